// Rays through a two-level BVH of triangles (lecture sections 62 and 63:
// a TLAS over instances, a BLAS per mesh), as src/raytrace/bvh.rs builds
// and flattens it (its layout is documented there). The CPU twin of this
// traversal is src/raytrace/traverse.rs; both are checked against brute
// force in f64 over every asset (tests/raytrace_bvh.rs, through
// raytrace/query.comp), and this one also through the bake's shadowed L_e
// (tests/radiosity.rs).
// Near-first traversal with one explicit stack for both levels, ray
// against box by slabs, the triangle test of section 58 (n and the rows of
// A+ precomputed); triangles are hit from both sides. A TLAS leaf takes the
// ray into its instance's object space (d not renormalised, so t stays the
// world's) and walks its BLAS; popping back to the stack depth where the
// instance was entered brings the world ray back.
//
// The includer defines BVH_SET and BVH_BINDING before including it: the
// nodes' binding, then the triangles' and the instances' (BVH_BINDINGS
// bindings in all, in the order of Bvh::gpu_buffers).
#ifndef UMBRA_BVH_GLSL
#define UMBRA_BVH_GLSL

#define BVH_BINDINGS 3
#define BVH_LEAF 0x80000000u
#define BVH_INSTANCE 0x40000000u
// One entry a level of both trees: twice src/raytrace/sah.rs's MAX_DEPTH.
#define BVH_STACK 64
#define BVH_NO_FLOOR 0xffffffffu
// With BVH_STATS defined, bvh_stats counts what the queries cost: nodes
// visited, boxes tested, triangles tested, instances entered, as
// src/raytrace/traverse.rs's Stats counts them.
#ifdef BVH_STATS
uvec4 bvh_stats = uvec4(0u);
#define BVH_COUNT(k) bvh_stats[k] += 1u
#else
#define BVH_COUNT(k)
#endif
// pbrt's gamma_3: a box test rounded the wrong way must not miss a
// triangle on the box's face (SLAB_SLACK in traverse.rs).
const float BVH_SLAB_SLACK = 1.0 + 3.0 * 1.1920929e-7;

struct BvhNode {
    vec3 lo;
    uint first; // inner: the first of two children; BLAS leaf: the first triangle; TLAS leaf: the instance
    vec3 hi;
    uint count; // BLAS leaf: BVH_LEAF | its triangles; TLAS leaf: BVH_LEAF | BVH_INSTANCE; inner: 0
};
struct BvhTriangle {
    vec4 p0; // w: the triangle's index in its mesh, as bits
    vec4 n;  // v1 x v2
    vec4 r1; // the rows of A+ = (A^T A)^-1 A^T, A = [v1, v2]
    vec4 r2;
};
struct BvhInstance {
    vec4 row[3]; // the world-to-object affine map's rows
    uvec4 info;  // x: the BLAS's root node, y: the world index of its triangle 0, z: mirrored (det < 0)
};
layout(std430, set = BVH_SET, binding = BVH_BINDING) readonly buffer BvhNodes { BvhNode node[]; } bvh_nodes;
layout(std430, set = BVH_SET, binding = BVH_BINDING + 1) readonly buffer BvhTriangles { BvhTriangle tri[]; } bvh_triangles;
layout(std430, set = BVH_SET, binding = BVH_BINDING + 2) readonly buffer BvhInstances { BvhInstance inst[]; } bvh_instances;

// 1/d, a zero component replaced by a tiny one of its sign (no 0 * inf).
vec3 bvh_inverse(vec3 d) {
    bvec3 tiny = lessThan(abs(d), vec3(1e-30));
    return 1.0 / mix(d, mix(vec3(1e-30), vec3(-1e-30), lessThan(d, vec3(0.0))), tiny);
}

// Where the ray enters node i's box before t_max, or -1.
float bvh_enters(uint i, vec3 o, vec3 inv, float t_max) {
    BVH_COUNT(1);
    vec3 a = (bvh_nodes.node[i].lo - o) * inv;
    vec3 b = (bvh_nodes.node[i].hi - o) * inv;
    vec3 near = min(a, b);
    vec3 far = max(a, b);
    float t_near = max(max(near.x, near.y), max(near.z, 0.0));
    float t_far = min(min(far.x, far.y), min(far.z, t_max)) * BVH_SLAB_SLACK;
    return t_near <= t_far ? t_near : -1.0;
}

// Section 58: t = <n, p0 - a> / <n, w> in (0, t_max), then
// (u1, u2) = A+ (a + t w - p0) inside the triangle.
bool bvh_triangle(uint k, vec3 o, vec3 d, float t_max, out float t, out vec2 uv) {
    BvhTriangle T = bvh_triangles.tri[k];
    float dn = dot(T.n.xyz, d);
    t = dn != 0.0 ? dot(T.n.xyz, T.p0.xyz - o) / dn : -1.0;
    if (!(t > 0.0 && t < t_max)) {
        return false;
    }
    vec3 b = o + d * t - T.p0.xyz;
    uv = vec2(dot(T.r1.xyz, b), dot(T.r2.xyz, b));
    return uv.x >= 0.0 && uv.y >= 0.0 && uv.x + uv.y <= 1.0;
}

