#version 450
// The lecture's second use of SSAO (section 54; shaders/common/ssao.glsl):
// the light bounced from nearby lit surfaces, weighted by the occluded
// fraction. With cosine-weighted directions the irradiance from the
// occluders is (pi / N) sum L_i over the occluded directions (L_i the lit
// radiance where direction i meets its occluder), so a diffuse surface of
// albedo c reflects c (1/N) sum L_i: added, times the bounce weight, to
// the lighting pass's radiance. Oracle: tests/ssao.rs (a bounce of 0
// changes nothing; a lit occluder adds light only where AO finds it).
#include "ssao.glsl"
layout(set = 0, binding = 3) uniform texture2D lit;
layout(set = 0, binding = 4) uniform texture2D g_albedo;
layout(location = 0) flat in uvec4 v_counts;
layout(location = 0) out vec4 radiance;

void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    vec4 L = texelFetch(sampler2D(lit, g_sampler), at, 0);
    float d = ssao_depth(at);
    if (d >= 1.0) {
        radiance = L;
        return;
    }
    mat4 world_to_clip = inverse(params.clip_to_world);
    vec3 p = ssao_world(at, d);
    vec3 n = ssao_normal(at);
    uint n_dirs = min(v_counts.x, MAX_DIRECTIONS);
    vec3 bounced = vec3(0.0);
    for (uint i = 0u; i < n_dirs; ++i) {
        ivec2 hit = ssao_probe(world_to_clip, p, ssao_direction(i, n_dirs, n));
        if (hit.x >= 0) {
            bounced += texelFetch(sampler2D(lit, g_sampler), hit, 0).rgb;
        }
    }
    vec3 albedo = texelFetch(sampler2D(g_albedo, g_sampler), at, 0).rgb;
    radiance = vec4(L.rgb + params.bounce.x * albedo * bounced / float(n_dirs), L.a);
}
