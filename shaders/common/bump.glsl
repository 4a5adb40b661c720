// Bump mapping on parametric surfaces (lecture section 56; src/scene/bump.rs).
// The surface p(u, v) is the teapot's Bezier patches, tessellated on the CPU
// on a dense (u, v) grid (naga has no tessellation stages): the vertex stage
// hands over p and (u, v) (TEXCOORD_0) and the unit normal n; p_u and p_v
// are the drawn triangle's partials, solved here from the screen
// derivatives of p and (u, v), then projected on n's tangent plane so that
// d = 0 gives n back (no facets). The displacement d is the normal slot's
// texture at q(u, v) (its UV map, affine: Dq its linear part), scaled by the
// material's height h (the normal scale's place); Dd by central differences
// one texel either side (textureOffset), so
//   p^_u = p_u + n h (Dd . Dq)_u,  p^_v = p_v + n h (Dd . Dq)_v,
//   n^ = normalize(p^_v x p^_u) (the teapot's outward order),
// and the side test: where <v, n> and <v, n^> differ in sign, n is kept.
// The Newton step (BUMP_CORRECTION): with A the view-projection and Q the
// first two clip coordinates, solve Q(A(p(u, v) + h d n - p(u0, v0))) = 0
// for the (u, v) whose displaced point the pixel sees, in one step from
// (u0, v0) with the equal-W assumption:
//   (u1, v1) = (u0, v0) - [Q(A p_u), Q(A p_v)]^-1 h d(q(u0, v0)) Q(A n).
// (The digest's f, Q(A(P(u0) + d N - P(u, v))), gives the opposite step,
// away from the point the pixel sees: with it tests/bump.rs measured the
// mean normal error up from 8.0 to 10.9 degrees, against 6.1 with this one.) Outside [0, 1]^2
// the step is skipped, clamped or wrapped (BUMP_OUTSIDE). d, Dd and every
// texture are then read at (u1, v1); p_u, p_v and n stay those of (u0, v0).
// Oracle: src/reference/bump.rs, a finely tessellated truly displaced
// teapot, ray cast (tests/bump.rs).
#ifndef UMBRA_BUMP_GLSL
#define UMBRA_BUMP_GLSL
// Model-code bits (src/scene/bump.rs).
#define BUMP_ON 32u
#define BUMP_CORRECTION 64u
#define BUMP_OUTSIDE(code) ((code >> 7) & 3u)
// The lighting model's own bits (MODEL_*, D_*, F_*: common/brdf.glsl).
#define BUMP_LIGHTING_BITS 31u
#define BUMP_SKIP 0u
#define BUMP_CLAMP 1u

// d at texture coordinates q and its gradient in q (untextured shaders
// have no displacement: zero). Read from level 0 of its mip chain: the
// differences are one level-0 texel apart (texel_size); at a coarser
// level, which trilinear and anisotropic filtering would pick, the offsets
// would reach 2^level texels and the gradient come out that much too steep.
#ifdef TEXTURED
#define DISPLACEMENT_AT(q, o) textureLodOffset(sampler2D(normal_texture, normal_sampler), q, 0.0, o).r
vec2 texel_size() {
    return 1.0 / vec2(textureSize(sampler2D(normal_texture, normal_sampler), 0));
}
#else
#define DISPLACEMENT_AT(q, o) 0.0
vec2 texel_size() {
    return vec2(1.0);
}
#endif

vec2 displacement_gradient(vec2 q) {
    float dx = DISPLACEMENT_AT(q, ivec2(1, 0)) - DISPLACEMENT_AT(q, ivec2(-1, 0));
    float dy = DISPLACEMENT_AT(q, ivec2(0, 1)) - DISPLACEMENT_AT(q, ivec2(0, -1));
    return vec2(dx, dy) / (2.0 * texel_size());
}

// The bumped shading normal (front side, before the back-face flip) for a
// fragment at world position p with unit normal n and coordinates uvs
// (xy: the patch's (u, v)); uvs comes back corrected when the code asks.
vec3 bumped_normal(vec3 p, vec3 n, inout vec4 uvs, uint code) {
    vec3 wx = dFdx(p);
    vec3 wy = dFdy(p);
    vec2 ux = dFdx(uvs.xy);
    vec2 uy = dFdy(uvs.xy);
    float det = ux.x * uy.y - uy.x * ux.y;
    if (abs(det) < 1e-20) {
        return n;
    }
    vec3 pu = (wx * uy.y - wy * ux.y) / det;
    vec3 pv = (wy * ux.x - wx * uy.x) / det;
    pu -= n * dot(n, pu);
    pv -= n * dot(n, pv);
    float h = material.params.z;
    if ((code & BUMP_CORRECTION) != 0u) {
        float d0 = DISPLACEMENT_AT(slot_uv(SLOT_normal, uvs), ivec2(0));
        mat2 df = mat2((draw.view_proj * vec4(pu, 0.0)).xy, (draw.view_proj * vec4(pv, 0.0)).xy);
        vec2 an = (draw.view_proj * vec4(n, 0.0)).xy;
        vec2 uv1 = uvs.xy - inverse(df) * (h * d0 * an);
        bool inside = all(greaterThanEqual(uv1, vec2(0.0))) && all(lessThanEqual(uv1, vec2(1.0)));
        uint outside = BUMP_OUTSIDE(code);
        vec2 fallback = outside == BUMP_SKIP ? uvs.xy : (outside == BUMP_CLAMP ? clamp(uv1, 0.0, 1.0) : fract(uv1));
        uvs.xy = inside ? uv1 : fallback;
    }
    // Dd . Dq: the gradient in q times the UV map's linear part (its rows).
    vec2 g = displacement_gradient(slot_uv(SLOT_normal, uvs));
    vec4 r0 = material.uv_map[2 * SLOT_normal];
    vec4 r1 = material.uv_map[2 * SLOT_normal + 1];
    vec2 duv = h * vec2(dot(g, vec2(r0.x, r1.x)), dot(g, vec2(r0.y, r1.y)));
    vec3 m = cross(pv + n * duv.y, pu + n * duv.x);
    // Oriented as n is: the unperturbed partials' cross product against n.
    vec3 nb = normalize(m) * sign(dot(cross(pv, pu), n));
    vec3 v = toward_viewer(draw.eye, p);
    return sign(dot(v, n)) == sign(dot(v, nb)) ? nb : n;
}
#endif
