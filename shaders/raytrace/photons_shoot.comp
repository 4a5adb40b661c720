#version 450
// The photon pass of src/raytrace/photons (lecture section 57), one
// invocation a photon: emitted from its light (emitters[] gives each
// light a range of the photons and the flux each carries) by the light's
// profile (point: the uniform sphere, or the cosine lobe about its axis;
// spot: within the outer cone with the raster path's smoothstep falloff
// by rejection; directional: over a disc across the scene's bounds),
// traced through the BVH (triangles, both sides), the analytic spheres,
// the CSG solids and the Bézier patches (trace_scene.glsl's solids_meet,
// as the tracers meet them): glass reflects or refracts by Russian roulette on the exact
// Fresnel reflectance (dielectric.glsl; the tint on entering), a mirror
// reflects with probability its mean reflectance (the flux scaled by
// reflectance / probability), and the first diffuse surface stores it if
// a specular bounce came before (the caustic map: L S+ D) and ends it.
// Photon i writes slot i (w = 0: nothing stored). CPU twin, its own
// code: src/reference/photons.rs.
#define BVH_SET 0
#define BVH_BINDING 1
#include "bvh.glsl"
#include "dielectric.glsl"
#include "trace_scene.glsl"
#include "photon_grid.glsl"

#define OPTICS_MIRROR 1u
#define OPTICS_GLASS 2u
const float FAR = 3.0e38;

layout(local_size_x = 64) in;

struct PhotonSphere {
    vec4 centre; // xyz; w: r^2
    vec4 info;   // x: r; y: the material, as bits
};
struct Emitter {
    vec4 power;  // rgb: each photon's flux; w: its first photon, as bits
    vec4 range;  // x: how many photons, as bits; y: the disc's radius (directional); z: the light, as bits
    vec4 centre; // xyz: the disc's centre (directional)
};
layout(std430, set = 1, binding = 2) readonly buffer Spheres { PhotonSphere s[]; } spheres;
layout(std430, set = 1, binding = 3) readonly buffer Emitters { Emitter e[]; } emitters;
layout(std430, set = 1, binding = 4) writeonly buffer Photons { Photon p[]; } photons;
layout(push_constant) uniform Shoot {
    uvec4 counts; // photons, emitters, spheres, the most bounces
    vec4 offset;  // x: how far off a surface a bounced photon starts
} shoot;

// A PCG step (O'Neill), the photon's own stream.
uint rng_state;
float rng() {
    rng_state = rng_state * 747796405u + 2891336453u;
    uint w = ((rng_state >> ((rng_state >> 28u) + 4u)) ^ rng_state) * 277803737u;
    return float((w >> 22u) ^ w) * (1.0 / 4294967296.0);
}

// The unit vector at cosine mu from unit axis a, azimuth phi.
vec3 around(vec3 a, float mu, float phi) {
    vec3 t = normalize(abs(a.x) < 0.9 ? cross(a, vec3(1.0, 0.0, 0.0)) : cross(a, vec3(0.0, 1.0, 0.0)));
    vec3 b = cross(a, t);
    float s = sqrt(max(1.0 - mu * mu, 0.0));
    return normalize(a * mu + (t * cos(phi) + b * sin(phi)) * s);
}

// The nearest sphere at t > 0 (section 59 with |d| = 1), or -1.
float sphere_hit(uint k, vec3 o, vec3 d) {
    vec3 oc = o - spheres.s[k].centre.xyz;
    float b = dot(d, oc);
    float disc = b * b - (dot(oc, oc) - spheres.s[k].centre.w);
    if (disc < 0.0) {
        return -1.0;
    }
    float t = -b - sqrt(disc);
    return t > 0.0 ? t : -b + sqrt(disc);
}

