#version 450
// A texel's coverage (lecture section 51.3, GPU step 2): the texel clipped
// against the fragment's triangle; blended over all triangles, red sums
// the covered part of the texel, green the covered world area, alpha keeps
// the largest piece (Blend::SumAndMax). Oracle: elements::texel_elements,
// through tests/radiosity.rs.
#include "texel_clip.glsl"
layout(location = 0) flat in vec4 v_a;
layout(location = 1) flat in vec4 v_b;
layout(location = 2) flat in vec4 v_c;
layout(location = 3) flat in float v_scale;
layout(location = 4) flat in uint v_triangle;
layout(location = 0) out vec4 coverage;
void main() {
    float area;
    vec2 middle;
    clip_texel(floor(gl_FragCoord.xy), v_a, v_b, v_c, area, middle);
    if (area <= 0.0) {
        discard;
    }
    coverage = vec4(area, area * v_scale, 0.0, area);
}
