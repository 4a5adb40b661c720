// Forward shading (lecture sections 41-46) with a glTF material and its
// lighting model: L = Le + ambient + environment + sum_i brdf(l_i, v) * E_i, with the
// BRDFs of common/brdf.glsl and E_i the irradiance of light i (attenuated,
// lights.glsl) at the (normal-mapped) shading normal. A pass adds the
// lights of its range (all of them; or, with shadow volumes, none in the
// base pass and one per lit pass). Double-sided materials shade back faces
// with the normal flipped. Oracle: src/reference/raycast.rs.
//
// Included by forward/lambert.frag (untextured materials: no texture reads,
// the slots' default values instead) and forward/lambert_textured.frag
// (TEXTURED defined): llvmpipe's five filtered reads cost more than the
// rest of the shader; and by their *_shadowed twins (SHADOW_MAPS defined),
// which weigh each light by its shadow maps' lit fraction.
#include "draw_constants.glsl"
#include "lights.glsl"
#include "material.glsl"
#include "lightmap.glsl"
#include "environment_lighting.glsl"
#ifdef SHADOW_MAPS
#include "shadow_maps.glsl"
#define SHADOWED(i, p) shadow_visibility(i, p, v_lighting.w)
#else
#define SHADOWED(i, p) 1.0
#endif
#include "varyings.glsl"
layout(location = 0) out vec4 radiance;

void main() {
    vec4 base;
    float ao;
    vec4 uv;
    Surface s = fragment_surface(base, ao, uv);
    vec3 emitted = emitted_radiance(uv);
    vec3 v = toward_viewer(draw.eye, v_world);
    vec3 ambient = ambient_reflected(s, v, lights.ambient.rgb, lights.sky.rgb, lights.ground.rgb, lights.zenith.xyz, ao);
    // With a lightmap: c/pi times its irradiance instead of the ambient (a
    // branch on a flat varying, so frames without one sample nothing).
    vec3 indirect = v_baked == 1u ? diffuse_color(s) / PI * baked_irradiance(v_lightmap) : ambient;
    vec3 L = float(v_lighting.z) * (emitted + indirect + environment_reflected(s, v, ao));
    // Gouraud (Lambertian materials only): the irradiance the vertices
    // found; otherwise the BRDF per pixel.
    L += diffuse_color(s) / PI * (gl_FrontFacing ? v_irradiance : v_irradiance_back);
    uint per_pixel = v_shading == SHADING_GOURAUD ? 0u : v_lighting.y;
    for (uint i = v_lighting.x; i < v_lighting.x + per_pixel; ++i) {
        vec3 l = light_direction(i, v_world);
        L += brdf(s, l, v) * light_irradiance(i, v_world, s.n) * SHADOWED(i, v_world);
    }
    radiance = vec4(L, mix(1.0, base.a, material.alpha.y));
}
