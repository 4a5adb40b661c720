// The environment as the path tracer lights with it (src/raytrace/
// pathtrace/environment.rs writes the buffers and says why): its
// equirectangular image read bilinearly, and the 2D piecewise-constant
// distribution over its texels (luminance x sin theta; marginal CDF over
// the rows, conditional CDF within each) that next-event estimation draws
// directions from, with the solid-angle pdf of any direction. Needs PI
// (brdf.glsl) and ENVIRONMENT_LIGHT_SET / ENVIRONMENT_LIGHT_BINDING
// (two bindings). Oracle: tests/raytrace_environment.rs.
#ifndef UMBRA_ENVIRONMENT_LIGHT_GLSL
#define UMBRA_ENVIRONMENT_LIGHT_GLSL

// rgb: the radiance before the intensity; a: the row's CDF up to and including the texel.
layout(std430, set = ENVIRONMENT_LIGHT_SET, binding = ENVIRONMENT_LIGHT_BINDING) readonly buffer EnvironmentTexels {
    vec4 t[];
} environment_texels;
layout(std430, set = ENVIRONMENT_LIGHT_SET, binding = ENVIRONMENT_LIGHT_BINDING + 1) readonly buffer EnvironmentRows {
    vec4 scale;      // x: intensity (0: none); y, z: cos and sin of the rotation about +y
    vec4 background; // rgb: the background's radiance; w: 1 to show the environment instead
    vec4 size;       // x, y: the image's width and height
    float marginal[]; // the rows' CDF
} environment_rows;

bool environment_lit() {
    return environment_rows.scale.x > 0.0;
}

// A world direction in the image's frame (the rotation undone), and back.
vec3 environment_source(vec3 d) {
    float c = environment_rows.scale.y;
    float s = environment_rows.scale.z;
    return vec3(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
}
vec3 environment_world(vec3 e) {
    float c = environment_rows.scale.y;
    float s = environment_rows.scale.z;
    return vec3(c * e.x + s * e.z, e.y, c * e.z - s * e.x);
}

// Image coordinates of a unit direction in the image's frame: u = 1/2 +
// atan2(x, -z) / 2pi, v = acos(y) / pi.
vec2 environment_uv(vec3 e) {
    return vec2(0.5 + atan(e.x, -e.z) / (2.0 * PI), acos(clamp(e.y, -1.0, 1.0)) / PI);
}

vec3 environment_texel(uint x, uint y) {
    return environment_texels.t[y * uint(environment_rows.size.x) + x].rgb;
}

// The radiance arriving from world direction d: bilinear between texel
// centres, wrapping in u, clamped in v, times the intensity.
vec3 environment_light(vec3 d) {
    vec2 uv = environment_uv(environment_source(d));
    float w = environment_rows.size.x;
    float h = environment_rows.size.y;
    float x = uv.x * w - 0.5;
    float y = clamp(uv.y * h - 0.5, 0.0, h - 1.0);
    float x0 = floor(x);
    float y0 = floor(y);
    uint i0 = uint(mod(x0, w)) % uint(w);
    uint i1 = (i0 + 1u) % uint(w);
    uint j0 = uint(y0);
    uint j1 = min(j0 + 1u, uint(h) - 1u);
    vec3 top = mix(environment_texel(i0, j0), environment_texel(i1, j0), x - x0);
    vec3 bottom = mix(environment_texel(i0, j1), environment_texel(i1, j1), x - x0);
    return environment_rows.scale.x * mix(top, bottom, y - y0);
}

// What a camera ray that leaves the scene along d shows.
vec3 environment_light_background(vec3 d) {
    return environment_rows.background.w > 0.0 ? environment_light(d) : environment_rows.background.rgb;
}

// Texel (x, y)'s probability from the CDFs' differences, and its row's
// and column's CDF below it.
float environment_texel_probability(uint x, uint y, out float below_row, out float below_column) {
    uint row = y * uint(environment_rows.size.x);
    below_row = y > 0u ? environment_rows.marginal[y - 1u] : 0.0;
    below_column = x > 0u ? environment_texels.t[row + x - 1u].a : 0.0;
    return (environment_rows.marginal[y] - below_row) * (environment_texels.t[row + x].a - below_column);
}

// The solid-angle pdf of a texel probability p at polar angle sin theta.
float environment_solid_angle_pdf(float p, float sin_theta) {
    return sin_theta > 0.0 ? p * environment_rows.size.x * environment_rows.size.y / (2.0 * PI * PI * sin_theta) : 0.0;
}

// The pdf next-event estimation draws world direction d with.
float environment_light_pdf(vec3 d) {
    vec3 e = environment_source(d);
    vec2 uv = environment_uv(e);
    uint x = min(uint(uv.x * environment_rows.size.x), uint(environment_rows.size.x) - 1u);
    uint y = min(uint(uv.y * environment_rows.size.y), uint(environment_rows.size.y) - 1u);
    float below_row;
    float below_column;
    float p = environment_texel_probability(x, y, below_row, below_column);
    return environment_solid_angle_pdf(p, sqrt(max(1.0 - e.y * e.y, 0.0)));
}

// A world direction drawn from the distribution by the uniform numbers
// xi, and its pdf; false where it fell on a pole (pdf unbounded).
bool environment_light_sample(vec2 xi, out vec3 d, out float pdf) {
    uint w = uint(environment_rows.size.x);
    uint h = uint(environment_rows.size.y);
    // The first row, then column, whose CDF passes xi.
    uint lo = 0u;
    uint hi = h - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) / 2u;
        if (environment_rows.marginal[mid] <= xi.x) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    uint y = lo;
    uint row = y * w;
    lo = 0u;
    hi = w - 1u;
    while (lo < hi) {
        uint mid = (lo + hi) / 2u;
        if (environment_texels.t[row + mid].a <= xi.y) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    uint x = lo;
    float below_row;
    float below_column;
    float p = environment_texel_probability(x, y, below_row, below_column);
    if (p <= 0.0) {
        return false;
    }
    // Where xi fell inside the texel, uniform there.
    float fy = clamp((xi.x - below_row) / (environment_rows.marginal[y] - below_row), 0.0, 1.0);
    float fx = clamp((xi.y - below_column) / (environment_texels.t[row + x].a - below_column), 0.0, 1.0);
    float phi = ((float(x) + fx) / float(w) - 0.5) * 2.0 * PI;
    float theta = (float(y) + fy) / float(h) * PI;
    float sin_theta = sin(theta);
    d = environment_world(vec3(sin_theta * sin(phi), cos(theta), -sin_theta * cos(phi)));
    pdf = environment_solid_angle_pdf(p, sin_theta);
    return pdf > 0.0;
}
#endif
