#version 450
// One axis of glow's separable blur (lecture section 53):
// out(q) = sum_{i=-d..d} in(q + offset - i axis) N_i, with the
// pixel-integrated Gaussian weights N_i computed on the CPU
// (src/render/post/glow_blur.rs) and the input zero-extended outside its
// rectangle; alpha carries the source depth, its minimum over the same
// taps (the propagated depth the glow is tested with). Oracle: the f64
// convolution of src/reference/glow.rs (tests/glow.rs: an impulse, a disc).
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = 0) readonly buffer Blur {
    ivec2 in_size;
    ivec2 out_size;
    ivec2 axis;    // (1, 0) or (0, 1)
    ivec2 offset;  // of the output's pixel (0, 0) in the input
    ivec4 radius;  // x: d
    float weights[];  // N_-d .. N_d
} blur;
layout(std430, set = 0, binding = 1) readonly buffer Input { vec4 p[]; } src;
layout(std430, set = 0, binding = 2) writeonly buffer Output { vec4 q[]; } dst;

void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    if (q.x >= blur.out_size.x || q.y >= blur.out_size.y) {
        return;
    }
    int d = blur.radius.x;
    vec3 sum = vec3(0.0);
    float depth = 1.0;
    for (int i = -d; i <= d; ++i) {
        ivec2 s = q + blur.offset - i * blur.axis;
        if (all(greaterThanEqual(s, ivec2(0))) && all(lessThan(s, blur.in_size))) {
            vec4 t = src.p[s.y * blur.in_size.x + s.x];
            sum += t.rgb * blur.weights[i + d];
            depth = min(depth, t.a);
        }
    }
    dst.q[q.y * blur.out_size.x + q.x] = vec4(sum, depth);
}
