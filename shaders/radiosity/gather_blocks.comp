#version 450
// One step of the Neumann series (lecture section 51.6), as gather.glsl
// computes it, with G read in row blocks (src/radiosity/blocks.rs,
// blocks.glsl): a subgroup of 8 lanes a block of 8 rows, a lane a row, 8
// blocks a workgroup. The block's rows share its chunks of 8 columns: lane
// s loads column s and its x (one gather each for the 8), and every lane
// takes the 8 x by shuffles from lanes 0 to 7, so a row pays for its own
// weights only, two RGBA32F texels a chunk. Shuffles, not broadcasts:
// on llvmpipe 22.3 this step with subgroupBroadcast in place of
// subgroupShuffle took 3.1 times as long (5.9 against 1.9 ms on the
// Cornell box in benches/solve.rs, measured once by swapping the two).
// Nor does every lane load each x: a load at one address for all lanes
// is still a gather there. The workgroup is 8 subgroups of 8 lanes
// (solve.rs takes this kernel only where subgroups are 8 lanes), and
// every lane of a subgroup runs its block's whole loop, so the shuffles
// always find their lanes active.
// Oracle: src/radiosity/solve.rs's CPU iteration (tests/radiosity.rs).
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_shuffle : require
#include "packet_texel.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer First { uint chunk[]; } first;
layout(set = 0, binding = 1, rgba32f) readonly uniform image2D g_weight;
layout(set = 0, binding = 2, r32ui) readonly uniform uimage2D g_column;
layout(set = 0, binding = 3, rgba32f) readonly uniform image2D macro;
#include "gather_step.glsl"
void main() {
    uint b = gl_WorkGroupID.x * 8u + gl_SubgroupID;
    uint l = gl_SubgroupInvocationID;
    vec3 y = vec3(0.0);
    uint blocks = (p.page.y + 7u) >> 3;
    uvec2 run = b < blocks ? uvec2(first.chunk[b], first.chunk[b + 1u]) : uvec2(0u);
    for (uint q = run.x; q < run.y; ++q) {
        uint c = imageLoad(g_column, packet_texel(8u * q + l)).x;
        vec3 xs = imageLoad(macro, packet_texel(c)).xyz;
        vec4 w0 = imageLoad(g_weight, packet_texel(16u * q + l));
        vec4 w1 = imageLoad(g_weight, packet_texel(16u * q + 8u + l));
        y += w0.x * subgroupShuffle(xs, 0u) + w0.y * subgroupShuffle(xs, 1u)
            + w0.z * subgroupShuffle(xs, 2u) + w0.w * subgroupShuffle(xs, 3u)
            + w1.x * subgroupShuffle(xs, 4u) + w1.y * subgroupShuffle(xs, 5u)
            + w1.z * subgroupShuffle(xs, 6u) + w1.w * subgroupShuffle(xs, 7u);
    }
    if (b < blocks && b * 8u + l < p.page.y) {
        finish(p.page.x + b * 8u + l, y);
    }
}
