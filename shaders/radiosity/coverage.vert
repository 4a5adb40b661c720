#version 450
// Elements on the GPU (lecture section 51.3, GPU step 1): each bake
// triangle drawn into the lightmap domain as its texel-aligned bounding
// box, so that every texel it touches, however thin it is, gets a
// fragment (the lecture draws edges, then interiors, for the same end);
// coverage.frag and best_triangle.frag clip the texel against the exact
// triangle. src/radiosity/coverage.rs draws it.
layout(location = 0) in vec2 corner; // of the box, in texels
layout(location = 1) in vec4 a;      // the triangle, counter-clockwise: whole texels, fractions
layout(location = 2) in vec4 b;
layout(location = 3) in vec4 c;
layout(location = 4) in float scale; // world m² per texel²
layout(location = 5) in uint triangle;
layout(push_constant) uniform Target {
    uvec4 size; // xy: the lightmap's texels
} target;
layout(location = 0) flat out vec4 v_a;
layout(location = 1) flat out vec4 v_b;
layout(location = 2) flat out vec4 v_c;
layout(location = 3) flat out float v_scale;
layout(location = 4) flat out uint v_triangle;
void main() {
    v_a = a;
    v_b = b;
    v_c = c;
    v_scale = scale;
    v_triangle = triangle;
    gl_Position = vec4(corner / vec2(target.size.xy) * 2.0 - 1.0, 0.0, 1.0);
}
