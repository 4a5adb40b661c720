#version 450
// The environment's radiance cube, level 0 (lecture section 48: the cube
// map a texture(samplerCube, w) lookup intersects): each texel the mean of
// 4x4 bilinear samples of the equirectangular image (src/scene/environment.rs
// gives its convention: u = 1/2 + atan2(x, -z) / 2 pi, v = acos(y) / pi),
// wrapping in u and clamped in v. Oracle: tests/ibl.rs, the background
// (level 0 along each pixel's ray) against the image sampled on the CPU.
#include "cube.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = 0) readonly buffer Equirect { vec4 texel[]; } equirect;
layout(std430, set = 0, binding = 1) writeonly buffer Cube { vec4 texel[]; } cube;
layout(push_constant) uniform Params {
    uvec4 sizes; // x, y: the image's width and height; z: the face size
} p;

#define PI 3.14159265358979

vec3 fetch(int x, int y) {
    int w = int(p.sizes.x);
    int h = int(p.sizes.y);
    x = ((x % w) + w) % w;
    y = clamp(y, 0, h - 1);
    return equirect.texel[y * w + x].rgb;
}

vec3 bilinear(vec3 d) {
    float u = 0.5 + atan(d.x, -d.z) / (2.0 * PI);
    float v = acos(clamp(d.y, -1.0, 1.0)) / PI;
    vec2 at = vec2(u * float(p.sizes.x), v * float(p.sizes.y)) - 0.5;
    ivec2 i = ivec2(floor(at));
    vec2 f = at - vec2(i);
    vec3 top = mix(fetch(i.x, i.y), fetch(i.x + 1, i.y), f.x);
    vec3 bottom = mix(fetch(i.x, i.y + 1), fetch(i.x + 1, i.y + 1), f.x);
    return mix(top, bottom, f.y);
}

void main() {
    uvec3 t = gl_GlobalInvocationID;
    uint size = p.sizes.z;
    if (t.x >= size || t.y >= size) {
        return;
    }
    vec3 sum = vec3(0.0);
    for (uint j = 0u; j < 4u; ++j) {
        for (uint i = 0u; i < 4u; ++i) {
            vec2 st = (vec2(t.xy) + (vec2(i, j) + 0.5) / 4.0) / float(size) * 2.0 - 1.0;
            sum += bilinear(normalize(cube_direction(t.z, st)));
        }
    }
    cube.texel[cube_index(0u, size, t)] = vec4(sum / 16.0, 1.0);
}
