#version 450
// The photon grid's first pass (src/raytrace/photons): each stored
// photon finds its bucket (photon_grid.glsl) and takes its rank there by
// an atomic add on the bucket's count; both go into its record for the
// scatter (photons_scatter.comp). Oracle: tests/photons.rs (the gathered
// irradiance against src/reference/photons.rs; every stored photon found
// once).
#include "photon_grid.glsl"

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) buffer Photons { Photon p[]; } photons;
layout(std430, set = 0, binding = 1) buffer Counts { uint c[]; } counts;
layout(push_constant) uniform Grid {
    uvec4 sizes; // photons, the table's size
    vec4 cell;   // x: the cell's edge 2r
} grid;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= grid.sizes.x || photons.p[i].position.w == 0.0) {
        return;
    }
    uint b = photon_bucket(photon_cell(photons.p[i].position.xyz, grid.cell.x), grid.sizes.y);
    uint rank = atomicAdd(counts.c[b], 1u);
    photons.p[i].power.w = uintBitsToFloat(rank);
    photons.p[i].normal.w = uintBitsToFloat(b);
}
