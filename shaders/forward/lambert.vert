#version 450
#include "draw.glsl"
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) flat out vec3 v_albedo;
layout(location = 3) flat out vec3 v_emission;
void main() {
    Instance i = instances.instance[gl_InstanceIndex];
    v_world = (i.model * vec4(position, 1.0)).xyz;
    // Unit before interpolation, as the oracle interpolates unit vertex normals.
    v_normal = normalize(mat3(i.normal) * normal);
    v_albedo = i.albedo.rgb;
    v_emission = i.emission.rgb;
    gl_Position = clip_position(position);
}
