#version 450
// The element tables (lecture section 51.3, GPU step 5): each used texel,
// numbered by the prefix sum of the flags (its inclusive sum less one),
// records its texel, its triangle, its covered world area and its
// collocation point: the preimage on the triangle of the middle of its
// largest piece. The texel table gets its element (NONE if unused); the
// last invocation writes n. Oracle: elements::texel_elements, through
// tests/radiosity.rs.
#include "texel_clip.glsl"
#define NONE 0xffffffffu
layout(local_size_x = 512) in;
layout(set = 0, binding = 0) uniform texture2D coverage;
layout(set = 0, binding = 1) uniform texture2D best;
layout(set = 0, binding = 2) uniform sampler nearest;
layout(std430, set = 0, binding = 3) readonly buffer Sums { uint sum[]; } sums;
layout(std430, set = 0, binding = 4) readonly buffer Triangles {
    // Per triangle: its lightmap a, b, c, counter-clockwise, as whole
    // texels and fractions; its world a, b, c (xyz).
    vec4 t[];
} triangles;
layout(std430, set = 0, binding = 5) writeonly buffer Records {
    // Per element: (point, world area), (x, y, triangle, 0) as bits.
    uvec4 record[];
} records;
layout(std430, set = 0, binding = 6) writeonly buffer Table { uint element[]; } table;
layout(std430, set = 0, binding = 7) writeonly buffer Count { uint n; } count;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: lightmap width, y: texels, z: the records' room
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.y) {
        return;
    }
    uint before = k == 0u ? 0u : sums.sum[k - 1u];
    if (k == p.sizes.y - 1u) {
        count.n = sums.sum[k];
    }
    if (sums.sum[k] == before) {
        table.element[k] = NONE;
        return;
    }
    uint e = before;
    table.element[k] = e;
    if (e >= p.sizes.z) {
        return; // the host refuses so many elements
    }
    ivec2 at = ivec2(k % p.sizes.x, k / p.sizes.x);
    float world_area = texelFetch(sampler2D(coverage, nearest), at, 0).g;
    uint i = uint(texelFetch(sampler2D(best, nearest), at, 0).r);
    vec4 la = triangles.t[6u * i];
    vec4 lb = triangles.t[6u * i + 1u];
    vec4 lc = triangles.t[6u * i + 2u];
    float area;
    vec2 middle;
    clip_texel(vec2(at), la, lb, lc, area, middle);
    // Barycentric weights of the centroid, relative to the texel, kept on
    // the triangle (a sliver's centroid may round just off it); then the
    // world point.
    vec2 a = near(la, vec2(at));
    vec2 ab = near(lb, vec2(at)) - a;
    vec2 ac = near(lc, vec2(at)) - a;
    float det = cross2(ab, ac);
    float u = max(cross2(middle - a, ac) / det, 0.0);
    float v = max(cross2(ab, middle - a) / det, 0.0);
    float over = max(u + v, 1.0);
    vec3 wa = triangles.t[6u * i + 3u].xyz;
    vec3 point = wa + (triangles.t[6u * i + 4u].xyz - wa) * (u / over) + (triangles.t[6u * i + 5u].xyz - wa) * (v / over);
    records.record[2u * e] = floatBitsToUint(vec4(point, world_area));
    records.record[2u * e + 1u] = uvec4(at, i, 0u);
}
