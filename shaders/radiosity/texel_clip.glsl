// A lightmap texel's square clipped against a counter-clockwise triangle
// (Sutherland–Hodgman, lecture section 19; src/geom/polygon.rs is the
// CPU's): the piece's area in texels and its centroid. The triangle's
// vertices come as whole texels and fractions (vec4: xy whole, zw
// fraction) and the piece is computed relative to the texel, so that f32
// keeps a vertex d texels away to about ulp(d) / 2 (1e-7 of a texel for
// the vertices at the texel, whose position matters most). `precise`
// (NoContraction, in every function: glslang does not carry it into
// callees): every shader that includes this computes the same bits for the
// same piece (coverage.frag's largest piece is found again by
// best_triangle.frag).
float cross2(vec2 u, vec2 v) {
    precise float r = u.x * v.y - u.y * v.x;
    return r;
}

// Vertex `v` (whole, fraction) relative to texel `texel`'s corner.
vec2 near(vec4 v, vec2 texel) {
    precise vec2 r = (v.xy - texel) + v.zw;
    return r;
}

void clip_texel(vec2 texel, vec4 whole_a, vec4 whole_b, vec4 whole_c, out float area, out vec2 middle) {
    vec2 triangle[3] = vec2[3](near(whole_a, texel), near(whole_b, texel), near(whole_c, texel));
    // A square clipped by three half-planes has at most 7 corners; rounding
    // on a sliver can add a few more, which the guards keep in bounds.
    vec2 piece[16];
    piece[0] = vec2(0.0, 0.0);
    piece[1] = vec2(1.0, 0.0);
    piece[2] = vec2(1.0, 1.0);
    piece[3] = vec2(0.0, 1.0);
    uint count = 4u;
    for (uint e = 0u; e < 3u; ++e) {
        vec2 from = triangle[e];
        vec2 along = triangle[(e + 1u) % 3u] - from;
        vec2 next[16];
        uint n = 0u;
        for (uint j = 0u; j < count; ++j) {
            vec2 p = piece[j];
            vec2 q = piece[(j + 1u) % count];
            precise float dp = cross2(along, p - from);
            precise float dq = cross2(along, q - from);
            if ((dp >= 0.0) != (dq >= 0.0) && n < 16u) {
                precise vec2 crossing = p + (q - p) * (dp / (dp - dq));
                next[n] = crossing;
                n += 1u;
            }
            if (dq >= 0.0 && n < 16u) {
                next[n] = q;
                n += 1u;
            }
        }
        piece = next;
        count = n;
    }
    precise float twice = 0.0;
    precise vec2 sum = vec2(0.0);
    for (uint j = 0u; j < count; ++j) {
        vec2 p = piece[j];
        vec2 q = piece[(j + 1u) % count];
        precise float w = cross2(p, q);
        twice += w;
        sum += (p + q) * w;
    }
    area = 0.5 * twice;
    // Relative to the texel.
    middle = twice > 0.0 ? sum / (3.0 * twice) : vec2(0.5);
}
