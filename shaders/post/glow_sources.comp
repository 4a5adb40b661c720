#version 450
// Glow's sources (lecture section 53): each source's billboard triangles
// (emissive objects' own, lights' camera-facing discs), given in pixels of
// an image larger than the frame by a margin d = ceil(3 sigma) each side,
// tested at each pixel's centre; the nearest source's emission and depth
// are stored, and its pixels counted (all, and visible: not behind the
// scene's depth, or off the frame where nothing hides them). Oracle:
// tests/glow.rs (the Cornell box's golden, a source at the frame's edge).
#include "glow.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = 0) readonly buffer Sources {
    GlowFrame frame;
    GlowSource sources[];
} src;
// x, y in pixels of the extended image, z the Vulkan depth.
layout(std430, set = 0, binding = 1) readonly buffer Vertices { vec4 v[]; } verts;
layout(set = 0, binding = 2) uniform texture2D depth;
layout(set = 0, binding = 3) uniform sampler depth_sampler;
// rgb the emission, a the source depth (1 where no source).
layout(std430, set = 0, binding = 4) writeonly buffer Emission { vec4 e[]; } emission;
layout(std430, set = 0, binding = 5) writeonly buffer Ids { uint id[]; } ids;  // source + 1, 0 for none
layout(std430, set = 0, binding = 6) buffer Counts { uint c[]; } counts;        // per source: all, visible

float cross2(vec2 a, vec2 b) {
    return a.x * b.y - a.y * b.x;
}

void main() {
    ivec2 frame = src.frame.size.xy;
    int margin = src.frame.size.z;
    ivec2 size = frame + 2 * margin;
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= size.x || p.y >= size.y) {
        return;
    }
    vec2 c = vec2(p) + 0.5;
    float nearest = 2.0;
    uint found = 0u;
    for (uint s = 0u; s < uint(src.frame.size.w); ++s) {
        GlowSource source = src.sources[s];
        if (any(lessThan(c, source.bounds.xy)) || any(greaterThan(c, source.bounds.zw))) {
            continue;
        }
        for (uint k = source.first; k < source.first + source.count; k += 3u) {
            vec3 a = verts.v[k].xyz, b = verts.v[k + 1u].xyz, t = verts.v[k + 2u].xyz;
            float area = cross2(b.xy - a.xy, t.xy - a.xy);
            if (area == 0.0) {
                continue;
            }
            vec3 w = vec3(cross2(b.xy - c, t.xy - c), cross2(t.xy - c, a.xy - c), cross2(a.xy - c, b.xy - c)) / area;
            float z = dot(w, vec3(a.z, b.z, t.z));
            if (all(greaterThanEqual(w, vec3(0.0))) && z < nearest) {
                nearest = z;
                found = s + 1u;
            }
        }
    }
    uint i = uint(p.y * size.x + p.x);
    ids.id[i] = found;
    if (found == 0u) {
        emission.e[i] = vec4(0.0, 0.0, 0.0, 1.0);
        return;
    }
    emission.e[i] = vec4(src.sources[found - 1u].emission.rgb, nearest);
    atomicAdd(counts.c[2u * (found - 1u)], 1u);
    ivec2 f = p - margin;
    bool off = any(lessThan(f, ivec2(0))) || any(greaterThanEqual(f, frame));
    if (off || nearest <= texelFetch(sampler2D(depth, depth_sampler), f, 0).r + GLOW_DEPTH_TOLERANCE) {
        atomicAdd(counts.c[2u * (found - 1u) + 1u], 1u);
    }
}
