#version 450
// The photon grid's last pass (src/raytrace/photons): each stored photon
// goes to sorted[starts[bucket] + rank], its bucket and rank from
// photons_count.comp. Oracle: tests/photons.rs.
#include "photon_grid.glsl"

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Photons { Photon p[]; } photons;
layout(std430, set = 0, binding = 1) readonly buffer Starts { uint s[]; } starts;
layout(std430, set = 0, binding = 2) writeonly buffer Sorted { Photon p[]; } sorted;
layout(push_constant) uniform Scatter {
    uvec4 sizes; // x: photons
} scatter;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= scatter.sizes.x) {
        return;
    }
    Photon P = photons.p[i];
    if (P.position.w == 0.0) {
        return;
    }
    sorted.p[starts.s[floatBitsToUint(P.normal.w)] + floatBitsToUint(P.power.w)] = P;
}
