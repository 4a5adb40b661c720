// What every forward geometry shader shares: the view-projection push
// constant and the per-instance records (set 1, one per object, indexed by
// gl_InstanceIndex; filled by src/render/forward.rs, std430).
#ifndef UMBRA_DRAW_GLSL
#define UMBRA_DRAW_GLSL
layout(push_constant) uniform Draw {
    mat4 view_proj; // world -> Vulkan clip space (src/scene/camera.rs)
} draw;

struct Instance {
    mat4 model;    // object -> world
    mat4 normal;   // inverse transpose of the model matrix's 3x3 (in a mat4)
    vec4 albedo;   // Lambertian reflectance, linear RGB
    vec4 emission; // emitted radiance, linear RGB
};

layout(std430, set = 1, binding = 0) readonly buffer Instances {
    Instance instance[];
} instances;

// The one expression every geometry pass uses for gl_Position, so that a
// depth pre-pass and a later pass produce the same depths.
vec4 clip_position(vec3 object_position) {
    return draw.view_proj * (instances.instance[gl_InstanceIndex].model * vec4(object_position, 1.0));
}
#endif
