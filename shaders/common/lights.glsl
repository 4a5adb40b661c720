// Lights for the forward pass: the uniform block the CPU fills in
// src/render/forward.rs (field order and std140 layout must match there).
// Point lights (isotropic, or a cosine lobe: one patch of an area light),
// spot lights (smoothstep between the inner and outer cone) and directional
// lights. The CPU oracle is src/reference/raycast.rs.
#ifndef UMBRA_LIGHTS_GLSL
#define UMBRA_LIGHTS_GLSL

#define MAX_LIGHTS 64
#define LIGHT_POINT 0u
#define LIGHT_SPOT 1u
#define LIGHT_DIRECTIONAL 2u
const float PI = 3.14159265358979323846;

struct Light {
    vec4 position;  // xyz: world position; w: kind (LIGHT_*)
    vec4 intensity; // radiant intensity along the axis, RGB (W/sr); directional: irradiance (W/m^2)
    vec4 axis;      // xyz: unit axis (spot and lobe: where it points; directional: the direction light travels)
                    // w = 1: a point light's cosine lobe about the axis
    vec4 cone;      // spot: x = cos(inner angle), y = cos(outer angle)
    vec4 attenuation; // (a, b, c): intensity / (a d^2 + b d + c) (lecture section 41)
};

layout(set = 0, binding = 0) uniform Lights {
    vec4 ambient;   // ambient radiance, RGB
    vec4 sky;       // hemispherical lighting (lecture section 42): sky radiance,
    vec4 ground;    // ground radiance
    vec4 zenith;    // and the unit zenith
    Light light[MAX_LIGHTS]; // a pass's range of them: draw.lighting (draw_constants.glsl)
} lights;

// The unit direction from `p` toward light `i`.
vec3 light_direction(uint i, vec3 p) {
    Light L = lights.light[i];
    return uint(L.position.w) == LIGHT_DIRECTIONAL ? -L.axis.xyz : normalize(L.position.xyz - p);
}

// Irradiance at `p` with normal `n` from light `i` (no visibility term).
vec3 light_irradiance(uint i, vec3 p, vec3 n) {
    Light L = lights.light[i];
    uint kind = uint(L.position.w);
    if (kind == LIGHT_DIRECTIONAL) {
        return L.intensity.rgb * max(dot(n, -L.axis.xyz), 0.0);
    }
    vec3 d = L.position.xyz - p;
    float r2 = dot(d, d);
    float r = sqrt(r2);
    vec3 l = d / r;
    float cos_surface = max(dot(n, l), 0.0);
    float along = dot(-l, L.axis.xyz);
    float lobe = kind == LIGHT_SPOT ? smoothstep(L.cone.y, L.cone.x, along) : mix(1.0, max(along, 0.0), L.axis.w);
    return L.intensity.rgb * lobe * cos_surface / dot(L.attenuation.xyz, vec3(r2, r, 1.0));
}
#endif
