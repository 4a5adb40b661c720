#version 450
// The per-element reduction (lecture section 51.5): one workgroup per
// element of the block; its tile's (macroelement id, weight) pairs go to
// shared memory, padded with NONE to 4096 (3 N^2 <= 4096 for N <= 36), are
// sorted by id with a bitonic network; a flag marks the first pixel of each
// run of equal ids, which sums the run's weights, and a prefix sum of the
// flags over the workgroup (scan.glsl) gives each run its place: row i of
// G, by column, in the element's slots of `rows`, its length in `counts`.
// 4096 uints and 4096 floats are the 32 KiB of shared memory lavapipe has,
// so the scan reuses the sorted keys' array once the runs are read.
// Oracle: reference/form_factors.rs, through tests/radiosity.rs.
#define NONE 0xffffffffu
#define PAIRS 4096u
#define THREADS 1024u
#define PER_THREAD 4u // PAIRS / THREADS
layout(local_size_x = 1024) in;
layout(set = 0, binding = 0) uniform utexture2D ids;
layout(set = 0, binding = 1) uniform sampler ids_sampler;
layout(std430, set = 0, binding = 2) readonly buffer Weights {
    float weight[]; // per tile pixel, row-major
} weights;
layout(std430, set = 0, binding = 3) writeonly buffer Rows {
    // Per element of the block: `PAIRS` slots of (id, weight bits).
    uvec2 entry[];
} rows;
layout(std430, set = 0, binding = 4) writeonly buffer Counts {
    uint count[];
} counts;
layout(push_constant) uniform Block {
    uvec4 tile; // x: tile width, y: tile height, z: tiles per row of the image, w: elements in the block
} block;
shared uint key[PAIRS];
shared float value[PAIRS];
#define SCAN key
#define SCAN_THREADS THREADS
#include "scan.glsl"

void main() {
    uint e = gl_WorkGroupID.x;
    uint t = gl_LocalInvocationID.x;
    uint tw = block.tile.x;
    uint pixels = block.tile.x * block.tile.y;
    ivec2 origin = ivec2((e % block.tile.z) * tw, (e / block.tile.z) * block.tile.y);
    for (uint k = t; k < PAIRS; k += THREADS) {
        bool inside = k < pixels;
        ivec2 at = origin + ivec2(k % tw, k / tw);
        key[k] = inside ? texelFetch(usampler2D(ids, ids_sampler), at, 0).r : NONE;
        value[k] = inside ? weights.weight[k] : 0.0;
    }
    barrier();
    for (uint size = 2u; size <= PAIRS; size <<= 1) {
        for (uint stride = size >> 1; stride > 0u; stride >>= 1) {
            for (uint k = t; k < PAIRS; k += THREADS) {
                uint partner = k ^ stride;
                if (partner > k) {
                    bool ascending = (k & size) == 0u;
                    uint a = key[k];
                    uint b = key[partner];
                    if ((a > b) == ascending) {
                        key[k] = b;
                        key[partner] = a;
                        float v = value[k];
                        value[k] = value[partner];
                        value[partner] = v;
                    }
                }
            }
            barrier();
        }
    }
    // This thread's slots PER_THREAD t ..: the runs that start there, and
    // their sums.
    uint ids[PER_THREAD];
    float sums[PER_THREAD];
    uint runs = 0u;
    for (uint j = 0u; j < PER_THREAD; ++j) {
        uint k = PER_THREAD * t + j;
        uint id = key[k];
        if (id != NONE && (k == 0u || key[k - 1u] != id)) {
            float sum = 0.0;
            for (uint q = k; q < PAIRS && key[q] == id; ++q) {
                sum += value[q];
            }
            ids[runs] = id;
            sums[runs] = sum;
            runs += 1u;
        }
    }
    uint end = inclusive_scan(t, runs);
    for (uint j = 0u; j < runs; ++j) {
        rows.entry[e * PAIRS + end - runs + j] = uvec2(ids[j], floatBitsToUint(sums[j]));
    }
    if (t == THREADS - 1u) {
        counts.count[e] = end;
    }
}
