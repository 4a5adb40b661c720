#version 450
// Shows one float G-buffer attachment as colours (the viewer's views,
// `--show`): albedo (linear, sRGB-encoded), normal (octahedral, decoded to
// n / 2 + 1/2), material (as stored, clamped to [0, 1]), emissive
// (tonemapped). One shader weighs the four decodings by a one-hot push
// constant rather than branching on it (lavapipe 22.3 leaks on branches on
// uniform values: common/material.glsl).
#include "color.glsl"
#include "octahedral.glsl"
layout(set = 0, binding = 0) uniform texture2D attachment;
layout(set = 0, binding = 1) uniform sampler attachment_sampler;
layout(push_constant) uniform GBufferView {
    vec4 weights; // albedo, normal, material, emissive
    float exposure;
} params;
layout(location = 0) out vec4 display;
void main() {
    vec4 t = texelFetch(sampler2D(attachment, attachment_sampler), ivec2(gl_FragCoord.xy), 0);
    vec3 albedo = srgb_encode(clamp(t.rgb, 0.0, 1.0));
    vec3 normal = oct_decode(t.xy) * 0.5 + 0.5;
    vec3 material = clamp(t.rgb, 0.0, 1.0);
    vec3 emissive = srgb_encode(tonemap_reinhard(max(t.rgb, vec3(0.0)), params.exposure));
    vec4 w = params.weights;
    display = vec4(w.x * albedo + w.y * normal + w.z * material + w.w * emissive, 1.0);
}
