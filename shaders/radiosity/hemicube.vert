#version 450
// The hemicube pass (lecture section 51.5): the bake's triangles seen from
// one element's collocation point through one face's camera
// (src/radiosity/form_factors.rs sets view_proj per face and the viewport
// to the face's pixels in the block's id image).
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 lightmap; // texels
layout(push_constant) uniform Face {
    mat4 view_proj;    // world -> Vulkan clip space of this face
    uvec4 lightmap_size; // x: the lightmap's width in texels, y: its height
} face;
layout(location = 0) out vec2 v_lightmap;
// As a flat varying: lavapipe inlines, and leaks on, uniform-only values in
// fragment-shader control flow (forward/lambert.vert).
layout(location = 1) flat out uvec2 v_size;
void main() {
    v_lightmap = lightmap;
    v_size = face.lightmap_size.xy;
    gl_Position = face.view_proj * vec4(position, 1.0);
}
