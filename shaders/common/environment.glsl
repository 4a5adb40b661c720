// Image-based lighting (lecture sections 48-50): what
// src/render/environment/ precomputed (set 5) and its lookups, for the
// background and for common/environment_lighting.glsl, which uses them so:
// the irradiance cube
// (section 48's quadrature) or the 9-polynomial (section 49) for the
// diffuse part; the prefiltered radiance cube, one level per roughness,
// times a table for the specular part (section 50's split sum):
// - metallic-roughness: L(r', roughness) (F0 A + B), with glTF's 2D table,
//   and the diffuse part c_diff I(n) / pi (1 - (F0 A + B)): what the
//   specular lobe does not reflect (as the Khronos sample viewer);
// - Cook-Torrance: the lecture's (2 / pi) L(r') (M0 + F0 M1) with its 1D
//   table of the V-groove G, L at the GGX roughness sqrt(m) (alpha ~ m);
// - the Phong family: k_s s L at the roughness of the Beckmann lobe
//   Blinn-Phong approximates, m_b^2 = 2 / (2m + 2) (Phong's about r);
// - Lambert and hemispherical: c_d I(n) / pi; Oren-Nayar times its C1.
// r' is the lobe's dominant direction (common/environment_lighting.glsl).
// Ambient occlusion multiplies the diffuse part. No environment: intensity
// 0 and 1x1 black images (never a branch on a uniform: material.glsl's
// note). Oracle: reference/ibl.rs's f64 integration of the same
// environment (tests/ibl.rs).
#ifndef UMBRA_ENVIRONMENT_GLSL
#define UMBRA_ENVIRONMENT_GLSL

layout(std140, set = 5, binding = 0) uniform EnvironmentParams {
    vec4 scale;      // x: intensity (0: none), y: 1 for the polynomial diffuse, 0 for the cube; z: the prefiltered cube's last level
    vec4 rotation;   // x, y: cos and sin of the environment's rotation about +y
    vec4 background; // rgb: the background's radiance, w: 1 to show the environment instead
} environment;
layout(std430, set = 5, binding = 1) readonly buffer EnvironmentPolynomial { vec4 a[9]; } environment_polynomial;
layout(set = 5, binding = 2) uniform textureCube environment_radiance;
layout(set = 5, binding = 3) uniform textureCube environment_irradiance;
layout(set = 5, binding = 4) uniform textureCube environment_prefiltered;
layout(set = 5, binding = 5) uniform texture2D environment_ggx_table;
layout(set = 5, binding = 6) uniform texture2D environment_moments_table;
layout(set = 5, binding = 7) uniform sampler environment_sampler;

// A world direction in the environment's own frame (rotated back about y).
vec3 environment_direction(vec3 d) {
    float c = environment.rotation.x;
    float s = environment.rotation.y;
    return vec3(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
}

// The radiance arriving from world direction d.
vec3 environment_radiance_from(vec3 d) {
    vec3 l = textureLod(samplerCube(environment_radiance, environment_sampler), environment_direction(d), 0.0).rgb;
    return environment.scale.x * l;
}

// The direction a pixel at Vulkan NDC xy looks along, for the inverse of
// the view-projection: from its point on the near plane to its point on
// the far plane (any projection).
vec3 view_ray(mat4 clip_to_world, vec2 ndc) {
    vec4 near = clip_to_world * vec4(ndc, 0.0, 1.0);
    vec4 far = clip_to_world * vec4(ndc, 1.0, 1.0);
    return normalize(far.xyz / far.w - near.xyz / near.w);
}

// What the background shows along world direction d.
vec3 environment_background(vec3 d) {
    return mix(environment.background.rgb, environment_radiance_from(d), environment.background.w);
}

// The irradiance at world normal n, by the chosen diffuse method.
vec3 environment_irradiance_at(vec3 n) {
    vec3 e = environment_direction(n);
    vec3 cube = textureLod(samplerCube(environment_irradiance, environment_sampler), e, 0.0).rgb;
    float p[9] = float[9](1.0, e.x, e.y, e.z, e.x * e.y, e.y * e.z, e.z * e.x, (e.x + e.y) * (e.x - e.y),
                          2.0 * e.z * e.z - e.x * e.x - e.y * e.y);
    vec3 polynomial = vec3(0.0);
    for (int i = 0; i < 9; ++i) {
        polynomial += environment_polynomial.a[i].rgb * p[i];
    }
    return environment.scale.x * mix(cube, max(polynomial, vec3(0.0)), environment.scale.y);
}

// The prefiltered radiance about world direction r at a roughness.
vec3 environment_prefiltered_at(vec3 r, float roughness) {
    float level = clamp(roughness, 0.0, 1.0) * environment.scale.z;
    vec3 l = textureLod(samplerCube(environment_prefiltered, environment_sampler), environment_direction(r), level).rgb;
    return environment.scale.x * l;
}
#endif
