// What forward/lambert.vert hands the fragment shaders that draw a
// material (the forward shading pass and the G-buffer pass), and the
// shading normal they build from it. Needs material.glsl first.
#ifndef UMBRA_VARYINGS_GLSL
#define UMBRA_VARYINGS_GLSL
#include "bump.glsl"
// Centroid-sampled: with MSAA a pixel on a silhouette is shaded once, at
// a point inside the covered part of its triangle, not at the pixel's
// centre, which may lie outside it, where the interpolated normal and
// UVs extrapolate (at one sample a pixel the two are the same).
layout(location = 0) centroid in vec3 v_world;
layout(location = 1) centroid in vec3 v_normal;
layout(location = 2) centroid in vec4 v_uv; // xy: TEXCOORD_0, zw: TEXCOORD_1
layout(location = 3) centroid in vec4 v_tangent;
layout(location = 4) centroid in vec4 v_color;
// The pass's lights as flat varyings (forward/lambert.vert says why): the
// first, how many, whether to add emission and ambient, and the shadow
// maps' filter radius.
layout(location = 5) flat in uvec4 v_lighting;
// The shading method and, for Gouraud, the vertices' irradiance
// (forward/lambert.vert).
layout(location = 6) flat in uint v_shading;
layout(location = 7) centroid in vec3 v_irradiance;
layout(location = 8) centroid in vec3 v_irradiance_back;
layout(location = 9) flat in uint v_model;
layout(location = 10) flat in uint v_object;
layout(location = 11) centroid in vec2 v_lightmap;
layout(location = 12) flat in uint v_baked;
#define SHADING_GOURAUD 1u
#define SHADING_FLAT 2u

// The normal-mapped normal of the front side; back faces of double-sided
// materials (the only back faces drawn) take its negation.
vec3 shading_normal() {
    vec3 n = normalize(v_normal);
    vec3 t = v_tangent.xyz;
    if (dot(t, t) > 0.0) {
        // The interpolated tangent made orthogonal to n; bitangent = w n x t.
        t = normalize(t - n * dot(n, t));
        vec3 b = cross(n, t) * v_tangent.w;
        vec3 m = SAMPLE(normal, v_uv, vec4(0.5, 0.5, 1.0, 1.0)).xyz * 2.0 - 1.0;
        m.xy *= material.params.z;
        n = normalize(t * m.x + b * m.y + n * m.z);
    }
    return gl_FrontFacing ? n : -n;
}

// The surface this fragment shows, with its base colour and ambient
// occlusion, and the texture coordinates it read them at (`uv`: v_uv, or
// bump mapping's corrected ones); alpha-masked fragments are discarded.
// The face's own normal (flat shading; toward the viewer, screen x right,
// y down) and the bump's partials are taken before the discard, while
// every pixel of the quad still runs.
Surface fragment_surface(out vec4 base, out float ao, out vec4 uv) {
    vec3 face = normalize(cross(dFdy(v_world), dFdx(v_world)));
    uv = v_uv;
    // A branch on a flat varying (the model code's bump bits), as for the
    // lighting model: draws without a bump map take none of it.
    bool bumped = (v_model & BUMP_ON) != 0u;
    vec3 bump_n = bumped ? bumped_normal(v_world, normalize(v_normal), uv, v_model) : vec3(0.0);
    base = base_color(uv, v_color);
    if (alpha_discarded(base.a)) {
        discard;
    }
    ao = 1.0 + material.params.w * (SAMPLE(occlusion, uv, vec4(1.0)).r - 1.0);
    vec3 smooth_n = bumped ? (gl_FrontFacing ? bump_n : -bump_n) : shading_normal();
    vec3 n = v_shading == SHADING_FLAT ? face : smooth_n;
    return material_surface(uv, base, n, v_tangent.xyz, v_model & BUMP_LIGHTING_BITS);
}
#endif
