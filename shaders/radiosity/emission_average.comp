#version 450
// Each element's L_e = e + c / pi * E, E the mean of the irradiance
// samples (alpha 1) in its texel's scale x scale block of the emission
// target (radiosity/emission.frag); a texel too thin for any sample takes
// E at its collocation point, shadowed as the samples are. c is the
// element's own (texture-averaged) reflectance.
#define BVH_SET 0
#define BVH_BINDING 1
#include "emitted.glsl"
layout(local_size_x = 64) in;
layout(set = 1, binding = 0) uniform texture2D samples;
layout(set = 1, binding = 1) uniform sampler samples_sampler;
struct Element {
    vec4 point;       // xyz: the collocation point; w: the texel's x
    vec4 normal;      // xyz: the unit normal; w: the texel's y
    vec4 reflectance; // rgb: c
    vec4 emission;    // rgb
};
layout(std430, set = 1, binding = 2) readonly buffer Elements { Element e[]; } elements;
layout(std430, set = 1, binding = 3) writeonly buffer Emitted { vec4 le[]; } emitted;
layout(push_constant) uniform Params {
    uvec4 params; // x: elements, y: scale, z: the lights' count
    uvec4 shadow; // as radiosity/emission.vert's
} p;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= p.params.x) {
        return;
    }
    Element el = elements.e[i];
    ivec2 corner = ivec2(el.point.w, el.normal.w) * int(p.params.y);
    vec3 sum = vec3(0.0);
    float count = 0.0;
    for (int y = 0; y < int(p.params.y); ++y) {
        for (int x = 0; x < int(p.params.y); ++x) {
            vec4 s = texelFetch(sampler2D(samples, samples_sampler), corner + ivec2(x, y), 0);
            sum += s.rgb * s.a;
            count += s.a;
        }
    }
    vec3 e = count > 0.0
        ? sum / count
        : lights_irradiance(el.point.xyz, el.normal.xyz, p.params.z, p.shadow.xy, uintBitsToFloat(p.shadow.z));
    emitted.le[i] = vec4(el.emission.rgb + el.reflectance.rgb / PI * e, 0.0);
}
