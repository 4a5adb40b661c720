#version 450
// One step of a bitonic sorting network over (key, value) pairs by key
// (lecture section 51.3, GPU step 4: texels by provisional macroelement
// id): for sequences of `size`, compare-exchange every pair `stride`
// apart, ascending where the element's `size` bit is clear. log2(P)
// (log2(P) + 1) / 2 steps sort P pairs. Oracle: the numbering it gives
// against elements::number_macroelements, in tests/radiosity.rs.
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) buffer Pairs { uvec2 pair[]; } pairs;
layout(push_constant) uniform Step {
    uvec4 step; // x: size, y: stride, z: compare-exchanges (P / 2)
} p;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= p.step.z) {
        return;
    }
    uint stride = p.step.y;
    uint lo = (i / stride) * 2u * stride + i % stride;
    uint hi = lo + stride;
    bool ascending = (lo & p.step.x) == 0u;
    uvec2 a = pairs.pair[lo];
    uvec2 b = pairs.pair[hi];
    if ((a.x > b.x) == ascending) {
        pairs.pair[lo] = b;
        pairs.pair[hi] = a;
    }
}
