// Cube-map faces as Vulkan orders and orients them (+x, -x, +y, -y, +z,
// -z; s to the right and t down on each face, in [-1, 1]), and the
// storage-buffer layout the environment's compute passes write before the
// copy into cube images (src/render/environment/): level after level,
// each face after face, rows top to bottom, one vec4 per texel.
#ifndef UMBRA_CUBE_GLSL
#define UMBRA_CUBE_GLSL

// The (unnormalised) direction through face point (s, t).
vec3 cube_direction(uint face, vec2 st) {
    float s = st.x;
    float t = st.y;
    switch (face) {
    case 0u: return vec3(1.0, -t, -s);
    case 1u: return vec3(-1.0, -t, s);
    case 2u: return vec3(s, 1.0, t);
    case 3u: return vec3(s, -1.0, -t);
    case 4u: return vec3(s, -t, 1.0);
    default: return vec3(-s, -t, -1.0);
    }
}

// The face point of texel `texel`'s centre on a face `size` texels wide.
vec2 cube_face_point(uvec2 texel, uint size) {
    return (vec2(texel) + 0.5) / float(size) * 2.0 - 1.0;
}

// The index of a texel in a level that starts at `offset` texels.
uint cube_index(uint offset, uint size, uvec3 texel) {
    return offset + (texel.z * size + texel.y) * size + texel.x;
}

// The solid angle of the texel at face point st: (4 / size^2) (1 + s^2 + t^2)^(-3/2)
// (DIGEST section 49).
float cube_texel_solid_angle(vec2 st, uint size) {
    float q = 1.0 + dot(st, st);
    return 4.0 / float(size * size) * inversesqrt(q) / q;
}

// The mip level of a cube `base_size` texels wide whose texels cover about
// `solid_angle` steradians (the level-0 texel covers (2 / base_size)^2).
float cube_lod(float solid_angle, uint base_size) {
    float texel = 4.0 / float(base_size * base_size);
    return max(0.5 * log2(solid_angle / texel), 0.0);
}

// The Householder reflection of the lecture (section 48) taking e3 to n:
// w = n + sgn(n_z) e3, H = I - 2 w w^T / (w^T w), H e3 = -sgn(n_z) n; the
// sign flipped back when n_z > 0 (the lecture's "if (Normal.z > 0) l = -l").
vec3 householder(vec3 n, vec3 l) {
    vec3 w = n;
    w.z += n.z > 0.0 ? 1.0 : -1.0;
    l -= w * (2.0 / dot(w, w) * dot(w, l));
    return n.z > 0.0 ? -l : l;
}
#endif
