// CSG solids ray traced by interval lists (lecture section 61): the f32
// twin of src/raytrace/csg/ (its module docs give the flat layout, the
// bound and the oracle; the GPU's hits are checked against the CPU's in
// tests/raytrace_prims.rs).
//
// Entry point:
//   bool csg_closest_hit(vec3 o, vec3 d, float t_min, float t_max, out CsgHit hit)
// the nearest endpoint with t_min < t < t_max over every solid in the
// buffers: t, the solid's outward unit normal there (a subtracted leaf's
// reversed), front (the ray enters the solid), the solid, the leaf (its
// index in the primitives buffer) and the leaf's material.
//
// Buffers (std430, set CSG_SET, bindings from CSG_BINDING, CSG_BINDINGS of
// them, which the includer defines before including this file), as
// Solids::gpu_buffers writes them:
//   CSG_BINDING:     solids     { vec4 lo; vec4 hi; uvec4 nodes (first, count) }
//   CSG_BINDING + 1: nodes      uint: op << 30 | leaf, post-order
//   CSG_BINDING + 2: primitives { vec4 row[3] (world to canonical); uvec4 (shape, material) }
// A solid has at most CSG_MAX_PRIMITIVES leaves (the CPU refuses more), so
// the stack of interval lists below never overflows and no list is cut.
#ifndef UMBRA_CSG_GLSL
#define UMBRA_CSG_GLSL

#include "box.glsl"

#define CSG_BINDINGS 3
// src/raytrace/csg/mod.rs's MAX_PRIMITIVES.
#define CSG_MAX_PRIMITIVES 8
#define CSG_MAX_ENDS (2 * CSG_MAX_PRIMITIVES)
#define CSG_LEAF 0u
#define CSG_UNION 1u
#define CSG_INTERSECTION 2u
#define CSG_DIFFERENCE 3u
#define CSG_SPHERE 0u
#define CSG_CUBOID 1u
#define CSG_CYLINDER 2u
// Faces (primitive.rs): the box's 2k (p_k = -1) and 2k + 1; the cylinder's:
#define CSG_SIDE 0u
#define CSG_TOP 1u
#define CSG_BOTTOM 2u
// "Unbounded": naga refuses infinite constants.
const float CSG_INF = 3.0e38;

struct CsgSolid {
    vec4 lo;
    vec4 hi;
    uvec4 nodes; // x: first node, y: node count
};
struct CsgPrimitive {
    vec4 row[3]; // world to canonical, affine rows
    uvec4 info;  // x: shape, y: material
};
layout(std430, set = CSG_SET, binding = CSG_BINDING) readonly buffer CsgSolids { CsgSolid solid[]; } csg_solids;
layout(std430, set = CSG_SET, binding = CSG_BINDING + 1) readonly buffer CsgNodes { uint node[]; } csg_nodes;
layout(std430, set = CSG_SET, binding = CSG_BINDING + 2) readonly buffer CsgPrimitives { CsgPrimitive prim[]; } csg_prims;

struct CsgHit {
    float t;
    vec3 normal;
    bool front;
    uint solid;
    uint primitive;
    uint material;
};

// The explicit stack of interval lists: endpoints' t and tags
// (leaf << 4 | face << 1 | flip), entry, exit, entry, ...
float csg_t[CSG_MAX_PRIMITIVES][CSG_MAX_ENDS];
uint csg_tag[CSG_MAX_PRIMITIVES][CSG_MAX_ENDS];
uint csg_len[CSG_MAX_PRIMITIVES];
float csg_merged_t[CSG_MAX_ENDS];
uint csg_merged_tag[CSG_MAX_ENDS];

vec3 csg_point(uint k, vec3 p) {
    CsgPrimitive q = csg_prims.prim[k];
    return vec3(dot(q.row[0], vec4(p, 1.0)), dot(q.row[1], vec4(p, 1.0)), dot(q.row[2], vec4(p, 1.0)));
}

