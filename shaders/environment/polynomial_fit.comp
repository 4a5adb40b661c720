#version 450
// The 9-polynomial irradiance of section 49 in one workgroup, the
// lecture's three stages: per-texel terms (the texel's radiance times its
// solid angle (4 / size^2) s^(-3/2), times each of p0..p8: 27 floats),
// the pairwise reduction in shared memory, and the division by the norms
// ||p_i||^2 (4 pi, 4 pi / 3 (x3), 4 pi / 15 (x3), 16 pi / 15, 16 pi / 5).
// The lecture fits the irradiance texture; this fits the radiance L and
// takes the irradiance from it by the cosine lobe's factor per degree
// (pi, 2 pi / 3, pi / 4: the Funk-Hecke theorem, as Ramamoorthi and
// Hanrahan do), so the two diffuse methods share nothing but the radiance
// cube. Result: a[i].rgb, I(n) = sum a_i p_i(n). Oracle: reference/ibl.rs's
// fit in f64, in tests/ibl.rs.
#include "cube.glsl"
#define THREADS 128
layout(local_size_x = THREADS) in;
layout(std430, set = 0, binding = 0) readonly buffer Cube { vec4 texel[]; } cube;
layout(std430, set = 0, binding = 1) writeonly buffer Polynomial { vec4 a[9]; } polynomial;
layout(push_constant) uniform Params {
    uvec4 level; // x: the level's offset in the cube buffer, y: its face size
} p;

#define PI 3.14159265358979
shared vec4 partial[THREADS][9];

void main() {
    uint thread = gl_LocalInvocationID.x;
    uint size = p.level.y;
    vec3 sum[9];
    for (uint k = 0u; k < 9u; ++k) {
        sum[k] = vec3(0.0);
    }
    for (uint i = thread; i < 6u * size * size; i += THREADS) {
        uvec3 t = uvec3(i % size, (i / size) % size, i / (size * size));
        vec2 st = cube_face_point(t.xy, size);
        vec3 w = normalize(cube_direction(t.z, st));
        vec3 l = cube_texel_solid_angle(st, size) * cube.texel[cube_index(p.level.x, size, t)].rgb;
        sum[0] += l;
        sum[1] += l * w.x;
        sum[2] += l * w.y;
        sum[3] += l * w.z;
        sum[4] += l * (w.x * w.y);
        sum[5] += l * (w.y * w.z);
        sum[6] += l * (w.z * w.x);
        sum[7] += l * ((w.x + w.y) * (w.x - w.y));
        sum[8] += l * (2.0 * w.z * w.z - w.x * w.x - w.y * w.y);
    }
    for (uint k = 0u; k < 9u; ++k) {
        partial[thread][k] = vec4(sum[k], 0.0);
    }
    barrier();
    for (uint half_width = THREADS / 2u; half_width > 0u; half_width /= 2u) {
        if (thread < half_width) {
            for (uint k = 0u; k < 9u; ++k) {
                partial[thread][k] += partial[thread + half_width][k];
            }
        }
        barrier();
    }
    if (thread == 0u) {
        float norm[9] = float[9](4.0 * PI, 4.0 * PI / 3.0, 4.0 * PI / 3.0, 4.0 * PI / 3.0, 4.0 * PI / 15.0,
                                 4.0 * PI / 15.0, 4.0 * PI / 15.0, 16.0 * PI / 15.0, 16.0 * PI / 5.0);
        float lobe[9] = float[9](PI, 2.0 * PI / 3.0, 2.0 * PI / 3.0, 2.0 * PI / 3.0, PI / 4.0, PI / 4.0, PI / 4.0,
                                 PI / 4.0, PI / 4.0);
        for (uint k = 0u; k < 9u; ++k) {
            polynomial.a[k] = partial[0][k] * (lobe[k] / norm[k]);
        }
    }
}
