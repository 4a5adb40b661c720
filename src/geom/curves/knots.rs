//! Boehm knot insertion (lecture section 24) and what it builds: clamping
//! an unclamped curve's ends, Bézier extraction (every inner knot raised to
//! multiplicity n) and degree elevation of a B-spline (each Bézier piece
//! elevated as in section 22; the inner knots then have multiplicity
//! n + 1 in degree n + 1, the same curve). None of them changes the curve.
//!
//! Oracle: the tests re-evaluate the curve by de Boor before and after
//! (1e-12), on clamped and unclamped knots, and check the insertion-order
//! independence the lecture states.

use super::bspline::BSpline;
use super::CurveError;
use crate::geom::bezier::{elevate as elevate_bezier, Point};

/// The curve with one more knot at t in [u_n, u_(N-n)), whose multiplicity
/// must stay at most n (new points: d'_i = d_i for i <= k-n, (1-a_i)
/// d_(i-1) + a_i d_i with a_i = (t-u_i)/(u_(i+n)-u_i) for k-n+1 <= i <= k-r,
/// d_(i-1) for i >= k-r+1).
pub fn insert_knot<P: Point>(s: &BSpline<P>, t: f64) -> Result<BSpline<P>, CurveError> {
    let (n, u, d) = (s.degree(), s.knots(), s.points());
    let (a, b) = s.domain();
    let r = u.iter().filter(|&&x| x == t).count();
    if !(a <= t && t < b) || r >= n {
        return Err(CurveError::Insert(t));
    }
    let k = (0..u.len()).rev().find(|&k| u[k] <= t).expect("t is at least u_n");
    let mut points = Vec::with_capacity(d.len() + 1);
    for i in 0..=d.len() {
        points.push(if i + n <= k {
            d[i]
        } else if i + r <= k {
            let alpha = (t - u[i]) / (u[i + n] - u[i]);
            d[i - 1] * (1.0 - alpha) + d[i] * alpha
        } else {
            d[i - 1]
        });
    }
    let mut knots = u.to_vec();
    knots.insert(k + 1, t);
    Ok(BSpline::from_parts(n, knots, points))
}

/// Insert t until it has multiplicity `target` (at most n).
fn raise<P: Point>(mut s: BSpline<P>, t: f64, target: usize) -> BSpline<P> {
    while s.knots().iter().filter(|&&x| x == t).count() < target {
        s = insert_knot(&s, t).expect("inner knot below multiplicity n");
    }
    s
}

/// Clamp the start: raise u_n to multiplicity n, then drop the points and
/// knots before it, so that s(u_n) = d_0 and the first n + 1 knots are u_n.
fn clamp_start<P: Point>(s: BSpline<P>) -> BSpline<P> {
    let n = s.degree();
    let a = s.domain().0;
    let s = raise(s, a, n);
    let first = s.knots().iter().position(|&x| x == a).expect("a is a knot");
    // u_(first..first+n) = a, so s(a) = d_(first-1) when first >= 1.
    let drop = first.saturating_sub(1);
    let mut knots = s.knots()[drop..].to_vec();
    knots[0] = a;
    BSpline::from_parts(n, knots, s.points()[drop..].to_vec())
}

/// The same curve with clamped ends (multiplicity n + 1 at both).
pub fn clamped<P: Point>(s: &BSpline<P>) -> BSpline<P> {
    clamp_start(clamp_start(s.clone()).reversed()).reversed()
}

/// Clamped, with every inner knot of multiplicity n: consecutive groups
/// of n + 1 points (sharing their ends) are the Bézier pieces.
pub fn bezier_pieces<P: Point>(s: &BSpline<P>) -> BSpline<P> {
    let mut c = clamped(s);
    let n = c.degree();
    let breaks = c.breakpoints();
    for &t in &breaks[1..breaks.len() - 1] {
        c = raise(c, t, n);
    }
    c
}

/// The same curve in degree n + 1.
pub fn elevate<P: Point>(s: &BSpline<P>) -> BSpline<P> {
    let c = bezier_pieces(s);
    let n = c.degree();
    let breaks = c.breakpoints();
    let pieces = breaks.len() - 1;
    let mut points = Vec::new();
    for p in 0..pieces {
        let e = elevate_bezier(&c.points()[p * n..=p * n + n]);
        points.extend_from_slice(if p == 0 { &e[..] } else { &e[1..] });
    }
    let mut knots = vec![breaks[0]; n + 2];
    for &t in &breaks[1..pieces] {
        knots.extend(std::iter::repeat_n(t, n + 1));
    }
    knots.extend(std::iter::repeat_n(breaks[pieces], n + 2));
    BSpline::from_parts(n + 1, knots, points)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::bspline::tests::sample;
    use glam::DVec3;

    fn worst(a: &BSpline<DVec3>, b: &BSpline<DVec3>) -> f64 {
        let (lo, hi) = a.domain();
        assert_eq!(b.domain(), (lo, hi));
        (0..=200)
            .map(|k| lo + (hi - lo) * k as f64 / 200.0)
            .map(|t| (a.point(t) - b.point(t)).length())
            .fold(0.0, f64::max)
    }

    #[test]
    fn knot_insertion_leaves_the_curve_unchanged() {
        let s = sample();
        let mut e = [0.0f64; 3];
        for t in [3.0, 3.3, 4.5, 4.9] {
            let i = insert_knot(&s, t).unwrap();
            assert_eq!(i.points().len(), s.points().len() + 1);
            e[0] = e[0].max(worst(&s, &i));
        }
        let ab = insert_knot(&insert_knot(&s, 3.3).unwrap(), 4.2).unwrap();
        let ba = insert_knot(&insert_knot(&s, 4.2).unwrap(), 3.3).unwrap();
        e[1] = ab.points().iter().zip(ba.points()).map(|(p, q)| (*p - *q).length()).fold(0.0, f64::max);
        assert_eq!(ab.knots(), ba.knots());
        let c = clamped(&s);
        assert_eq!(c.knots()[..4], [2.0; 4]);
        assert!((c.points()[0] - s.point(2.0)).length() < 1e-12);
        e[2] = worst(&s, &c);
        println!("knot insertion, order independence, clamping: worst {e:?}");
        assert!(e.iter().all(|&x| x < 1e-12));
        assert_eq!(insert_knot(&s, 1.0).unwrap_err(), CurveError::Insert(1.0), "outside the domain");
        assert_eq!(insert_knot(&c, 2.0).unwrap_err(), CurveError::Insert(2.0), "multiplicity n already");
    }

    #[test]
    fn degree_elevation_leaves_the_curve_unchanged() {
        let s = sample();
        let e1 = elevate(&s);
        let e2 = elevate(&e1);
        assert_eq!((e1.degree(), e2.degree()), (4, 5));
        let (a, b) = (worst(&s, &e1), worst(&s, &e2));
        println!("degree elevation 3 -> 4 -> 5: worst {a:.1e}, {b:.1e}");
        assert!(a < 1e-12 && b < 1e-12);
    }
}
