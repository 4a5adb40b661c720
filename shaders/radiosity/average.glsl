// x = A L (lecture section 51.4): per macroelement j, the average of the
// radiance over its elements weighted by their areas (A's row j, CSR:
// start[j]..start[j + 1] into element and weight). RGB in xyz.
// With X_IMAGE, x goes into an RGBA32F image, macroelement j at
// (j % 4096, j / 4096) (packet_texel.glsl), else a buffer.
// Oracle: src/radiosity/solve.rs's CPU iteration, through tests/radiosity.rs.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Start { uint start[]; } a_start;
layout(std430, set = 0, binding = 1) readonly buffer Element { uint element[]; } a_element;
layout(std430, set = 0, binding = 2) readonly buffer Weight { float weight[]; } a_weight;
layout(std430, set = 0, binding = 3) readonly buffer Radiance { vec4 l[]; } radiance;
#ifdef X_IMAGE
#include "packet_texel.glsl"
layout(set = 0, binding = 4, rgba32f) writeonly uniform image2D macro;
#else
layout(std430, set = 0, binding = 4) writeonly buffer Macro { vec4 x[]; } macro;
#endif
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: m macroelements
} p;
void main() {
    uint j = gl_GlobalInvocationID.x;
    if (j >= p.sizes.x) {
        return;
    }
    vec3 sum = vec3(0.0);
    for (uint k = a_start.start[j]; k < a_start.start[j + 1u]; ++k) {
        sum += a_weight.weight[k] * radiance.l[a_element.element[k]].xyz;
    }
#ifdef X_IMAGE
    imageStore(macro, packet_texel(j), vec4(sum, 0.0));
#else
    macro.x[j] = vec4(sum, 0.0);
#endif
}
