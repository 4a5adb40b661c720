// One step of the Neumann series (lecture section 51.6), as gather.glsl
// computes it, with G read in packets (src/radiosity/packets.rs): each
// row's entries in runs of four, padded with zero weights, row i's first
// packet at (start_i - base + 3 (i - first row) + 3) / 4 of its page (so no
// prefix sum is needed: packets.rs says why rows never overlap). A packet
// is one RGBA32F texel of weights and one RGBA16UI texel of columns, of
// two images of PACKET_ROW texels a row, texel t at (t % PACKET_ROW,
// t / PACKET_ROW). On llvmpipe an image load is one vector gather where a
// storage-buffer load at a divergent offset is a loop over the lanes, and
// a packet is a quarter of the loop's trips over a row.
// x from an RGBA32F image (average_image.comp writes it). SUBGROUP_ROW: a
// subgroup of 8 lanes a row, 8 rows a workgroup (the lanes take every
// eighth packet, a subgroupAdd ends it: solve.rs takes it only where
// subgroups are 8 lanes), else an invocation a row. The solve reads
// packets where row blocks (gather_blocks.comp) cannot run or would hold
// too many empty slots (src/radiosity/blocks.rs, MIN_FILL).
// Oracle: src/radiosity/solve.rs's CPU iteration (tests/radiosity.rs).
#ifdef SUBGROUP_ROW
#extension GL_KHR_shader_subgroup_arithmetic : require
#extension GL_KHR_shader_subgroup_basic : require
#endif
#include "packet_texel.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Start { uint start[]; } g_start;
layout(set = 0, binding = 1, rgba32f) readonly uniform image2D g_value;
layout(set = 0, binding = 2, rgba16ui) readonly uniform uimage2D g_column;
layout(set = 0, binding = 3, rgba32f) readonly uniform image2D macro;
#include "gather_step.glsl"
vec3 x_at(uint j) {
    return imageLoad(macro, packet_texel(j)).xyz;
}
vec3 packet(uint t) {
    vec4 v = imageLoad(g_value, packet_texel(t));
    uvec4 c = imageLoad(g_column, packet_texel(t));
    return v.x * x_at(c.x) + v.y * x_at(c.y) + v.z * x_at(c.z) + v.w * x_at(c.w);
}
// Row i's first packet and its packets.
uvec2 packets_of(uint i) {
    uint s = g_start.start[i] - p.page.z;
    uint e = g_start.start[i + 1u] - p.page.z;
    return uvec2((s + 3u * (i - p.page.x) + 3u) >> 2, (e - s + 3u) >> 2);
}
void main() {
#ifdef SUBGROUP_ROW
    // Row r of the page: the workgroup's (r % 8)th subgroup of 8 lanes,
    // by the subgroup's own numbering (Vulkan does not promise that a
    // subgroup is 8 consecutive local invocations).
    uint r = gl_WorkGroupID.x * 8u + gl_SubgroupID;
    uint i = p.page.x + r;
    uvec2 run = r < p.page.y ? packets_of(i) : uvec2(0u);
    vec3 y = vec3(0.0);
    for (uint t = gl_SubgroupInvocationID; t < run.y; t += 8u) {
        y += packet(run.x + t);
    }
    y = subgroupAdd(y);
    if (gl_SubgroupInvocationID == 0u && r < p.page.y) {
        finish(i, y);
    }
#else
    if (gl_GlobalInvocationID.x >= p.page.y) {
        return;
    }
    uint i = p.page.x + gl_GlobalInvocationID.x;
    uvec2 run = packets_of(i);
    vec3 y = vec3(0.0);
    for (uint t = run.x; t < run.x + run.y; ++t) {
        y += packet(t);
    }
    finish(i, y);
#endif
}
