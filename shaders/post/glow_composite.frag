#version 450
// Glow added to the frame's radiance (lecture section 53) where the scene
// lies no nearer than the glow's propagated source depth: a source's halo
// does not cover what stands in front of it. Oracle: tests/glow.rs.
#include "glow.glsl"
layout(set = 0, binding = 0) uniform texture2D radiance;
layout(set = 0, binding = 1) uniform texture2D depth;
layout(set = 0, binding = 2) uniform sampler nearest;
layout(std430, set = 0, binding = 3) readonly buffer Glow { vec4 g[]; } glow;
layout(location = 0) out vec4 result;
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    int width = textureSize(sampler2D(radiance, nearest), 0).x;
    vec4 c = texelFetch(sampler2D(radiance, nearest), p, 0);
    vec4 g = glow.g[p.y * width + p.x];
    float d = texelFetch(sampler2D(depth, nearest), p, 0).r;
    result = vec4(c.rgb + (d >= g.a - GLOW_DEPTH_TOLERANCE ? g.rgb : vec3(0.0)), c.a);
}
