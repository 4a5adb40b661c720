// The scene as the ray tracers read it (src/raytrace/trace_scene.rs
// writes it): per triangle its vertex and geometric normals and material,
// indexed by BvhHit.triangle, and the materials; set 1, bindings 0 and 1.
// The CSG solids (csg.glsl) and Bézier patches (bezier.glsl) follow the
// BVH's buffers in its set, then each triangle's UVs and vertex colours
// and the base-colour textures' texels (linear RGBA, every texture at its
// own offset and size), sampled here at level 0 with the texture's
// magnification filter and wrap modes, as reference::texture::sample does
// (no sampler object: a storage buffer of texels, filtered by hand).
// Included after bvh.glsl by whitted.comp and pathtrace.comp.
#ifndef UMBRA_TRACE_SCENE_GLSL
#define UMBRA_TRACE_SCENE_GLSL
#include "brdf.glsl"
#define CSG_SET BVH_SET
#define CSG_BINDING (BVH_BINDING + BVH_BINDINGS)
#include "csg.glsl"
#define BEZIER_SET BVH_SET
#define BEZIER_BINDING (CSG_BINDING + CSG_BINDINGS)
#include "bezier.glsl"
#define SURFACE_BINDING (BEZIER_BINDING + BEZIER_BINDINGS)
#define TEXELS_BINDING (SURFACE_BINDING + 1)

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
    vec4 uv_row0;  // the base-colour slot's UV map, row 0; w: its UV set
    vec4 uv_row1;  // row 1
    uvec4 texture; // the base-colour texture: first texel (NO_TEXTURE: none), width, height, TEXTURE_* bits
};
// A triangle's vertex k: uv[k] = (TEXCOORD_0, TEXCOORD_1), color[k] COLOR_0.
struct TraceSurface {
    vec4 uv[3];
    vec4 color[3];
};
layout(std430, set = 1, binding = 0) readonly buffer Triangles { TraceTriangle t[]; } triangles;
layout(std430, set = 1, binding = 1) readonly buffer Materials { TraceMaterial m[]; } materials;
layout(std430, set = BVH_SET, binding = SURFACE_BINDING) readonly buffer Surfaces { TraceSurface s[]; } surfaces;
layout(std430, set = BVH_SET, binding = TEXELS_BINDING) readonly buffer Texels { vec4 t[]; } texels;

// TraceMaterial.texture.w: wrap_u in bits 0-1, wrap_v in 2-3 (WRAP_*;
// 0 repeats),
// TEXTURE_LINEAR for a linear magnification filter (else nearest).
#define NO_TEXTURE 0xffffffffu
#define WRAP_MIRRORED 1u
#define WRAP_CLAMP 2u
#define TEXTURE_LINEAR 16u

struct Meeting {
    float t;
    vec3 n;       // unit shading normal, on the ray's side
    vec3 g;       // unit geometric normal, on the ray's side
    bool outside; // from the front face, or the sphere's outside
    uint material;
    vec3 base;    // the base colour here (x texture x vertex colour on a triangle)
};

// A meeting on an untextured surface (a sphere, a solid, a patch): its
// base colour the material's.
Meeting plain_meeting(float t, vec3 n, vec3 g, bool outside, uint material) {
    return Meeting(t, n, g, outside, material, materials.m[material].base.rgb);
}

// i mod size, in [0, size), for negative i too: in integers (a float
// division may round k size / size below k on devices whose division is
// not exact, a texel past the row), and % on non-negative operands only
// (GLSL leaves it undefined on negative ones).
int floor_mod(int i, int size) {
    int r = abs(i) % size;
    return i < 0 && r != 0 ? size - r : r;
}

// Texel index i wrapped into [0, size) by `mode` (the Vulkan spec's
// "Wrapping Operation").
int wrapped(int i, int size, uint mode) {
    if (mode == WRAP_CLAMP) {
        return clamp(i, 0, size - 1);
    }
    if (mode == WRAP_MIRRORED) {
        int period = floor_mod(i, 2 * size);
        return period < size ? period : 2 * size - 1 - period;
    }
    return floor_mod(i, size);
}

