#version 450
// Stencil shadow volumes, the extrusion (lecture section 40), on the GPU:
// one invocation per caster triangle (src/geom/shadow_casters.rs, which
// also states the rule on the CPU for its tests). A triangle facing away
// from the light gives its part of the volume's caps: the near cap (the
// triangle itself, reversed so that the volume's outward side faces the
// light, and pulled a hair toward the light so that the dark side's own
// surface lies inside the volume) and the far cap (the triangle projected
// from the light to infinity: w = 0). Each of its edges whose neighbour
// faces the light is a silhouette edge and gives the quad swept from it to
// infinity. Every face is oriented outward from the volume, so that the
// stencil pass can count front and back faces. Triangles go to `vertex`,
// counted into the indirect draw's vertex count.
//
// Oracle: the ray-cast shadow test in src/reference/shadow.rs, through
// tests/shadows.rs.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Corners {
    vec4 corner[]; // three per triangle, counter-clockwise from outside; w = 1
};
layout(std430, set = 0, binding = 1) readonly buffer Across {
    uvec4 across[]; // per triangle, xyz: the triangle across edge k (corner k to k + 1)
};
layout(std430, set = 0, binding = 2) buffer Indirect {
    uint vertex_count; // VkDrawIndirectCommand, set to (0, 1, 0, 0) before
    uint instance_count;
    uint first_vertex;
    uint first_instance;
} indirect;
layout(std430, set = 0, binding = 3) writeonly buffer Volume {
    vec4 vertex[]; // at most 24 per caster triangle
};

layout(push_constant) uniform Extrude {
    vec4 light;     // w = 1: a point light's position; w = 0: the unit direction toward a directional light
    uvec4 triangles; // x: how many
} extrude;

// How far the near cap moves toward the light, as a fraction of the
// distance to a point light (metres for a directional one).
const float PULL = 1e-4;

// From the light through p (for a directional light, its direction).
vec3 away(vec3 p) {
    return p * extrude.light.w - extrude.light.xyz;
}

vec4 near(vec3 p) {
    return vec4(p - PULL * away(p), 1.0);
}

vec4 far(vec3 p) {
    return vec4(away(p), 0.0);
}

bool faces_light(uint t) {
    vec3 a = corner[3 * t].xyz;
    vec3 b = corner[3 * t + 1].xyz;
    vec3 c = corner[3 * t + 2].xyz;
    return dot(cross(b - a, c - a), extrude.light.xyz - a * extrude.light.w) > 0.0;
}

void main() {
    uint t = gl_GlobalInvocationID.x;
    if (t >= extrude.triangles.x || faces_light(t)) {
        return;
    }
    vec3 v[3] = vec3[3](corner[3 * t].xyz, corner[3 * t + 1].xyz, corner[3 * t + 2].xyz);
    bool silhouette[3];
    uint edges = 0u;
    for (uint k = 0u; k < 3u; ++k) {
        silhouette[k] = faces_light(across[t][k]);
        edges += uint(silhouette[k]);
    }
    uint at = atomicAdd(indirect.vertex_count, 6u + 6u * edges);
    vertex[at] = near(v[0]);
    vertex[at + 1u] = near(v[2]);
    vertex[at + 2u] = near(v[1]);
    vertex[at + 3u] = far(v[0]);
    vertex[at + 4u] = far(v[1]);
    vertex[at + 5u] = far(v[2]);
    at += 6u;
    for (uint k = 0u; k < 3u; ++k) {
        if (silhouette[k]) {
            vec3 p = v[k];
            vec3 q = v[(k + 1u) % 3u];
            vertex[at] = near(p);
            vertex[at + 1u] = near(q);
            vertex[at + 2u] = far(q);
            vertex[at + 3u] = near(p);
            vertex[at + 4u] = far(q);
            vertex[at + 5u] = far(p);
            at += 6u;
        }
    }
}
