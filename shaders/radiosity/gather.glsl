// One step of the Neumann series (lecture section 51.6): per element i,
// y = (G x)_i = sum over row i of G (CSR) of G_ij x_j, the irradiance from
// the macroelements' radiance; then L_new = L_e + c / pi * y (c the
// element's diffuse reflectance, rho = c / pi), and the step's residual
// max |L_new - L_old| by an atomic max on the bits of the non-negative
// float. With `irradiance` set, y itself is written instead (the lightmap's
// G A L_K, without D). G's entries come in pages of whole rows (each
// within the storage-buffer range): a dispatch per page, its columns and
// values bound, their offsets start[i] less the page's first.
// Two variants: gather.comp reads x from a storage buffer, and
// gather_uniform.comp, where x has at most UNIFORM_X macroelements, from a
// uniform block. The second is what makes a step fast on lavapipe: there a
// storage-buffer load at a per-invocation offset is a loop over the
// invocations, one scalar load (and bounds check) per component each,
// where a uniform block's is one vector gather; x's three components are
// three of the five loads of an entry. `umbra bake` prints a step's time
// against a copy of G's bytes. The bake reads G in row blocks instead
// (gather_blocks.comp, 4 to 5 times faster here: benches/solve.rs), or
// in packets (gather_packets.comp); this CSR gather is the packets'
// fallback past 65536 macroelements and the bench's baseline.
// Oracle: src/radiosity/solve.rs's CPU iteration.
// UNIFORM_X: solve.rs's UNIFORM_X (64 KiB of vec4, a uniform block's
// range on the devices that allow it).
#define UNIFORM_X 4096
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Start { uint start[]; } g_start;
layout(std430, set = 0, binding = 1) readonly buffer Column { uint column[]; } g_column;
layout(std430, set = 0, binding = 2) readonly buffer Value { float value[]; } g_value;
#ifdef X_IN_UNIFORMS
layout(std140, set = 0, binding = 3) uniform Macro { vec4 x[UNIFORM_X]; } macro;
#else
layout(std430, set = 0, binding = 3) readonly buffer Macro { vec4 x[]; } macro;
#endif
#include "gather_step.glsl"
void main() {
    if (gl_GlobalInvocationID.x >= p.page.y) {
        return;
    }
    uint i = p.page.x + gl_GlobalInvocationID.x;
    vec3 y = vec3(0.0);
    uint end = g_start.start[i + 1u] - p.page.z;
    for (uint k = g_start.start[i] - p.page.z; k < end; ++k) {
        y += g_value.value[k] * macro.x[g_column.column[k]].xyz;
    }
    finish(i, y);
}
