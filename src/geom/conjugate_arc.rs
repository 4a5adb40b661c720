//! Ellipses and elliptic arcs in general position by recursive halving of
//! conjugate semi-axes (lecture section 15). The ellipse is the affine image
//! of the unit circle, x(θ) = s + u cos θ + v sin θ, with u, v conjugate
//! semi-axes (the images of two perpendicular radii). On the circle the
//! midpoint of the arc between radii v₀, v₁ spanning angle α is
//! (v₀ + v₁)/(2 cos(α/2)); the map is affine, so the same combination of
//! the images is on the ellipse. A quarter arc halved k times spans
//! π/2^(k+1), so its factor is a_k = 1/(2 cos(π/2^(k+2))) (the digest's
//! correction: the slide's 1/cos(π/2^(k+1)) is infinite at k = 0).
//!
//! A whole ellipse is four quarter arcs with exactly the lecture's factors;
//! an arc θ₀ → θ₁ is cut into the fewest equal pieces of at most a quarter
//! turn, of angle α, halved with 1/(2 cos(α/2^(k+1))) (the lecture's factors
//! when α = π/2). Halving stops at depth n or when the piece is close enough:
//! its chord's greatest distance from the arc, which is exactly the distance
//! of the arc's midpoint from the chord (there the tangent is parallel to
//! the chord, the circle's property kept by the affine map), is at most the
//! tolerance.
//!
//! Oracle: the tests below: every output vertex's affine preimage has unit
//! length to 1e-12, the greatest chord distance (measured by sampling the
//! ellipse) falls by 4 per level, the tolerance is met, and arcs start and
//! end where asked.

use glam::DVec2;
use std::f64::consts::{FRAC_PI_2, TAU};

/// An ellipse by its centre and two conjugate semi-axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    pub centre: DVec2,
    pub u: DVec2,
    pub v: DVec2,
}

impl Ellipse {
    /// The point at parameter angle `theta`: centre + u cos θ + v sin θ.
    pub fn point(&self, theta: f64) -> DVec2 {
        self.centre + self.u * theta.cos() + self.v * theta.sin()
    }
}

/// When halving stops: at `depth` levels, or earlier where a chord is
/// within `tolerance` of its arc (0: always `depth` levels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Flattening {
    pub depth: u32,
    pub tolerance: f64,
}

/// The polyline of the arc θ₀ → θ₁ (either direction), from `e.point(θ₀)`
/// to `e.point(θ₁)`; each piece of at most a quarter turn has at most
/// 2^depth segments.
pub fn arc(e: &Ellipse, theta0: f64, theta1: f64, flat: Flattening) -> Vec<DVec2> {
    let span = theta1 - theta0;
    let pieces = (span.abs() / FRAC_PI_2).ceil().max(1.0) as u32;
    let alpha = span / f64::from(pieces);
    let factors: Vec<f64> = (0..flat.depth).map(|k| 1.0 / (2.0 * (alpha / 2f64.powi(k as i32 + 1)).cos())).collect();
    let mut out = vec![e.point(theta0)];
    for i in 0..pieces {
        let v0 = e.point(theta0 + alpha * f64::from(i)) - e.centre;
        let v1 = e.point(theta0 + alpha * f64::from(i + 1)) - e.centre;
        halve(0, e.centre, v0, v1, &factors, flat.tolerance, &mut out);
    }
    out
}

/// The closed polyline of the whole ellipse, four quarter arcs from `u`,
/// its first vertex repeated at the end.
pub fn ellipse(e: &Ellipse, flat: Flattening) -> Vec<DVec2> {
    let mut out = arc(e, 0.0, TAU, flat);
    let first = out[0];
    *out.last_mut().unwrap() = first;
    out
}

/// The lecture's rEllipse: push the arc v0 → v1 about `s` after its first
/// point.
fn halve(k: usize, s: DVec2, v0: DVec2, v1: DVec2, factors: &[f64], tolerance: f64, out: &mut Vec<DVec2>) {
    if k == factors.len() {
        out.push(s + v1);
        return;
    }
    let v2 = factors[k] * (v0 + v1);
    if chord_distance(v0, v1, v2) <= tolerance {
        out.push(s + v1);
    } else {
        halve(k + 1, s, v0, v2, factors, tolerance, out);
        halve(k + 1, s, v2, v1, factors, tolerance, out);
    }
}

