#version 450
// The irradiance lightmap (lecture section 51.6, t_3): each used texel
// takes its element's G A L_K (A = 1, defined); the others are 0 with
// A = 0 until lightmap_dilate.comp. Oracle: bake::lightmap on the CPU
// (tests/radiosity.rs).
#define NONE 0xffffffffu
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) readonly buffer Table { uint element[]; } table; // per texel, NONE if unused
layout(std430, set = 0, binding = 1) readonly buffer Irradiance { vec4 e[]; } irradiance; // per element
layout(std430, set = 0, binding = 2) writeonly buffer Texels { vec4 texel[]; } texels;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: texels
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.x) {
        return;
    }
    uint i = table.element[k];
    texels.texel[k] = i == NONE ? vec4(0.0) : vec4(irradiance.e[i].xyz, 1.0);
}
