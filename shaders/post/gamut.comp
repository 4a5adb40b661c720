#version 450
// The lecture's whole-image desaturation factor (section 65): for each
// pixel of the HDR radiance, the largest s <= 1 with Y + s (c - Y) free of
// negative channels (Y its luminance; pixels with Y <= 0 are left to the
// clip), and the minimum over the image by an atomic min on the bits of
// the non-negative float (their order as unsigned integers is the floats').
// The buffer starts at 1.0 (src/render/gamut.rs). Oracle:
// src/reference/color.rs, through tests/color.rs.
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0) uniform texture2D hdr;
layout(set = 0, binding = 1) uniform sampler hdr_sampler;
layout(std430, set = 0, binding = 2) buffer Factor {
    uint bits; // floatBitsToUint(s)
} factor;

void main() {
    ivec2 size = textureSize(sampler2D(hdr, hdr_sampler), 0);
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) {
        return;
    }
    vec3 c = texelFetch(sampler2D(hdr, hdr_sampler), p, 0).rgb;
    float y = dot(c, vec3(0.2126, 0.7152, 0.0722));
    float s = 1.0;
    for (int k = 0; k < 3; ++k) {
        if (y > 0.0 && c[k] < 0.0) {
            s = min(s, y / (y - c[k]));
        }
    }
    if (s < 1.0) {
        atomicMin(factor.bits, floatBitsToUint(s));
    }
}
