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

// The GGX roughness (alpha = roughness^2) whose prefiltered level stands
// for a model's specular lobe: glTF's own; Cook-Torrance's m as alpha;
// the Phong family's exponent by the Beckmann lobe Blinn-Phong
// approximates, m_b^2 = 2 / (2m + 2), m_b as alpha.
float environment_roughness(Surface s) {
    uint model = s.code & 7u;
    if (model == MODEL_COOK_TORRANCE) {
        return sqrt(max(s.shape, MIN_ROUGHNESS) * mix(1.0, s.anisotropy, 0.5));
    }
    if (uses_exponent(model)) {
        return sqrt(sqrt(2.0 / (2.0 * s.shape + 2.0)));
    }
    return clamp(s.shape, 0.0, 1.0);
}

// The radiance s reflects toward v of the environment, with ambient
// occlusion ao on its diffuse part.
vec3 environment_reflected(Surface s, vec3 v, float ao) {
    uint model = s.code & 7u;
    float cv = clamp(dot(s.n, v), 1e-4, 1.0);
    float roughness = environment_roughness(s);
    vec3 mirror = 2.0 * dot(s.n, v) * s.n - v;
    // Phong's lobe is about r itself; the microfacet lobes lean toward n.
    vec3 r = model == MODEL_PHONG ? mirror : dominant_direction(s.n, mirror, roughness);
    vec3 diffuse = diffuse_color(s) / PI * environment_irradiance_at(s.n) * ao;
    vec3 f0 = specular_f0(s);
    if (model == MODEL_METALLIC_ROUGHNESS) {
        vec2 ab = environment_table(environment_ggx_table, vec2(cv, roughness));
        vec3 e = f0 * ab.x + ab.y;
        return diffuse * (1.0 - e) + environment_prefiltered_at(r, roughness) * e;
    }
    if (model == MODEL_COOK_TORRANCE) {
        vec2 m = environment_table(environment_moments_table, vec2(cv, 0.5));
        vec3 specular = 2.0 / PI * environment_prefiltered_at(r, roughness) * (m.x + f0 * m.y);
        return diffuse * (1.0 - s.specular) + specular * s.specular;
    }
    if (uses_exponent(model)) {
        vec3 grey = mix(vec3(1.0), s.base, s.metallic);
        return diffuse * (1.0 - s.specular) + grey * environment_prefiltered_at(r, roughness) * s.specular;
    }
    if (model == MODEL_OREN_NAYAR) {
        // Oren-Nayar's C1 = 1 - sigma^2 / (2 (sigma^2 + 0.33)): its
        // view-independent part, what it keeps of Lambert's reflection
        // of a uniform surround (the C2 and C3 terms add about 2%).
        float sigma2 = s.shape * s.shape;
        return diffuse * (1.0 - 0.5 * sigma2 / (sigma2 + 0.33));
    }
    return diffuse;
}
#endif