vec4 texel_at(uvec4 T, ivec2 i) {
    int w = int(T.y);
    int x = wrapped(i.x, w, T.w & 3u);
    int y = wrapped(i.y, int(T.z), (T.w >> 2u) & 3u);
    return texels.t[T.x + uint(y * w + x)];
}

// The base-colour texture of M at uv, level 0 with its magnification
// filter (linear: the four texels around uv x size - 0.5); white without one.
vec4 base_texture(TraceMaterial M, vec2 uv) {
    uvec4 T = M.texture;
    if (T.x == NO_TEXTURE) {
        return vec4(1.0);
    }
    vec2 size = vec2(T.yz);
    if ((T.w & TEXTURE_LINEAR) == 0u) {
        return texel_at(T, ivec2(floor(uv * size)));
    }
    vec2 p = uv * size - 0.5;
    vec2 b = floor(p);
    vec2 f = p - b;
    ivec2 i = ivec2(b);
    vec4 row0 = mix(texel_at(T, i), texel_at(T, i + ivec2(1, 0)), f.x);
    vec4 row1 = mix(texel_at(T, i + ivec2(0, 1)), texel_at(T, i + ivec2(1, 1)), f.x);
    return mix(row0, row1, f.y);
}

// Base colour x texture x vertex colour at a BVH hit on material M: the
// UVs of the slot's set interpolated, then mapped by its UV map's rows.
vec3 triangle_base(BvhHit hit, TraceMaterial M) {
    TraceSurface S = surfaces.s[hit.triangle];
    vec3 w = vec3(1.0 - hit.uv.x - hit.uv.y, hit.uv.x, hit.uv.y);
    vec4 uvs = S.uv[0] * w.x + S.uv[1] * w.y + S.uv[2] * w.z;
    vec3 uv = vec3(M.uv_row0.w == 1.0 ? uvs.zw : uvs.xy, 1.0);
    vec2 mapped = vec2(dot(M.uv_row0.xyz, uv), dot(M.uv_row1.xyz, uv));
    vec4 colour = S.color[0] * w.x + S.color[1] * w.y + S.color[2] * w.z;
    return M.base.rgb * base_texture(M, mapped).rgb * colour.rgb;
}

// The BRDF's view of material M of base colour `base` (Meeting.base) at
// unit normal n (on the viewer's side), its model replaced by
// `override_model` unless that is NO_OVERRIDE; the scratch direction from
// no tangent (brdf.glsl's fallback).
Surface material_surface(TraceMaterial M, vec3 base, vec3 n, uint override_model) {
    uint code = floatBitsToUint(M.emission.w);
    if (override_model != NO_OVERRIDE) {
        code = override_model | (code & ~7u);
    }
    float shape = uses_exponent(code & 7u) ? M.lobe.y : M.lobe.x;
    vec3 t = scratch_direction(n, vec3(0.0), M.extra.z);
    return make_surface(n, t, base, code, vec4(shape, M.lobe.z, M.lobe.w, M.extra.y), M.base.w);
}

// What a BVH hit meets: the interpolated vertex normal and the face's,
// both turned to the ray's side.
Meeting triangle_meeting(BvhHit hit) {
    TraceTriangle T = triangles.t[hit.triangle];
    float side = hit.front ? 1.0 : -1.0;
    vec3 n = T.n0.xyz * (1.0 - hit.uv.x - hit.uv.y) + T.n1.xyz * hit.uv.x + T.n2.xyz * hit.uv.y;
    uint material = floatBitsToUint(T.face.w);
    vec3 base = triangle_base(hit, materials.m[material]);
    return Meeting(hit.t, normalize(n) * side, T.face.xyz * side, hit.front, material, base);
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
        m = plain_meeting(c.t, n, n, c.front, c.material);
        t_max = c.t;
        found = true;
    }
    BezierHit b;
    if (bezier_closest_hit(o, d, 0.0, t_max, b)) {
        bool outside = dot(b.normal, d) > 0.0;
        vec3 n = outside ? -b.normal : b.normal;
        m = plain_meeting(b.t, n, n, outside, b.material);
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
