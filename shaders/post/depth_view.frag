#version 450
// Shows the depth buffer: Vulkan depth d in [0, 1] back to eye-space
// distance z = n f / (f - d (f - n)) (the inverse of the projection's third
// row, src/scene/camera.rs), then near..far of the scene's bounds mapped to
// white..dark grey. Nothing drawn (d = 1) is black.
layout(set = 0, binding = 0) uniform texture2D depth;
layout(set = 0, binding = 1) uniform sampler depth_sampler;
layout(push_constant) uniform DepthView {
    float n;        // projection near
    float f;        // projection far
    float nearest;  // eye depth shown white
    float farthest; // eye depth shown dark grey
    float parallel; // 1 for orthographic and oblique views (linear depth), else 0
} params;
layout(location = 0) out vec4 display;
void main() {
    float d = texelFetch(sampler2D(depth, depth_sampler), ivec2(gl_FragCoord.xy), 0).r;
    if (d >= 1.0) {
        display = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    // Both inverses, weighed by the projection's kind (no branch on a push
    // constant: lavapipe 22.3 leaks on those).
    float perspective = params.n * params.f / (params.f - d * (params.f - params.n));
    float linear = params.n + d * (params.f - params.n);
    float z = mix(perspective, linear, params.parallel);
    float t = clamp((z - params.nearest) / (params.farthest - params.nearest), 0.0, 1.0);
    display = vec4(vec3(1.0 - 0.85 * t), 1.0);
}
