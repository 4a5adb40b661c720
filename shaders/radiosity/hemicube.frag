#version 450
// Each hemicube pixel records the macroelement it sees: the lightmap texel
// under the fragment, through the texel table (src/radiosity/form_factors.rs:
// per texel its element's macroelement, NONE where unused). Back faces see
// nothing (the scene's meshes are closed and face outward).
#define NONE 0xffffffffu
layout(location = 0) in vec2 v_lightmap;
layout(location = 1) flat in uvec2 v_size;
layout(std430, set = 0, binding = 0) readonly buffer TexelMacro {
    uint macroelement[];
} table;
layout(location = 0) out uint id;
void main() {
    uvec2 t = uvec2(clamp(floor(v_lightmap), vec2(0.0), vec2(v_size) - 1.0));
    id = gl_FrontFacing ? table.macroelement[t.y * v_size.x + t.x] : NONE;
}
