// The deferred lighting pass (lecture section 52): for each pixel the
// G-buffer holds a surface (common/gbuffer.glsl), its radiance is emission
// + ambient + environment (common/environment.glsl) + the sum over the lights of brdf * irradiance (shadowed by
// the shadow maps with SHADOW_MAPS), with the lighting models of
// common/brdf.glsl. The world position is the stored one
// (STORED_POSITION) or reconstructed from depth: pixel centre (the
// sample's position with MSAA: gl_FragCoord) -> Vulkan
// NDC (x, y, depth), then (PV)^-1 and the division by w (DIGEST section 6;
// Vulkan's z is the depth itself, no 2z - 1). A fullscreen fragment pass
// rather than compute: it writes the radiance attachment the forward
// blended pass then draws into, with no copy. Oracle: the CPU evaluation
// of the same G-buffer in tests/deferred.rs. Pixels with no surface show
// the environment's background. With SSAO, the ambient factor of the
// SSAO passes (shaders/ssao/blur.frag) multiplies the material's ambient
// occlusion, so the ambient and environment diffuse terms.
#include "lighting_constants.glsl"
#include "brdf.glsl"
#include "octahedral.glsl"
#include "environment_lighting.glsl"
#ifdef SHADOW_MAPS
#include "shadow_maps.glsl"
#define SHADOWED(i, p) shadow_visibility(i, p, v_lighting.w)
#else
#define SHADOWED(i, p) 1.0
#endif
// MSAA: a multisampled G-buffer, lit once per sample (gl_SampleID makes
// the pass run per sample, at each sample's position), every sample
// whether or not the pixel's samples agree (the per-pixel shortcut where
// they do is left out), then resolved by the average (render/resolve.rs).
#ifdef MSAA
#define GTEXTURE texture2DMS
#define UGTEXTURE utexture2DMS
#define FETCH(image, at) texelFetch(sampler2DMS(image, g_sampler), at, gl_SampleID)
#define UFETCH(image, at) texelFetch(usampler2DMS(image, g_sampler), at, gl_SampleID)
#else
#define GTEXTURE texture2D
#define UGTEXTURE utexture2D
#define FETCH(image, at) texelFetch(sampler2D(image, g_sampler), at, 0)
#define UFETCH(image, at) texelFetch(usampler2D(image, g_sampler), at, 0)
#endif
layout(set = 1, binding = 0) uniform GTEXTURE g_albedo;
layout(set = 1, binding = 1) uniform GTEXTURE g_normal;
layout(set = 1, binding = 2) uniform GTEXTURE g_material;
layout(set = 1, binding = 3) uniform GTEXTURE g_emissive;
layout(set = 1, binding = 4) uniform UGTEXTURE g_model;
layout(set = 1, binding = 5) uniform UGTEXTURE g_id;
layout(set = 1, binding = 6) uniform GTEXTURE g_depth;
layout(set = 1, binding = 7) uniform sampler g_sampler;
#ifdef STORED_POSITION
layout(set = 1, binding = 8) uniform GTEXTURE g_position;
#endif
#ifdef SSAO
layout(set = 1, binding = 9) uniform texture2D ssao_factor;
#define AMBIENT_FACTOR(at) FETCH(ssao_factor, at).r
#else
#define AMBIENT_FACTOR(at) 1.0
#endif
layout(location = 0) flat in uvec4 v_lighting;
layout(location = 0) out vec4 radiance;

vec3 world_position(ivec2 at) {
#ifdef STORED_POSITION
    return FETCH(g_position, at).xyz;
#else
    vec2 ndc = gl_FragCoord.xy / params.extent.xy * 2.0 - 1.0;
    vec4 p = params.clip_to_world * vec4(ndc, FETCH(g_depth, at).r, 1.0);
    return p.xyz / p.w;
#endif
}

void main() {
    ivec2 at = ivec2(gl_FragCoord.xy);
    if (UFETCH(g_id, at).r == 0u) {
        vec2 ndc = gl_FragCoord.xy / params.extent.xy * 2.0 - 1.0;
        radiance = vec4(environment_background(view_ray(params.clip_to_world, ndc)), 1.0);
        return;
    }
    vec4 albedo = FETCH(g_albedo, at);
    albedo.a *= AMBIENT_FACTOR(at);
    vec4 nt = FETCH(g_normal, at);
    vec4 m = FETCH(g_material, at);
    vec4 emissive = FETCH(g_emissive, at);
    vec3 n = oct_decode(nt.xy);
    vec3 t = oct_decode(nt.zw);
    uint code = UFETCH(g_model, at).r;
    Surface s = make_surface(n, normalize(t - n * dot(n, t)), albedo.rgb, code, m, emissive.a);
    vec3 p = world_position(at);
    vec3 v = toward_viewer(params.eye, p);
    vec3 L = emissive.rgb + ambient_reflected(s, v, lights.ambient.rgb, lights.sky.rgb, lights.ground.rgb,
                                              lights.zenith.xyz, albedo.a)
             + environment_reflected(s, v, albedo.a);
    for (uint i = v_lighting.x; i < v_lighting.x + v_lighting.y; ++i) {
        L += brdf(s, light_direction(i, p), v) * light_irradiance(i, p, s.n) * SHADOWED(i, p);
    }
    radiance = vec4(L, 1.0);
}
