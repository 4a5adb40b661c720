#version 450
// The second half of a level of scan_blocks.comp: every value of block b > 0
// adds the scanned total of blocks 0..b-1. Oracle: see scan_blocks.comp.
layout(local_size_x = 1024) in;
layout(std430, set = 0, binding = 0) buffer Values { uint value[]; } values;
layout(std430, set = 0, binding = 1) readonly buffer Totals { uint total[]; } totals;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: values
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    uint block = gl_WorkGroupID.x;
    if (block > 0u && k < p.sizes.x) {
        values.value[k] += totals.total[block - 1u];
    }
}
