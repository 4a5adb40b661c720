#version 450
// One triangle covering the viewport on the far plane (depth 1), so the
// background's depth test (equal) keeps only pixels no surface covered.
void main() {
    vec2 uv = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(uv * 2.0 - 1.0, 1.0, 1.0);
}
