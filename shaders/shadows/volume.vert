#version 450
// Stencil shadow volumes, the counting pass (lecture section 40): the
// extruded triangles of shadows/extrude.comp, points at infinity (w = 0)
// included, under the infinite-far-plane projection.
layout(location = 0) in vec4 position;
layout(push_constant) uniform Volume {
    mat4 view_proj; // world -> Vulkan clip space, far plane at infinity
} volume;
void main() {
    gl_Position = volume.view_proj * position;
}
