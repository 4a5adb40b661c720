//! B-spline curves (lecture section 23): degree n, non-decreasing knots
//! u_0..u_N, control points d_0..d_(N-n-1), evaluated on the domain
//! [u_n, u_(N-n)] by the de Boor algorithm as the digest corrects it
//! (denominator u_(i+n+1-j) - u_i, j up to n - r, r < n), clamped or
//! unclamped knots alike; the derivative is the B-spline of degree n - 1
//! over u_1..u_(N-1) with points n (d_(i+1) - d_i) / (u_(i+n+1) - u_(i+1)).
//!
//! Oracle: the tests check de Boor against the Mansfield-de Boor-Cox basis
//! sum, Bézier extraction (a clamped curve without inner knots is its
//! Bézier curve), and the derivative against central differences.

use super::CurveError;
use crate::geom::bezier::Point;

/// Clamped knots (multiplicity n + 1 at 0 and 1) with uniform inner knots,
/// for `count` points of `degree`.
pub fn clamped_uniform_knots(degree: usize, count: usize) -> Vec<f64> {
    let inner = count.saturating_sub(degree + 1);
    let mut knots = vec![0.0; degree + 1];
    knots.extend((1..=inner).map(|i| i as f64 / (inner + 1) as f64));
    knots.extend(std::iter::repeat_n(1.0, degree + 1));
    knots
}

#[derive(Debug, Clone, PartialEq)]
pub struct BSpline<P> {
    degree: usize,
    knots: Vec<f64>,
    points: Vec<P>,
}

impl<P: Point> BSpline<P> {
    /// Checked: at least n + 1 points, N + 1 = points + n + 1 finite,
    /// non-decreasing knots, no inner knot of multiplicity above n, and a
    /// non-empty domain.
    pub fn new(degree: usize, knots: Vec<f64>, points: Vec<P>) -> Result<Self, CurveError> {
        if points.len() < degree + 1 {
            return Err(CurveError::TooFewPoints { points: points.len(), degree });
        }
        if knots.len() != points.len() + degree + 1 {
            return Err(CurveError::KnotCount { knots: knots.len(), points: points.len(), degree });
        }
        if let Some(i) = (0..knots.len()).find(|&i| !knots[i].is_finite() || (i > 0 && knots[i] < knots[i - 1])) {
            return Err(CurveError::Decreasing(i));
        }
        let n = degree;
        let (a, b) = (knots[n], knots[knots.len() - 1 - n]);
        if a >= b {
            return Err(CurveError::EmptyDomain(a, b));
        }
        for &value in &knots[n + 1..knots.len() - 1 - n] {
            let multiplicity = knots.iter().filter(|&&u| u == value).count();
            if multiplicity > n {
                return Err(CurveError::Multiplicity { value, multiplicity, degree });
            }
        }
        Ok(BSpline { degree, knots, points })
    }

    /// Clamped (end knots of multiplicity n + 1) with uniform inner knots
    /// over [0, 1]; with n + 1 points this is the Bézier curve.
    pub fn clamped_uniform(degree: usize, points: Vec<P>) -> Result<Self, CurveError> {
        Self::new(degree, clamped_uniform_knots(degree, points.len()), points)
    }

    pub fn degree(&self) -> usize {
        self.degree
    }

    pub fn knots(&self) -> &[f64] {
        &self.knots
    }

    pub fn points(&self) -> &[P] {
        &self.points
    }

    /// [u_n, u_(N-n)].
    pub fn domain(&self) -> (f64, f64) {
        (self.knots[self.degree], self.knots[self.knots.len() - 1 - self.degree])
    }

    /// The k with u_k <= t < u_(k+1) inside the domain (the last non-empty
    /// span for t at or past its end, the first one before its start).
    pub fn span(&self, t: f64) -> usize {
        let n = self.degree;
        let last = self.knots.len() - 2 - n;
        let t = t.clamp(self.knots[n], self.knots[last + 1]);
        let mut k = last;
        while k > n && (self.knots[k] > t || self.knots[k] == self.knots[k + 1]) {
            k -= 1;
        }
        k
    }

    /// s(t) by de Boor.
    pub fn point(&self, t: f64) -> P {
        let (n, u) = (self.degree, &self.knots);
        let k = self.span(t);
        let mut r = 0;
        while r < n && t == u[k - r] {
            r += 1;
        }
        // d[i - (k - n)] holds d_i^(j) for i = k-n..k.
        let mut d: Vec<P> = self.points[k - n..=k].to_vec();
        for j in 1..=n - r {
            for i in (k - n + j..=k - r).rev() {
                let alpha = (t - u[i]) / (u[i + n + 1 - j] - u[i]);
                let o = i - (k - n);
                d[o] = d[o - 1] * (1.0 - alpha) + d[o] * alpha;
            }
        }
        d[k - r - (k - n)]
    }

    /// s', a B-spline of degree n - 1 (the curve itself for n = 0 would
    /// have no derivative; degree 0 is refused).
    pub fn derivative(&self) -> BSpline<P> {
        let (n, u) = (self.degree, &self.knots);
        assert!(n >= 1, "a B-spline of degree 0 has no derivative here");
        let points = (0..self.points.len() - 1)
            .map(|i| {
                let h = u[i + n + 1] - u[i + 1];
                let diff = self.points[i + 1] - self.points[i];
                if h > 0.0 {
                    diff * (n as f64 / h)
                } else {
                    diff * 0.0
                }
            })
            .collect();
        BSpline { degree: n - 1, knots: u[1..u.len() - 1].to_vec(), points }
    }

