// G's CSR page into row blocks (src/radiosity/blocks.rs, read by
// gather_blocks.comp): per block of 8 consecutive rows, the union of its
// rows' columns in chunks of four (the last padded with column 0), and per
// chunk and row of the block the row's four weights there (0 where the
// row has no entry in that column). An invocation a block merges its
// rows' columns: each step takes the least column at the rows' heads and
// moves on every head holding it, so each entry lands once in a slot of
// its own column (rows in column order, as scatter.comp writes them, give
// the union; unsorted rows only waste slots). COUNT: each block's chunks
// into `chunks`; else the chunks themselves, from the block's first chunk
// (the prefix sum of the counts, relative to the block page), weights
// into an RGBA32F image (chunk q, row l at texel 8 q + l), columns into a
// buffer (a uvec4 a chunk).
// Oracle: tests/radiosity.rs, the solve on blocks against the CPU's f64
// iteration on the CSR.
#include "packet_texel.glsl"
#define ROWS 8u
#define CHUNK 8u
#define NONE 0xffffffffu
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Start { uint start[]; } g_start;
layout(std430, set = 0, binding = 1) readonly buffer Column { uint column[]; } g_column;
layout(std430, set = 0, binding = 2) readonly buffer Value { float value[]; } g_value;
#ifdef COUNT
layout(std430, set = 0, binding = 3) writeonly buffer Chunks { uint chunks[]; } counts;
#else
layout(std430, set = 0, binding = 3) readonly buffer First { uint chunk[]; } first;
layout(set = 0, binding = 4, rgba32f) writeonly uniform image2D weights;
layout(set = 0, binding = 5, r32ui) writeonly uniform uimage2D columns;
#endif
layout(push_constant) uniform Page {
    uvec4 page; // x: the blocks' first row, y: their rows, z: the G page's first offset, w: the first block's count slot
} p;
#ifndef COUNT
// Chunk q: row l's weights at texels 16 q + l (its first four columns)
// and 16 q + 8 + l, its columns at texels 8 q to 8 q + 7.
void store(uint q, vec4 w[2 * ROWS], uint c[CHUNK]) {
    for (uint l = 0u; l < ROWS; ++l) {
        imageStore(weights, packet_texel(2u * ROWS * q + l), w[2u * l]);
        imageStore(weights, packet_texel(2u * ROWS * q + ROWS + l), w[2u * l + 1u]);
    }
    for (uint s = 0u; s < CHUNK; ++s) {
        imageStore(columns, packet_texel(CHUNK * q + s), uvec4(c[s]));
    }
}
#endif
void main() {
    uint b = gl_GlobalInvocationID.x;
    if (b * ROWS >= p.page.y) {
        return;
    }
    uint head[ROWS];
    uint end[ROWS];
    for (uint l = 0u; l < ROWS; ++l) {
        uint r = b * ROWS + l;
        bool row = r < p.page.y;
        head[l] = row ? g_start.start[p.page.x + r] - p.page.z : 0u;
        end[l] = row ? g_start.start[p.page.x + r + 1u] - p.page.z : 0u;
    }
    uint k = 0u;
#ifndef COUNT
    uint q = first.chunk[b];
    vec4 w[2 * ROWS];
    uint c[CHUNK];
#endif
    while (true) {
        uint least = NONE;
        for (uint l = 0u; l < ROWS; ++l) {
            if (head[l] < end[l]) {
                least = min(least, g_column.column[head[l]]);
            }
        }
        if (least == NONE) {
            break;
        }
        for (uint l = 0u; l < ROWS; ++l) {
            bool here = head[l] < end[l] && g_column.column[head[l]] == least;
#ifndef COUNT
            w[2u * l + ((k >> 2) & 1u)][k & 3u] = here ? g_value.value[head[l]] : 0.0;
#endif
            head[l] += here ? 1u : 0u;
        }
#ifndef COUNT
        c[k & 7u] = least;
        if ((k & 7u) == 7u) {
            store(q, w, c);
            q += 1u;
        }
#endif
        k += 1u;
    }
#ifdef COUNT
    counts.chunks[p.page.w + b] = (k + 7u) >> 3;
#else
    if ((k & 7u) != 0u) {
        for (uint s = k & 7u; s < CHUNK; ++s) {
            c[s] = 0u;
            for (uint l = 0u; l < ROWS; ++l) {
                w[2u * l + (s >> 2)][s & 3u] = 0.0;
            }
        }
        store(q, w, c);
    }
#endif
}
