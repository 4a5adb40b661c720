#version 450
// Provisional macroelement ids (lecture section 51.3, GPU step 4): each
// used texel's checkerboard cell within its chart's rectangle, combined
// with the chart into one id ordered as (chart, cell x, cell y); unused
// texels get NONE, so the sort moves them to the end. Written as (id,
// texel) pairs for the sort, padded with NONE to its power of two.
// Oracle: elements::number_macroelements, through tests/radiosity.rs.
#define NONE 0xffffffffu
layout(local_size_x = 512) in;
layout(std430, set = 0, binding = 0) readonly buffer Charts { uint chart[]; } texels; // per texel, NONE if unused
layout(std430, set = 0, binding = 1) readonly buffer Rects {
    uvec4 rect[]; // per chart: x, y, cells a column, the id of its first cell
} charts;
layout(std430, set = 0, binding = 2) writeonly buffer Pairs { uvec2 pair[]; } pairs;
layout(push_constant) uniform Sizes {
    uvec4 sizes; // x: lightmap width, y: texels, z: pairs (a power of two), w: cell size in texels
} p;

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k >= p.sizes.z) {
        return;
    }
    uint c = k < p.sizes.y ? texels.chart[k] : NONE;
    uint id = NONE;
    if (c != NONE) {
        uvec4 r = charts.rect[c];
        uvec2 cell = (uvec2(k % p.sizes.x, k / p.sizes.x) - r.xy) / p.sizes.w;
        id = r.w + cell.x * r.z + cell.y;
    }
    pairs.pair[k] = uvec2(id, k);
}
