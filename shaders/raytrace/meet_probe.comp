#version 450
// What the tracers meet on CSG solids and Bézier patches (trace_scene.glsl's
// solids_meet over src/raytrace/trace_scene.rs's buffers) for given rays,
// so that tests/raytrace.rs checks the uploaded scene end to end (the nets
// in world space, the materials renumbered, the normals face-forwarded)
// against the CPU's patch and CSG hits. Per ray (o, d): (t, n) and
// (found, outside, material as bits, 0). The lights bind as in the tracers
// (brdf.glsl declares them); the triangles are not traced here.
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
} probe;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= probe.count) {
        return;
    }
    Meeting m = Meeting(0.0, vec3(0.0), vec3(0.0), false, 0u);
    bool found = solids_meet(rays.ray[i].o.xyz, rays.ray[i].d.xyz, 3.0e38, m);
    met.m[2u * i] = vec4(m.t, m.n);
    met.m[2u * i + 1u] = vec4(found ? 1.0 : 0.0, m.outside ? 1.0 : 0.0, uintBitsToFloat(m.material), 0.0);
}
