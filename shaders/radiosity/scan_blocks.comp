#version 450
// A prefix sum over any length, level by level (lecture section 51.3): each
// workgroup scans its 1024 values in place (scan.glsl) and writes their
// total, which the next level scans; scan_add.comp then adds each block's
// predecessors. Oracle: the macroelement numbers against
// elements::number_macroelements, in tests/radiosity.rs.
#define THREADS 1024u
layout(local_size_x = 1024) in;
layout(std430, set = 0, binding = 0) buffer Values { uint value[]; } values;
layout(std430, set = 0, binding = 1) writeonly buffer Totals { uint total[]; } totals;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: values
} p;
shared uint scan[2u * THREADS];
#define SCAN scan
#define SCAN_THREADS THREADS
#include "scan.glsl"

void main() {
    uint t = gl_LocalInvocationID.x;
    uint k = gl_WorkGroupID.x * THREADS + t;
    uint sum = inclusive_scan(t, k < p.sizes.x ? values.value[k] : 0u);
    if (k < p.sizes.x) {
        values.value[k] = sum;
    }
    if (t == THREADS - 1u) {
        totals.total[gl_WorkGroupID.x] = sum;
    }
}
