// Rays against bicubic Bézier patches by subdivision and Newton (lecture
// section 60): the f32 twin of src/raytrace/bezier/ (its module docs give
// the method, the flat layout and the oracle; the GPU's hits are checked
// against the CPU's and against the patch in tests/raytrace_prims.rs).
//
// Entry point:
//   bool bezier_closest_hit(vec3 o, vec3 d, float t_min, float t_max, out BezierHit hit)
// the nearest hit with t_min < t < t_max over every patch in the buffer:
// t, the patch's (u, v), the unit normal p_u x p_v (the teapot's nets make
// it point inwards), the patch's index and its material.
//
// Buffer (std430, set BEZIER_SET, binding BEZIER_BINDING, BEZIER_BINDINGS
// of them, which the includer defines before including this file), as
// Patches::gpu_buffers writes it:
//   patches { vec4 lo; vec4 hi; uvec4 info (x: material); vec4 p[16] (net[i][j] at 4 i + j, i along u) }
#ifndef UMBRA_BEZIER_GLSL
#define UMBRA_BEZIER_GLSL

#include "box.glsl"

#define BEZIER_BINDINGS 1
// src/raytrace/bezier/mod.rs's MAX_DEPTH, NEWTON_STEPS and POLISH.
#define BEZIER_MAX_DEPTH 16
#define BEZIER_NEWTON_STEPS 12
#define BEZIER_POLISH 2
// Newton's stopping residual relative to the patch's size (f32: the CPU's
// 1e-12 is below rounding); the hull's pruning margin relative to the patch's size
// (PRUNE); and the uniqueness test's angular margin.
const float BEZIER_TOLERANCE = 1e-6;
const float BEZIER_PRUNE = 1e-6;
const float BEZIER_MARGIN = 1e-4;
const float BEZIER_PI = 3.14159265358979;

struct BezierPatchData {
    vec4 lo;
    vec4 hi;
    uvec4 info;
    vec4 p[16];
};
layout(std430, set = BEZIER_SET, binding = BEZIER_BINDING) readonly buffer BezierPatches { BezierPatchData bp[]; } bezier_patches;

struct BezierHit {
    float t;
    vec2 uv;
    vec3 normal;
    uint patch_index;
    uint material;
};

// The patch's net in the ray's frame, and the explicit stack of
// sub-domains (u0, u1, v0, v1) with their depths.
vec3 bezier_frame[16];
vec4 bezier_stack[BEZIER_MAX_DEPTH + 1];
uint bezier_depth[BEZIER_MAX_DEPTH + 1];

// The cubic segment of c over [a, b], by two de Casteljau splits.
void bezier_segment(inout vec3 c[4], float a, float b) {
    if (b < 1.0) {
        vec3 p10 = mix(c[0], c[1], b), p11 = mix(c[1], c[2], b), p12 = mix(c[2], c[3], b);
        vec3 p20 = mix(p10, p11, b), p21 = mix(p11, p12, b);
        c[1] = p10;
        c[2] = p20;
        c[3] = mix(p20, p21, b);
    }
    if (a > 0.0) {
        float s = a / b;
        vec3 p10 = mix(c[0], c[1], s), p11 = mix(c[1], c[2], s), p12 = mix(c[2], c[3], s);
        vec3 p20 = mix(p10, p11, s), p21 = mix(p11, p12, s);
        c[0] = mix(p20, p21, s);
        c[1] = p21;
        c[2] = p12;
    }
}

// The sub-net of the frame net over dom.
void bezier_sub_net(vec4 dom, out vec3 sub[16]) {
    for (int j = 0; j < 4; ++j) {
        vec3 c[4] = vec3[4](bezier_frame[j], bezier_frame[4 + j], bezier_frame[8 + j], bezier_frame[12 + j]);
        bezier_segment(c, dom.x, dom.y);
        for (int i = 0; i < 4; ++i) {
            sub[4 * i + j] = c[i];
        }
    }
    for (int i = 0; i < 4; ++i) {
        vec3 c[4] = vec3[4](sub[4 * i], sub[4 * i + 1], sub[4 * i + 2], sub[4 * i + 3]);
        bezier_segment(c, dom.z, dom.w);
        for (int j = 0; j < 4; ++j) {
            sub[4 * i + j] = c[j];
        }
    }
}

float bezier_cross(vec2 a, vec2 b) {
    return a.x * b.y - a.y * b.x;
}

