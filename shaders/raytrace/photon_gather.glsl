// The photon map's radiance estimate (lecture section 57):
// E(x) ~ sum of the flux of the photons within r of x whose surface
// normal agrees with n (within PHOTON_NORMAL_COS), over pi r^2. The grid
// is photon_grid.glsl's, built by src/raytrace/photons; the includer
// defines PHOTON_SET and PHOTON_BINDING (PHOTON_BINDINGS bindings from
// it: the header, the buckets' starts, the photons sorted by bucket).
// With the header's w = 0 (photons off) it gives 0 without reading more.
// Used by whitted.comp at diffuse hits and photons_query.comp (the
// tests' read-back, against src/reference/photons.rs).
#ifndef UMBRA_PHOTON_GATHER_GLSL
#define UMBRA_PHOTON_GATHER_GLSL
#include "photon_grid.glsl"

#define PHOTON_BINDINGS 3
// cos 25 degrees: a photon on a surface facing elsewhere (the other side
// of a thin wall, a corner) does not count.
#define PHOTON_NORMAL_COS 0.9

layout(std430, set = PHOTON_SET, binding = PHOTON_BINDING) readonly buffer PhotonHeader {
    vec4 info; // x: the radius r; y: the cell's edge 2r; z: the table's size, as bits; w: 1 on, 0 off
} photon_header;
layout(std430, set = PHOTON_SET, binding = PHOTON_BINDING + 1) readonly buffer PhotonStarts {
    uint s[]; // bucket b's photons are sorted[s[b] .. s[b + 1]]
} photon_starts;
layout(std430, set = PHOTON_SET, binding = PHOTON_BINDING + 2) readonly buffer PhotonSorted {
    Photon p[];
} photon_sorted;

// The irradiance at x (unit normal n) from the stored photons.
vec3 photon_irradiance(vec3 x, vec3 n) {
    vec4 info = photon_header.info;
    if (info.w == 0.0) {
        return vec3(0.0);
    }
    float r = info.x;
    uint table = floatBitsToUint(info.z);
    ivec3 base = photon_cell(x - vec3(r), info.y);
    uint seen[8];
    vec3 sum = vec3(0.0);
    for (uint k = 0u; k < 8u; ++k) {
        uint b = photon_bucket(base + ivec3(k & 1u, (k >> 1) & 1u, (k >> 2) & 1u), table);
        // Two cells in one bucket: its photons once.
        bool again = false;
        for (uint j = 0u; j < k; ++j) {
            again = again || seen[j] == b;
        }
        seen[k] = b;
        if (again) {
            continue;
        }
        for (uint i = photon_starts.s[b]; i < photon_starts.s[b + 1u]; ++i) {
            Photon P = photon_sorted.p[i];
            vec3 to = P.position.xyz - x;
            if (dot(to, to) <= r * r && dot(P.normal.xyz, n) >= PHOTON_NORMAL_COS) {
                sum += P.power.rgb;
            }
        }
    }
    return sum / (3.14159265358979 * r * r);
}
#endif
