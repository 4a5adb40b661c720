#version 450
// The per-element reduction (lecture section 51.5): one workgroup per
// element of the block; its tile's (macroelement id, weight) pairs,
// padded with NONE to 4096 (3 N^2 <= 4096 for N <= 36), are sorted by id
// with a bitonic network; each run of equal ids is summed, and a prefix
// sum over the workgroup (scan.glsl) of the runs each invocation starts
// (the lecture's first-occurrence flags, counted per invocation) gives
// each run its place: row i of G, by column, in the element's slots of
// `rows`, its length in `counts`.
//
// Each invocation holds OWN consecutive pairs in registers: the network's
// steps with a stride below OWN exchange within one invocation, without a
// barrier (45 barriers instead of 79), and each run is summed from the
// invocations' partial sums (a run crossing invocations collects the
// heads of those it covers), not pixel by pixel. 4096 uints and 4096
// floats are the 32 KiB of shared memory lavapipe has; the summing and the
// scan reuse them once the pairs are in registers.
// Oracle: reference/form_factors.rs, through tests/radiosity.rs.
#define NONE 0xffffffffu
#define PAIRS 4096u
#define THREADS 256u
#define OWN 16u // PAIRS / THREADS
layout(local_size_x = 256) in;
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
    uvec4 tile; // x: tile width, y: tile height, z: tiles per row of the image
} block;
shared uint key[PAIRS];
shared float value[PAIRS];
#define SCAN key
#define SCAN_THREADS THREADS
#include "scan.glsl"

// This invocation's pairs base .. base + OWN - 1.
uint own_key[OWN];
float own_value[OWN];

// The network's steps of sequence `size` from `stride` down to 1, within
// this invocation's pairs (stride < OWN).
void own_steps(uint base, uint size, uint stride) {
    for (; stride > 0u; stride >>= 1) {
        for (uint j = 0u; j < OWN; ++j) {
            uint partner = j ^ stride;
            bool ascending = ((base + j) & size) == 0u;
            if (partner > j && (own_key[j] > own_key[partner]) == ascending) {
                uint k = own_key[j];
                own_key[j] = own_key[partner];
                own_key[partner] = k;
                float v = own_value[j];
                own_value[j] = own_value[partner];
                own_value[partner] = v;
            }
        }
    }
}

void load_own(uint base) {
    for (uint j = 0u; j < OWN; ++j) {
        own_key[j] = key[base + j];
        own_value[j] = value[base + j];
    }
}

void store_own(uint base) {
    for (uint j = 0u; j < OWN; ++j) {
        key[base + j] = own_key[j];
        value[base + j] = own_value[j];
    }
}

void main() {
    uint e = gl_WorkGroupID.x;
    uint t = gl_LocalInvocationID.x;
    uint base = OWN * t;
    uint tw = block.tile.x;
    uint pixels = block.tile.x * block.tile.y;
    ivec2 origin = ivec2((e % block.tile.z) * tw, (e / block.tile.z) * block.tile.y);
    for (uint j = 0u; j < OWN; ++j) {
        uint k = base + j;
        bool inside = k < pixels;
        own_key[j] = inside ? texelFetch(usampler2D(ids, ids_sampler), origin + ivec2(k % tw, k / tw), 0).r : NONE;
        own_value[j] = inside ? weights.weight[k] : 0.0;
    }
    for (uint size = 2u; size <= OWN; size <<= 1) {
        own_steps(base, size, size >> 1);
    }
    store_own(base);
    barrier();
    for (uint size = 2u * OWN; size <= PAIRS; size <<= 1) {
        for (uint stride = size >> 1; stride >= OWN; stride >>= 1) {
            for (uint q = t; q < PAIRS / 2u; q += THREADS) {
                uint lo = (q / stride) * 2u * stride + q % stride;
                uint hi = lo + stride;
                bool ascending = (lo & size) == 0u;
                uint a = key[lo];
                uint b = key[hi];
                if ((a > b) == ascending) {
                    key[lo] = b;
                    key[hi] = a;
                    float v = value[lo];
                    value[lo] = value[hi];
                    value[hi] = v;
                }
            }
            barrier();
        }
        load_own(base);
        own_steps(base, size, OWN >> 1);
        store_own(base);
        barrier();
    }
    // The runs that start in this invocation's pairs, summed within them;
    // `head` sums the leading pairs that continue the run before them.
    uint before = t == 0u ? NONE : key[base - 1u];
    uint run_ids[OWN];
    float sums[OWN];
    uint runs = 0u;
    float head = 0.0;
    uint last = before;
    for (uint j = 0u; j < OWN; ++j) {
        uint id = own_key[j];
        if (id == NONE) {
            break;
        }
        if (id != last) {
            run_ids[runs] = id;
            sums[runs] = own_value[j];
            runs += 1u;
            last = id;
        } else if (runs == 0u) {
            head += own_value[j];
        } else {
            sums[runs - 1u] += own_value[j];
        }
    }
    // The last run collects the heads of the invocations after this one,
    // while they continue it whole.
    barrier();
    value[t] = head;
    key[t] = uint(runs == 0u && own_key[0] != NONE);
    barrier();
    if (runs > 0u) {
        for (uint q = t + 1u; q < THREADS; ++q) {
            sums[runs - 1u] += value[q];
            if (key[q] == 0u) {
                break;
            }
        }
    }
    uint end = inclusive_scan(t, runs);
    for (uint j = 0u; j < runs; ++j) {
        rows.entry[e * PAIRS + end - runs + j] = uvec2(run_ids[j], floatBitsToUint(sums[j]));
    }
    if (t == THREADS - 1u) {
        counts.count[e] = end;
    }
}
