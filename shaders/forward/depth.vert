#version 450
// Depth pre-pass: positions only. `invariant` makes gl_Position bit-identical
// to forward/lambert.vert so the colour pass can test with EQUAL.
#include "draw.glsl"
layout(location = 0) in vec3 position;
invariant gl_Position;
void main() {
    gl_Position = draw.view_proj * vec4(position, 1.0);
}
