#version 450
// HDR radiance -> display sRGB as post/tonemap.frag, after bringing the
// image into the sRGB gamut the lecture's way (section 65): every pixel
// toward its luminance by the one factor s of post/gamut.comp.
#include "color.glsl"
layout(set = 0, binding = 0) uniform texture2D hdr;
layout(set = 0, binding = 1) uniform sampler hdr_sampler;
layout(std430, set = 0, binding = 2) readonly buffer Factor {
    uint bits; // floatBitsToUint(s)
} factor;
layout(push_constant) uniform Tonemap { float exposure; } params;
layout(location = 0) out vec4 display;
void main() {
    vec3 c = texelFetch(sampler2D(hdr, hdr_sampler), ivec2(gl_FragCoord.xy), 0).rgb;
    float y = dot(c, vec3(0.2126, 0.7152, 0.0722));
    c = vec3(y) + (c - vec3(y)) * uintBitsToFloat(factor.bits);
    display = vec4(srgb_encode(tonemap_reinhard(c, params.exposure)), 1.0);
}
