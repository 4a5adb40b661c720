// The deferred lighting pass's push constants (src/render/deferred.rs).
#ifndef UMBRA_LIGHTING_CONSTANTS_GLSL
#define UMBRA_LIGHTING_CONSTANTS_GLSL
layout(push_constant) uniform Params {
    mat4 clip_to_world; // (PV)^-1, Vulkan clip space -> world
    vec4 eye;           // the centre of projection, homogeneous (common/draw_constants.glsl)
    vec4 extent;        // xy: the image size in pixels
    uvec4 lighting;     // x: the first light, y: how many, z: unused, w: the shadow maps' filter radius
} params;
#endif
