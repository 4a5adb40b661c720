#version 450
// The photon grid's prefix sum (src/raytrace/photons): starts[b] = the
// photons in buckets before b, starts[table] = all of them. One workgroup:
// each invocation sums its run of buckets, the runs' sums are scanned in
// shared memory (Hillis-Steele), then each invocation writes its run.
// Oracle: tests/photons.rs (starts[table] is the stored photons' count
// read back from the photons themselves).

#define GROUP 256
layout(local_size_x = GROUP) in;

layout(std430, set = 0, binding = 0) readonly buffer Counts { uint c[]; } counts;
layout(std430, set = 0, binding = 1) writeonly buffer Starts { uint s[]; } starts;
layout(push_constant) uniform Scan {
    uvec4 sizes; // x: the table's size (a multiple of GROUP)
} scan;

shared uint sums[GROUP];

void main() {
    uint me = gl_LocalInvocationID.x;
    uint run = scan.sizes.x / GROUP;
    uint first = me * run;
    uint total = 0u;
    for (uint b = first; b < first + run; ++b) {
        total += counts.c[b];
    }
    sums[me] = total;
    barrier();
    for (uint step = 1u; step < GROUP; step *= 2u) {
        uint add = me >= step ? sums[me - step] : 0u;
        barrier();
        sums[me] += add;
        barrier();
    }
    uint at = sums[me] - total;
    for (uint b = first; b < first + run; ++b) {
        starts.s[b] = at;
        at += counts.c[b];
    }
    if (me == GROUP - 1u) {
        starts.s[scan.sizes.x] = at;
    }
}