// The walk's state: the ray in the space being walked, the instance's
// base triangle and mirroring, and the stack depth it was entered at.
struct BvhWalk {
    vec3 o;
    vec3 d;
    vec3 inv;
    uint base;
    bool mirrored;
    uint floor;
};

// Into instance j's object space, entered at stack depth `depth`: returns
// its BLAS's root.
uint bvh_enter_instance(uint j, vec3 o, vec3 d, uint depth, inout BvhWalk w) {
    BVH_COUNT(3);
    BvhInstance I = bvh_instances.inst[j];
    w.o = vec3(dot(I.row[0], vec4(o, 1.0)), dot(I.row[1], vec4(o, 1.0)), dot(I.row[2], vec4(o, 1.0)));
    w.d = vec3(dot(I.row[0].xyz, d), dot(I.row[1].xyz, d), dot(I.row[2].xyz, d));
    w.inv = bvh_inverse(w.d);
    w.base = I.info.y;
    w.mirrored = I.info.z != 0u;
    w.floor = depth;
    return I.info.x;
}

// Back to the world ray when the instance's stack entries are spent.
void bvh_leave_instance(uint depth, vec3 o, vec3 d, vec3 inv, inout BvhWalk w) {
    if (depth == w.floor) {
        w = BvhWalk(o, d, inv, 0u, false, BVH_NO_FLOOR);
    }
}

// The nearest hit of bvh_closest_hit.
struct BvhHit {
    float t;
    uint triangle; // its world index: the instance's base + BvhTriangle.p0.w
    vec2 uv;       // the weights (u1, u2) of its second and third vertex
    bool front;    // the ray met its counter-clockwise face
};

// The walk of both queries: the nearest triangle the ray o + t d meets at
// 0 < t < t_max, or with `any` the first found (shadow rays). A pushed box
// is skipped when the ray enters it beyond the nearest hit so far, as the
// CPU twin (traverse.rs) does for both.
bool bvh_walk(vec3 o, vec3 d, float t_max, bool any, out BvhHit hit) {
    hit = BvhHit(t_max, 0u, vec2(0.0), false);
    bool found = false;
    vec3 inv = bvh_inverse(d);
    if (bvh_enters(0u, o, inv, t_max) < 0.0) {
        return false;
    }
    BvhWalk w = BvhWalk(o, d, inv, 0u, false, BVH_NO_FLOOR);
    uint stack[BVH_STACK];
    float stack_t[BVH_STACK];
    uint depth = 0u;
    uint i = 0u;
    for (;;) {
        BvhNode n = bvh_nodes.node[i];
        BVH_COUNT(0);
        if (n.count == (BVH_LEAF | BVH_INSTANCE)) {
            i = bvh_enter_instance(n.first, o, d, depth, w);
            continue;
        }
        if ((n.count & BVH_LEAF) != 0u) {
            uint end = n.first + (n.count & ~BVH_LEAF);
            for (uint k = n.first; k < end; ++k) {
                float t;
                vec2 uv;
                BVH_COUNT(2);
                if (bvh_triangle(k, w.o, w.d, hit.t, t, uv)) {
                    BvhTriangle T = bvh_triangles.tri[k];
                    // A mirrored instance's world triangles list vertices 2
                    // and 3 swapped, and keep the mesh's front (bvh.rs).
                    uv = w.mirrored ? uv.yx : uv;
                    hit = BvhHit(t, w.base + floatBitsToUint(T.p0.w), uv, dot(T.n.xyz, w.d) < 0.0);
                    found = true;
                    if (any) {
                        return true;
                    }
                }
            }
        } else {
            float a = bvh_enters(n.first, w.o, w.inv, hit.t);
            float b = bvh_enters(n.first + 1u, w.o, w.inv, hit.t);
            if (a >= 0.0 && b >= 0.0) {
                stack[depth] = a <= b ? n.first + 1u : n.first;
                stack_t[depth] = max(a, b);
                ++depth;
                i = a <= b ? n.first : n.first + 1u;
                continue;
            }
            if (a >= 0.0 || b >= 0.0) {
                i = a >= 0.0 ? n.first : n.first + 1u;
                continue;
            }
        }
        // The next pushed box that the ray still enters before the hit.
        for (;;) {
            bvh_leave_instance(depth, o, d, inv, w);
            if (depth == 0u) {
                return found;
            }
            --depth;
            if (stack_t[depth] <= hit.t) {
                i = stack[depth];
                break;
            }
        }
    }
}
// Whether the ray o + t d meets a triangle at 0 < t < t_max (shadow rays).
bool bvh_any_hit(vec3 o, vec3 d, float t_max) {
    BvhHit hit;
    return bvh_walk(o, d, t_max, true, hit);
}

// The nearest triangle the ray o + t d meets at 0 < t < t_max.
bool bvh_closest_hit(vec3 o, vec3 d, float t_max, out BvhHit hit) {
    return bvh_walk(o, d, t_max, false, hit);
}
#endif
