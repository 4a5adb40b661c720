//! Ray against an axis-aligned box by slabs (DIGEST section 62), in f64:
//! the bounding-box pre-test of the CSG solids and Bézier patches.
//!
//! Oracle: their tests (a box test that missed would lose hits the
//! analytic and tessellated answers have).

use glam::DVec3;

/// Whether o + t d meets the box [lo, hi] for some t in [t_min, t_max];
/// an empty box (lo > hi on some axis) meets nothing.
pub fn box_hit(lo: DVec3, hi: DVec3, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
    if lo.cmpgt(hi).any() {
        return false;
    }
    let (mut near, mut far) = (t_min, t_max);
    for k in 0..3 {
        if d[k] == 0.0 {
            if o[k] < lo[k] || o[k] > hi[k] {
                return false;
            }
            continue;
        }
        let (a, b) = ((lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]);
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    near <= far
}
