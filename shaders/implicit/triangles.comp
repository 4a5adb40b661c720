#version 450
// Implicit surfaces, step 4: each cell's triangles, from its case's row of
// the table: a vertex's edge code is corner * 8 + kind, its index the
// edge's number from the crossing flags' prefix sum, so cells sharing an
// edge share its vertex. Twin: geom/implicit/march.rs. Oracle:
// tests/implicit.rs.
layout(local_size_x = 64) in;
#include "grid.glsl"
layout(std430, set = 0, binding = 1) readonly buffer Table { uint word[]; } table;
layout(std430, set = 0, binding = 2) readonly buffer Numbers { uint number[]; } numbers;
layout(std430, set = 0, binding = 3) readonly buffer Starts { uint end[]; } starts;
layout(std430, set = 0, binding = 4) writeonly buffer Indices { uint index[]; } indices;

void main() {
    uvec3 cell = gl_GlobalInvocationID;
    uvec3 cells = p.points.xyz - 1u;
    if (any(greaterThanEqual(cell, cells))) {
        return;
    }
    uint row = cell_case(cell) * p.table.x;
    uint count = table.word[row];
    uint first = starts.end[cell.x + cells.x * (cell.y + cells.y * cell.z)] - count;
    for (uint k = 0u; k < 3u * count; k++) {
        uint code = table.word[row + 1u + k];
        uint c = code / 8u;
        uvec3 q = cell + uvec3(c & 1u, (c >> 1) & 1u, (c >> 2) & 1u);
        indices.index[3u * first + k] = numbers.number[p.points.w * corner_index(q) + code % 8u] - 1u;
    }
}
