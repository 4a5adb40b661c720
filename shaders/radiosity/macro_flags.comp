#version 450
// First-occurrence flags (lecture section 51.3, GPU step 4): over the
// sorted pairs, 1 where a run of equal provisional ids starts (NONE, the
// unused texels, never), for the prefix sum that numbers the runs.
// Oracle: elements::number_macroelements, through tests/radiosity.rs.
#define NONE 0xffffffffu
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) readonly buffer Pairs { uvec2 pair[]; } pairs;
layout(std430, set = 0, binding = 1) writeonly buffer Flags { uint flag[]; } flags;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: pairs
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.x) {
        return;
    }
    uint id = pairs.pair[k].x;
    flags.flag[k] = uint(id != NONE && (k == 0u || pairs.pair[k - 1u].x != id));
}