bool photon_meet(vec3 o, vec3 d, out Meeting m) {
    BvhHit hit;
    bool found = bvh_closest_hit(o, d, FAR, hit);
    float t = found ? hit.t : FAR;
    int nearest = -1;
    for (uint k = 0u; k < shoot.counts.z; ++k) {
        float ts = sphere_hit(k, o, d);
        if (ts > 0.0 && ts < t) {
            t = ts;
            nearest = int(k);
        }
    }
    // The CSG solids and Bézier patches nearer than both (trace_scene.glsl,
    // as the tracers meet them).
    if (solids_meet(o, d, t, m)) {
        return true;
    }
    if (nearest >= 0) {
        PhotonSphere S = spheres.s[nearest];
        vec3 out_n = (o + d * t - S.centre.xyz) / S.info.x;
        bool outside = dot(out_n, d) < 0.0;
        vec3 n = outside ? out_n : -out_n;
        m = plain_meeting(t, n, n, outside, floatBitsToUint(S.info.y));
        return true;
    }
    if (found) {
        m = triangle_meeting(hit);
    }
    return found;
}

// Photon i's light, origin, direction and flux.
void emit(uint i, out vec3 o, out vec3 d, out vec3 power) {
    uint k = 0u;
    while (k + 1u < shoot.counts.y && i >= floatBitsToUint(emitters.e[k + 1u].power.w)) {
        ++k;
    }
    Emitter E = emitters.e[k];
    Light L = lights.light[floatBitsToUint(E.range.z)];
    power = E.power.rgb;
    uint kind = uint(L.position.w);
    float phi = 6.28318530717959 * rng();
    o = L.position.xyz;
    if (kind == LIGHT_DIRECTIONAL) {
        d = L.axis.xyz;
        float s = E.range.y * sqrt(rng());
        o = E.centre.xyz - d * (2.0 * E.range.y) + (around(d, 0.0, phi) * s);
    } else if (kind == LIGHT_SPOT) {
        // Uniform within the outer cone, kept with the falloff's probability.
        float mu = 1.0;
        for (uint tries = 0u; tries < 64u; ++tries) {
            mu = mix(L.cone.y, 1.0, rng());
            if (rng() < smoothstep(L.cone.y, L.cone.x, mu)) {
                break;
            }
        }
        d = around(L.axis.xyz, mu, phi);
    } else if (L.axis.w > 0.5) {
        d = around(L.axis.xyz, sqrt(rng()), phi);
    } else {
        d = around(vec3(0.0, 1.0, 0.0), 1.0 - 2.0 * rng(), phi);
    }
}

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= shoot.counts.x) {
        return;
    }
    rng_state = i * 2654435761u + 1013904223u;
    rng();
    vec3 o, d, power;
    emit(i, o, d, power);
    Photon stored = Photon(vec4(0.0), vec4(0.0), vec4(0.0));
    bool specular = false;
    for (uint bounce = 0u; bounce <= shoot.counts.w; ++bounce) {
        Meeting m;
        if (!photon_meet(o, d, m)) {
            break;
        }
        vec3 p = o + d * m.t;
        TraceMaterial M = materials.m[m.material];
        uint kind = uint(M.optics.w);
        if (kind == OPTICS_GLASS) {
            float from = m.outside ? 1.0 : M.extra.x;
            float into = m.outside ? M.extra.x : 1.0;
            vec3 refracted;
            vec2 split = dielectric_split(d, m.n, from, into, refracted);
            if (rng() < split.x) {
                d = reflect(d, m.n);
            } else {
                d = refracted;
                power *= m.outside ? M.optics.rgb : vec3(1.0);
            }
        } else if (kind == OPTICS_MIRROR) {
            float keep = (M.optics.r + M.optics.g + M.optics.b) / 3.0;
            if (rng() >= keep) {
                break;
            }
            power *= M.optics.rgb / keep;
            d = reflect(d, m.n);
        } else {
            if (specular) {
                stored = Photon(vec4(p, 1.0), vec4(power, 0.0), vec4(m.n, 0.0));
            }
            break;
        }
        specular = true;
        o = p + m.g * (shoot.offset.x * (dot(m.g, d) < 0.0 ? -1.0 : 1.0));
    }
    photons.p[i] = stored;
}
