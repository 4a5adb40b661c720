#version 450
// Depth pre-pass of opaque objects: positions only, through the same
// clip_position() as forward/lambert.vert, so the colour pass can test
// LESS_OR_EQUAL against it.
#include "draw.glsl"
layout(location = 0) in vec3 position;
void main() {
    gl_Position = clip_position(position);
}
