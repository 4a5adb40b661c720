#version 450
// The progressive path tracer of src/raytrace/pathtrace (its module doc
// says what it samples and why): one invocation a pixel, its camera ray's
// hit found once, `spp` paths from it summed into the accumulation image
// (rgb the sum, a the count; restarted when `frame` is 0), the mean so far
// written as the frame's radiance. Lambertian and glossy surfaces (the
// BRDF library, brdf.glsl, sampled by cosine-weighted bounces), next-event
// estimation to the emissive triangles by area with the balance
// heuristic against the bounce, shadow rays to the lights (triangles,
// CSG solids and Bézier patches: trace_scene.glsl), cosine-
// weighted bounces, Russian roulette. The environment (environment_light.glsl):
// a camera ray that escapes shows the background, a bounce that escapes
// gathers its radiance, and next-event estimation draws a direction from
// its importance distribution (a shadow ray toward it), the two combined
// by the balance heuristic as the emitters' are. CPU oracle:
// src/reference/pathtrace.rs.
#define BVH_SET 0
#define BVH_BINDING 1
#include "bvh.glsl"
#include "trace_scene.glsl"

// src/raytrace/pathtrace/mod.rs: MAX_VERTICES.
#define MAX_VERTICES 64
// Russian roulette from this vertex on (0 is the camera ray's hit).
#define ROULETTE_FROM 3
const float FAR = 3.0e38;

layout(local_size_x = 8, local_size_y = 8) in;

struct Emitter {
    vec4 v0;       // w: the triangle's area
    vec4 v1;       // w: the areas summed up to and including it
    vec4 v2;
    vec4 normal;   // the unit front normal
    vec4 radiance; // rgb
};
layout(std430, set = 1, binding = 2) readonly buffer Emitters { Emitter e[]; } emitters;
layout(set = 1, binding = 3, rgba32f) uniform image2D accumulated;
layout(set = 1, binding = 4, rgba32f) uniform writeonly image2D radiance;
#define ENVIRONMENT_LIGHT_SET 1
#define ENVIRONMENT_LIGHT_BINDING 5
#include "environment_light.glsl"
layout(push_constant) uniform Trace {
    vec4 origin0;  // the camera's rays as whitted.comp's; w: the ray offset
    vec4 origin_x; // w: the emitters' total area
    vec4 origin_y;
    vec4 dir0;     // w: 1 to draw the environment by next-event estimation, 0 to meet it by bounces alone
    vec4 dir_x;
    vec4 dir_y;
    uvec4 size;   // width, height, samples this dispatch, frames summed before (0: start again)
    uvec4 counts; // lights (0 where they stand for the emitters), emitters, the seed, the dispatch in the frame
} trace;

// PCG (O'Neill's RXS M XS, 32-bit state), one stream per invocation.
uint rng;
uint pcg_hash(uint v) {
    uint s = v * 747796405u + 2891336453u;
    uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
}
float unit() {
    rng = rng * 747796405u + 2891336453u;
    uint w = ((rng >> ((rng >> 28u) + 4u)) ^ rng) * 277803737u;
    return float(((w >> 22u) ^ w) >> 8) * (1.0 / 16777216.0);
}

// The balance heuristic's weight of a sample of pdf `mine` against `other`.
float balance(float mine, float other) {
    return mine / (mine + other);
}

float offset() {
    return trace.origin0.w;
}

// The BRDF toward l: c / pi for a Lambertian surface (lambertian), else
// the model's, seen from v.
vec3 reflected(Surface s, bool lambertian, vec3 l, vec3 v) {
    return lambertian ? diffuse_color(s) / PI : brdf(s, l, v);
}

// The nearest triangle, CSG solid or Bézier patch on o + t d; `triangle`:
// whether it is a triangle (the emitters next-event estimation samples).
bool meet(vec3 o, vec3 d, out Meeting m, out bool triangle) {
    BvhHit hit;
    bool found = bvh_closest_hit(o, d, FAR, hit);
    triangle = false;
    if (solids_meet(o, d, found ? hit.t : FAR, m)) {
        return true;
    }
    if (found) {
        m = triangle_meeting(hit);
        triangle = true;
    }
    return found;
}

// Whether anything lies on o + t d, 0 < t < t_max.
bool blocked(vec3 o, vec3 d, float t_max) {
    return bvh_any_hit(o, d, t_max) || solids_block(o, d, t_max);
}

// Whether next-event estimation draws the environment.
bool environment_drawn() {
    return environment_lit() && trace.dir0.w != 0.0;
}

