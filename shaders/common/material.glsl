// A glTF metallic-roughness material as the forward pass reads it (set 2;
// filled by src/render/materials.rs, std140): factors, and five textures
// with their own samplers (a 1x1 white texture where a slot is empty).
// The CPU oracle of every expression here is src/reference/raycast.rs.
#ifndef UMBRA_MATERIAL_GLSL
#define UMBRA_MATERIAL_GLSL
#define ALPHA_OPAQUE 0u
#define ALPHA_MASK 1u
#define ALPHA_BLEND 2u

layout(std140, set = 2, binding = 0) uniform Material {
    vec4 base_color; // linear RGBA factor
    vec4 emission;   // rgb: emitted radiance factor
    vec4 params;     // x: metallic, y: roughness, z: normal scale, w: occlusion strength
    uvec4 mode;      // x: ALPHA_*, y: has a normal map
    vec4 cutoff;     // x: alpha cutoff (mask)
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

// Base colour times texture times vertex colour, RGBA.
vec4 base_color(vec2 uv, vec4 vertex_color) {
    return material.base_color * texture(sampler2D(base_color_texture, base_color_sampler), uv) * vertex_color;
}

// Whether a masked material discards this fragment.
bool alpha_discarded(float alpha) {
    return material.mode.x == ALPHA_MASK && alpha < material.cutoff.x;
}
#endif
