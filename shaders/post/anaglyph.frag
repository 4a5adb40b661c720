#version 450
// A red-cyan anaglyph of a stereo pair's display images (lecture section 9;
// src/render/stereo.rs composes the same on the CPU): red from the left
// view, green and blue from the right, the display values as the glasses
// filter them.
layout(set = 0, binding = 0) uniform texture2D left;
layout(set = 0, binding = 1) uniform texture2D right;
layout(set = 0, binding = 2) uniform sampler views_sampler;
layout(location = 0) out vec4 display;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 l = texelFetch(sampler2D(left, views_sampler), p, 0);
    vec4 r = texelFetch(sampler2D(right, views_sampler), p, 0);
    display = vec4(l.r, r.g, r.b, l.a);
}
