#version 450
// Used texels (lecture section 51.3, GPU steps 2-3): a texel is an element
// when its triangles cover at least MIN_COVER of it (and one of them is
// its largest piece's, as it always should be); its flag 1, summed by
// the prefix sum that numbers the elements in texel order and counts n.
// Oracle: elements::texel_elements, through tests/radiosity.rs.
layout(local_size_x = 512) in;
layout(set = 0, binding = 0) uniform texture2D coverage;
layout(set = 0, binding = 1) uniform texture2D best;
layout(set = 0, binding = 2) uniform sampler nearest;
layout(std430, set = 0, binding = 3) writeonly buffer Flags { uint flag[]; } flags;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: lightmap width, y: texels, z: MIN_COVER's bits
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.y) {
        return;
    }
    ivec2 at = ivec2(k % p.sizes.x, k / p.sizes.x);
    float covered = texelFetch(sampler2D(coverage, nearest), at, 0).r;
    float triangle = texelFetch(sampler2D(best, nearest), at, 0).r;
    flags.flag[k] = uint(covered >= uintBitsToFloat(p.sizes.z) && triangle < 16777216.0);
}