// The convex-hull test: the origin outside conv{q} by more than margin
// (bounding box first; tests2d.rs's excludes). Written without a
// `continue` in its loop: with one, lavapipe (Mesa 22.3) ended the caller's
// traversal loop after its first sub-patch for a ray through the teapot
// bottom's centre, where four collapsed edges meet (tests/raytrace_prims.rs
// has that ray).
bool bezier_excludes(vec3 q[16], float margin) {
    vec2 lo = q[0].xy, hi = q[0].xy;
    for (int k = 1; k < 16; ++k) {
        lo = min(lo, q[k].xy);
        hi = max(hi, q[k].xy);
    }
    if (lo.x > margin || lo.y > margin || hi.x < -margin || hi.y < -margin) {
        return true;
    }
    for (int a = 0; a < 16; ++a) {
        float len = length(q[a].xy);
        bool left = len > margin, right = len > margin;
        for (int b = 0; b < 16; ++b) {
            float c = bezier_cross(q[a].xy, q[b].xy);
            bool along = abs(c) <= margin * len && dot(q[a].xy, q[b].xy) > margin * len;
            left = left && (c > margin * len || along);
            right = right && (-c > margin * len || along);
        }
        if (left || right) {
            return true;
        }
    }
    return false;
}

// The sector (centre angle, half width) of the difference family
// q[k + step] - q[k] over the 12 k's `step` allows, if pointed (no atan of
// a zero vector is taken: GLSL leaves atan(0, 0) undefined).
bool bezier_sector(vec3 q[16], int step, out vec2 sector) {
    sector = vec2(0.0);
    vec2 sum = vec2(0.0);
    float scale = 0.0, shortest = 3.0e38;
    for (int k = 0; k < 16; ++k) {
        if (k + step < 16 && (step == 4 || k % 4 != 3)) {
            vec2 v = q[k + step].xy - q[k].xy;
            sum += v;
            scale = max(scale, length(v));
            shortest = min(shortest, length(v));
        }
    }
    if (!(shortest > 1e-6 * scale && length(sum) > 1e-6 * scale)) {
        return false;
    }
    float lo = BEZIER_PI, hi = -BEZIER_PI;
    for (int k = 0; k < 16; ++k) {
        if (k + step < 16 && (step == 4 || k % 4 != 3)) {
            vec2 v = q[k + step].xy - q[k].xy;
            float a = atan(bezier_cross(sum, v), dot(sum, v));
            lo = min(lo, a);
            hi = max(hi, a);
        }
    }
    sector = vec2(atan(sum.y, sum.x) + 0.5 * (lo + hi), 0.5 * (hi - lo));
    return hi - lo < BEZIER_PI - BEZIER_MARGIN;
}

// The uniqueness test: C_u and C_v pointed, and C_u apart from +-C_v.
bool bezier_unique(vec3 q[16]) {
    vec2 su, sv;
    if (!bezier_sector(q, 4, su) || !bezier_sector(q, 1, sv)) {
        return false;
    }
    float apart = mod(su.x - sv.x, 2.0 * BEZIER_PI);
    apart = min(apart, 2.0 * BEZIER_PI - apart);
    float width = su.y + sv.y + BEZIER_MARGIN;
    return width < apart && apart + width < BEZIER_PI;
}

// A cubic and its derivative at t.
void bezier_cubic(vec3 c0, vec3 c1, vec3 c2, vec3 c3, float t, out vec3 p, out vec3 dp) {
    vec3 a = mix(c0, c1, t), b = mix(c1, c2, t), c = mix(c2, c3, t);
    vec3 e = mix(a, b, t), f = mix(b, c, t);
    p = mix(e, f, t);
    dp = 3.0 * (f - e);
}

// p, p_u, p_v of a net at (u, v).
void bezier_eval(vec3 net[16], vec2 uv, out vec3 p, out vec3 pu, out vec3 pv) {
    vec3 r[4], rv[4];
    for (int i = 0; i < 4; ++i) {
        bezier_cubic(net[4 * i], net[4 * i + 1], net[4 * i + 2], net[4 * i + 3], uv.y, r[i], rv[i]);
    }
    bezier_cubic(r[0], r[1], r[2], r[3], uv.x, p, pu);
    vec3 unused;
    bezier_cubic(rv[0], rv[1], rv[2], rv[3], uv.x, pv, unused);
}

// Newton on the frame net's (x, y) = 0 from dom's centre: (u, v).
// BEZIER_POLISH more steps once the residual is below the tolerance,
// keeping the iterate of least residual (mod.rs's POLISH).
bool bezier_newton(vec4 dom, float tolerance, out vec2 root) {
    vec2 uv = 0.5 * vec2(dom.x + dom.y, dom.z + dom.w);
    vec3 p, pu, pv;
    float best = tolerance;
    int polish = BEZIER_POLISH;
    bool found = false;
    for (int k = 0; k < BEZIER_NEWTON_STEPS; ++k) {
        bezier_eval(bezier_frame, uv, p, pu, pv);
        float residual = length(p.xy);
        if (residual < tolerance) {
            if (!found || residual < best) {
                best = residual;
                root = uv;
                found = true;
            }
            if (polish == 0) {
                break;
            }
            --polish;
        }
        float det = pu.x * pv.y - pu.y * pv.x;
        if (det == 0.0) {
            break;
        }
        uv -= vec2(pv.y * p.x - pv.x * p.y, pu.x * p.y - pu.y * p.x) / det;
        if (any(lessThan(uv, vec2(-0.5))) || any(greaterThan(uv, vec2(1.5)))) {
            break;
        }
    }
    return found;
}

