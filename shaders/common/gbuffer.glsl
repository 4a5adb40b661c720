// The G-buffer pass (lecture section 52): what the lighting models need
// of each pixel's nearest surface, in six attachments (src/render/
// deferred.rs lists their formats and the lighting pass that reads them):
//   0 albedo   RGBA16 UNORM: base colour (linear), ambient occlusion
//   1 normal   RGBA16 SNORM: shading normal, scratch direction (octahedral)
//   2 material RGBA16F: exponent or roughness, metallic, specular k_s, anisotropy a
//   3 emissive RGBA16F: emitted radiance, index of refraction
//   4 model    R8 UINT: the lighting model code (common/brdf.glsl)
//   5 id       R32 UINT: object index + 1 (0: background)
//   6 position RGBA32F world position (STORED_POSITION only)
// Included by deferred/gbuffer*.frag (TEXTURED, STORED_POSITION).
#include "draw_constants.glsl"
#include "material.glsl"
#include "varyings.glsl"
#include "octahedral.glsl"
layout(location = 0) out vec4 g_albedo;
layout(location = 1) out vec4 g_normal;
layout(location = 2) out vec4 g_material;
layout(location = 3) out vec4 g_emissive;
layout(location = 4) out uint g_model;
layout(location = 5) out uint g_id;
#ifdef STORED_POSITION
layout(location = 6) out vec4 g_position;
#endif

void main() {
    vec4 base;
    float ao;
    vec4 uv;
    Surface s = fragment_surface(base, ao, uv);
    g_albedo = vec4(base.rgb, ao);
    g_normal = vec4(oct_encode(s.n), oct_encode(s.t));
    g_material = vec4(s.shape, s.metallic, s.specular, s.anisotropy);
    g_emissive = vec4(emitted_radiance(uv), s.ior);
    g_model = v_model & BUMP_LIGHTING_BITS;
    g_id = v_object;
#ifdef STORED_POSITION
    g_position = vec4(v_world, 1.0);
#endif
}
