// The photon map's hashed uniform grid (lecture section 57: photons
// stored for "all photons within r" queries), as src/raytrace/photons
// builds it: a photon's record, its cell (edge 2r, so a ball of radius r
// meets at most 2 x 2 x 2 cells) and that cell's bucket in a table of a
// power-of-two size. Included by photons_count.comp, photons_scatter.comp
// and photon_gather.glsl.
#ifndef UMBRA_PHOTON_GRID_GLSL
#define UMBRA_PHOTON_GRID_GLSL

struct Photon {
    vec4 position; // xyz; w: 1 stored, 0 no photon in this slot
    vec4 power;    // rgb: flux (W); w: its rank in its bucket, as bits (photons_count.comp)
    vec4 normal;   // xyz: the unit surface normal on the side it came from; w: its bucket, as bits
};

// The integer cell holding p, for cells of edge `cell`.
ivec3 photon_cell(vec3 p, float cell) {
    return ivec3(floor(p / cell));
}

// The bucket of cell c in a table of `table` (a power of two) buckets
// (Teschner et al.'s spatial hash, standard).
uint photon_bucket(ivec3 c, uint table) {
    uvec3 u = uvec3(c);
    return ((u.x * 73856093u) ^ (u.y * 19349663u) ^ (u.z * 83492791u)) & (table - 1u);
}
#endif
