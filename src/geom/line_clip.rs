//! Line-segment clipping (lecture section 18): Cohen–Sutherland and
//! Liang–Barsky against an axis-aligned rectangle, and Liang–Barsky against
//! any convex region given as half-spaces, in any dimension and in
//! homogeneous coordinates (clip space, before the divide, where linear
//! interpolation is exact). The hidden-line PNG cuts its segments to the
//! frame with `liang_barsky`.
//!
//! Cohen–Sutherland: a 4-bit outcode per endpoint (0 inside); reject when
//! the codes share a bit, accept when both are 0, otherwise move the outside
//! endpoint to the side named by its lowest bit and force that bit to 0 to
//! absorb round-off. The forced bits stay forced for that endpoint, so each
//! endpoint is cut at most four times and the loop always ends.
//!
//! Liang–Barsky: each boundary is p·t ≤ q on the parameter t of
//! p₀ + t(p₁ − p₀); `lb_test` is the slide's LBTest with the digest's
//! corrections: the parallel branch keeps the segment iff q ≥ 0, and p₁ is
//! updated before p₀. A half-space ⟨h, x⟩ ≥ 0 is the boundary
//! p = −⟨h, d⟩, q = ⟨h, x₀⟩.
//!
//! Oracle: the tests below: on random segments, the analytic answer (each
//! boundary's crossing solved on its own, the pieces between crossings kept
//! where their midpoint is inside) for both algorithms and for half-spaces in
//! 2D homogeneous coordinates and in 4D clip space; the two rectangle
//! algorithms agree; and the classic acceptance and rejection cases.

use glam::{DVec2, DVec3, DVec4};
use std::ops::{Add, Mul, Sub};

/// The closed rectangle min ≤ p ≤ max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub min: DVec2,
    pub max: DVec2,
}

const LEFT: u8 = 1;
const RIGHT: u8 = 2;
const BOTTOM: u8 = 4;
const TOP: u8 = 8;

fn outcode(p: DVec2, r: &Rect) -> u8 {
    let mut code = 0;
    if p.x < r.min.x {
        code |= LEFT;
    } else if p.x > r.max.x {
        code |= RIGHT;
    }
    if p.y < r.min.y {
        code |= BOTTOM;
    } else if p.y > r.max.y {
        code |= TOP;
    }
    code
}

/// The point where the segment from `a` (outside) to `b` meets the side
/// named by `bit`, that coordinate set exactly.
fn cut(a: DVec2, b: DVec2, bit: u8, r: &Rect) -> DVec2 {
    let d = b - a;
    match bit {
        LEFT | RIGHT => {
            let x = if bit == LEFT { r.min.x } else { r.max.x };
            DVec2::new(x, a.y + d.y * (x - a.x) / d.x)
        }
        _ => {
            let y = if bit == BOTTOM { r.min.y } else { r.max.y };
            DVec2::new(a.x + d.x * (y - a.y) / d.y, y)
        }
    }
}

/// Cohen–Sutherland: the part of the segment inside `r`, in its direction.
pub fn cohen_sutherland(p0: DVec2, p1: DVec2, r: &Rect) -> Option<(DVec2, DVec2)> {
    // (point, its code, the bits forced to 0 for it)
    let mut a = (p0, outcode(p0, r), 0u8);
    let mut b = (p1, outcode(p1, r), 0u8);
    let mut swapped = false;
    loop {
        if a.1 | b.1 == 0 {
            return Some(if swapped { (b.0, a.0) } else { (a.0, b.0) });
        }
        if a.1 & b.1 != 0 {
            return None;
        }
        if a.1 == 0 {
            std::mem::swap(&mut a, &mut b);
            swapped = !swapped;
        }
        let bit = a.1 & a.1.wrapping_neg();
        let p = cut(a.0, b.0, bit, r);
        let forced = a.2 | bit;
        a = (p, outcode(p, r) & !forced, forced);
    }
}

