#version 450
// The deferred lighting pass: one triangle over the viewport; the pass's
// lights go to the fragment shader as flat varyings (lavapipe inlines, and
// leaks on, loops bounded by uniforms: forward/lambert.vert).
#include "lighting_constants.glsl"
layout(location = 0) flat out uvec4 v_lighting;
void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
    v_lighting = params.lighting;
}
