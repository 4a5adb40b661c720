#version 450
// Implicit surfaces: the surface's vertex and triangle counts, the last
// values of the two inclusive prefix sums, for the host to size the
// outputs of steps 3 and 4. Oracle: tests/implicit.rs.
layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 0) readonly buffer Numbers { uint number[]; } numbers;
layout(std430, set = 0, binding = 1) readonly buffer Ends { uint end[]; } ends;
layout(std430, set = 0, binding = 2) writeonly buffer Totals { uint total[]; } totals;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: edge ids, y: cells
} p;

void main() {
    totals.total[0] = numbers.number[p.sizes.x - 1u];
    totals.total[1] = ends.end[p.sizes.y - 1u];
}
