// G's CSR page into row blocks (src/radiosity/blocks.rs, read by
// gather_blocks.comp): per block of 8 consecutive rows, the union of its
// rows' columns in chunks of 8 (the last padded with column 0), and per
// chunk and row of the block the row's 8 weights there (0 where the row
// has no entry in that column). A subgroup of 8 lanes merges a block, a
// lane a row, 8 blocks a workgroup: each step takes the least column at
// the rows' heads (subgroupMin) and moves on every head holding it, so
// each entry lands once in a slot of its own column (rows in column order,
// as scatter.comp writes them, give the union; unsorted rows or a column
// twice only waste slots). COUNT: each counted block's chunks and entries
// into `chunks` (every block, or every `counting.x`th for an estimate of the
// fill, `Blocks::new`); else
// the chunks themselves, from the block's first chunk (the prefix sum of
// the counts, relative to the page of blocks): row l's weights of chunk q
// into an RGBA32F image at texels 16 q + l (its first four columns) and
// 16 q + 8 + l, the chunk's column s into an R32UI image at texel 8 q + s.
// Oracle: tests/radiosity.rs, the solve on blocks against the CPU's f64
// iteration on the CSR.
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_arithmetic : require
#include "packet_texel.glsl"
#define ROWS 8u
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
    uvec4 counting; // x: the stride between the blocks counted (COUNT)
} p;
#ifndef COUNT
// Chunk q's texels of row l (its weights) and of column l (its column).
void store(uint q, uint l, vec4 w[2], uint column) {
    imageStore(weights, packet_texel(16u * q + l), w[0]);
    imageStore(weights, packet_texel(16u * q + 8u + l), w[1]);
    imageStore(columns, packet_texel(8u * q + l), uvec4(column));
}
#endif
void main() {
    // Block b of the page, by the subgroup's own numbering: the whole
    // subgroup takes the same branches, so every lane reaches subgroupMin.
    uint b = gl_WorkGroupID.x * 8u + gl_SubgroupID;
#ifdef COUNT
    uint slot = p.page.w + b;
    b *= p.counting.x;
#endif
    uint l = gl_SubgroupInvocationID;
    if (b * ROWS >= p.page.y) {
        return;
    }
    uint r = b * ROWS + l;
    uint head = 0u;
    uint end = 0u;
    if (r < p.page.y) {
        head = g_start.start[p.page.x + r] - p.page.z;
        end = g_start.start[p.page.x + r + 1u] - p.page.z;
    }
    uint k = 0u;
#ifdef COUNT
    uint entries_of_row = end - head;
#else
    // The chunk's weights so far shift in from the end (a register move,
    // where an index into them would be a store to memory on llvmpipe).
    uint q = first.chunk[b];
    vec4 w[2] = vec4[2](vec4(0.0), vec4(0.0));
    uint mine = 0u;
#endif
    while (true) {
        uint c = NONE;
        if (head < end) {
            c = g_column.column[head];
        }
        uint least = subgroupMin(c);
        if (least == NONE) {
            break;
        }
        bool here = c == least;
#ifndef COUNT
        float v = 0.0;
        if (here) {
            v = g_value.value[head];
        }
        w = vec4[2](vec4(w[0].yzw, w[1].x), vec4(w[1].yzw, v));
        if ((k & 7u) == l) {
            mine = least;
        }
        if ((k & 7u) == 7u) {
            store(q, l, w, mine);
            q += 1u;
        }
#endif
        head += here ? 1u : 0u;
        k += 1u;
    }
#ifdef COUNT
    uint entries = subgroupAdd(entries_of_row);
    if (l == 0u) {
        counts.chunks[2u * slot] = (k + 7u) >> 3;
        counts.chunks[2u * slot + 1u] = entries;
    }
#else
    if ((k & 7u) != 0u) {
        for (uint s = k & 7u; s < 8u; ++s) {
            w = vec4[2](vec4(w[0].yzw, w[1].x), vec4(w[1].yzw, 0.0));
        }
        store(q, l, w, l < (k & 7u) ? mine : 0u);
    }
#endif
}
