#version 450
// Dilation (lecture section 51.6): an unused texel next to used ones takes
// the mean of its used 8-neighbours (A = 1), so that bilinear filtering
// never reads an undefined texel; one ring, which the charts' gutter
// leaves room for. Neighbours are summed in the CPU's order.
// Oracle: bake::lightmap on the CPU (tests/radiosity.rs).
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) readonly buffer Texels { vec4 texel[]; } texels;
layout(std430, set = 0, binding = 1) writeonly buffer Dilated { vec4 texel[]; } dilated;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: width, y: height
} p;
const ivec2 NEIGHBOURS[8] = ivec2[8](ivec2(-1, -1), ivec2(0, -1), ivec2(1, -1), ivec2(-1, 0), ivec2(1, 0),
                                     ivec2(-1, 1), ivec2(0, 1), ivec2(1, 1));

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
        if (all(greaterThanEqual(n, ivec2(0))) && all(lessThan(n, size))) {
            vec4 u = texels.texel[n.y * size.x + n.x];
            if (u.w == 1.0) {
                sum += u.xyz;
                count += 1u;
            }
        }
    }
    dilated.texel[k] = count > 0u ? vec4(sum / float(count), 1.0) : vec4(0.0);
}
