// The radiance a surface reflects of the environment (lecture sections
// 48-50), from the precomputed images of common/environment.glsl, whose
// header says how each lighting model reads them.
#ifndef UMBRA_ENVIRONMENT_LIGHTING_GLSL
#define UMBRA_ENVIRONMENT_LIGHTING_GLSL
#include "brdf.glsl"
#include "environment.glsl"

// A table at (cos theta_v, roughness): texel i's centre (i + 1/2) / w holds
// cos theta_v = (i + 1/2) / w, so the coordinates are the texture's.
vec2 environment_table(texture2D table, vec2 at) {
    return textureLod(sampler2D(table, environment_sampler), clamp(at, 0.0, 1.0), 0.0).xy;
}

// Where a rough lobe's reflected light comes from: the mirror direction r
// drawn toward the normal as the roughness grows (Frostbite's dominant
// direction, mix(n, r, (1 - a)(sqrt(1 - a) + a)), a = roughness^2), where
// the split sum's n = v = r lobe misses the true lobe's shift toward n.
vec3 dominant_direction(vec3 n, vec3 r, float roughness) {
    float a = roughness * roughness;
    return normalize(mix(n, r, (1.0 - a) * (sqrt(1.0 - a) + a)));
}

// The radiance s reflects toward v of the environment, with ambient
// occlusion ao on its diffuse part.
vec3 environment_reflected(Surface s, vec3 v, float ao) {
    uint model = s.code & 7u;
    float cv = clamp(dot(s.n, v), 1e-4, 1.0);
    vec3 r = dominant_direction(s.n, 2.0 * dot(s.n, v) * s.n - v, s.shape);
    vec3 diffuse = diffuse_color(s) / PI * environment_irradiance_at(s.n) * ao;
    float dielectric = pow((s.ior - 1.0) / (s.ior + 1.0), 2.0);
    vec3 f0 = mix(vec3(dielectric), s.base, s.metallic);
    if (model == MODEL_METALLIC_ROUGHNESS) {
        vec2 ab = environment_table(environment_ggx_table, vec2(cv, s.shape));
        vec3 e = f0 * ab.x + ab.y;
        return diffuse * (1.0 - e) + environment_prefiltered_at(r, s.shape) * e;
    }
    if (model == MODEL_COOK_TORRANCE) {
        vec2 m = environment_table(environment_moments_table, vec2(cv, 0.5));
        float roughness = sqrt(max(s.shape, MIN_ROUGHNESS) * mix(1.0, s.anisotropy, 0.5));
        vec3 specular = 2.0 / PI * environment_prefiltered_at(r, roughness) * (m.x + f0 * m.y);
        return diffuse * (1.0 - s.specular) + specular * s.specular;
    }
    if (uses_exponent(model)) {
        float roughness = sqrt(sqrt(2.0 / (2.0 * s.shape + 2.0)));
        vec3 grey = mix(vec3(1.0), s.base, s.metallic);
        return diffuse * (1.0 - s.specular) + grey * environment_prefiltered_at(r, roughness) * s.specular;
    }
    return diffuse;
}
#endif
