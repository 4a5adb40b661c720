#version 450
// HDR radiance -> display sRGB: exposure, Reinhard, the exact sRGB transfer
// function (common/color.glsl). Writes a UNORM target, so the encoding is
// applied exactly once, here.
#include "color.glsl"
layout(set = 0, binding = 0) uniform texture2D hdr;
layout(set = 0, binding = 1) uniform sampler hdr_sampler;
layout(push_constant) uniform Tonemap { float exposure; } params;
layout(location = 0) out vec4 display;
void main() {
    vec3 c = texelFetch(sampler2D(hdr, hdr_sampler), ivec2(gl_FragCoord.xy), 0).rgb;
    display = vec4(srgb_encode(tonemap_reinhard(c, params.exposure)), 1.0);
}
