#version 450
// What the tracers meet on CSG solids and Bézier patches (trace_scene.glsl's
// solids_meet over src/raytrace/trace_scene.rs's buffers) and, with
// `triangles` set, on the BVH's triangles (bvh_closest_hit and
// triangle_meeting), for given rays, so that tests check the uploaded
// scene end to end (the nets in world space, the materials renumbered, the
// normals face-forwarded, the triangle records found by the two-level
// BVH's numbering) against the CPU's hits. Per ray (o, d): (t, n),
// (found, outside, material as bits, 0) and (g, 0). The lights bind as in
// the tracers (brdf.glsl declares them); spheres are not traced here.
#define BVH_SET 0
#define BVH_BINDING 1
#include "bvh.glsl"
#include "trace_scene.glsl"
layout(local_size_x = 64) in;
struct ProbeRay {
    vec4 o;
    vec4 d;
};
layout(std430, set = 1, binding = 2) readonly buffer Rays { ProbeRay ray[]; } rays;
layout(std430, set = 1, binding = 3) writeonly buffer Met { vec4 m[]; } met;
layout(push_constant) uniform Probe {
    uint count;
    uint triangles; // 1: meet the BVH's triangles too
} probe;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= probe.count) {
        return;
    }
    vec3 o = rays.ray[i].o.xyz;
    vec3 d = rays.ray[i].d.xyz;
    Meeting m = Meeting(0.0, vec3(0.0), vec3(0.0), false, 0u, vec3(0.0));
    float t_max = 3.0e38;
    BvhHit hit;
    bool found = probe.triangles != 0u && bvh_closest_hit(o, d, t_max, hit);
    if (found) {
        m = triangle_meeting(hit);
        t_max = hit.t;
    }
    found = solids_meet(o, d, t_max, m) || found;
    met.m[3u * i] = vec4(m.t, m.n);
    met.m[3u * i + 1u] = vec4(found ? 1.0 : 0.0, m.outside ? 1.0 : 0.0, uintBitsToFloat(m.material), 0.0);
    met.m[3u * i + 2u] = vec4(m.g, 0.0);
}