/// The lecture's LBTest: narrow [t.0, t.1] by the boundary p·t ≤ q; false
/// when nothing is left.
fn lb_test(p: f64, q: f64, t: &mut (f64, f64)) -> bool {
    if p < 0.0 {
        let r = q / p;
        if r > t.1 {
            return false;
        }
        if r > t.0 {
            t.0 = r;
        }
    } else if p > 0.0 {
        let r = q / p;
        if r < t.0 {
            return false;
        }
        if r < t.1 {
            t.1 = r;
        }
    } else {
        return q >= 0.0;
    }
    true
}

/// Liang–Barsky: the part of the segment inside `r`, in its direction.
pub fn liang_barsky(p0: DVec2, p1: DVec2, r: &Rect) -> Option<(DVec2, DVec2)> {
    let d = p1 - p0;
    let mut t = (0.0, 1.0);
    let boundaries = [(-d.x, p0.x - r.min.x), (d.x, r.max.x - p0.x), (-d.y, p0.y - r.min.y), (d.y, r.max.y - p0.y)];
    if !boundaries.iter().all(|&(p, q)| lb_test(p, q, &mut t)) {
        return None;
    }
    // p1 first: it is computed from the original p0.
    let q1 = if t.1 < 1.0 { p0 + d * t.1 } else { p1 };
    let q0 = if t.0 > 0.0 { p0 + d * t.0 } else { p0 };
    Some((q0, q1))
}

/// A point or plane in homogeneous coordinates: what the half-space clip
/// needs of a vector type.
pub trait Homogeneous: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {
    fn dot(self, other: Self) -> f64;
}

impl Homogeneous for DVec3 {
    fn dot(self, other: Self) -> f64 {
        DVec3::dot(self, other)
    }
}

impl Homogeneous for DVec4 {
    fn dot(self, other: Self) -> f64 {
        DVec4::dot(self, other)
    }
}

/// Liang–Barsky against the region where ⟨plane, x⟩ ≥ 0 for every plane:
/// the parameter interval [t₀, t₁] ⊆ [0, 1] of p₀ + t(p₁ − p₀) inside, or
/// None. The interval lets a caller interpolate vertex attributes.
pub fn clip_interval<V: Homogeneous>(p0: V, p1: V, planes: &[V]) -> Option<(f64, f64)> {
    let d = p1 - p0;
    let mut t = (0.0, 1.0);
    planes.iter().all(|&h| lb_test(-h.dot(d), h.dot(p0), &mut t)).then_some(t)
}

