#version 450
#include "draw.glsl"
#include "lights.glsl"
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 uv; // xy: TEXCOORD_0, zw: TEXCOORD_1
layout(location = 3) in vec4 tangent;
layout(location = 4) in vec4 color;
// Its position in the lightmap, in texels (zero without a bake).
layout(location = 5) in vec2 lightmap_position;
layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec4 v_uv;
layout(location = 3) out vec4 v_tangent;
layout(location = 4) out vec4 v_color;
// The pass's lights reach the fragment shader as flat varyings, not as
// uniforms: lavapipe (Mesa 22.3) inlines a uniform loop bound and then
// recompiles, and leaks, the shader at every bind.
layout(location = 5) flat out uvec4 v_lighting;
// The shading method (lecture section 55), as a flat varying for the same
// reason: Phong (normals interpolated, lit per pixel), Gouraud (lit per
// vertex, the irradiance interpolated) or flat (the face's own normal).
#define SHADING_PHONG 0u
#define SHADING_GOURAUD 1u
#define SHADING_FLAT 2u
layout(location = 6) flat out uint v_shading;
// Gouraud: the pass's lights' irradiance at the vertex, on the front side
// and on the back (for double-sided materials' back faces); zero otherwise.
layout(location = 7) out vec3 v_irradiance;
layout(location = 8) out vec3 v_irradiance_back;
// The material's lighting model code (common/brdf.glsl), per draw.
layout(location = 9) flat out uint v_model;
// The object's index + 1 (the instance record carries it), for the
// G-buffer's id; 0 is the background.
layout(location = 10) flat out uint v_object;
// Whether the frame shades with a lightmap (render/lightmap.rs), and where.
layout(location = 11) out vec2 v_lightmap;
layout(location = 12) flat out uint v_baked;
void main() {
    Instance i = instances.instance[gl_InstanceIndex];
    v_world = (i.model * vec4(position, 1.0)).xyz;
    // Unit before interpolation, as the oracle interpolates unit vertex
    // normals; tangents transform with the model matrix itself.
    v_normal = normalize(mat3(i.normal) * normal);
    vec3 t = mat3(i.model) * tangent.xyz;
    v_tangent = vec4(dot(t, t) > 0.0 ? normalize(t) : t, tangent.w);
    v_uv = uv;
    v_color = color;
    v_lighting = draw.lighting;
    v_shading = uint(draw.frame.y);
    v_model = uint(draw.frame.z);
    v_object = uint(i.normal[3].x) + 1u;
    v_lightmap = lightmap_position;
    v_baked = uint(draw.frame.w);
    // Gouraud: the pass's lights at the vertex (no lights otherwise). The
    // bound comes from push constants: lavapipe 22.3 inlines (and leaks on)
    // uniform-bounded loops in fragment shaders, not here (measured: the
    // viewer's RSS stays flat over 120 frames of Gouraud).
    vec3 front = vec3(0.0);
    vec3 back = vec3(0.0);
    uint first = draw.lighting.x;
    uint last = first + draw.lighting.y * uint(draw.frame.y == 1.0);
    for (uint l = first; l < last; ++l) {
        front += light_irradiance(l, v_world, v_normal);
        back += light_irradiance(l, v_world, -v_normal);
    }
    v_irradiance = front;
    v_irradiance_back = back;
    gl_Position = clip_position(position);
}