// The light reaching x (face normal n) from one emitter sample, one
// environment sample and every light, each times the BRDF toward it.
vec3 direct(vec3 x, vec3 n, Surface s, bool lambertian, vec3 view) {
    vec3 sum = vec3(0.0);
    vec3 origin = x + n * offset();
    uint count = trace.counts.y;
    float total = trace.origin_x.w;
    float pick = unit() * total;
    float u = unit();
    float v = unit();
    if (count > 0u) {
        // The first emitter whose running area passes `pick`.
        uint lo = 0u;
        uint hi = count - 1u;
        while (lo < hi) {
            uint mid = (lo + hi) / 2u;
            if (emitters.e[mid].v1.w <= pick) {
                lo = mid + 1u;
            } else {
                hi = mid;
            }
        }
        Emitter E = emitters.e[lo];
        if (u + v > 1.0) {
            u = 1.0 - u;
            v = 1.0 - v;
        }
        vec3 y = E.v0.xyz + (E.v1.xyz - E.v0.xyz) * u + (E.v2.xyz - E.v0.xyz) * v;
        vec3 d = y - origin;
        float r2 = dot(d, d);
        float r = sqrt(r2);
        vec3 w = d / r;
        float cos_x = dot(n, w);
        float cos_y = -dot(E.normal.xyz, w);
        // Short of the emitter, so that it does not hide itself.
        if (cos_x > 0.0 && cos_y > 0.0 && !blocked(origin, w, r * (1.0 - 1e-4))) {
            float weight = balance(r2 / (cos_y * total), cos_x / PI);
            sum += reflected(s, lambertian, w, view) * E.radiance.rgb * (cos_x * cos_y / r2 * total * weight);
        }
    }
    vec2 xi = vec2(unit(), unit());
    vec3 l;
    float pdf;
    if (environment_drawn() && environment_light_sample(xi, l, pdf)) {
        float cos_x = dot(n, l);
        if (cos_x > 0.0 && !blocked(origin, l, FAR)) {
            float weight = balance(pdf, cos_x / PI);
            sum += reflected(s, lambertian, l, view) * environment_light(l) * (cos_x / pdf * weight);
        }
    }
    for (uint i = 0u; i < trace.counts.x; ++i) {
        vec3 e = light_irradiance(i, x, n);
        if (e == vec3(0.0)) {
            continue;
        }
        vec3 w = light_direction(i, x);
        Light L = lights.light[i];
        float t_max = uint(L.position.w) == LIGHT_DIRECTIONAL ? FAR : distance(L.position.xyz, origin);
        if (!blocked(origin, w, t_max)) {
            sum += reflected(s, lambertian, w, view) * e;
        }
    }
    return sum;
}

// One path's radiance back along the camera ray (direction d) that met
// `first` at p0.
vec3 path(Meeting first, vec3 p0, vec3 d) {
    vec3 l = vec3(0.0);
    vec3 throughput = vec3(1.0);
    Meeting m = first;
    vec3 x = p0;
    for (uint vertex = 0u; vertex < MAX_VERTICES; ++vertex) {
        TraceMaterial M = materials.m[m.material];
        if (!m.outside && M.extra.w == 0.0) {
            break; // the back of a single-sided surface absorbs
        }
        if (vertex == 0u && m.outside) {
            l += M.emission.rgb;
        }
        vec3 n = m.g;
        Surface s = material_surface(M, m.base, n, NO_OVERRIDE);
        uint model = s.code & 7u;
        bool lambertian = model == MODEL_LAMBERT || model == MODEL_HEMISPHERICAL;
        vec3 v = -d;
        l += throughput * direct(x, n, s, lambertian, v);
        // Cosine-weighted about n: f cos / pdf = f pi (c for Lambert).
        float u1 = unit();
        float phi = 2.0 * PI * unit();
        vec3 a = normalize(cross(abs(n.x) > 0.5 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0), n));
        vec3 b = cross(n, a);
        float r = sqrt(u1);
        vec3 w = normalize(a * (r * cos(phi)) + b * (r * sin(phi)) + n * sqrt(1.0 - u1));
        throughput *= lambertian ? diffuse_color(s) : brdf(s, w, v) * PI;
        if (vertex >= ROULETTE_FROM) {
            float survive = min(max(throughput.r, max(throughput.g, throughput.b)), 0.95);
            if (unit() >= survive) {
                break;
            }
            throughput /= survive;
        }
        if (throughput == vec3(0.0)) {
            break;
        }
        vec3 o = x + n * offset();
        Meeting next;
        bool triangle;
        if (!meet(o, w, next, triangle)) {
            // The environment, weighted against what next-event
            // estimation would have drawn here.
            float weight = environment_drawn() ? balance(dot(n, w) / PI, environment_light_pdf(w)) : 1.0;
            l += throughput * environment_light(w) * weight;
            break;
        }
        vec3 le = next.outside ? materials.m[next.material].emission.rgb : vec3(0.0);
        if (le != vec3(0.0)) {
            // What next-event estimation would have drawn here (it draws
            // emissive triangles only: a solid's emission is the bounce's).
            float cos_y = dot(next.g, -w);
            float t = next.t;
            float weight = triangle && trace.counts.y > 0u ? balance(dot(n, w) / PI, t * t / (cos_y * trace.origin_x.w)) : 1.0;
            l += throughput * le * weight;
        }
        m = next;
        x = o + w * next.t;
        d = w;
    }
    return l;
}

void main() {
    uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= trace.size.x || px.y >= trace.size.y) {
        return;
    }
    uint frame = trace.size.w;
    uint dispatch = trace.counts.w;
    rng = pcg_hash(px.y * trace.size.x + px.x + pcg_hash(frame + pcg_hash(dispatch + pcg_hash(trace.counts.z))));
    vec2 at = vec2(px) + 0.5;
    vec3 o = trace.origin0.xyz + at.x * trace.origin_x.xyz + at.y * trace.origin_y.xyz;
    vec3 d = normalize(trace.dir0.xyz + at.x * trace.dir_x.xyz + at.y * trace.dir_y.xyz);
    vec3 sum = vec3(0.0);
    Meeting first;
    bool triangle;
    if (meet(o, d, first, triangle)) {
        vec3 p0 = o + d * first.t;
        for (uint k = 0u; k < trace.size.z; ++k) {
            sum += path(first, p0, d);
        }
    } else {
        sum = environment_light_background(d) * float(trace.size.z);
    }
    vec4 so_far = frame == 0u && dispatch == 0u ? vec4(0.0) : imageLoad(accumulated, ivec2(px));
    so_far += vec4(sum, float(trace.size.z));
    imageStore(accumulated, ivec2(px), so_far);
    imageStore(radiance, ivec2(px), vec4(so_far.rgb / so_far.a, 1.0));
}
