// A clear dielectric's surface (lecture sections 45 and 47) for the ray
// tracer (whitted.comp) and its probe (fresnel_probe.comp, which
// tests/raytrace.rs checks against the amplitude coefficients'
// transmittance in f64: R + T = 1). The CPU twin, written apart, is
// src/reference/whitted.rs.
#ifndef UMBRA_DIELECTRIC_GLSL
#define UMBRA_DIELECTRIC_GLSL

// Section 47, GLSL's convention: l the incident unit direction, n the unit
// normal on its side (<n, l> < 0), eta = eta1 / eta2;
// k = 1 - eta^2 (1 - <n, l>^2) < 0 is total internal reflection (false).
bool refract_dielectric(vec3 l, vec3 n, float eta, out vec3 r) {
    float nl = dot(n, l);
    float k = 1.0 - eta * eta * (1.0 - nl * nl);
    r = vec3(0.0);
    if (k < 0.0) {
        return false;
    }
    r = normalize(eta * l - (eta * nl + sqrt(k)) * n);
    return true;
}

// Section 45's exact Fresnel reflectance of unpolarised light, for
// eta = eta2 / eta1 at incidence cosine c: with g = sqrt(eta^2 + c^2 - 1),
// F = 1/2 (g - c)^2 / (g + c)^2 (1 + (c (g + c) - 1)^2 / (c (g - c) + 1)^2);
// 1 where g^2 < 0 (total internal reflection). brdf.glsl's fresnel_exact
// takes F0, from which eta is always read as > 1: it cannot leave glass.
float fresnel_dielectric(float eta, float c) {
    float g2 = eta * eta + c * c - 1.0;
    if (g2 < 0.0) {
        return 1.0;
    }
    float g = sqrt(g2);
    float q = (g - c) / (g + c);
    float ratio = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return 0.5 * q * q * (1.0 + ratio * ratio);
}

// The reflected and transmitted weights of a ray of unit direction d
// meeting the surface of unit normal n (on d's side) from index `from`
// into `into`, and the refracted direction t: (F, 1 - F), or (1, 0) and
// no t under total internal reflection.
vec2 dielectric_split(vec3 d, vec3 n, float from, float into, out vec3 t) {
    if (!refract_dielectric(d, n, from / into, t)) {
        return vec2(1.0, 0.0);
    }
    float f = fresnel_dielectric(into / from, max(-dot(n, d), 0.0));
    return vec2(f, 1.0 - f);
}
#endif
