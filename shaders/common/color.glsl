// Colour output: tonemapping and the sRGB transfer function (lecture section
// 65, slides 395-398). The CPU oracle is src/reference/color.rs.
#ifndef UMBRA_COLOR_GLSL
#define UMBRA_COLOR_GLSL

// Reinhard's operator x / (1 + x), per channel, after exposure: maps [0, inf)
// onto [0, 1) without clipping highlights.
vec3 tonemap_reinhard(vec3 radiance, float exposure) {
    vec3 x = max(radiance * exposure, vec3(0.0));
    return x / (1.0 + x);
}

// The exact sRGB encoding: 12.92 x below 0.0031308, else 1.055 x^(1/2.4) - 0.055.
float srgb_encode(float x) {
    x = clamp(x, 0.0, 1.0);
    return x < 0.0031308 ? 12.92 * x : 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

vec3 srgb_encode(vec3 c) {
    return vec3(srgb_encode(c.r), srgb_encode(c.g), srgb_encode(c.b));
}
#endif
