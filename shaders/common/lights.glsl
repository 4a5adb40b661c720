// Point lights for the forward pass: the uniform block the CPU fills from
// src/render/lights.rs (field order and std140 layout must match there).
#ifndef UMBRA_LIGHTS_GLSL
#define UMBRA_LIGHTS_GLSL

#define MAX_POINT_LIGHTS 64
const float PI = 3.14159265358979323846;

struct PointLight {
    vec4 position;  // world position (w unused)
    vec4 intensity; // radiant intensity along the lobe axis, RGB (W/sr)
    vec4 axis;      // xyz: lobe axis; w = 1: cosine lobe (a patch of an area light), 0: isotropic
};

layout(set = 0, binding = 0) uniform Lights {
    vec4 ambient;   // ambient radiance, RGB
    uvec4 count;    // x: number of lights in use
    PointLight light[MAX_POINT_LIGHTS];
} lights;

// Irradiance at `p` with normal `n` from light `i` (no visibility term).
vec3 point_light_irradiance(uint i, vec3 p, vec3 n) {
    PointLight L = lights.light[i];
    vec3 d = L.position.xyz - p;
    float r2 = dot(d, d);
    vec3 l = d * inversesqrt(r2);
    float cos_surface = max(dot(n, l), 0.0);
    float lobe = mix(1.0, max(dot(-l, L.axis.xyz), 0.0), L.axis.w);
    return L.intensity.rgb * lobe * cos_surface / r2;
}
#endif
