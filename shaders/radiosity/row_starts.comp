#version 450
// CSR row starts of G (lecture section 51.5): the block's row lengths,
// prefix-summed in one workgroup (scan.glsl), continue the starts of the
// rows before it: start[first + 1 + k] = start[first] + the lengths of
// rows 0..=k of the block. The total, start[first + n], goes to the host,
// which places the next block's rows. Oracle: Matrix::read against the
// ray-cast rows, in tests/radiosity.rs.
#define THREADS 1024u
layout(local_size_x = 1024) in;
layout(std430, set = 0, binding = 0) readonly buffer Counts { uint count[]; } counts;
layout(std430, set = 0, binding = 1) buffer Start { uint start[]; } g;
layout(std430, set = 0, binding = 2) writeonly buffer Total { uint total; } total;
layout(push_constant) uniform Block {
    uvec4 block; // x: the block's first row, y: its rows (at most THREADS)
} p;
shared uint scan[2u * THREADS];
#define SCAN scan
#define SCAN_THREADS THREADS
#include "scan.glsl"

void main() {
    uint t = gl_LocalInvocationID.x;
    uint first = p.block.x;
    uint end = inclusive_scan(t, t < p.block.y ? counts.count[t] : 0u);
    uint base = g.start[first];
    if (t < p.block.y) {
        g.start[first + 1u + t] = base + end;
    }
    if (t == THREADS - 1u) {
        total.total = base + end;
    }
}
