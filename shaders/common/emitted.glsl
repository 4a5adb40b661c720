// The irradiance of the scene's first `count` lights at p with normal n,
// from which the radiosity bake's L_0 = e + c / pi * E (lecture section
// 51.6): the lecture's is unshadowed; here each light whose bit is set in
// `casting` (none for the unshadowed form) counts only where a shadow ray
// from p, moved `offset` along n, reaches it through the BVH of the
// occluders (raytrace/bvh.glsl). Shared by radiosity/emission.frag and
// radiosity/emission_average.comp, which define BVH_SET and BVH_BINDING.
// CPU twin: src/radiosity/bake.rs's `emission`.
#ifndef UMBRA_EMITTED_GLSL
#define UMBRA_EMITTED_GLSL
#include "lights.glsl"
#include "../raytrace/bvh.glsl"

// Whether light i reaches p + offset n unblocked.
bool light_reaches(uint i, vec3 p, vec3 n, float offset) {
    Light L = lights.light[i];
    vec3 o = p + n * offset;
    if (uint(L.position.w) == LIGHT_DIRECTIONAL) {
        return !bvh_any_hit(o, -L.axis.xyz, 3.0e38);
    }
    vec3 d = L.position.xyz - o;
    float r = length(d);
    return !bvh_any_hit(o, d / r, r);
}

vec3 lights_irradiance(vec3 p, vec3 n, uint count, uvec2 casting, float offset) {
    vec3 irradiance = vec3(0.0);
    for (uint i = 0u; i < count; ++i) {
        vec3 e = light_irradiance(i, p, n);
        bool shadowed = ((i < 32u ? casting.x >> i : casting.y >> (i - 32u)) & 1u) != 0u;
        if (shadowed && max(e.r, max(e.g, e.b)) > 0.0 && !light_reaches(i, p, n, offset)) {
            e = vec3(0.0);
        }
        irradiance += e;
    }
    return irradiance;
}
#endif
