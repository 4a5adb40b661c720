#version 450
// One sample of the lights' irradiance (radiosity/emission.vert), shadowed
// unless the bake asks for the lecture's unshadowed L_0; alpha 1 marks it
// written.
#define BVH_SET 0
#define BVH_BINDING 1
#include "emitted.glsl"
layout(location = 0) in vec3 v_world;
layout(location = 1) flat in vec3 v_normal;
layout(location = 2) flat in uint v_lights;
layout(location = 3) flat in uvec2 v_casting;
layout(location = 4) flat in float v_offset;
layout(location = 0) out vec4 irradiance;
void main() {
    irradiance = vec4(lights_irradiance(v_world, v_normal, v_lights, v_casting, v_offset), 1.0);
}
