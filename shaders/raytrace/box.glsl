// Ray against an axis-aligned box by slabs (DIGEST section 62): the
// bounding-box pre-test of csg.glsl's solids and bezier.glsl's patches,
// the twin of src/raytrace/slabs.rs.
#ifndef UMBRA_BOX_GLSL
#define UMBRA_BOX_GLSL

// Whether o + t d meets [lo, hi] for some t in [t_min, t_max]; an empty
// box (lo > hi on some axis: the tracers' dummy records) meets nothing.
bool ray_box(vec3 lo, vec3 hi, vec3 o, vec3 d, float t_min, float t_max) {
    if (any(greaterThan(lo, hi))) {
        return false;
    }
    float near = t_min, far = t_max;
    for (uint k = 0u; k < 3u; ++k) {
        if (d[k] == 0.0) {
            if (o[k] < lo[k] || o[k] > hi[k]) {
                return false;
            }
            continue;
        }
        float a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
        near = max(near, min(a, b));
        far = min(far, max(a, b));
    }
    return near <= far;
}

#endif
