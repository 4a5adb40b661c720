#version 450
// G's entries into place (lecture section 51.5, the final shader): one
// workgroup per row of the block copies the row's entries from its slots
// in the reduction's output to their CSR offsets, start[row] less the
// page's first offset, in the page's column and value arrays (a page is a
// run of whole rows within the device's storage-buffer range).
// Oracle: Matrix::read against the ray-cast rows, in tests/radiosity.rs.
#define PAIRS 4096u
layout(local_size_x = 256) in;
layout(std430, set = 0, binding = 0) readonly buffer Rows { uvec2 entry[]; } rows;
layout(std430, set = 0, binding = 1) readonly buffer Counts { uint count[]; } counts;
layout(std430, set = 0, binding = 2) readonly buffer Start { uint start[]; } g;
layout(std430, set = 0, binding = 3) writeonly buffer Column { uint column[]; } page_column;
layout(std430, set = 0, binding = 4) writeonly buffer Value { float value[]; } page_value;
layout(push_constant) uniform Block {
    uvec4 block; // x: the block's first row, y: the page's first offset
} p;

void main() {
    uint e = gl_WorkGroupID.x;
    uint at = g.start[p.block.x + e] - p.block.y;
    for (uint j = gl_LocalInvocationID.x; j < counts.count[e]; j += 256u) {
        uvec2 entry = rows.entry[e * PAIRS + j];
        page_column.column[at + j] = entry.x;
        page_value.value[at + j] = uintBitsToFloat(entry.y);
    }
}
