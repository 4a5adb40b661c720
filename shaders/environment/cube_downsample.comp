#version 450
// One mip level of a cube in the environment's buffer (common/cube.glsl's
// layout): each texel the mean of the four below it on the same face (the
// box filter a blit would apply). Oracle: tests/ibl.rs, through what
// reads the mips: the studio's irradiance and prefiltered cubes against
// their f64 integrals.
#include "cube.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = 0) buffer Cube { vec4 texel[]; } cube;
layout(push_constant) uniform Params {
    uvec4 levels; // x: the source level's offset, y: the destination's, z: the destination's face size
} p;

void main() {
    uvec3 t = gl_GlobalInvocationID;
    uint size = p.levels.z;
    if (t.x >= size || t.y >= size) {
        return;
    }
    vec4 sum = vec4(0.0);
    for (uint j = 0u; j < 2u; ++j) {
        for (uint i = 0u; i < 2u; ++i) {
            sum += cube.texel[cube_index(p.levels.x, 2u * size, uvec3(2u * t.xy + uvec2(i, j), t.z))];
        }
    }
    cube.texel[cube_index(p.levels.y, size, t)] = sum / 4.0;
}