/// The part of the segment where ⟨plane, x⟩ ≥ 0 for every plane.
pub fn clip_segment_halfspaces<V: Homogeneous>(p0: V, p1: V, planes: &[V]) -> Option<(V, V)> {
    let (t0, t1) = clip_interval(p0, p1, planes)?;
    let d = p1 - p0;
    let q1 = if t1 < 1.0 { p0 + d * t1 } else { p1 };
    let q0 = if t0 > 0.0 { p0 + d * t0 } else { p0 };
    Some((q0, q1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_random::Lcg;

    /// The analytic answer: the parameters where the segment crosses each
    /// boundary (given as affine functions of t, inside where ≥ 0), solved
    /// one by one; of the pieces between them, those whose midpoint is
    /// inside; the region is convex, so they form one interval.
    fn analytic(boundaries: &[(f64, f64)]) -> Option<(f64, f64)> {
        // Each boundary: value(t) = c + s·t.
        let inside = |t: f64| boundaries.iter().all(|&(c, s)| c + s * t >= 0.0);
        let mut ts = vec![0.0, 1.0];
        ts.extend(boundaries.iter().filter(|b| b.1 != 0.0).map(|&(c, s)| -c / s).filter(|t| *t > 0.0 && *t < 1.0));
        ts.sort_by(f64::total_cmp);
        let kept: Vec<(f64, f64)> =
            ts.windows(2).filter(|w| w[1] > w[0] && inside(0.5 * (w[0] + w[1]))).map(|w| (w[0], w[1])).collect();
        Some((kept.first()?.0, kept.last()?.1))
    }

    fn rect_boundaries(p0: DVec2, p1: DVec2, r: &Rect) -> [(f64, f64); 4] {
        let d = p1 - p0;
        [(p0.x - r.min.x, d.x), (r.max.x - p0.x, -d.x), (p0.y - r.min.y, d.y), (r.max.y - p0.y, -d.y)]
    }

    const R: Rect = Rect { min: DVec2::new(-1.0, -0.5), max: DVec2::new(2.0, 1.5) };

    fn random_point(rng: &mut Lcg) -> DVec2 {
        // Some on the rectangle's lines, to exercise the parallel branch.
        let mut c = |lo: f64, hi: f64, sides: [f64; 2]| match rng.below(8) {
            0 => sides[0],
            1 => sides[1],
            _ => lo + (hi - lo) * rng.unit(),
        };
        DVec2::new(c(-3.0, 4.0, [R.min.x, R.max.x]), c(-2.5, 3.5, [R.min.y, R.max.y]))
    }

    /// Nothing, or a single point (to round-off).
    fn touch(a: Option<(DVec2, DVec2)>) -> bool {
        a.is_none_or(|(a, b)| (a - b).length() < 1e-9)
    }

    fn close(a: Option<(DVec2, DVec2)>, b: Option<(DVec2, DVec2)>) -> bool {
        match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => (a.0 - b.0).length() < 1e-9 && (a.1 - b.1).length() < 1e-9,
            _ => false,
        }
    }

    #[test]
    fn both_rectangle_clippers_give_the_analytic_intersection() {
        let mut rng = Lcg(18);
        let (mut accepted, mut rejected) = (0, 0);
        for _ in 0..5000 {
            let (p0, p1) = (random_point(&mut rng), random_point(&mut rng));
            let want =
                analytic(&rect_boundaries(p0, p1, &R)).map(|(t0, t1)| (p0 + (p1 - p0) * t0, p0 + (p1 - p0) * t1));
            // A segment touching the rectangle in one point (starting at a
            // corner and leaving it) is measure zero for the analytic pieces;
            // a clipper may keep that point, give or take round-off.
            let cs = cohen_sutherland(p0, p1, &R);
            let lb = liang_barsky(p0, p1, &R);
            if want.is_none() && cs.is_none() && lb.is_none() {
                rejected += 1;
                continue;
            }
            if touch(want) && touch(cs) && touch(lb) {
                continue;
            }
            assert!(close(cs, want), "Cohen–Sutherland {p0} → {p1}: {cs:?}, want {want:?}");
            assert!(close(lb, want), "Liang–Barsky {p0} → {p1}: {lb:?}, want {want:?}");
            assert!(close(cs, lb));
            accepted += 1;
        }
        assert!(accepted > 1000 && rejected > 1000, "{accepted} accepted, {rejected} rejected");
    }

    #[test]
    fn the_classic_cases() {
        let inside = (DVec2::new(0.0, 0.0), DVec2::new(1.5, 1.0));
        let one_side = (DVec2::new(-3.0, 0.0), DVec2::new(-2.0, 1.0));
        // Codes LEFT and TOP share no bit, yet the segment misses the
        // corner (−1, 1.5): Cohen–Sutherland must cut before rejecting.
        let past_corner = (DVec2::new(-2.0, 1.0), DVec2::new(0.0, 3.0));
        let through = (DVec2::new(-2.0, 0.5), DVec2::new(3.0, 0.5));
        let on_side = (DVec2::new(-2.0, 1.5), DVec2::new(3.0, 1.5));
        type Clip = fn(DVec2, DVec2, &Rect) -> Option<(DVec2, DVec2)>;
        for clip in [cohen_sutherland as Clip, liang_barsky] {
            assert_eq!(clip(inside.0, inside.1, &R), Some(inside), "unchanged inside");
            assert_eq!(clip(one_side.0, one_side.1, &R), None);
            assert_eq!(clip(past_corner.0, past_corner.1, &R), None);
            assert_eq!(clip(through.0, through.1, &R), Some((DVec2::new(-1.0, 0.5), DVec2::new(2.0, 0.5))));
            assert_eq!(clip(through.1, through.0, &R), Some((DVec2::new(2.0, 0.5), DVec2::new(-1.0, 0.5))));
            // On the boundary is inside (q ≥ 0 in the parallel branch).
            assert_eq!(clip(on_side.0, on_side.1, &R), Some((DVec2::new(-1.0, 1.5), DVec2::new(2.0, 1.5))));
            let point = DVec2::new(0.5, 0.5);
            assert_eq!(clip(point, point, &R), Some((point, point)));
        }
    }

    #[test]
    fn half_spaces_in_homogeneous_2d_match_the_rectangle() {
        let planes = [
            DVec3::new(1.0, 0.0, -R.min.x),
            DVec3::new(-1.0, 0.0, R.max.x),
            DVec3::new(0.0, 1.0, -R.min.y),
            DVec3::new(0.0, -1.0, R.max.y),
        ];
        let mut rng = Lcg(19);
        for _ in 0..2000 {
            let (p0, p1) = (random_point(&mut rng), random_point(&mut rng));
            // Homogeneous points with positive weights, powers of two so
            // that a point on a side stays exactly on it.
            let (w0, w1) = (2f64.powi(rng.below(5) as i32 - 2), 2f64.powi(rng.below(5) as i32 - 2));
            let got = clip_segment_halfspaces(p0.extend(1.0) * w0, p1.extend(1.0) * w1, &planes);
            let want = liang_barsky(p0, p1, &R);
            let got = got.map(|(a, b)| (a.truncate() / a.z, b.truncate() / b.z));
            if touch(got) && touch(want) {
                continue;
            }
            assert!(close(got, want), "{p0} → {p1}: {got:?}, want {want:?}");
        }
    }

    /// Vulkan's clip volume, −W ≤ X, Y ≤ W and 0 ≤ Z ≤ W, as five
    /// half-spaces, on segments whose W changes sign.
    #[test]
    fn half_spaces_in_4d_clip_space_give_the_analytic_interval() {
        let planes = [
            DVec4::new(1.0, 0.0, 0.0, 1.0),
            DVec4::new(-1.0, 0.0, 0.0, 1.0),
            DVec4::new(0.0, 1.0, 0.0, 1.0),
            DVec4::new(0.0, -1.0, 0.0, 1.0),
            DVec4::new(0.0, 0.0, 1.0, 0.0),
            DVec4::new(0.0, 0.0, -1.0, 1.0),
        ];
        let mut rng = Lcg(20);
        let mut kept = 0;
        for _ in 0..3000 {
            let mut point = || {
                DVec4::new(
                    rng.unit() * 4.0 - 2.0,
                    rng.unit() * 4.0 - 2.0,
                    rng.unit() * 3.0 - 1.0,
                    rng.unit() * 3.0 - 1.0,
                )
            };
            let (p0, p1) = (point(), point());
            let d = p1 - p0;
            let boundaries: Vec<(f64, f64)> = planes.iter().map(|h| (h.dot(p0), h.dot(d))).collect();
            let want = analytic(&boundaries);
            let got = clip_interval(p0, p1, &planes);
            match (got, want) {
                (Some(g), Some(w)) => {
                    assert!((g.0 - w.0).abs() < 1e-9 && (g.1 - w.1).abs() < 1e-9, "{p0} → {p1}: {g:?}, want {w:?}");
                    let (q0, q1) = clip_segment_halfspaces(p0, p1, &planes).unwrap();
                    assert!(planes.iter().all(|h| h.dot(q0) >= -1e-12 && h.dot(q1) >= -1e-12));
                    kept += 1;
                }
                (None, None) => {}
                (Some(g), None) => assert!(g.1 - g.0 < 1e-12, "{p0} → {p1}: kept {g:?}, want nothing"),
                (None, Some(w)) => panic!("{p0} → {p1}: rejected, want {w:?}"),
            }
        }
        assert!(kept > 300, "{kept} kept");
    }
}
