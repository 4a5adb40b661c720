#version 450
// One step of the Neumann series (lecture section 51.6): per element i,
// y = (G x)_i = sum over row i of G (CSR) of G_ij x_j, the irradiance from
// the macroelements' radiance; then L_new = L_e + c / pi * y (c the
// element's diffuse reflectance, rho = c / pi), and the step's residual
// max |L_new - L_old| by an atomic max on the bits of the non-negative
// float. With `irradiance` set, y itself is written instead (the lightmap's
// G A L_K, without D). G's entries come in pages of whole rows (each
// within the storage-buffer range): a dispatch per page, its columns and
// values bound, their offsets start[i] less the page's first.
// On lavapipe a step takes about 15 times a copy of G's bytes (`umbra bake`
// prints both): llvmpipe loads from storage buffers at per-invocation
// offsets one invocation at a time, with bounds checks, where the copy is a
// memcpy; the loop without its three loads takes an eighth of the time.
// Oracle: src/radiosity/solve.rs's CPU iteration.
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Start { uint start[]; } g_start;
layout(std430, set = 0, binding = 1) readonly buffer Column { uint column[]; } g_column;
layout(std430, set = 0, binding = 2) readonly buffer Value { float value[]; } g_value;
layout(std430, set = 0, binding = 3) readonly buffer Macro { vec4 x[]; } macro;
layout(std430, set = 0, binding = 4) readonly buffer Emitted { vec4 le[]; } emitted;
layout(std430, set = 0, binding = 5) readonly buffer Reflectance { vec4 c[]; } reflectance;
layout(std430, set = 0, binding = 6) readonly buffer Old { vec4 l[]; } old;
layout(std430, set = 0, binding = 7) writeonly buffer New { vec4 l[]; } new_radiance;
layout(std430, set = 0, binding = 8) buffer Residual { uint bits[]; } residual;
layout(push_constant) uniform Step {
    uvec4 page; // x: its first row, y: its rows, z: its first offset
    uvec4 step; // x: the iteration (residual slot), y: 1 to write irradiance
} p;
const float PI = 3.14159265358979323846;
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
    if (p.step.y == 1u) {
        new_radiance.l[i] = vec4(y, 1.0);
        return;
    }
    vec3 l = emitted.le[i].xyz + reflectance.c[i].xyz / PI * y;
    vec3 d = abs(l - old.l[i].xyz);
    new_radiance.l[i] = vec4(l, 1.0);
    atomicMax(residual.bits[p.step.x], floatBitsToUint(max(d.x, max(d.y, d.z))));
}
