// Shadow maps, the lookup (lecture section 40, the depth-buffer shadow
// algorithm): the lit fraction of light i at world point p, from its maps
// in the shadow atlas (src/render/shadow_maps.rs fills ShadowData and
// renders the atlas; src/scene/light_views.rs makes the views). A point
// light's map is the cube face of the major axis of p − light; a
// directional light's, the cascade of p's view depth; a spot light's, its
// one map. p goes to the map's clip space and is compared, with the map's
// depth, at pcf × pcf texels around it (percentage-closer filtering
// through a comparison sampler; the taps stay inside the map's tile).
// Oracle: src/reference/shadow.rs, through tests/shadows.rs.
#ifndef UMBRA_SHADOW_MAPS_GLSL
#define UMBRA_SHADOW_MAPS_GLSL

struct ShadowTile {
    mat4 light_clip; // world -> the map's Vulkan clip space
    vec4 rect;       // the map's tile in the atlas: uv offset (xy), uv size (zw)
};

struct LightShadow {
    vec4 info;   // x: how many maps (0: never shadowed); y: 0 spot, 1 cube, 2 cascades
    vec4 ends;   // cascades: the view depth at which each ends
    ShadowTile tile[6];
};

layout(std430, set = 3, binding = 0) readonly buffer ShadowData {
    vec4 eye;     // the camera's position
    vec4 forward; // its unit viewing direction
    vec4 texel;   // xy: one atlas texel in uv
    LightShadow light[];
} shadow_data;
layout(set = 3, binding = 1) uniform texture2D shadow_atlas;
layout(set = 3, binding = 2) uniform samplerShadow shadow_sampler;

uint shadow_tile(uint i, vec3 p) {
    vec4 info = shadow_data.light[i].info;
    uint kind = uint(info.y);
    if (kind == 1u) {
        vec3 d = p - lights.light[i].position.xyz;
        vec3 a = abs(d);
        uint axis = (a.x >= a.y && a.x >= a.z) ? 0u : ((a.y >= a.z) ? 1u : 2u);
        return axis * 2u + uint(d[axis] < 0.0);
    }
    if (kind == 2u) {
        float depth = dot(p - shadow_data.eye.xyz, shadow_data.forward.xyz);
        uint c = 0u;
        vec4 ends = shadow_data.light[i].ends;
        for (uint k = 0u; k + 1u < uint(info.x); ++k) {
            c += uint(depth > ends[k]);
        }
        return c;
    }
    return 0u;
}

// The fraction of light i's PCF taps at p that see the light; `radius`
// is (pcf - 1) / 2.
float shadow_visibility(uint i, vec3 p, uint radius) {
    if (shadow_data.light[i].info.x < 0.5) {
        return 1.0;
    }
    ShadowTile t = shadow_data.light[i].tile[shadow_tile(i, p)];
    vec4 clip = t.light_clip * vec4(p, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (clip.w <= 0.0 || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) {
        return 1.0;
    }
    vec2 texel = shadow_data.texel.xy;
    vec2 lo = t.rect.xy + 0.5 * texel;
    vec2 hi = t.rect.xy + t.rect.zw - 0.5 * texel;
    vec2 centre = t.rect.xy + uv * t.rect.zw;
    int r = int(radius);
    float lit = 0.0;
    for (int y = -r; y <= r; ++y) {
        for (int x = -r; x <= r; ++x) {
            vec2 at = clamp(centre + vec2(x, y) * texel, lo, hi);
            lit += textureLod(sampler2DShadow(shadow_atlas, shadow_sampler), vec3(at, ndc.z), 0.0);
        }
    }
    float taps = float((2 * r + 1) * (2 * r + 1));
    return lit / taps;
}
#endif
