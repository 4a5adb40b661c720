#version 450
// Whitted ray tracing (lecture section 57) of src/raytrace/whitted: one
// invocation a pixel, its primary ray through the pixel's centre, its ray
// tree searched depth-first on an explicit stack. A hit adds weight x its
// local radiance (emission, ambient, and the lights each shadow ray
// reaches, by the material's BRDF, brdf.glsl); a mirror of reflectance c
// adds (1 - c) of it and pushes the reflected ray with weight x c; glass
// pushes the reflected ray with weight x F and the refracted one with
// weight x (1 - F) x tint (on entering), F the exact Fresnel reflectance
// (dielectric.glsl). A child is pushed below the depth limit only, and
// only when its weight reaches the pruning threshold in some channel.
// Triangles through the BVH (bvh.glsl, hit from both sides), spheres by
// section 59's test, CSG solids by interval lists and Bézier patches by
// subdivision and Newton (trace_scene.glsl), the nearest of them. Buffers: src/raytrace/trace_scene.rs.
// The environment (set 5, as the raster paths read it): a primary ray that
// meets nothing shows the background, a reflected or refracted one the
// environment's radiance, and a hit's local radiance adds what it reflects
// of the environment, unshadowed (environment_lighting.glsl, the forward
// path's term). CPU twin: src/reference/whitted.rs.
#define BVH_SET 0
#define BVH_BINDING 1
#include "brdf.glsl"
#include "bvh.glsl"
#include "dielectric.glsl"
#include "trace_scene.glsl"
#define PHOTON_SET 2
#define PHOTON_BINDING 0
#include "photon_gather.glsl"
#include "environment_lighting.glsl"

// src/raytrace/ray_tree.rs: MAX_DEPTH; a depth-first search pushing both
// children of a ray holds at most one pending ray a level.
#define MAX_DEPTH 8
#define RAY_STACK (MAX_DEPTH + 1)
#define OPTICS_MIRROR 1u
#define OPTICS_GLASS 2u
const float FAR = 3.0e38;

layout(local_size_x = 8, local_size_y = 8) in;

struct TraceSphere {
    vec4 centre; // xyz; w: r^2
    vec4 info;   // x: r; y: the material, as bits
};
layout(std430, set = 1, binding = 2) readonly buffer Spheres { TraceSphere s[]; } spheres;
layout(set = 1, binding = 3, rgba32f) uniform writeonly image2D radiance;
// The camera's rays at image point (x, y): origin0 + x origin_x + y
// origin_y, direction dir0 + x dir_x + y dir_y (normalised here).
layout(push_constant) uniform Trace {
    vec4 origin0;  // w: how far off a surface secondary rays start
    vec4 origin_x; // w: the pruning weight
    vec4 origin_y;
    vec4 dir0;
    vec4 dir_x;
    vec4 dir_y;
    uvec4 size;   // width, height, the ray tree's depth, shadow rays (0 or 1)
    uvec4 counts; // lights, spheres, the lighting override's model (or NO_OVERRIDE)
} trace;

// Section 59, with |d| = 1 (a = 1) and r^2 stored: b = <d, o - c> and
// c = |o - c|^2 - r^2 take 7 multiplications before the discriminant
// b^2 - c; then t1 = -b - sqrt, else t2 = -b + sqrt. Negative: no hit.
float sphere_t(uint k, vec3 o, vec3 d) {
    TraceSphere S = spheres.s[k];
    vec3 oc = o - S.centre.xyz;
    float b = dot(d, oc);
    float c = dot(oc, oc) - S.centre.w;
    float disc = b * b - c;
    if (disc < 0.0) {
        return -1.0;
    }
    float root = sqrt(disc);
    float t1 = -b - root;
    return t1 > 0.0 ? t1 : -b + root;
}

bool meet(vec3 o, vec3 d, out Meeting m) {
    BvhHit hit;
    bool found = bvh_closest_hit(o, d, FAR, hit);
    float t = found ? hit.t : FAR;
    int sphere = -1;
    for (uint k = 0u; k < trace.counts.y; ++k) {
        float ts = sphere_t(k, o, d);
        if (ts > 0.0 && ts < t) {
            t = ts;
            sphere = int(k);
        }
    }
    if (solids_meet(o, d, t, m)) {
        return true;
    }
    if (sphere >= 0) {
        TraceSphere S = spheres.s[sphere];
        vec3 out_n = (o + d * t - S.centre.xyz) / S.info.x;
        bool outside = dot(out_n, d) < 0.0;
        vec3 n = outside ? out_n : -out_n;
        m = plain_meeting(t, n, n, outside, floatBitsToUint(S.info.y));
        return true;
    }
    if (!found) {
        m = Meeting(FAR, vec3(0.0), vec3(0.0), false, 0u, vec3(0.0));
        return false;
    }
    m = triangle_meeting(hit);
    return true;
}

