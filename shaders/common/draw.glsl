// What every forward geometry shader shares: the view-projection push
// constant and the per-instance records (set 1: a uniform block of up to
// INSTANCES_PER_BLOCK instances, indexed by gl_InstanceIndex; filled by
// src/render/instances.rs, std140).
#ifndef UMBRA_DRAW_GLSL
#define UMBRA_DRAW_GLSL
#include "draw_constants.glsl"

#define INSTANCES_PER_BLOCK 128
struct Instance {
    mat4 model;  // object -> world
    mat4 normal; // inverse transpose of the model matrix's 3x3 (in a mat4)
};

layout(std140, set = 1, binding = 0) uniform Instances {
    Instance instance[INSTANCES_PER_BLOCK];
} instances;

// The scene's user clip planes (lecture section 21), world space: a point
// p is kept where dot(plane, (p, 1)) >= 0; unused planes are (0, 0, 0, 1).
// The same for every instance block (src/render/forward.rs).
#define MAX_CLIP_PLANES 8
layout(std140, set = 1, binding = 1) uniform Clip {
    vec4 plane[MAX_CLIP_PLANES];
} clip;
out float gl_ClipDistance[MAX_CLIP_PLANES];

// The one expression every geometry pass uses for gl_Position, so that a
// depth pre-pass and a later pass produce the same depths; it also writes
// the clip distances, so that every pass cuts the same.
vec4 clip_position(vec3 object_position) {
    vec4 world = instances.instance[gl_InstanceIndex].model * vec4(object_position, 1.0);
    vec4 position = draw.view_proj * world;
    for (int i = 0; i < MAX_CLIP_PLANES; ++i) {
        gl_ClipDistance[i] = dot(clip.plane[i], world);
    }
    // Eye depth is clip w for every perspective projection.
    gl_ClipDistance[0] = min(gl_ClipDistance[0], draw.frame.x - position.w);
    return position;
}
#endif
