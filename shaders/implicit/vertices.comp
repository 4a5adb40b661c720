#version 450
// Implicit surfaces, step 3: each crossing edge's vertex, at its number from
// the flags' inclusive prefix sum, by linear interpolation of the samples
// (p = p_a + s_a / (s_a - s_b) (p_b - p_a)), its normal interpolated alike
// between the corners' gradients. Twin: geom/implicit/march.rs. Oracle:
// tests/implicit.rs.
layout(local_size_x = 64) in;
#include "grid.glsl"
layout(std430, set = 0, binding = 1) readonly buffer Numbers { uint number[]; } numbers;
struct Vertex {
    vec4 position;
    vec4 normal;
};
layout(std430, set = 0, binding = 2) writeonly buffer Vertices { Vertex v[]; } vertices;

void main() {
    uvec3 g = gl_GlobalInvocationID;
    uint kinds = p.points.w;
    if (g.x >= kinds * p.points.x || g.y >= p.points.y || g.z >= p.points.z) {
        return;
    }
    uvec3 a = uvec3(g.x / kinds, g.y, g.z);
    uint kind = g.x % kinds;
    if (!crosses(a, kind)) {
        return;
    }
    uint id = g.x + kinds * p.points.x * (g.y + p.points.y * g.z);
    uvec3 b = a + KIND_STEPS[kind];
    float sa = sample_at(a), sb = sample_at(b);
    float t = sa / (sa - sb);
    vec3 position = p.origin.xyz + p.spacing.xyz * (vec3(a) + t * vec3(KIND_STEPS[kind]));
    vec3 n = mix(gradient(a), gradient(b), t);
    float len = length(n);
    vertices.v[numbers.number[id] - 1u] = Vertex(vec4(position, 1.0), vec4(len > 0.0 ? n / len : vec3(0.0), 0.0));
}
