#version 450
// Implicit surfaces, step 2: each cell's triangle count from its case's row
// of the method's table (geom/implicit/table.rs); their prefix sum places
// each cell's triangles. Twin: geom/implicit/march.rs. Oracle:
// tests/implicit.rs.
layout(local_size_x = 64) in;
#include "grid.glsl"
layout(std430, set = 0, binding = 1) readonly buffer Table { uint word[]; } table;
layout(std430, set = 0, binding = 2) writeonly buffer Counts { uint count[]; } counts;

void main() {
    uvec3 cell = gl_GlobalInvocationID;
    uvec3 cells = p.points.xyz - 1u;
    if (any(greaterThanEqual(cell, cells))) {
        return;
    }
    counts.count[cell.x + cells.x * (cell.y + cells.y * cell.z)] = table.word[cell_case(cell) * p.table.x];
}
