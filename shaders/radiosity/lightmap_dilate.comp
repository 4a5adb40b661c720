#version 450
// Dilation (lecture section 51.6): an unused texel next to used ones is
// defined (A = 1) so that bilinear filtering never reads an undefined
// texel; one ring, which the charts' gutter leaves room for. It takes the
// mean, over its used 8-neighbours b, of the chart's field extrapolated
// linearly along the direction from the texel to b: 2 b - i with i the
// texel beyond b (when i is used too; b itself otherwise), each channel
// at least 0. So a lookup between a chart's border texel and the ring
// follows the field's slope out to the chart's edge instead of holding
// the border element's value: where irradiance falls towards a concave
// edge (a room's corners), a constant ring left a bright band along it.
// Neighbours are summed in the CPU's order.
// Oracle: bake::lightmap on the CPU (tests/radiosity.rs), and the edge
// band against the path-traced truth (tests/radiosity_truth.rs).
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) readonly buffer Texels { vec4 texel[]; } texels;
layout(std430, set = 0, binding = 1) writeonly buffer Dilated { vec4 texel[]; } dilated;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: width, y: height
} p;
const ivec2 NEIGHBOURS[8] = ivec2[8](ivec2(-1, -1), ivec2(0, -1), ivec2(1, -1), ivec2(-1, 0), ivec2(1, 0),
                                     ivec2(-1, 1), ivec2(0, 1), ivec2(1, 1));

bool inside(ivec2 n, ivec2 size) {
    return all(greaterThanEqual(n, ivec2(0))) && all(lessThan(n, size));
}

void main() {
    ivec2 size = ivec2(p.sizes.xy);
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.x * p.sizes.y) {
        return;
    }
    ivec2 at = ivec2(k % p.sizes.x, k / p.sizes.x);
    vec4 t = texels.texel[k];
    if (t.w == 1.0) {
        dilated.texel[k] = t;
        return;
    }
    vec3 sum = vec3(0.0);
    uint count = 0u;
    for (int j = 0; j < 8; ++j) {
        ivec2 n = at + NEIGHBOURS[j];
        if (inside(n, size)) {
            vec4 b = texels.texel[n.y * size.x + n.x];
            if (b.w == 1.0) {
                ivec2 beyond = n + NEIGHBOURS[j];
                vec4 i = inside(beyond, size) ? texels.texel[beyond.y * size.x + beyond.x] : vec4(0.0);
                sum += i.w == 1.0 ? max(2.0 * b.xyz - i.xyz, vec3(0.0)) : b.xyz;
                count += 1u;
            }
        }
    }
    dilated.texel[k] = count > 0u ? vec4(sum / float(count), 1.0) : vec4(0.0);
}
