#version 450
// One level of the prefiltered radiance cube of section 50's split sum:
// for each texel's direction r (the lecture's assumption n = v = r), the
// mean radiance over glTF's specular lobe there,
// L_i(r) = integral of w(l) L(l) / integral of w(l), w = D(h) V <n,l>
// (D Trowbridge-Reitz with alpha = roughness^2, V the height-correlated
// Smith visibility at <n,v> = 1), so a uniform environment stays itself
// and the 2D table, normalised against the same lobe, holds the
// magnitude. The lecture weighs by D alone; at high roughness that lobe
// reaches the horizon at a quarter of its peak, where the BRDF's V <n,l>
// has none (measured: a rough metal under a linear environment read 25%
// low against the f64 integral). The lecture's quadrature: the
// (lambda, theta) rectangle split into N x M cells, weight sin(theta),
// the samples rotated onto r by the Householder reflection, D from
// cos^2(theta_h) = (1 + cos(theta_l)) / 2 - over the part of the
// hemisphere where D exceeds 1e-6 of its peak, the rows crowded toward
// the lobe's core, so a narrow lobe gets its samples and a long tail too. Each sample reads the radiance cube at the mip level of
// its cell's solid angle. Oracle: the sphere grid against the f64
// integral, tests/ibl.rs.
#include "cube.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform textureCube radiance;
layout(set = 0, binding = 1) uniform sampler radiance_sampler;
layout(std430, set = 0, binding = 2) buffer Prefiltered { vec4 texel[]; } prefiltered;
layout(push_constant) uniform Params {
    uvec4 sizes;  // x: this level's offset, y: its face size, z: the radiance cube's face size
    uvec4 counts; // x: N (lambda), y: M (theta)
    vec4 lobe;    // x: roughness
} p;

#define PI 3.14159265358979
#define MIN_ROUGHNESS 0.03

void main() {
    uvec3 t = gl_GlobalInvocationID;
    uint size = p.sizes.y;
    if (t.x >= size || t.y >= size) {
        return;
    }
    vec3 r = normalize(cube_direction(t.z, cube_face_point(t.xy, size)));
    // Roughness at least MIN_ROUGHNESS, as the BRDF and the GGX table.
    float alpha = max(p.lobe.x, MIN_ROUGHNESS);
    alpha *= alpha;
    float a2 = alpha * alpha;
    // D / D(0) = a2^2 / q^2 with q = cos^2(theta_h) (a2 - 1) + 1: below 1e-6
    // where q > 1000 a2. Trowbridge-Reitz's tail is long: cut at 1e-4, a
    // lobe of roughness 0.2 loses 0.8% of its weight, and next to a panel
    // 900 times brighter than the room that is 7% of what it reflects.
    float cos2_max = a2 >= 0.001 ? 0.0 : (1.0 - 1000.0 * a2) / (1.0 - a2);
    // At least the texel's own footprint (a mirror's lobe is a direction).
    float theta_max = clamp(2.0 * acos(sqrt(cos2_max)), 1.0 / float(size), 0.5 * PI);
    uint N = p.counts.x;
    uint M = p.counts.y;
    vec3 sum = vec3(0.0);
    float weights = 0.0;
    for (uint j = 0u; j < M; ++j) {
        // theta = theta_max u^2: rows crowd toward the lobe's core, each
        // weighed by its width d(theta)/du = 2 theta_max u.
        float u = (float(j) + 0.5) / float(M);
        float theta = theta_max * u * u;
        float width = 2.0 * theta_max * u / float(M);
        // q = cos^2(theta_h) (a2 - 1) + 1 = sin^2(theta_h) + a2 cos^2(theta_h),
        // theta_h = theta / 2: never 0 (the first form rounds to 0 on the
        // mirror level wherever cos(theta) rounds to 1).
        float sin_h = sin(0.5 * theta);
        float q = sin_h * sin_h + a2 * (1.0 - sin_h * sin_h);
        float d = a2 / (PI * q * q);
        float cl = cos(theta);
        float visibility = 0.5 / (cl + sqrt(cl * cl * (1.0 - a2) + a2));
        float cell = (2.0 * PI / float(N)) * width * sin(theta);
        float lod = cube_lod(cell, p.sizes.z) + 1.0;
        float w = d * visibility * cl * sin(theta) * width;
        for (uint i = 0u; i < N; ++i) {
            float lambda = 2.0 * PI * (float(i) + 0.5) / float(N);
            vec3 l = householder(r, vec3(sin(theta) * cos(lambda), sin(theta) * sin(lambda), cl));
            sum += w * textureLod(samplerCube(radiance, radiance_sampler), l, lod).rgb;
            weights += w;
        }
    }
    prefiltered.texel[cube_index(p.sizes.x, size, t)] = vec4(sum / weights, 1.0);
}
