#version 450
// Depth pre-pass of alpha-masked objects: also the UV and vertex colour the
// mask test needs (forward/depth_mask.frag).
#include "draw.glsl"
layout(location = 0) in vec3 position;
layout(location = 2) in vec4 uv; // both UV sets
layout(location = 4) in vec4 color;
layout(location = 0) out vec4 v_uv;
layout(location = 1) out vec4 v_color;
void main() {
    v_uv = uv;
    v_color = color;
    gl_Position = clip_position(position);
}
