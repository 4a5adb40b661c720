// The scene as the ray tracers read it (src/raytrace/trace_scene.rs
// writes it): per triangle its vertex and geometric normals and material,
// indexed by BvhHit.triangle, and the materials; set 1, bindings 0 and 1.
// The CSG solids (csg.glsl) and Bézier patches (bezier.glsl) follow the
// BVH's buffers in its set. Included after bvh.glsl by whitted.comp and
// pathtrace.comp.
#ifndef UMBRA_TRACE_SCENE_GLSL
#define UMBRA_TRACE_SCENE_GLSL
#include "brdf.glsl"
#define CSG_SET BVH_SET
#define CSG_BINDING (BVH_BINDING + BVH_BINDINGS)
#include "csg.glsl"
#define BEZIER_SET BVH_SET
#define BEZIER_BINDING (CSG_BINDING + CSG_BINDINGS)
#include "bezier.glsl"

// A lighting override's word for none.
#define NO_OVERRIDE 0xffffffffu

struct TraceTriangle {
    vec4 n0; // the unit vertex normals
    vec4 n1;
    vec4 n2;
    vec4 face; // xyz: the unit geometric normal (front); w: the material, as bits
};
struct TraceMaterial {
    vec4 base;     // rgb: base colour; w: the BRDF's ior
    vec4 lobe;     // roughness, exponent, metallic, k_s
    vec4 emission; // rgb; w: the model code, as bits
    vec4 optics;   // rgb: mirror reflectance or glass tint; w: OPTICS_*
    vec4 extra;    // x: the glass's ior; y: anisotropy; z: its angle; w: double-sided (1)
};
layout(std430, set = 1, binding = 0) readonly buffer Triangles { TraceTriangle t[]; } triangles;
layout(std430, set = 1, binding = 1) readonly buffer Materials { TraceMaterial m[]; } materials;

struct Meeting {
    float t;
    vec3 n;       // unit shading normal, on the ray's side
    vec3 g;       // unit geometric normal, on the ray's side
    bool outside; // from the front face, or the sphere's outside
    uint material;
};

// The BRDF's view of material M at unit normal n (on the viewer's side),
// its model replaced by `override_model` unless that is NO_OVERRIDE; the
// scratch direction from no tangent (brdf.glsl's fallback).
Surface material_surface(TraceMaterial M, vec3 n, uint override_model) {
    uint code = floatBitsToUint(M.emission.w);
    if (override_model != NO_OVERRIDE) {
        code = override_model | (code & ~7u);
    }
    float shape = uses_exponent(code & 7u) ? M.lobe.y : M.lobe.x;
    vec3 t = scratch_direction(n, vec3(0.0), M.extra.z);
    return make_surface(n, t, M.base.rgb, code, vec4(shape, M.lobe.z, M.lobe.w, M.extra.y), M.base.w);
}

// What a BVH hit meets: the interpolated vertex normal and the face's,
// both turned to the ray's side.
Meeting triangle_meeting(BvhHit hit) {
    TraceTriangle T = triangles.t[hit.triangle];
    float side = hit.front ? 1.0 : -1.0;
    vec3 n = T.n0.xyz * (1.0 - hit.uv.x - hit.uv.y) + T.n1.xyz * hit.uv.x + T.n2.xyz * hit.uv.y;
    return Meeting(hit.t, normalize(n) * side, T.face.xyz * side, hit.front, floatBitsToUint(T.face.w));
}

// The nearest CSG solid or Bézier patch on o + t d, 0 < t < t_max, into m:
// a solid's normal is its outward one at the endpoint (outside: the ray
// enters); a patch's is p_u x p_v (the teapot's nets make it point
// inwards) reversed and face-forwarded, outside where that faces the ray.
// Both are their own geometric normals.
bool solids_meet(vec3 o, vec3 d, float t_max, inout Meeting m) {
    bool found = false;
    CsgHit c;
    if (csg_closest_hit(o, d, 0.0, t_max, c)) {
        vec3 n = c.front ? c.normal : -c.normal;
        m = Meeting(c.t, n, n, c.front, c.material);
        t_max = c.t;
        found = true;
    }
    BezierHit b;
    if (bezier_closest_hit(o, d, 0.0, t_max, b)) {
        bool outside = dot(b.normal, d) > 0.0;
        vec3 n = outside ? -b.normal : b.normal;
        m = Meeting(b.t, n, n, outside, b.material);
        found = true;
    }
    return found;
}

// Whether a CSG solid or a Bézier patch lies on o + t d, 0 < t < t_max.
bool solids_block(vec3 o, vec3 d, float t_max) {
    CsgHit c;
    BezierHit b;
    return csg_closest_hit(o, d, 0.0, t_max, c) || bezier_closest_hit(o, d, 0.0, t_max, b);
}
#endif
