// A baked irradiance lightmap (src/render/lightmap.rs): filtered bilinearly
// at the fragment's lightmap position (in texels). Set 4; a black 1x1
// image where nothing was baked.
#ifndef UMBRA_LIGHTMAP_GLSL
#define UMBRA_LIGHTMAP_GLSL
layout(set = 4, binding = 0) uniform texture2D lightmap;
layout(set = 4, binding = 1) uniform sampler lightmap_sampler;

vec3 baked_irradiance(vec2 texels) {
    vec2 size = vec2(textureSize(sampler2D(lightmap, lightmap_sampler), 0));
    return texture(sampler2D(lightmap, lightmap_sampler), texels / size).rgb;
}
#endif
