// The unshadowed irradiance of the scene's first `count` lights at p with
// normal n, from which the radiosity bake's L_0 = e + c / pi * E (lecture
// section 51.6). Shared by radiosity/emission.frag and
// radiosity/emission_average.comp. CPU twin: src/radiosity/bake.rs's
// `emission`.
#ifndef UMBRA_EMITTED_GLSL
#define UMBRA_EMITTED_GLSL
#include "lights.glsl"
vec3 lights_irradiance(vec3 p, vec3 n, uint count) {
    vec3 irradiance = vec3(0.0);
    for (uint i = 0u; i < count; ++i) {
        irradiance += light_irradiance(i, p, n);
    }
    return irradiance;
}
#endif
