// The lighting models (lecture sections 41, 42, 44-46), shared by the
// deferred lighting pass and the forward pass. The CPU oracle, with the
// reasons for each normalisation and the furnace and reciprocity tests, is
// src/reference/brdf.rs; keep the two alike. Model codes are
// Lighting::code in src/scene/lighting.rs.
#ifndef UMBRA_BRDF_GLSL
#define UMBRA_BRDF_GLSL

#define MODEL_LAMBERT 0u
#define MODEL_PHONG 1u
#define MODEL_BLINN_PHONG 2u
#define MODEL_ANISOTROPIC_BLINN_PHONG 3u
#define MODEL_HEMISPHERICAL 4u
#define MODEL_COOK_TORRANCE 5u
#define MODEL_OREN_NAYAR 6u
#define MODEL_METALLIC_ROUGHNESS 7u

// The Phong family's lobes take an exponent (the others a roughness).
bool uses_exponent(uint model) {
    return model == MODEL_PHONG || model == MODEL_BLINN_PHONG || model == MODEL_ANISOTROPIC_BLINN_PHONG;
}

// The models with a specular lobe, whose diffuse part is weighted k_d.
bool has_specular(uint model) {
    return uses_exponent(model) || model == MODEL_COOK_TORRANCE;
}
// Flags of the model code: D = Trowbridge-Reitz (else Beckmann), F =
// Schlick (else exact).
#define D_TROWBRIDGE_REITZ 8u
#define F_SCHLICK 16u
#define MIN_ROUGHNESS 0.03
#include "lights.glsl"

struct Surface {
    vec3 n;         // unit shading normal, on the viewer's side
    vec3 t;         // unit scratch direction, orthogonal to n
    vec3 base;      // base colour
    uint code;      // MODEL_* | D_* | F_*
    float shape;    // the Phong exponent m, or roughness (by model)
    float metallic;
    float specular; // k_s (k_d = 1 - k_s)
    float anisotropy;
    float ior;
};

// A surface from its parts; `params` are (shape, metallic, specular,
// anisotropy), the G-buffer's material channels in order.
Surface make_surface(vec3 n, vec3 t, vec3 base, uint code, vec4 params, float ior) {
    Surface s;
    s.n = n;
    s.t = t;
    s.base = base;
    s.code = code;
    s.shape = params.x;
    s.metallic = params.y;
    s.specular = params.z;
    s.anisotropy = params.w;
    s.ior = ior;
    return s;
}

// The unit direction from world point p toward the viewer, for the centre
// of projection `eye`, homogeneous: (eye, 1), or (toward the viewer, 0)
// for parallel projections (Camera::centre_of_projection).
vec3 toward_viewer(vec4 eye, vec3 p) {
    return normalize(eye.xyz - p * eye.w);
}

// Fresnel's F0: ((eta - 1) / (eta + 1))^2 for a dielectric, the base
// colour for a metal, mixed by metallic (reference/brdf.rs: Surface::f0).
vec3 specular_f0(Surface s) {
    float dielectric = pow((s.ior - 1.0) / (s.ior + 1.0), 2.0);
    return mix(vec3(dielectric), s.base, s.metallic);
}

vec3 diffuse_color(Surface s) {
    return s.base * (1.0 - s.metallic);
}

// (m+1)/(2 pi) <r,v>^m / <n,v>: Phong with W = <n,l>/<n,v>.
float phong_lobe(Surface s, vec3 l, vec3 v) {
    vec3 r = s.n * (2.0 * dot(s.n, l)) - l;
    float m = s.shape;
    return (m + 1.0) / (2.0 * PI) * pow(max(dot(r, v), 0.0), m) / dot(s.n, v);
}

// scale (e+1)/(8 pi) <n,h>^e / max(<n,l>, <n,v>), e = 2m.
float blinn_phong_lobe(Surface s, vec3 h, float scale, float cl, float cv) {
    float e = 2.0 * s.shape;
    return scale * (e + 1.0) / (8.0 * PI) * pow(max(dot(s.n, h), 0.0), e) / max(cl, cv);
}

