#version 450
// Forward Lambert (lecture section 41): L = Le + rho * La + sum_i rho/pi * E_i,
// with E_i the irradiance of light i. Oracle: src/reference/raycast.rs.
#include "lights.glsl"
layout(location = 0) in vec3 v_world;
layout(location = 1) in vec3 v_normal;
layout(location = 2) flat in vec3 v_albedo;
layout(location = 3) flat in vec3 v_emission;
layout(location = 0) out vec4 radiance;
void main() {
    vec3 n = normalize(v_normal);
    vec3 rho = v_albedo;
    vec3 L = v_emission + rho * lights.ambient.rgb;
    for (uint i = 0; i < lights.count.x; ++i) {
        L += rho / PI * light_irradiance(i, v_world, n);
    }
    radiance = vec4(L, 1.0);
}
