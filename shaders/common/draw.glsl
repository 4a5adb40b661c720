// Per-draw push constants shared by the forward geometry shaders.
#ifndef UMBRA_DRAW_GLSL
#define UMBRA_DRAW_GLSL
layout(push_constant) uniform Draw {
    mat4 view_proj; // world -> Vulkan clip space (src/scene/camera.rs)
    vec4 albedo;    // Lambertian reflectance, linear RGB
    vec4 emission;  // emitted radiance, linear RGB
} draw;
#endif
