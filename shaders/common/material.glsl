// A glTF metallic-roughness material as the forward pass reads it (set 2;
// filled by src/render/materials.rs, std140): factors, and five textures
// with their own samplers (a 1x1 white texture where a slot is empty; a
// flat (0.5, 0.5, 1) one for an absent normal map). No branch depends on a
// material value alone: lavapipe (Mesa 22.3) recompiles, and leaks, a
// shader whose uniform-only conditions it can inline, at every bind.
// The CPU oracle of every expression here is src/reference/raycast.rs.
#ifndef UMBRA_MATERIAL_GLSL
#define UMBRA_MATERIAL_GLSL
#include "brdf.glsl"

layout(std140, set = 2, binding = 0) uniform Material {
    vec4 base_color; // linear RGBA factor
    vec4 emission;   // rgb: emitted radiance factor
    vec4 params;     // x: metallic, y: roughness, z: normal scale, w: occlusion strength
    vec4 alpha;      // x: cutoff (0 unless masked), y: 1 if blended (alpha written), else 0
    // The lighting model (common/brdf.glsl, src/scene/lighting.rs):
    vec4 lobe;       // x: specular k_s, y: exponent m, z: anisotropy a, w: scratch angle (radians)
    vec4 optics;     // x: index of refraction (the model code comes per draw: draw_constants.glsl)
    // Per texture slot s (SLOT_* below): rows 2s and 2s+1 of its UV map's
    // 2x3 matrix (KHR_texture_transform) in xyz; row 2s's w: its UV set (0 or 1).
    vec4 uv_map[10];
} material;
layout(set = 2, binding = 1) uniform texture2D base_color_texture;
layout(set = 2, binding = 2) uniform texture2D metallic_roughness_texture;
layout(set = 2, binding = 3) uniform texture2D normal_texture;
layout(set = 2, binding = 4) uniform texture2D occlusion_texture;
layout(set = 2, binding = 5) uniform texture2D emissive_texture;
layout(set = 2, binding = 6) uniform sampler base_color_sampler;
layout(set = 2, binding = 7) uniform sampler metallic_roughness_sampler;
layout(set = 2, binding = 8) uniform sampler normal_sampler;
layout(set = 2, binding = 9) uniform sampler occlusion_sampler;
layout(set = 2, binding = 10) uniform sampler emissive_sampler;

#define SLOT_base_color 0
#define SLOT_metallic_roughness 1
#define SLOT_normal 2
#define SLOT_occlusion 3
#define SLOT_emissive 4

// Slot s's coordinates from both UV sets (xy: TEXCOORD_0, zw: TEXCOORD_1):
// its set chosen by mix (no branch), then its affine map.
vec2 slot_uv(int s, vec4 uvs) {
    vec4 r0 = material.uv_map[2 * s];
    vec4 r1 = material.uv_map[2 * s + 1];
    vec3 uv = vec3(mix(uvs.xy, uvs.zw, r0.w), 1.0);
    return vec2(dot(r0.xyz, uv), dot(r1.xyz, uv));
}

// A texture slot at its coordinates from uvs (both sets); where TEXTURED is
// not defined (untextured materials), the value an empty slot's default
// texture holds instead.
#ifdef TEXTURED
#define SAMPLE(slot, uvs, untextured) texture(sampler2D(slot##_texture, slot##_sampler), slot_uv(SLOT_##slot, uvs))
#else
#define SAMPLE(slot, uvs, untextured) (untextured)
#endif

// The emitted radiance: the factor times the emissive texture.
vec3 emitted_radiance(vec4 uv) {
    return material.emission.rgb * SAMPLE(emissive, uv, vec4(1.0)).rgb;
}

// Base colour times texture times vertex colour, RGBA.
vec4 base_color(vec4 uv, vec4 vertex_color) {
    return material.base_color * SAMPLE(base_color, uv, vec4(1.0)) * vertex_color;
}

// The surface the lighting models read at a point with shading normal n
// (toward the viewer) and tangent t (zero for none). `code` is the model
// code, passed in from a varying or an image, never a uniform: a branch on
// a uniform would be inlined (the note above).
Surface material_surface(vec4 uv, vec4 base, vec3 n, vec3 t, uint code) {
    vec2 mr = SAMPLE(metallic_roughness, uv, vec4(1.0)).bg;
    float roughness = material.params.y * mr.y;
    float shape = uses_exponent(code & 7u) ? material.lobe.y : roughness;
    vec4 params = vec4(shape, material.params.x * mr.x, material.lobe.x, material.lobe.z);
    return make_surface(n, scratch_direction(n, t, material.lobe.w), base.rgb, code, params, material.optics.x);
}

// Whether a masked material discards this fragment (the cutoff of other
// materials is 0, which no alpha falls below).
bool alpha_discarded(float alpha) {
    return alpha < material.alpha.x;
}
#endif
