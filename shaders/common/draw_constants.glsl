// The forward passes' push constants (src/render/forward.rs,
// DrawConstants), for vertex and fragment shaders alike.
#ifndef UMBRA_DRAW_CONSTANTS_GLSL
#define UMBRA_DRAW_CONSTANTS_GLSL
layout(push_constant) uniform Draw {
    mat4 view_proj; // world -> Vulkan clip space (src/scene/camera.rs)
    // The shading passes' share of the light (src/render/forward.rs):
    // x: the first light, y: how many, z: 1 to add emission and ambient,
    // w: the shadow maps' filter radius.
    uvec4 lighting;
    // x: the farthest eye depth drawn, for projections whose far plane is
    // at infinity (shadow volumes); otherwise past the far plane.
    // y: the shading method (SHADING_* in forward/lambert.vert); z: the
    // material's lighting model code (common/brdf.glsl), per draw; w: 1 to
    // shade with the lightmap (render/lightmap.rs) instead of the ambient.
    vec4 frame;
    // The centre of projection, homogeneous: (eye, 1), or (toward the
    // viewer, 0) for parallel projections (Camera::centre_of_projection).
    vec4 eye;
} draw;
#endif