float fresnel_exact(float f0, float c) {
    float root = sqrt(clamp(f0, 0.0, 0.999));
    float eta = (1.0 + root) / (1.0 - root);
    float g = sqrt(eta * eta + c * c - 1.0);
    float ratio = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    float q = (g - c) / (g + c);
    return 0.5 * q * q * (1.0 + ratio * ratio);
}

// D G F / (4 <n,l> <n,v>).
vec3 cook_torrance(Surface s, vec3 l, vec3 v) {
    vec3 h = normalize(l + v);
    float nh = dot(s.n, h);
    float cl = dot(s.n, l);
    float cv = dot(s.n, v);
    float mu = max(s.shape, MIN_ROUGHNESS);
    float mv = max(mu * s.anisotropy, MIN_ROUGHNESS);
    vec3 b = cross(s.n, s.t);
    float ht = dot(h, s.t) / mu;
    float hb = dot(h, b) / mv;
    float x = ht * ht + hb * hb;
    float nh2 = nh * nh;
    float d = (s.code & D_TROWBRIDGE_REITZ) != 0u
        ? 1.0 / (PI * mu * mv * (nh2 + x) * (nh2 + x))
        : exp(-x / nh2) / (PI * mu * mv * nh2 * nh2);
    float g = min(1.0, min(2.0 * nh * cv / dot(v, h), 2.0 * nh * cl / dot(l, h)));
    float c = clamp(dot(l, h), 0.0, 1.0);
    vec3 f0 = specular_f0(s);
    vec3 f = (s.code & F_SCHLICK) != 0u
        ? f0 + (1.0 - f0) * pow(1.0 - c, 5.0)
        : vec3(fresnel_exact(f0.r, c), fresnel_exact(f0.g, c), fresnel_exact(f0.b, c));
    return f * (d * g / (4.0 * cl * cv));
}

// glTF 2.0's metallic-roughness BRDF: (1 - F) c_diff / pi + F D V, with
// alpha = roughness^2, Trowbridge-Reitz D, the height-correlated Smith V
// and Schlick's F at <v,h> (reference/brdf.rs: metallic_roughness).
vec3 metallic_roughness(Surface s, vec3 l, vec3 v) {
    vec3 h = normalize(l + v);
    float nh = dot(s.n, h);
    float cl = dot(s.n, l);
    float cv = dot(s.n, v);
    float alpha = max(s.shape, MIN_ROUGHNESS);
    alpha *= alpha;
    float a2 = alpha * alpha;
    float q = nh * nh * (a2 - 1.0) + 1.0;
    float d = a2 / (PI * q * q);
    float visibility = 0.5 / (cl * sqrt(cv * cv * (1.0 - a2) + a2) + cv * sqrt(cl * cl * (1.0 - a2) + a2));
    vec3 f0 = specular_f0(s);
    vec3 f = f0 + (1.0 - f0) * pow(1.0 - clamp(dot(v, h), 0.0, 1.0), 5.0);
    return (1.0 - f) * diffuse_color(s) / PI + f * (d * visibility);
}

// Oren-Nayar's first-order factor, sigma = roughness.
float oren_nayar(Surface s, vec3 l, vec3 v) {
    float sigma2 = s.shape * s.shape;
    float cl = dot(s.n, l);
    float cv = max(dot(s.n, v), 0.0);
    float theta_l = acos(min(cl, 1.0));
    float theta_v = acos(min(cv, 1.0));
    float alpha = max(theta_l, theta_v);
    float beta = min(theta_l, theta_v);
    vec3 lp = l - s.n * cl;
    vec3 vp = v - s.n * dot(s.n, v);
    float lengths = length(lp) * length(vp);
    float c = lengths > 1e-6 ? dot(lp, vp) / lengths : 0.0; // as brdf.rs
    float c1 = 1.0 - 0.5 * sigma2 / (sigma2 + 0.33);
    float d = c >= 0.0 ? sin(alpha) : sin(alpha) - pow(2.0 * beta / PI, 3.0);
    float c2 = 0.45 * sigma2 / (sigma2 + 0.09) * d;
    float c3 = 0.125 * sigma2 / (sigma2 + 0.09) * pow(4.0 * alpha * beta / (PI * PI), 2.0);
    return c1 + c * c2 * tan(beta) + (1.0 - abs(c)) * c3 * tan((alpha + beta) / 2.0);
}

