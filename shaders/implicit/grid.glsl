// The sampled grid of an implicit surface (lecture sections 67-68), as
// src/geom/implicit/mod.rs stores it: oriented samples, negative inside, at
// the corners of a grid, x fastest; an edge id is kinds * corner + kind, the
// kinds' steps those of geom/implicit/table.rs's KIND_STEPS. The includer
// binds the samples at binding 0. Oracle: tests/implicit.rs.
layout(std430, set = 0, binding = 0) readonly buffer Samples { float s[]; } samples;
layout(push_constant) uniform Grid {
    uvec4 points; // xyz: corners per axis, w: edge kinds per corner (3 or 7)
    uvec4 table;  // x: u32s per case in the table (geom's table::ROW)
    vec4 origin;
    vec4 spacing;
} p;

const uvec3 KIND_STEPS[7] = uvec3[7](uvec3(1, 0, 0), uvec3(0, 1, 0), uvec3(0, 0, 1), uvec3(1, 1, 0),
                                     uvec3(0, 1, 1), uvec3(1, 0, 1), uvec3(1, 1, 1));

uint corner_index(uvec3 q) {
    return q.x + p.points.x * (q.y + p.points.y * q.z);
}

float sample_at(uvec3 q) {
    return samples.s[corner_index(q)];
}

// Whether edge `kind` of corner `a` stays in the grid and changes sign.
bool crosses(uvec3 a, uint kind) {
    uvec3 b = a + KIND_STEPS[kind];
    if (any(greaterThanEqual(b, p.points.xyz))) {
        return false;
    }
    return (sample_at(a) < 0.0) != (sample_at(b) < 0.0);
}

// Central differences, one-sided on the grid's faces.
vec3 gradient(uvec3 q) {
    vec3 g;
    for (int a = 0; a < 3; a++) {
        uvec3 lo = q, hi = q;
        lo[a] = q[a] > 0u ? q[a] - 1u : 0u;
        hi[a] = min(q[a] + 1u, p.points[a] - 1u);
        g[a] = (sample_at(hi) - sample_at(lo)) / (float(hi[a] - lo[a]) * p.spacing[a]);
    }
    return g;
}

// A cell's sign case: bit c set when corner c (bit 0 +x, 1 +y, 2 +z) is inside.
uint cell_case(uvec3 cell) {
    uint c = 0u;
    for (uint k = 0u; k < 8u; k++) {
        uvec3 q = cell + uvec3(k & 1u, (k >> 1) & 1u, (k >> 2) & 1u);
        c |= sample_at(q) < 0.0 ? 1u << k : 0u;
    }
    return c;
}
