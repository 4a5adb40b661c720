#version 450
// The test kernel of csg.glsl and bezier.glsl (tests/raytrace_prims.rs):
// one invocation per ray, the nearest hit on the CSG solids (mode 0) or on
// the Bézier patches (mode 1) written out for comparison with the CPU.
#define CSG_SET 0
#define CSG_BINDING 0
#include "csg.glsl"
#define BEZIER_SET 0
#define BEZIER_BINDING (CSG_BINDING + CSG_BINDINGS)
#include "bezier.glsl"
layout(local_size_x = 64) in;
struct Ray {
    vec4 o; // w: t_min
    vec4 d; // w: t_max
};
struct Hit {
    vec4 normal_t;   // xyz: the normal; w: t, or -1 for a miss
    vec4 uv;         // Bézier: (u, v)
    uvec4 ids;       // the leaf or patch, material, front, solid
};
layout(std430, set = 0, binding = 4) readonly buffer Rays { Ray r[]; } rays;
layout(std430, set = 0, binding = 5) writeonly buffer Hits { Hit h[]; } hits;
layout(push_constant) uniform Params {
    uvec4 p; // x: rays, y: mode
} params;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.p.x) {
        return;
    }
    Ray ray = rays.r[i];
    Hit out_hit = Hit(vec4(0.0, 0.0, 0.0, -1.0), vec4(0.0), uvec4(0u));
    if (params.p.y == 0u) {
        CsgHit h;
        if (csg_closest_hit(ray.o.xyz, ray.d.xyz, ray.o.w, ray.d.w, h)) {
            out_hit = Hit(vec4(h.normal, h.t), vec4(0.0), uvec4(h.primitive, h.material, h.front ? 1u : 0u, h.solid));
        }
    } else {
        BezierHit h;
        if (bezier_closest_hit(ray.o.xyz, ray.d.xyz, ray.o.w, ray.d.w, h)) {
            out_hit = Hit(vec4(h.normal, h.t), vec4(h.uv, 0.0, 0.0), uvec4(h.patch_index, h.material, 1u, 0u));
        }
    }
    hits.h[i] = out_hit;
}
