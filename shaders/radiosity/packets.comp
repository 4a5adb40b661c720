#version 450
// G's CSR page repacked into packets (src/radiosity/packets.rs, read by
// gather_packets.comp): per row i of the page, its entries in runs of
// four from packet (start_i - base + 3 (i - first row) + 3) / 4, the last
// run padded with zero weights (column 0); weights into an RGBA32F image,
// columns (below 65536) into an RGBA16UI one, texel t at
// (t % PACKET_ROW, t / PACKET_ROW).
// Oracle: tests/radiosity.rs, the solve on packets against the CPU's on CSR.
#include "packet_texel.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Start { uint start[]; } g_start;
layout(std430, set = 0, binding = 1) readonly buffer Column { uint column[]; } g_column;
layout(std430, set = 0, binding = 2) readonly buffer Value { float value[]; } g_value;
layout(set = 0, binding = 3, rgba32f) writeonly uniform image2D values;
layout(set = 0, binding = 4, rgba16ui) writeonly uniform uimage2D columns;
layout(push_constant) uniform Page {
    uvec4 page; // x: its first row, y: its rows, z: its first offset
} p;
void main() {
    if (gl_GlobalInvocationID.x >= p.page.y) {
        return;
    }
    uint i = p.page.x + gl_GlobalInvocationID.x;
    uint s = g_start.start[i] - p.page.z;
    uint e = g_start.start[i + 1u] - p.page.z;
    uint first = (s + 3u * gl_GlobalInvocationID.x + 3u) >> 2;
    for (uint k = s; k < e; k += 4u) {
        vec4 v = vec4(0.0);
        uvec4 c = uvec4(0u);
        for (uint q = 0u; q < 4u && k + q < e; ++q) {
            v[q] = g_value.value[k + q];
            c[q] = g_column.column[k + q];
        }
        uint t = first + (k - s) / 4u;
        ivec2 at = packet_texel(t);
        imageStore(values, at, v);
        imageStore(columns, at, c);
    }
}
