#version 450
// G's entries into place (lecture section 51.5, the final shader): one
// workgroup per row of the block walks the element's `touched` words
// (reduce.comp), each invocation a run of them; a prefix sum of their bit
// counts over the workgroup (scan.glsl) places each touched column, in
// column order, at the row's CSR offset, start[row] less the page's first
// offset, in the page's column and value arrays (a page is a run of whole
// rows within the device's storage-buffer range), with its fixed-point sum
// as a float. It clears the words and sums it read, for the next block.
// Oracle: Matrix::read against the ray-cast rows, in tests/radiosity.rs.
#define THREADS 64u
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) buffer Dense { uint sum[]; } dense;
layout(std430, set = 0, binding = 1) buffer Touched { uint bits[]; } touched;
layout(std430, set = 0, binding = 2) readonly buffer Start { uint start[]; } g;
layout(std430, set = 0, binding = 3) writeonly buffer Column { uint column[]; } page_column;
layout(std430, set = 0, binding = 4) writeonly buffer Value { float value[]; } page_value;
layout(push_constant) uniform Block {
    uvec4 block; // x: the block's first row, y: the page's first offset, z: m, w: words per element
} p;
shared uint scan[2u * THREADS];
#define SCAN scan
#define SCAN_THREADS THREADS
#include "scan.glsl"
// The unit of reduce.comp's fixed-point sums.
const float UNIT = 1.0 / 1073741824.0;

void main() {
    uint e = gl_WorkGroupID.x;
    uint t = gl_LocalInvocationID.x;
    uint words = p.block.w;
    uint per = (words + THREADS - 1u) / THREADS;
    uint w0 = e * words + min(t * per, words);
    uint w1 = e * words + min((t + 1u) * per, words);
    uint mine = 0u;
    for (uint w = w0; w < w1; ++w) {
        mine += bitCount(touched.bits[w]);
    }
    uint at = g.start[p.block.x + e] - p.block.y + inclusive_scan(t, mine) - mine;
    uint row = e * p.block.z;
    for (uint w = w0; w < w1; ++w) {
        uint bits = touched.bits[w];
        touched.bits[w] = 0u;
        uint first = (w - e * words) * 32u;
        while (bits != 0u) {
            uint c = first + uint(findLSB(bits));
            bits &= bits - 1u;
            page_column.column[at] = c;
            page_value.value[at] = float(dense.sum[row + c]) * UNIT;
            dense.sum[row + c] = 0u;
            at += 1u;
        }
    }
}
