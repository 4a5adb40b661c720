#version 450
// Implicit surfaces, step 1 (lecture sections 67-68): flag each grid edge
// whose ends lie on opposite sides; the prefix sum of the flags numbers the
// surface's vertices in edge-id order. Twin: geom/implicit/march.rs.
// Oracle: tests/implicit.rs.
layout(local_size_x = 64) in;
#include "grid.glsl"
layout(std430, set = 0, binding = 1) writeonly buffer Flags { uint flag[]; } flags;

void main() {
    uvec3 g = gl_GlobalInvocationID;
    uint kinds = p.points.w;
    if (g.x >= kinds * p.points.x || g.y >= p.points.y || g.z >= p.points.z) {
        return;
    }
    uint id = g.x + kinds * p.points.x * (g.y + p.points.y * g.z);
    flags.flag[id] = crosses(uvec3(g.x / kinds, g.y, g.z), g.x % kinds) ? 1u : 0u;
}
