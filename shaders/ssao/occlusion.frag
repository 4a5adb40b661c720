#version 450
// The SSAO pass (lecture section 54; shaders/common/ssao.glsl): each
// pixel's unoccluded fraction of N directions over the hemisphere of
// radius r (1 on the background). Oracle: tests/ssao.rs casts rays of
// length r from the same points (rebuilt from the read-back depth) on the
// CPU, and checks a flat floor (1) and an inside corner (analytic).
#include "ssao.glsl"
layout(location = 0) flat in uvec4 v_counts;
layout(location = 0) out float unoccluded;

void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    float d = ssao_depth(at);
    if (d >= 1.0) {
        unoccluded = 1.0;
        return;
    }
    mat4 world_to_clip = inverse(params.clip_to_world);
    vec3 p = ssao_world(at, d);
    vec3 n = ssao_normal(at);
    uint n_dirs = min(v_counts.x, MAX_DIRECTIONS);
    uint occluded = 0u;
    for (uint i = 0u; i < n_dirs; ++i) {
        occluded += ssao_probe(world_to_clip, p, ssao_direction(i, n_dirs, n)).x >= 0 ? 1u : 0u;
    }
    unoccluded = 1.0 - float(occluded) / float(n_dirs);
}
