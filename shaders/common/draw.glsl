// Per-draw push constants shared by the forward geometry shaders.
#ifndef UMBRA_DRAW_GLSL
#define UMBRA_DRAW_GLSL
layout(push_constant) uniform Draw {
    mat4 view_proj; // world -> Vulkan clip space (src/scene/camera.rs)
    vec4 albedo;    // Lambertian reflectance, linear RGB
    vec4 emission;  // emitted radiance, linear RGB
} draw;

// The one expression every geometry pass uses for gl_Position, so that a
// depth pre-pass and a later pass produce the same depths.
vec4 clip_position(vec3 world) {
    return draw.view_proj * vec4(world, 1.0);
}
#endif