    /// The same basis with other control points (as many).
    pub(crate) fn with_points<Q>(&self, points: Vec<Q>) -> BSpline<Q> {
        assert_eq!(points.len(), self.points.len());
        BSpline { degree: self.degree, knots: self.knots.clone(), points }
    }

    /// Unchecked, for the knot algorithms that keep the invariants.
    pub(crate) fn from_parts(degree: usize, knots: Vec<f64>, points: Vec<P>) -> Self {
        debug_assert_eq!(knots.len(), points.len() + degree + 1);
        BSpline { degree, knots, points }
    }

    /// The curve traversed backwards: knots -u reversed, points reversed.
    pub fn reversed(&self) -> BSpline<P> {
        let knots = self.knots.iter().rev().map(|u| -u).collect();
        let points = self.points.iter().rev().copied().collect();
        BSpline { degree: self.degree, knots, points }
    }

    /// The distinct knots of the domain, from its start to its end.
    pub fn breakpoints(&self) -> Vec<f64> {
        let (a, b) = self.domain();
        let mut v: Vec<f64> = self.knots.iter().copied().filter(|&u| u >= a && u <= b).collect();
        v.dedup();
        v
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::geom::bezier::de_casteljau;
    use glam::DVec3;

    /// N_i^n(t) by the Mansfield-de Boor-Cox recurrence, 0/0 = 0, with the
    /// half-open spans closed at the domain's end.
    pub(crate) fn basis(u: &[f64], i: usize, n: usize, t: f64, end: f64) -> f64 {
        if n == 0 {
            let on = if t == end { u[i] < u[i + 1] && u[i + 1] == end } else { u[i] <= t && t < u[i + 1] };
            return if on { 1.0 } else { 0.0 };
        }
        let ratio = |num: f64, den: f64| if den == 0.0 { 0.0 } else { num / den };
        ratio(t - u[i], u[i + n] - u[i]) * basis(u, i, n - 1, t, end)
            + ratio(u[i + n + 1] - t, u[i + n + 1] - u[i + 1]) * basis(u, i + 1, n - 1, t, end)
    }

    pub(crate) fn sample() -> BSpline<DVec3> {
        let points = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 2.0, 0.5),
            DVec3::new(2.0, -1.0, 1.0),
            DVec3::new(3.5, 1.5, -0.5),
            DVec3::new(4.0, 0.0, 0.2),
            DVec3::new(5.0, 2.0, 1.0),
            DVec3::new(6.0, 0.5, 0.0),
        ];
        // Unclamped, with a double knot.
        BSpline::new(3, vec![0.0, 0.5, 1.0, 2.0, 2.0, 3.0, 4.5, 5.0, 6.0, 7.0, 8.0], points).unwrap()
    }

    #[test]
    fn de_boor_equals_the_basis_sum_on_clamped_and_unclamped_knots() {
        let clamped =
            BSpline::new(2, vec![0.0, 0.0, 0.0, 1.0, 3.0, 3.0, 3.0], sample().points()[..4].to_vec()).unwrap();
        let mut worst = 0.0f64;
        for s in [sample(), clamped] {
            let (a, b) = s.domain();
            for k in 0..=100 {
                let t = a + (b - a) * k as f64 / 100.0;
                let sum = s
                    .points()
                    .iter()
                    .enumerate()
                    .fold(DVec3::ZERO, |acc, (i, p)| acc + *p * basis(s.knots(), i, s.degree(), t, b));
                worst = worst.max((s.point(t) - sum).length());
            }
        }
        println!("de Boor against the basis sum: worst {worst:.1e}");
        assert!(worst < 1e-12);
    }

    #[test]
    fn a_clamped_curve_without_inner_knots_is_its_bezier_curve() {
        let p = sample().points()[..5].to_vec();
        let s = BSpline::clamped_uniform(4, p.clone()).unwrap();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            assert!((s.point(t) - de_casteljau(&p, t)).length() < 1e-12);
        }
    }

    #[test]
    fn the_derivative_matches_central_differences() {
        let s = sample();
        let d = s.derivative();
        let h = 1e-6;
        for t in [3.2, 3.7, 4.1, 4.9] {
            let central = (s.point(t + h) - s.point(t - h)) / (2.0 * h);
            assert!((d.point(t) - central).length() < 1e-6, "t = {t}");
        }
    }

    #[test]
    fn bad_nets_are_refused() {
        let p = sample().points().to_vec();
        assert!(matches!(BSpline::new(3, vec![0.0; 5], p.clone()), Err(CurveError::KnotCount { .. })));
        let mut k: Vec<f64> = (0..11).map(f64::from).collect();
        k[6] = 1.0;
        assert_eq!(BSpline::new(3, k, p.clone()), Err(CurveError::Decreasing(6)));
        let k = vec![0.0, 1.0, 2.0, 3.0, 4.0, 4.0, 4.0, 4.0, 5.0, 6.0, 7.0];
        assert!(matches!(BSpline::new(3, k, p.clone()), Err(CurveError::Multiplicity { .. })));
        assert!(matches!(BSpline::new(3, vec![0.0; 3], p[..2].to_vec()), Err(CurveError::TooFewPoints { .. })));
    }
}