// Section 60 on patch k: (t, u, v) of its nearest hit in (t_min, t_max).
bool bezier_hit_patch(uint k, vec3 o, vec3 d, float t_min, float t_max, out vec3 tuv) {
    float len = length(d);
    vec3 w = d / len;
    float s = w.z >= 0.0 ? 1.0 : -1.0;
    vec3 h = w + vec3(0.0, 0.0, s);
    float hk = 2.0 / dot(h, h);
    float sigma = -s / len; // t = sigma z
    vec3 lo = bezier_patches.bp[k].lo.xyz, hi = bezier_patches.bp[k].hi.xyz;
    float size = length(hi - lo);
    float tolerance = BEZIER_TOLERANCE * size;
    for (int i = 0; i < 16; ++i) {
        vec3 p = bezier_patches.bp[k].p[i].xyz - o;
        bezier_frame[i] = p - h * (hk * dot(h, p));
    }
    bool found = false;
    float best = t_max;
    int top = 0;
    bezier_stack[0] = vec4(0.0, 1.0, 0.0, 1.0);
    bezier_depth[0] = 0u;
    // At most 2^(MAX_DEPTH + 1) pops: the loop is bounded as well as the stack.
    for (uint pops = 0u; top >= 0 && pops < (2u << BEZIER_MAX_DEPTH); ++pops) {
        vec4 dom = bezier_stack[top];
        uint depth = bezier_depth[top];
        --top;
        vec3 sub[16];
        bezier_sub_net(dom, sub);
        float t0 = 3.0e38, t1 = -3.0e38;
        for (int i = 0; i < 16; ++i) {
            t0 = min(t0, sigma * sub[i].z);
            t1 = max(t1, sigma * sub[i].z);
        }
        if (t1 <= t_min || t0 >= best - BEZIER_PRUNE * size || bezier_excludes(sub, tolerance)) {
            continue;
        }
        bool unique = bezier_unique(sub);
        if (unique || depth == uint(BEZIER_MAX_DEPTH)) {
            vec2 uv;
            if (bezier_newton(dom, tolerance, uv)) {
                // Any root of the patch is a hit, and the sub-domain's own
                // root ends its search, both judged at Newton's point
                // clamped to the domain (mod.rs).
                vec3 p, pu, pv;
                vec2 on = clamp(uv, 0.0, 1.0);
                bezier_eval(bezier_frame, on, p, pu, pv);
                float t = sigma * p.z;
                if (length(p.xy) < tolerance && t > t_min && t < best) {
                    best = t;
                    tuv = vec3(t, on);
                    found = true;
                    bezier_eval(bezier_frame, clamp(uv, dom.xz, dom.yw), p, pu, pv);
                    if (length(p.xy) < tolerance) {
                        continue;
                    }
                }
            }
            if (depth == uint(BEZIER_MAX_DEPTH)) {
                continue;
            }
        }
        vec4 a = dom, b = dom;
        if (dom.y - dom.x >= dom.w - dom.z) {
            a.y = b.x = 0.5 * (dom.x + dom.y);
        } else {
            a.w = b.z = 0.5 * (dom.z + dom.w);
        }
        bezier_stack[++top] = a;
        bezier_depth[top] = depth + 1u;
        bezier_stack[++top] = b;
        bezier_depth[top] = depth + 1u;
    }
    return found;
}

bool bezier_closest_hit(vec3 o, vec3 d, float t_min, float t_max, out BezierHit hit) {
    hit.t = t_max;
    bool found = false;
    uint count = bezier_patches.bp.length();
    for (uint k = 0u; k < count; ++k) {
        vec3 tuv;
        if (!ray_box(bezier_patches.bp[k].lo.xyz, bezier_patches.bp[k].hi.xyz, o, d, t_min, hit.t)
            || !bezier_hit_patch(k, o, d, t_min, hit.t, tuv)) {
            continue;
        }
        vec3 net[16];
        for (int i = 0; i < 16; ++i) {
            net[i] = bezier_patches.bp[k].p[i].xyz;
        }
        vec3 p, pu, pv;
        bezier_eval(net, tuv.yz, p, pu, pv);
        vec3 n = cross(pu, pv);
        if (length(n) <= 1e-6 * (length(pu) + length(pv))) {
            // A collapsed edge: a small step towards the centre.
            bezier_eval(net, tuv.yz + (vec2(0.5) - tuv.yz) * 1e-3, p, pu, pv);
            n = cross(pu, pv);
        }
        hit.t = tuv.x;
        hit.uv = tuv.yz;
        hit.normal = normalize(n);
        hit.patch_index = k;
        hit.material = bezier_patches.bp[k].info.x;
        found = true;
    }
    return found;
}

#endif
