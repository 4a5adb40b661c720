// The end of a step of the Neumann series, shared by gather.glsl (CSR),
// gather_packets.glsl (packets) and gather_blocks.comp (row blocks):
// bindings 4 to 8 and the push constants of all, and finish(i, y): L_new = L_e + c / pi * y for element i (c its
// diffuse reflectance, rho = c / pi), and the step's residual
// max |L_new - L_old| by an atomic max on the bits of the non-negative
// float; with `irradiance` set, y itself is written instead (the
// lightmap's G A L_K, without D).
// Oracle: src/radiosity/solve.rs's CPU iteration (tests/radiosity.rs).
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
void finish(uint i, vec3 y) {
    if (p.step.y == 1u) {
        new_radiance.l[i] = vec4(y, 1.0);
        return;
    }
    vec3 l = emitted.le[i].xyz + reflectance.c[i].xyz / PI * y;
    vec3 d = abs(l - old.l[i].xyz);
    new_radiance.l[i] = vec4(l, 1.0);
    atomicMax(residual.bits[p.step.x], floatBitsToUint(max(d.x, max(d.y, d.z))));
}