/// The distance of the arc's midpoint `m` from the chord v0 v1.
fn chord_distance(v0: DVec2, v1: DVec2, m: DVec2) -> f64 {
    let chord = v1 - v0;
    let len = chord.length();
    if len == 0.0 {
        (m - v0).length()
    } else {
        chord.perp_dot(m - v0).abs() / len
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DMat2;

    /// The affine preimage of `p` (u, v as columns).
    fn preimage(e: &Ellipse, p: DVec2) -> DVec2 {
        DMat2::from_cols(e.u, e.v).inverse() * (p - e.centre)
    }

    fn sample() -> Ellipse {
        // Conjugate but not perpendicular.
        Ellipse { centre: DVec2::new(3.0, -1.0), u: DVec2::new(5.0, 1.0), v: DVec2::new(1.5, 2.0) }
    }

    /// The greatest distance of the ellipse from the polyline's chords,
    /// by sampling each segment's arc at its preimage angles.
    fn max_chord_distance(e: &Ellipse, poly: &[DVec2]) -> f64 {
        let mut worst: f64 = 0.0;
        for w in poly.windows(2) {
            let (a, b) = (preimage(e, w[0]), preimage(e, w[1]));
            let (ta, mut tb) = (a.y.atan2(a.x), b.y.atan2(b.x));
            if tb < ta {
                tb += TAU;
            }
            let chord = w[1] - w[0];
            for i in 0..=256 {
                let p = e.point(ta + (tb - ta) * f64::from(i) / 256.0);
                worst = worst.max(chord.perp_dot(p - w[0]).abs() / chord.length());
            }
        }
        worst
    }

    #[test]
    fn every_vertex_is_on_the_ellipse() {
        let e = sample();
        for depth in 0..=8 {
            let poly = ellipse(&e, Flattening { depth, tolerance: 0.0 });
            assert_eq!(poly.len(), 4 * (1 << depth) + 1);
            assert_eq!(poly[0], poly[poly.len() - 1]);
            for p in &poly {
                assert!((preimage(&e, *p).length() - 1.0).abs() < 1e-12, "depth {depth}: {p} off the ellipse");
            }
        }
    }

    #[test]
    fn the_chord_distance_falls_as_four_to_the_minus_depth() {
        let e = sample();
        let d: Vec<f64> =
            (0..=9).map(|depth| max_chord_distance(&e, &ellipse(&e, Flattening { depth, tolerance: 0.0 }))).collect();
        let ratios: Vec<f64> = d.windows(2).map(|w| w[0] / w[1]).collect();
        println!("max chord distance by depth: {d:.3?}, ratios {ratios:.3?}");
        for n in 3..9 {
            let ratio = d[n] / d[n + 1];
            let slack = if n >= 5 { 0.01 } else { 0.2 };
            assert!((ratio - 4.0).abs() < slack, "depth {n} -> {}: ratio {ratio}", n + 1);
        }
    }

    #[test]
    fn the_tolerance_is_met_with_fewer_segments() {
        let e = sample();
        for tolerance in [0.3, 0.01, 1e-4] {
            let poly = ellipse(&e, Flattening { depth: 16, tolerance });
            assert!(max_chord_distance(&e, &poly) <= tolerance * (1.0 + 1e-9), "tolerance {tolerance}");
            assert!(poly.len() < 4 * (1 << 16), "tolerance {tolerance}: never stopped early");
        }
    }

    #[test]
    fn arcs_run_between_their_angles_in_order() {
        let e = sample();
        for (t0, t1) in [(0.3, 2.0), (1.0, -2.5), (-0.2, 5.9), (0.5, 0.5 + 1e-3)] {
            let poly = arc(&e, t0, t1, Flattening { depth: 5, tolerance: 0.0 });
            assert!((poly[0] - e.point(t0)).length() < 1e-12);
            assert!((poly[poly.len() - 1] - e.point(t1)).length() < 1e-12);
            // Preimage angles advance monotonically from t0 to t1.
            let mut last = t0;
            for p in &poly[1..] {
                let q = preimage(&e, *p);
                assert!((q.length() - 1.0).abs() < 1e-12);
                let mut t = q.y.atan2(q.x);
                // Unwrap next to the previous angle.
                t += TAU * ((last - t) / TAU).round();
                assert!((t - last) * (t1 - t0) > 0.0, "arc {t0} -> {t1} turns back");
                last = t;
            }
            assert!((last - t1).abs() < 1e-9);
        }
    }
}
