#version 450
// The per-element reduction (lecture section 51.5), by counting instead of
// the lecture's sort: one workgroup per element of the block adds each
// pixel's weight of its tile into the element's dense row of m sums, at
// the macroelement the pixel sees. The weights are fixed point (units of
// 2^-30, each at least 1; a row's sum, at most about pi, stays below 2^32)
// and added with integer atomics, so the sums are exact and do not depend
// on the order of the adds. The add that finds a column at 0 is the
// column's first: it sets the column's bit in the element's `touched`
// words and counts it, so `counts` gets the row's length without a scan of
// the row. scatter.comp later moves the touched columns into CSR, in
// column order, and clears what this wrote.
// Oracle: reference/form_factors.rs, through tests/radiosity.rs.
#define NONE 0xffffffffu
#define THREADS 64u
layout(local_size_x = 64) in;
layout(set = 0, binding = 0) uniform utexture2D ids;
layout(set = 0, binding = 1) uniform sampler ids_sampler;
layout(std430, set = 0, binding = 2) readonly buffer Weights {
    uint weight[]; // per tile pixel, row-major, fixed point
} weights;
layout(std430, set = 0, binding = 3) buffer Dense {
    uint sum[]; // per element of the block, m sums (0 where untouched)
} dense;
layout(std430, set = 0, binding = 4) buffer Touched {
    uint bits[]; // per element of the block, ceil(m / 32) words
} touched;
layout(std430, set = 0, binding = 5) writeonly buffer Counts {
    uint count[];
} counts;
layout(push_constant) uniform Block {
    uvec4 tile; // x: tile width, y: tile height, z: tiles per row of the image
    uvec4 row;  // x: m, y: words per element of `touched`
} block;
shared uint found;

void main() {
    uint e = gl_WorkGroupID.x;
    uint t = gl_LocalInvocationID.x;
    if (t == 0u) {
        found = 0u;
    }
    barrier();
    uint tw = block.tile.x;
    uint pixels = block.tile.x * block.tile.y;
    ivec2 origin = ivec2((e % block.tile.z) * tw, (e / block.tile.z) * block.tile.y);
    uint row = e * block.row.x;
    uint words = e * block.row.y;
    uint mine = 0u;
    for (uint k = t; k < pixels; k += THREADS) {
        uint id = texelFetch(usampler2D(ids, ids_sampler), origin + ivec2(k % tw, k / tw), 0).r;
        if (id != NONE && atomicAdd(dense.sum[row + id], weights.weight[k]) == 0u) {
            atomicOr(touched.bits[words + id / 32u], 1u << (id % 32u));
            mine += 1u;
        }
    }
    atomicAdd(found, mine);
    barrier();
    if (t == 0u) {
        counts.count[e] = found;
    }
}
