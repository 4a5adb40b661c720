#version 450
// SSAO's bilateral blur (shaders/common/ssao.glsl): the unoccluded
// fraction averaged over the 5 x 5 pixels about each, weighted by
// exp(-(dx^2 + dy^2) / (2 sigma^2)) (sigma 1.5 pixels), by
// max(n . n_j, 0)^8 (normal-aware) and by exp(-(n . (p_j - p) / (0.1 r))^2)
// (depth-aware: the distance of p_j from p's tangent plane), background
// pixels left out; then the ambient factor 1 - strength (1 - blurred).
// Oracle: tests/ssao.rs applies the same filter in f64 to the read-back
// unoccluded fraction.
#include "ssao.glsl"
layout(set = 0, binding = 3) uniform texture2D unoccluded;
// Unused: the SSAO passes share their vertex shader (ssao.vert).
layout(location = 0) flat in uvec4 v_counts;
layout(location = 0) out float factor;

void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    float d = ssao_depth(at);
    if (d >= 1.0) {
        factor = 1.0;
        return;
    }
    ivec2 size = ivec2(params.extent.xy);
    vec3 p = ssao_world(at, d);
    vec3 n = ssao_normal(at);
    float r = params.extent.z;
    float sum = 0.0;
    float weights = 0.0;
    for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
            ivec2 j = at + ivec2(dx, dy);
            if (any(lessThan(j, ivec2(0))) || any(greaterThanEqual(j, size))) {
                continue;
            }
            float dj = ssao_depth(j);
            if (dj >= 1.0) {
                continue;
            }
            float plane = dot(n, ssao_world(j, dj) - p) / (0.1 * r);
            float w = exp(-float(dx * dx + dy * dy) / (2.0 * 1.5 * 1.5)) * pow(max(dot(n, ssao_normal(j)), 0.0), 8.0)
                      * exp(-plane * plane);
            sum += w * texelFetch(sampler2D(unoccluded, g_sampler), j, 0).r;
            weights += w;
        }
    }
    factor = 1.0 - params.extent.w * (1.0 - sum / weights);
}
