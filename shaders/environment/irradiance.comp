#version 450
// The irradiance cube of section 48: for each texel's normal n,
// I(n) = integral over the hemisphere of L(l) <l, n>, by the lecture's
// golden-angle quadrature (N points uniform in the unit disc lifted to the
// hemisphere: cosine-weighted directions; DPHI = 2 pi t^2 = 2.399963229)
// rotated onto n by the Householder reflection, Q(L) = pi / N sum L(l_i).
// Each sample reads the radiance cube at the mip level whose texels cover
// its share of the hemisphere (pi / (N cos theta) sr), so no sample skips
// light between them. Oracle: reference/ibl.rs's quadrature in f64 over
// the same environment, in tests/ibl.rs.
#include "cube.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform textureCube radiance;
layout(set = 0, binding = 1) uniform sampler radiance_sampler;
layout(std430, set = 0, binding = 2) writeonly buffer Irradiance { vec4 texel[]; } irradiance;
layout(push_constant) uniform Params {
    uvec4 sizes; // x: the face size, y: N, z: the radiance cube's face size
} p;

#define PI 3.14159265358979
#define DPHI 2.399963229

void main() {
    uvec3 t = gl_GlobalInvocationID;
    uint size = p.sizes.x;
    if (t.x >= size || t.y >= size) {
        return;
    }
    vec3 n = normalize(cube_direction(t.z, cube_face_point(t.xy, size)));
    uint N = p.sizes.y;
    vec3 sum = vec3(0.0);
    float phi = 0.5 * DPHI;
    for (uint i = 1u; i < 2u * N; i += 2u, phi += DPHI) {
        float r = sqrt(float(i) / float(2u * N));
        float z = sqrt(float(2u * N - i) / float(2u * N));
        vec3 l = householder(n, vec3(r * cos(phi), r * sin(phi), z));
        float lod = cube_lod(PI / (float(N) * z), p.sizes.z);
        sum += textureLod(samplerCube(radiance, radiance_sampler), l, lod).rgb;
    }
    irradiance.texel[cube_index(0u, size, t)] = vec4(sum * (PI / float(N)), 1.0);
}
