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
// stencil pass can count front and back faces. A triangle of an open mesh
// cast face by face gives its own closed elementary volume instead.
// Triangles go to `vertex`, counted into the indirect draw's vertex count.
//
// Oracle: the ray-cast shadow test in src/reference/shadow.rs, through
// tests/shadows.rs.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Corners {
    vec4 corner[]; // three per triangle, counter-clockwise from outside; w = 1
};
layout(std430, set = 0, binding = 1) readonly buffer Across {
    uvec4 across[]; // per triangle, xyz: the triangle across edge k (corner k to k + 1), or OPEN
};
// A triangle of an open mesh cast face by face (OPEN in src/geom/shadow_casters.rs).
const uint OPEN = 0xffffffffu;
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
    vec4 eye;       // xyz: the camera's position; w: its near plane's distance
    uvec4 triangles; // x: how many
} extrude;

// How far the caps move along the ray from the eye, in steps of the depth
// buffer. Under the infinite-far projection a depth d = 1 - n / z just
// below 1 holds z to 2^-24 z^2 / n, so a step grows with the square of
// the distance. Moving along the eye's rays leaves every vertex on its
// pixel, so a cap covers exactly its face's pixels and only depth decides
// which of the two lies in front. Measured on the teapot scene
// (tests/shadows.rs; disagreeing pixels of 29701): 2 steps 199 (faces
// fight their caps), 4 steps 17, 8 steps 20, 16 steps 30 (shadow edges
// move); 8 keeps twice the margin from the fighting.
const float PUSH = 8.0;
const float DEPTH_STEP = 5.9604645e-8;

// From the light through p (for a directional light, its direction).
vec3 away(vec3 p) {
    return p * extrude.light.w - extrude.light.xyz;
}

// p moved toward the eye by `steps` depth-buffer steps (negative: away).
vec4 near(vec3 p, float steps) {
    vec3 to_eye = extrude.eye.xyz - p;
    float z = length(to_eye);
    return vec4(p + to_eye * (steps * DEPTH_STEP * z / extrude.eye.w), 1.0);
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

// A triangle of an open mesh: the lecture's elementary volume of the face
// alone, whichever way it faces. Oriented toward the light, it is the near
// cap, a quad swept from each edge, and the far cap. The cap moves a hair
// along the eye's rays: away from the eye when the face's front faces the
// light (so that its lit surface lies outside its own volume), toward the
// eye when it faces away (its surface is then in its own shadow, as on a
// closed mesh's dark side).
void elementary_volume(uint t) {
    vec3 v[3] = vec3[3](corner[3 * t].xyz, corner[3 * t + 1].xyz, corner[3 * t + 2].xyz);
    bool lit_side = faces_light(t);
    if (!lit_side) {
        v = vec3[3](v[0], v[2], v[1]);
    }
    float push = lit_side ? -PUSH : PUSH;
    vec4 cap[3] = vec4[3](near(v[0], push), near(v[1], push), near(v[2], push));
    uint at = atomicAdd(indirect.vertex_count, 24u);
    vertex[at] = cap[0];
    vertex[at + 1u] = cap[1];
    vertex[at + 2u] = cap[2];
    vertex[at + 3u] = far(v[2]);
    vertex[at + 4u] = far(v[1]);
    vertex[at + 5u] = far(v[0]);
    at += 6u;
    for (uint k = 0u; k < 3u; ++k) {
        uint l = (k + 1u) % 3u;
        vertex[at] = cap[l];
        vertex[at + 1u] = cap[k];
        vertex[at + 2u] = far(v[k]);
        vertex[at + 3u] = cap[l];
        vertex[at + 4u] = far(v[k]);
        vertex[at + 5u] = far(v[l]);
        at += 6u;
    }
}

void main() {
    uint t = gl_GlobalInvocationID.x;
    if (t >= extrude.triangles.x) {
        return;
    }
    if (across[t].x == OPEN) {
        elementary_volume(t);
        return;
    }
    if (faces_light(t)) {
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
    vertex[at] = near(v[0], PUSH);
    vertex[at + 1u] = near(v[2], PUSH);
    vertex[at + 2u] = near(v[1], PUSH);
    vertex[at + 3u] = far(v[0]);
    vertex[at + 4u] = far(v[1]);
    vertex[at + 5u] = far(v[2]);
    at += 6u;
    for (uint k = 0u; k < 3u; ++k) {
        if (silhouette[k]) {
            vec3 p = v[k];
            vec3 q = v[(k + 1u) % 3u];
            vertex[at] = near(p, PUSH);
            vertex[at + 1u] = near(q, PUSH);
            vertex[at + 2u] = far(q);
            vertex[at + 3u] = near(p, PUSH);
            vertex[at + 4u] = far(q);
            vertex[at + 5u] = far(p);
            at += 6u;
        }
    }
}
