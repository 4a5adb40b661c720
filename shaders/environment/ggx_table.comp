#version 450
// glTF's split-sum table over (cos theta_v, roughness): the directional
// albedo of its specular lobe F D V <n,l> split by Schlick's F into
// E = F0 A + B, A = integral of (1 - (1 - <v,h>)^5) D V <n,l>,
// B = integral of (1 - <v,h>)^5 D V <n,l> (the UE4 form of section 50's
// split sum; D and V as common/brdf.glsl's metallic_roughness, alpha =
// max(roughness, MIN_ROUGHNESS)^2). The half vector is sampled by the
// inverse of D <n,h>'s distribution on a stratified n x n grid (the
// strata crowded toward the tail), so narrow lobes get every sample. Texel (i, j): cos theta_v = (i + 1/2) / w,
// roughness = (j + 1/2) / h. Oracle: reference/ibl.rs's ggx_scale_bias in
// f64, in tests/ibl.rs.
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, set = 0, binding = 0) writeonly buffer Table { vec4 texel[]; } table;
layout(push_constant) uniform Params {
    uvec4 sizes; // x, y: the table's width and height, z: n
} p;

#define PI 3.14159265358979
#define MIN_ROUGHNESS 0.03

void main() {
    uvec2 t = gl_GlobalInvocationID.xy;
    if (t.x >= p.sizes.x || t.y >= p.sizes.y) {
        return;
    }
    float cv = (float(t.x) + 0.5) / float(p.sizes.x);
    float roughness = max((float(t.y) + 0.5) / float(p.sizes.y), MIN_ROUGHNESS);
    float alpha = roughness * roughness;
    float a2 = alpha * alpha;
    vec3 v = vec3(sqrt(1.0 - cv * cv), 0.0, cv);
    uint n = p.sizes.z;
    vec2 sum = vec2(0.0);
    for (uint j = 0u; j < n; ++j) {
        // xi = 1 - (1 - u)^2, weight 2 (1 - u): strata crowd toward xi = 1,
        // the distribution's tail (h far from n), which grazing views reach.
        float u = (float(j) + 0.5) / float(n);
        float xi = 1.0 - (1.0 - u) * (1.0 - u);
        float stratum = 2.0 * (1.0 - u);
        float ch = sqrt((1.0 - xi) / (1.0 + (a2 - 1.0) * xi));
        float sh = sqrt(1.0 - ch * ch);
        // One row at a time, then into the total: fewer float roundings
        // of a small term into a large sum.
        vec2 row = vec2(0.0);
        for (uint i = 0u; i < n; ++i) {
            float phi = 2.0 * PI * (float(i) + 0.5) / float(n);
            vec3 h = vec3(sh * cos(phi), sh * sin(phi), ch);
            float vh = dot(v, h);
            vec3 l = 2.0 * vh * h - v;
            float cl = l.z;
            if (cl > 0.0 && vh > 0.0) {
                float visibility = 0.5 / (cl * sqrt(cv * cv * (1.0 - a2) + a2) + cv * sqrt(cl * cl * (1.0 - a2) + a2));
                // f / F <n,l> / pdf(l), pdf(l) = D <n,h> / (4 <v,h>).
                float w = 4.0 * visibility * cl * vh / ch;
                float fc = pow(1.0 - vh, 5.0);
                row += vec2(1.0 - fc, fc) * (w * stratum);
            }
        }
        sum += row;
    }
    table.texel[t.y * p.sizes.x + t.x] = vec4(sum / float(n * n), 0.0, 1.0);
}