// rho(l, v), 1/sr: zero with the light behind the surface; the specular
// lobes zero with the viewer behind it (the lecture's nu for them; the
// diffuse part stays: reference/brdf.rs says why).
vec3 brdf(Surface s, vec3 l, vec3 v) {
    float cl = dot(s.n, l);
    float cv = dot(s.n, v);
    if (cl <= 0.0) {
        return vec3(0.0);
    }
    uint model = s.code & 7u;
    vec3 diffuse = diffuse_color(s) / PI;
    if (model == MODEL_LAMBERT || model == MODEL_HEMISPHERICAL) {
        return diffuse;
    }
    if (model == MODEL_OREN_NAYAR) {
        return diffuse * oren_nayar(s, l, v);
    }
    if (model == MODEL_METALLIC_ROUGHNESS) {
        return cv <= 0.0 ? diffuse : metallic_roughness(s, l, v);
    }
    if (cv <= 0.0) {
        return diffuse * (1.0 - s.specular);
    }
    vec3 grey = mix(vec3(1.0), s.base, s.metallic);
    vec3 lobe;
    if (model == MODEL_PHONG) {
        lobe = grey * phong_lobe(s, l, v);
    } else if (model == MODEL_BLINN_PHONG) {
        lobe = grey * blinn_phong_lobe(s, normalize(l + v), 1.0, cl, cv);
    } else if (model == MODEL_ANISOTROPIC_BLINN_PHONG) {
        vec3 w = l + v;
        vec3 b = cross(s.n, s.t);
        vec3 h = normalize(s.n * dot(s.n, w) + s.t * dot(s.t, w) + b * (s.anisotropy * dot(b, w)));
        lobe = grey * blinn_phong_lobe(s, h, s.anisotropy, cl, cv);
    } else {
        lobe = cook_torrance(s, l, v);
    }
    return diffuse * (1.0 - s.specular) + lobe * s.specular;
}

// The ambient radiance reflected by the diffuse part k_d c_d: hemispherical
// materials from the sky and the ground (the lecture's t), the others
// `uniform` from all around.
vec3 ambient_reflected(Surface s, vec3 v, vec3 uniform_ambient, vec3 sky, vec3 ground, vec3 zenith, float ao) {
    vec3 incident = uniform_ambient;
    uint model = s.code & 7u;
    if (model == MODEL_HEMISPHERICAL) {
        float z = dot(zenith, s.n);
        float t = dot(v, s.n) > 0.0 ? (1.0 - z) / 2.0 : (1.0 + z) / 2.0;
        incident = mix(sky, ground, t);
    }
    float kd = has_specular(model) ? 1.0 - s.specular : 1.0;
    return diffuse_color(s) * incident * (kd * ao);
}

// The scratch direction: t (the mesh's tangent, or zero for none) made
// orthogonal to n, else along the circles of latitude about y (about x
// near the poles); turned by `angle` about n.
vec3 scratch_direction(vec3 n, vec3 t, float angle) {
    if (dot(t, t) > 0.0) {
        t = normalize(t - n * dot(n, t));
    } else {
        t = normalize(cross(abs(n.y) < 0.999 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0), n));
    }
    return t * cos(angle) + cross(n, t) * sin(angle);
}
#endif
