#version 450
// The lecture's 1D split-sum table (section 50) for Cook-Torrance with the
// V-groove G, which has no roughness: over cos theta_v,
// M0 = integral of G (1 - <l,h>)^5 / (4 <v,n>) and
// M1 = integral of G (1 - (1 - <l,h>)^5) / (4 <v,n>) over the hemisphere,
// so M = M0 + F0 M1 with Schlick's F. The lecture's quadrature: the
// (lambda, theta) rectangle in N x M cells, lambda_i = pi (2i - 1) / N,
// theta_j = pi (2j - 1) / (4M), integral = pi^2 / (N M) sum f sin(theta).
// Texel i: cos theta_v = (i + 1/2) / w. Oracle: reference/ibl.rs's m0_m1
// in f64, in tests/ibl.rs.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) writeonly buffer Table { vec4 texel[]; } table;
layout(push_constant) uniform Params {
    uvec4 sizes; // x: the table's width, y: N, z: M
} p;

#define PI 3.14159265358979

void main() {
    uint t = gl_GlobalInvocationID.x;
    if (t >= p.sizes.x) {
        return;
    }
    float cv = (float(t) + 0.5) / float(p.sizes.x);
    vec3 v = vec3(sqrt(1.0 - cv * cv), 0.0, cv);
    uint N = p.sizes.y;
    uint M = p.sizes.z;
    vec2 sum = vec2(0.0);
    for (uint j = 1u; j <= M; ++j) {
        float theta = PI * float(2u * j - 1u) / float(4u * M);
        for (uint i = 1u; i <= N; ++i) {
            float lambda = PI * float(2u * i - 1u) / float(N);
            vec3 l = vec3(sin(theta) * cos(lambda), sin(theta) * sin(lambda), cos(theta));
            vec3 h = normalize(l + v);
            float g = min(1.0, min(2.0 * h.z * cv / dot(v, h), 2.0 * h.z * l.z / dot(l, h)));
            float fc = pow(1.0 - clamp(dot(l, h), 0.0, 1.0), 5.0);
            sum += vec2(fc, 1.0 - fc) * (g / (4.0 * cv) * sin(theta));
        }
    }
    table.texel[t] = vec4(sum * (PI * PI / float(N * M)), 0.0, 1.0);
}
