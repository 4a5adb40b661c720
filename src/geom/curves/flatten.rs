//! Flattening a curve to a chord tolerance (lecture section 22): each span
//! between distinct knots is bisected, at least twice, until the curve at
//! the middle and at the quarters of every piece lies within the tolerance
//! (metres) of the piece's chord. The error measured is the distance of
//! p(t_mid) from the chord's midpoint and of p(t_quarter) from the chord,
//! which for a smooth curve bounds the chord's distance from the arc to
//! second order.
//!
//! Oracle: the tests (a circle's chords within the tolerance, more samples
//! for a smaller one).

use super::nurbs::Nurbs;
use glam::DVec3;

/// The deepest bisection of one span.
const MAX_DEPTH: u32 = 16;

fn distance_to_segment(p: DVec3, a: DVec3, b: DVec3) -> f64 {
    let ab = b - a;
    let l = ab.length_squared();
    let s = if l > 0.0 { ((p - a).dot(ab) / l).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * s)).length()
}

fn bisect(c: &Nurbs, t0: f64, t1: f64, tolerance: f64, depth: u32, out: &mut Vec<f64>) {
    let (a, b) = (c.point(t0), c.point(t1));
    let q = |f: f64| c.point(t0 + (t1 - t0) * f);
    let err = [q(0.25), q(0.5), q(0.75)].iter().map(|&p| distance_to_segment(p, a, b)).fold(0.0, f64::max);
    if depth < MAX_DEPTH && (depth < 2 || err > tolerance) {
        let tm = 0.5 * (t0 + t1);
        bisect(c, t0, tm, tolerance, depth + 1, out);
        bisect(c, tm, t1, tolerance, depth + 1, out);
    } else {
        out.push(t1);
    }
}

/// Increasing parameters from the domain's start to its end.
pub fn parameters(c: &Nurbs, tolerance: f64) -> Vec<f64> {
    let breaks = c.homogeneous().breakpoints();
    let mut out = vec![breaks[0]];
    for w in breaks.windows(2) {
        bisect(c, w[0], w[1], tolerance, 0, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::arcs::circle;

    #[test]
    fn a_circle_is_flattened_within_the_tolerance() {
        let c = circle(DVec3::ZERO, 1.0);
        let mut last = 0;
        for tol in [1e-2, 5e-3, 2.5e-3] {
            let t = parameters(&c, tol);
            let worst = t
                .windows(2)
                .map(|w| {
                    let (a, b) = (c.point(w[0]), c.point(w[1]));
                    1.0 - ((a + b) * 0.5).length()
                })
                .fold(0.0, f64::max);
            println!("circle r = 1, tolerance {tol}: {} samples, worst chord sagitta {worst:.2e}", t.len());
            assert!(worst <= tol && t.len() > last);
            last = t.len();
        }
    }
}
