#version 450
// The per-element reduction (lecture section 51.5): one workgroup per
// element of the block; its tile's (macroelement id, weight) pairs go to
// shared memory, padded with NONE to 4096 (3 N^2 <= 4096 for N <= 36), are
// sorted by id with a bitonic network, and the first pixel of each run of
// equal ids sums the run's weights: one entry of row i of G, appended to
// the element's row with an atomic counter (the CPU sorts rows by column).
// 4096 uints and 4096 floats are the 32 KiB of shared memory lavapipe has.
// Oracle: reference/form_factors.rs, through tests/radiosity.rs.
#define NONE 0xffffffffu
#define PAIRS 4096u
#define THREADS 1024u
layout(local_size_x = 1024) in;
layout(set = 0, binding = 0) uniform utexture2D ids;
layout(set = 0, binding = 1) uniform sampler ids_sampler;
layout(std430, set = 0, binding = 2) readonly buffer Weights {
    float weight[]; // per tile pixel, row-major
} weights;
layout(std430, set = 0, binding = 3) buffer Rows {
    // Per element of the block: `PAIRS` slots of (id, weight bits).
    uvec2 entry[];
} rows;
layout(std430, set = 0, binding = 4) buffer Counts {
    uint count[];
} counts;
layout(push_constant) uniform Block {
    uvec4 tile; // x: tile width, y: tile height, z: tiles per row of the image, w: elements in the block
} block;
shared uint key[PAIRS];
shared float value[PAIRS];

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
    for (uint k = t; k < PAIRS; k += THREADS) {
        uint id = key[k];
        if (id != NONE && (k == 0u || key[k - 1u] != id)) {
            float sum = 0.0;
            for (uint j = k; j < PAIRS && key[j] == id; ++j) {
                sum += value[j];
            }
            uint slot = atomicAdd(counts.count[e], 1u);
            rows.entry[e * PAIRS + slot] = uvec2(id, floatBitsToUint(sum));
        }
    }
}