// Whether something lies on the ray o + t l, 0 < t < t_max.
bool blocked(vec3 o, vec3 l, float t_max) {
    for (uint k = 0u; k < trace.counts.y; ++k) {
        float ts = sphere_t(k, o, l);
        if (ts > 0.0 && ts < t_max) {
            return true;
        }
    }
    return bvh_any_hit(o, l, t_max) || solids_block(o, l, t_max);
}

// Where a ray leaving p toward `dir` starts: off the surface on its side.
vec3 leaving(vec3 p, vec3 g, vec3 dir) {
    return p + g * (trace.origin0.w * (dot(g, dir) < 0.0 ? -1.0 : 1.0));
}

// Emission, ambient, the environment and every light a shadow ray
// reaches, seen along d.
vec3 local_radiance(Meeting m, vec3 p, vec3 d) {
    TraceMaterial M = materials.m[m.material];
    Surface s = material_surface(M, m.base, m.n, trace.counts.z);
    vec3 v = -d;
    vec3 sum = M.emission.rgb
        + ambient_reflected(s, v, lights.ambient.rgb, lights.sky.rgb, lights.ground.rgb, lights.zenith.xyz, 1.0)
        + environment_reflected(s, v, 1.0);
    for (uint i = 0u; i < trace.counts.x; ++i) {
        vec3 l = light_direction(i, p);
        if (trace.size.w != 0u) {
            vec3 o = leaving(p, m.g, l);
            Light L = lights.light[i];
            float t_max = uint(L.position.w) == LIGHT_DIRECTIONAL ? FAR : distance(L.position.xyz, o);
            if (blocked(o, l, t_max)) {
                continue;
            }
        }
        sum += brdf(s, l, v) * light_irradiance(i, p, m.n);
    }
    return sum;
}

struct Ray {
    vec3 o;
    vec3 d;
    vec3 w; // the product of the reflectances and transmittances above it
    uint depth;
};

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= trace.size.x || px.y >= trace.size.y) {
        return;
    }
    vec2 at = vec2(px) + 0.5;
    vec3 o = trace.origin0.xyz + at.x * trace.origin_x.xyz + at.y * trace.origin_y.xyz;
    vec3 d = normalize(trace.dir0.xyz + at.x * trace.dir_x.xyz + at.y * trace.dir_y.xyz);
    Ray stack[RAY_STACK];
    stack[0] = Ray(o, d, vec3(1.0), 1u);
    uint top = 1u;
    vec3 sum = vec3(0.0);
    while (top > 0u) {
        Ray r = stack[--top];
        Meeting m;
        if (!meet(r.o, r.d, m)) {
            sum += r.w * (r.depth == 1u ? environment_background(r.d) : environment_radiance_from(r.d));
            continue;
        }
        vec3 p = r.o + r.d * m.t;
        TraceMaterial M = materials.m[m.material];
        uint kind = uint(M.optics.w);
        // Up to two children: (direction, weight).
        vec3 dirs[2];
        vec3 weights[2];
        uint children = 0u;
        vec3 mirrored = reflect(r.d, m.n);
        if (kind == OPTICS_GLASS) {
            float from = m.outside ? 1.0 : M.extra.x;
            float into = m.outside ? M.extra.x : 1.0;
            vec3 refracted;
            vec2 split = dielectric_split(r.d, m.n, from, into, refracted);
            dirs[0] = mirrored;
            weights[0] = r.w * split.x;
            children = 1u;
            if (split.y > 0.0) {
                dirs[1] = refracted;
                weights[1] = r.w * split.y * (m.outside ? M.optics.rgb : vec3(1.0));
                children = 2u;
            }
        } else if (kind == OPTICS_MIRROR) {
            sum += r.w * (1.0 - M.optics.rgb) * local_radiance(m, p, r.d);
            dirs[0] = mirrored;
            weights[0] = r.w * M.optics.rgb;
            children = 1u;
        } else {
            // The caustic by c / pi E, c the diffuse colour base (1 - metallic).
            vec3 c = m.base * (1.0 - M.lobe.z);
            sum += r.w * (local_radiance(m, p, r.d) + c / PI * photon_irradiance(p, m.n));
        }
        for (uint k = 0u; k < children; ++k) {
            vec3 w = weights[k];
            bool heavy = max(w.r, max(w.g, w.b)) >= trace.origin_x.w;
            if (r.depth < trace.size.z && heavy && top < RAY_STACK) {
                stack[top++] = Ray(leaving(p, m.g, dirs[k]), dirs[k], w, r.depth + 1u);
            }
        }
    }
    imageStore(radiance, ivec2(px), vec4(sum, 1.0));
}
