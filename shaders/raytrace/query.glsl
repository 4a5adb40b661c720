// The BVH query harness (src/raytrace/query.rs), the body of query.comp
// and of query_stats.comp (BVH_STATS: bvh.glsl's counters too): each
// invocation reads a ray (o, d, t_max) and writes its closest hit through
// bvh_closest_hit and/or its any-hit flag through bvh_any_hit (push
// constant `queries`: bit 0 closest, bit 1 any). Checked against brute
// force in f64 over every asset in tests/raytrace_bvh.rs, the counters
// against the CPU traversal's; timed in benches/raytrace.rs.
#define BVH_SET 0
#define BVH_BINDING 0
#include "bvh.glsl"
layout(local_size_x = 64) in;
struct Ray {
    vec4 o; // w: t_max
    vec4 d;
};
layout(std430, set = 0, binding = BVH_BINDINGS) readonly buffer Rays { Ray ray[]; } rays;
// Per ray: (t, triangle, u, v) as bits (triangle ~0 for none), then
// (front, any hit, 0, 0), then the counters (0 without BVH_STATS).
layout(std430, set = 0, binding = BVH_BINDINGS + 1) writeonly buffer Hits { uvec4 hit[]; } hits;
layout(push_constant) uniform Params {
    uvec4 p; // x: rays, y: queries
} params;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= params.p.x) {
        return;
    }
    Ray r = rays.ray[i];
    uvec4 closest = uvec4(0u, 0xffffffffu, 0u, 0u);
    uint front = 0u;
    if ((params.p.y & 1u) != 0u) {
        BvhHit h;
        if (bvh_closest_hit(r.o.xyz, r.d.xyz, r.o.w, h)) {
            closest = uvec4(floatBitsToUint(h.t), h.triangle, floatBitsToUint(h.uv.x), floatBitsToUint(h.uv.y));
            front = h.front ? 1u : 0u;
        }
    }
    uint any = 0u;
    if ((params.p.y & 2u) != 0u) {
        any = bvh_any_hit(r.o.xyz, r.d.xyz, r.o.w) ? 1u : 0u;
    }
    hits.hit[3u * i] = closest;
    hits.hit[3u * i + 1u] = uvec4(front, any, 0u, 0u);
#ifdef BVH_STATS
    hits.hit[3u * i + 2u] = bvh_stats;
#else
    hits.hit[3u * i + 2u] = uvec4(0u);
#endif
}
