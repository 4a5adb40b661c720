#version 450
// Each texel's triangle (lecture section 51.3, GPU step 5): the fragments
// whose piece is the texel's largest (coverage.frag's alpha, within 1e-6)
// write their triangle's index, and Blend::Min keeps the lowest, as the
// CPU keeps the first. Indices below 2^24 are exact as floats.
// Oracle: elements::texel_elements, through tests/radiosity.rs.
#include "texel_clip.glsl"
layout(set = 0, binding = 0) uniform texture2D coverage;
layout(set = 0, binding = 1) uniform sampler coverage_sampler;
layout(location = 0) flat in vec4 v_a;
layout(location = 1) flat in vec4 v_b;
layout(location = 2) flat in vec4 v_c;
layout(location = 3) flat in float v_scale;
layout(location = 4) flat in uint v_triangle;
layout(location = 0) out float best;
void main() {
    float largest = texelFetch(sampler2D(coverage, coverage_sampler), ivec2(gl_FragCoord.xy), 0).a;
    float area;
    vec2 middle;
    clip_texel(floor(gl_FragCoord.xy), v_a, v_b, v_c, area, middle);
    if (area <= 0.0 || area < largest * (1.0 - 1e-6)) {
        discard;
    }
    best = float(v_triangle);
}
