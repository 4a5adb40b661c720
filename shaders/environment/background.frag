#version 450
// The forward path's background (src/render/environment/background.rs):
// the environment's radiance along each pixel's view ray, or the scene's
// background colour (common/environment.glsl). The deferred lighting pass
// does the same where the G-buffer holds no surface.
#include "environment.glsl"
layout(push_constant) uniform Params {
    mat4 clip_to_world; // (PV)^-1
    vec4 extent;        // xy: the image size in pixels
} params;
layout(location = 0) out vec4 radiance;

void main() {
    vec2 ndc = gl_FragCoord.xy / params.extent.xy * 2.0 - 1.0;
    radiance = vec4(environment_background(view_ray(params.clip_to_world, ndc)), 1.0);
}