vec3 csg_vector(uint k, vec3 v) {
    CsgPrimitive q = csg_prims.prim[k];
    return vec3(dot(q.row[0].xyz, v), dot(q.row[1].xyz, v), dot(q.row[2].xyz, v));
}

// x² (GLSL's pow is undefined for a negative base).
float csg_square(float x) {
    return x * x;
}

// The roots of a t^2 + 2 b t + c (a > 0), if two, from the discriminant
// b^2 - a c given as `disc` (primitive.rs: without its cancellation).
bool csg_quadratic(float a, float b, float disc, out vec2 t) {
    float s = sqrt(max(disc, 0.0));
    t = vec2(-b - s, -b + s) / a;
    return disc > 0.0;
}

// Where o + t d lies in -1 <= x <= 1.
bool csg_slab(float o, float d, out vec2 t) {
    if (d == 0.0) {
        t = vec2(-CSG_INF, CSG_INF);
        return abs(o) <= 1.0;
    }
    vec2 ab = vec2(-1.0 - o, 1.0 - o) / d;
    t = vec2(min(ab.x, ab.y), max(ab.x, ab.y));
    return true;
}

// Leaf k's interval along the ray onto stack level `level`.
void csg_push_leaf(uint k, vec3 wo, vec3 wd, uint level) {
    csg_len[level] = 0u;
    vec3 o = csg_point(k, wo);
    vec3 d = csg_vector(k, wd);
    uint shape = csg_prims.prim[k].info.x;
    vec2 t;
    uvec2 face = uvec2(CSG_SIDE);
    if (shape == CSG_SPHERE) {
        vec3 m = cross(o, d);
        if (!csg_quadratic(dot(d, d), dot(o, d), dot(d, d) - dot(m, m), t)) {
            return;
        }
    } else if (shape == CSG_CUBOID) {
        t = vec2(-CSG_INF, CSG_INF);
        for (uint a = 0u; a < 3u; ++a) {
            vec2 s;
            if (!csg_slab(o[a], d[a], s)) {
                return;
            }
            uvec2 f = d[a] > 0.0 ? uvec2(2u * a, 2u * a + 1u) : uvec2(2u * a + 1u, 2u * a);
            if (s.x > t.x) {
                t.x = s.x;
                face.x = f.x;
            }
            if (s.y < t.y) {
                t.y = s.y;
                face.y = f.y;
            }
        }
    } else {
        float a = d.x * d.x + d.z * d.z;
        float c = o.x * o.x + o.z * o.z - 1.0;
        vec2 side = vec2(-CSG_INF, CSG_INF);
        if (a == 0.0) {
            if (c > 0.0) {
                return;
            }
        } else if (!csg_quadratic(a, o.x * d.x + o.z * d.z, a - csg_square(o.x * d.z - o.z * d.x), side)) {
            return;
        }
        vec2 cap;
        if (!csg_slab(o.y, d.y, cap)) {
            return;
        }
        uvec2 caps = d.y > 0.0 ? uvec2(CSG_BOTTOM, CSG_TOP) : uvec2(CSG_TOP, CSG_BOTTOM);
        t = vec2(max(cap.x, side.x), min(cap.y, side.y));
        face = uvec2(cap.x > side.x ? caps.x : CSG_SIDE, cap.y < side.y ? caps.y : CSG_SIDE);
    }
    if (!(t.x < t.y)) {
        return;
    }
    csg_t[level][0] = t.x;
    csg_t[level][1] = t.y;
    csg_tag[level][0] = k << 4 | face.x << 1;
    csg_tag[level][1] = k << 4 | face.y << 1;
    csg_len[level] = 2u;
}

bool csg_inside(uint op, bool a, bool b) {
    return op == CSG_UNION ? (a || b) : op == CSG_INTERSECTION ? (a && b) : (a && !b);
}

