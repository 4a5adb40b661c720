#version 450
// One sample of the lights' irradiance (radiosity/emission.vert); alpha 1
// marks it written.
#include "emitted.glsl"
layout(location = 0) in vec3 v_world;
layout(location = 1) flat in vec3 v_normal;
layout(location = 2) flat in uint v_lights;
layout(location = 0) out vec4 irradiance;
void main() {
    irradiance = vec4(lights_irradiance(v_world, v_normal, v_lights), 1.0);
}
