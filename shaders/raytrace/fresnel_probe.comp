#version 450
// The ray tracer's dielectric surface (dielectric.glsl) evaluated for
// given rays, so that tests/raytrace.rs checks the shader's own Fresnel:
// per case (from, into, incidence angle in radians), the reflected and
// transmitted weights, whether it refracts, and the refracted direction's
// sine (Snell: from sin(theta1) = into sin(theta2)). Incidence in the
// x-y plane on the surface y = 0 from above.
#include "dielectric.glsl"
layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 0) readonly buffer Cases { vec4 c[]; } cases;
layout(std430, set = 0, binding = 1) writeonly buffer Results { vec4 r[]; } results;
layout(push_constant) uniform Probe {
    uint count;
} probe;
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= probe.count) {
        return;
    }
    vec4 c = cases.c[i];
    vec3 d = vec3(sin(c.z), -cos(c.z), 0.0);
    vec3 t;
    vec2 w = dielectric_split(d, vec3(0.0, 1.0, 0.0), c.x, c.y, t);
    results.r[i] = vec4(w, w.y > 0.0 ? 1.0 : 0.0, t.x);
}
