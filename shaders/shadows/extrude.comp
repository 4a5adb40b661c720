#version 450
// Stencil shadow volumes, the extrusion (lecture section 40), on the GPU:
// one invocation per caster triangle (src/geom/shadow_casters.rs, which
// also states the rule on the CPU for its tests). A triangle facing away
// from the light gives its part of the volume's caps: the near cap (the
// triangle itself, reversed so that the volume's outward side faces the
// light, and moved just behind its face as the eye sees it (`behind`) so
// that the dark side's own surface lies inside the volume) and the far cap (the triangle projected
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
// the distance. Measured (tests/shadows.rs; disagreeing pixels): the
// teapot scene's 29701 pixels, 200 at 2 steps (faces fight their caps),
// 11 at 4, 9 at 8 and at 16; the coarse sphere's 11668, 5 at 2 and 4 at
// 4, 8 and 16. 8 keeps a margin from the fighting.
const float PUSH = 8.0;
const float DEPTH_STEP = 5.9604645e-8;

// From the light through p (for a directional light, its direction).
vec3 away(vec3 p) {
    return p * extrude.light.w - extrude.light.xyz;
}

// A cap's corner p moved PUSH depth-buffer steps away from the eye along
// its ray: the corner stays on its pixel, and depth alone puts the cap just
// behind its face. Only caps move: a silhouette quad keeps its edge where
// the face has it (the same line on screen as the cap's, so no pixel falls
// between them), for a quad moved back too would pass behind the points of
// a face the light grazes, whose wedge of shadow is thinner than the push.
vec4 behind(vec3 p) {
    vec3 to_eye = extrude.eye.xyz - p;
    float z = length(to_eye);
    return vec4(p - to_eye * (PUSH * DEPTH_STEP * z / extrude.eye.w), 1.0);
}

vec4 on_face(vec3 p) {
    return vec4(p, 1.0);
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
// cap, a quad swept from each edge, and the far cap. With the cap just
// behind the face (`behind`), a face seen from the light's side lies in
// front of its own volume (lit), and one seen from its dark side inside it
// (in its own shadow, as on a closed mesh's dark side).
void elementary_volume(uint t) {
    vec3 v[3] = vec3[3](corner[3 * t].xyz, corner[3 * t + 1].xyz, corner[3 * t + 2].xyz);
    if (!faces_light(t)) {
        v = vec3[3](v[0], v[2], v[1]);
    }
    uint at = atomicAdd(indirect.vertex_count, 24u);
    vertex[at] = behind(v[0]);
    vertex[at + 1u] = behind(v[1]);
    vertex[at + 2u] = behind(v[2]);
    vertex[at + 3u] = far(v[2]);
    vertex[at + 4u] = far(v[1]);
    vertex[at + 5u] = far(v[0]);
    at += 6u;
    for (uint k = 0u; k < 3u; ++k) {
        uint l = (k + 1u) % 3u;
        vertex[at] = on_face(v[l]);
        vertex[at + 1u] = on_face(v[k]);
        vertex[at + 2u] = far(v[k]);
        vertex[at + 3u] = on_face(v[l]);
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
    vertex[at] = behind(v[0]);
    vertex[at + 1u] = behind(v[2]);
    vertex[at + 2u] = behind(v[1]);
    vertex[at + 3u] = far(v[0]);
    vertex[at + 4u] = far(v[1]);
    vertex[at + 5u] = far(v[2]);
    at += 6u;
    for (uint k = 0u; k < 3u; ++k) {
        if (silhouette[k]) {
            vec3 p = v[k];
            vec3 q = v[(k + 1u) % 3u];
            vertex[at] = on_face(p);
            vertex[at + 1u] = on_face(q);
            vertex[at + 2u] = far(q);
            vertex[at + 3u] = on_face(p);
            vertex[at + 4u] = far(q);
            vertex[at + 5u] = far(p);
            at += 6u;
        }
    }
}