// Levels `level` (a) and `level + 1` (b) into `level`: a op b by one sweep
// over both lists (src/raytrace/csg/merge.rs).
void csg_merge(uint op, uint level) {
    uint la = level, lb = level + 1u;
    uint i = 0u, j = 0u, n = 0u;
    bool in_a = false, in_b = false, inside = false;
    while (i < csg_len[la] || j < csg_len[lb]) {
        bool from_a = j == csg_len[lb] || (i < csg_len[la] && csg_t[la][i] <= csg_t[lb][j]);
        float t;
        uint tag;
        if (from_a) {
            in_a = !in_a;
            t = csg_t[la][i];
            tag = csg_tag[la][i];
            ++i;
        } else {
            in_b = !in_b;
            t = csg_t[lb][j];
            tag = csg_tag[lb][j] ^ (op == CSG_DIFFERENCE ? 1u : 0u);
            ++j;
        }
        bool now = csg_inside(op, in_a, in_b);
        if (now == inside) {
            continue;
        }
        inside = now;
        if (n > 0u && csg_merged_t[n - 1u] >= t) {
            --n; // joins touching intervals, drops empty ones
        } else {
            csg_merged_t[n] = t;
            csg_merged_tag[n] = tag;
            ++n;
        }
    }
    for (uint k = 0u; k < n; ++k) {
        csg_t[la][k] = csg_merged_t[k];
        csg_tag[la][k] = csg_merged_tag[k];
    }
    csg_len[la] = n;
}

// The outward unit normal of the endpoint tagged `tag` at t.
vec3 csg_normal(uint tag, vec3 o, vec3 d, float t) {
    uint k = tag >> 4, face = (tag >> 1) & 7u;
    vec3 p = csg_point(k, o + t * d);
    uint shape = csg_prims.prim[k].info.x;
    vec3 n;
    if (shape == CSG_SPHERE) {
        n = p;
    } else if (shape == CSG_CUBOID) {
        n = vec3(0.0);
        n[face / 2u] = (face & 1u) == 1u ? 1.0 : -1.0;
    } else {
        n = face == CSG_TOP ? vec3(0.0, 1.0, 0.0) : face == CSG_BOTTOM ? vec3(0.0, -1.0, 0.0) : vec3(p.x, 0.0, p.z);
    }
    CsgPrimitive q = csg_prims.prim[k];
    vec3 w = normalize(n.x * q.row[0].xyz + n.y * q.row[1].xyz + n.z * q.row[2].xyz);
    return (tag & 1u) == 1u ? -w : w;
}

bool csg_closest_hit(vec3 o, vec3 d, float t_min, float t_max, out CsgHit hit) {
    hit.t = t_max;
    bool found = false;
    uint solids = csg_solids.solid.length();
    for (uint s = 0u; s < solids; ++s) {
        CsgSolid solid = csg_solids.solid[s];
        if (!ray_box(solid.lo.xyz, solid.hi.xyz, o, d, t_min, hit.t)) {
            continue;
        }
        uint level = 0u;
        for (uint n = solid.nodes.x; n < solid.nodes.x + solid.nodes.y; ++n) {
            uint word = csg_nodes.node[n];
            uint op = word >> 30;
            if (op == CSG_LEAF) {
                csg_push_leaf(word & 0x3fffffffu, o, d, level);
                ++level;
            } else {
                level -= 1u;
                csg_merge(op, level - 1u);
            }
        }
        for (uint k = 0u; k < csg_len[0]; ++k) {
            float t = csg_t[0][k];
            if (t > t_min) {
                if (t < hit.t) {
                    uint tag = csg_tag[0][k];
                    hit.t = t;
                    hit.normal = csg_normal(tag, o, d, t);
                    hit.front = k % 2u == 0u;
                    hit.solid = s;
                    hit.primitive = tag >> 4;
                    hit.material = csg_prims.prim[tag >> 4].info.y;
                    found = true;
                }
                break;
            }
        }
    }
    return found;
}

#endif
