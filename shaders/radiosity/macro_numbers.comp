#version 450
// Final macroelement numbers (lecture section 51.3, GPU step 4): the
// inclusive prefix sum of the first-occurrence flags, less one, at each
// sorted pair is its run's number, written to the pair's texel (NONE stays
// for unused texels); their count m is the sum at the last pair.
// Oracle: elements::number_macroelements, through tests/radiosity.rs.
#define NONE 0xffffffffu
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) readonly buffer Pairs { uvec2 pair[]; } pairs;
layout(std430, set = 0, binding = 1) readonly buffer Sums { uint sum[]; } sums;
layout(std430, set = 0, binding = 2) writeonly buffer Numbers { uint number[]; } texels; // per texel
layout(std430, set = 0, binding = 3) writeonly buffer Count { uint m; } count;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: pairs
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.x) {
        return;
    }
    uvec2 pair = pairs.pair[k];
    if (pair.x != NONE) {
        texels.number[pair.y] = sums.sum[k] - 1u;
    }
    if (k == p.sizes.x - 1u) {
        count.m = sums.sum[k];
    }
}
