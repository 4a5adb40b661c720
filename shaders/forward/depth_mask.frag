#version 450
// Alpha mask in the depth pre-pass: the same base_color() and
// alpha_discarded() as forward/lambert.frag, so both passes discard the
// same fragments.
#define TEXTURED
#include "material.glsl"
layout(location = 0) in vec4 v_uv;
layout(location = 1) in vec4 v_color;
void main() {
    if (alpha_discarded(base_color(v_uv, v_color).a)) {
        discard;
    }
}
