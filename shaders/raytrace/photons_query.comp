#version 450
// The photon map's irradiance at given points (photon_gather.glsl), for
// tests/photons.rs to compare with src/reference/photons.rs.
#define PHOTON_SET 0
#define PHOTON_BINDING 0
#include "photon_gather.glsl"

layout(local_size_x = 64) in;

struct Point {
    vec4 p; // xyz
    vec4 n; // xyz: unit normal
};
layout(std430, set = 0, binding = 3) readonly buffer Points { Point q[]; } points;
layout(std430, set = 0, binding = 4) writeonly buffer Irradiance { vec4 e[]; } irradiance;
layout(push_constant) uniform Query {
    uvec4 sizes; // x: points
} query;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i < query.sizes.x) {
        irradiance.e[i] = vec4(photon_irradiance(points.q[i].p.xyz, points.q[i].n.xyz), 0.0);
    }
}
