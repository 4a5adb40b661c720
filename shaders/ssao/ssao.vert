#version 450
// The SSAO passes (shaders/common/ssao.glsl): one triangle over the
// viewport; the direction count reaches the fragment shader as a flat
// varying, not a uniform loop bound (lavapipe recompiles, and leaks, a
// shader whose loop a uniform bounds: forward/lambert.vert).
#define SSAO_CONSTANTS_ONLY
#include "ssao.glsl"
layout(location = 0) flat out uvec4 v_counts;
void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(uv * 2.0 - 1.0, 0.0, 1.0);
    v_counts = params.counts;
}
