#version 450
// L_e in the lightmap domain (lecture section 51.6): the bake's triangles
// drawn at their lightmap positions into a target `scale` times the
// lightmap's resolution, each fragment the lights' irradiance, shadowed
// through the occluders' BVH unless the bake asks for the lecture's
// unshadowed form (shaders/radiosity/emission.frag);
// shaders/radiosity/emission_average.comp then averages each element's
// samples into e + c / pi * E. src/radiosity/emission.rs draws it.
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 lightmap; // texels
layout(location = 2) in vec3 normal;   // the triangle's unit normal
layout(push_constant) uniform Target {
    uvec4 size;   // xy: the lightmap's texels, z: the lights' count
    uvec4 shadow; // xy: the lights whose shadows count (bit i: light i), z: the ray offset's float bits
} target;
layout(location = 0) out vec3 v_world;
layout(location = 1) flat out vec3 v_normal;
// As flat varyings: lavapipe inlines, and leaks on, uniform loop bounds
// in fragment shaders (forward/lambert.vert).
layout(location = 2) flat out uint v_lights;
layout(location = 3) flat out uvec2 v_casting;
layout(location = 4) flat out float v_offset;
void main() {
    v_world = position;
    v_normal = normal;
    v_lights = target.size.z;
    v_casting = target.shadow.xy;
    v_offset = uintBitsToFloat(target.shadow.z);
    gl_Position = vec4(lightmap / vec2(target.size.xy) * 2.0 - 1.0, 0.0, 1.0);
}
