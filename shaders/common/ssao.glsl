// Screen-space ambient occlusion (lecture section 54), shared by the AO
// pass, its blur and the bounced light (shaders/ssao/, src/render/post/
// ssao.rs): the push constants, the G-buffer reads, and the probe of one
// direction of the hemisphere of radius r on the tangent-plane side.
//
// The estimator: N directions cosine-weighted about the normal n (the
// golden-angle spiral of section 48: N points uniform in the unit disc
// lifted to the hemisphere, turned onto n by the Householder reflection),
// each probed at STEPS points p + r k/STEPS l, k = 1..STEPS. A point q is
// inside an occluder when it lies behind the visible surface at its pixel
// (the world point b rebuilt from depth, with normal n_b): more than
// BIAS r behind b's tangent plane, and within r of b (a surface further in
// front is a foreground object, not one q is inside). A direction whose
// first such point exists is occluded; the unoccluded fraction is the
// cosine-weighted ambient visibility (1/pi) integral V(l) cos(theta) dl.
// Points off screen or on the background are free.
#ifndef UMBRA_SSAO_GLSL
#define UMBRA_SSAO_GLSL
#include "octahedral.glsl"
#include "cube.glsl"
#define DPHI 2.399963229
#define STEPS 4
#define BIAS 0.005
// src/settings/ssao.rs: SsaoSettings::DIRECTIONS.
#define MAX_DIRECTIONS 512u
layout(push_constant) uniform Params {
    mat4 clip_to_world; // (PV)^-1, Vulkan clip space -> world
    vec4 extent;        // xy: the image size in pixels, z: the radius r, w: the strength
    uvec4 counts;       // x: directions N, yzw: unused
    vec4 bounce;        // x: the bounced light's weight
} params;

// The vertex shader takes the constants only (a binding it declared would
// be reflected as read in the vertex stage too).
#ifndef SSAO_CONSTANTS_ONLY
layout(set = 0, binding = 0) uniform texture2D g_depth;
layout(set = 0, binding = 1) uniform texture2D g_normal;
layout(set = 0, binding = 2) uniform sampler g_sampler;

float ssao_depth(ivec2 at) {
    return texelFetch(sampler2D(g_depth, g_sampler), at, 0).r;
}

vec3 ssao_normal(ivec2 at) {
    return oct_decode(texelFetch(sampler2D(g_normal, g_sampler), at, 0).xy);
}

// The world point seen at pixel `at` with depth d: the pixel's centre to
// Vulkan NDC, (PV)^-1 and the division by w (DIGEST section 52).
vec3 ssao_world(ivec2 at, float d) {
    vec2 ndc = (vec2(at) + 0.5) / params.extent.xy * 2.0 - 1.0;
    vec4 p = params.clip_to_world * vec4(ndc, d, 1.0);
    return p.xyz / p.w;
}

// Direction i of N about n.
vec3 ssao_direction(uint i, uint n_dirs, vec3 n) {
    float k = float(2u * i + 1u) / float(2u * n_dirs);
    float rho = sqrt(k);
    float phi = (float(i) + 0.5) * DPHI;
    return householder(n, vec3(rho * cos(phi), rho * sin(phi), sqrt(1.0 - k)));
}

// The pixel where direction l from p (normal n) first meets an occluder
// within r, or (-1, -1).
ivec2 ssao_probe(mat4 world_to_clip, vec3 p, vec3 l) {
    float r = params.extent.z;
    ivec2 size = ivec2(params.extent.xy);
    for (int k = 1; k <= STEPS; ++k) {
        vec3 q = p + l * (r * float(k) / float(STEPS));
        vec4 c = world_to_clip * vec4(q, 1.0);
        if (c.w <= 0.0) {
            break;
        }
        vec3 ndc = c.xyz / c.w;
        if (abs(ndc.x) >= 1.0 || abs(ndc.y) >= 1.0 || ndc.z < 0.0) {
            break;
        }
        ivec2 at = clamp(ivec2((ndc.xy * 0.5 + 0.5) * params.extent.xy), ivec2(0), size - 1);
        float d = ssao_depth(at);
        if (d >= 1.0) {
            continue;
        }
        vec3 b = ssao_world(at, d);
        if (distance(q, b) < r && dot(q - b, ssao_normal(at)) < -BIAS * r) {
            return at;
        }
    }
    return ivec2(-1);
}
#endif
#endif
