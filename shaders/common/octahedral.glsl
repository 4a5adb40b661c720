// Octahedral unit-vector encoding (the G-buffer's normal and scratch
// direction, two 16-bit SNORM channels each): project onto the octahedron
// |x| + |y| + |z| = 1 and fold the lower half over the upper. The CPU twin,
// and the measured error that chose it, are in src/geom/octahedral.rs.
#ifndef UMBRA_OCTAHEDRAL_GLSL
#define UMBRA_OCTAHEDRAL_GLSL
vec2 sign_not_zero(vec2 v) {
    return vec2(v.x >= 0.0 ? 1.0 : -1.0, v.y >= 0.0 ? 1.0 : -1.0);
}

vec2 oct_encode(vec3 n) {
    vec2 p = n.xy / (abs(n.x) + abs(n.y) + abs(n.z));
    return n.z >= 0.0 ? p : (1.0 - abs(p.yx)) * sign_not_zero(p);
}

vec3 oct_decode(vec2 e) {
    vec3 n = vec3(e, 1.0 - abs(e.x) - abs(e.y));
    float t = max(-n.z, 0.0);
    n.xy -= t * sign_not_zero(n.xy);
    return normalize(n);
}
#endif
