//! Rational B-spline curves, NURBS (lecture section 27): control points
//! P_i = (w_i p_i, w_i) in homogeneous coordinates, every polynomial
//! algorithm (de Boor, knot insertion, elevation) run on the homogeneous
//! curve A(t) = (a(t), w(t)), and the division at the end: p = a / w. The
//! derivative by the quotient rule, p' = (a' - w' p) / w, with A' the
//! homogeneous curve's B-spline derivative. Bézier and polynomial
//! B-spline curves are the case w = 1 (then p' = a' exactly).
//!
//! Oracle: the tests check the quotient rule against central differences,
//! equal weights against the polynomial curve, and (in `arcs`) the circle.

use super::bspline::BSpline;
use super::{knots, CurveError};
use glam::{DVec3, DVec4};

#[derive(Debug, Clone, PartialEq)]
pub struct Nurbs {
    curve: BSpline<DVec4>,
    hodograph: BSpline<DVec4>,
}

impl Nurbs {
    /// From Cartesian points and positive weights (None: all 1).
    pub fn new(degree: usize, knots: Vec<f64>, points: &[DVec3], weights: Option<&[f64]>) -> Result<Self, CurveError> {
        if !points.iter().all(|p| p.is_finite()) {
            return Err(CurveError::NotFinite);
        }
        let ones = vec![1.0; points.len()];
        let weights = weights.unwrap_or(&ones);
        if weights.len() != points.len() {
            return Err(CurveError::WeightCount { weights: weights.len(), points: points.len() });
        }
        if let Some((index, &value)) = weights.iter().enumerate().find(|(_, w)| !(w.is_finite() && **w > 0.0)) {
            return Err(CurveError::Weight { index, value });
        }
        let homogeneous = points.iter().zip(weights).map(|(p, &w)| (*p * w).extend(w)).collect();
        Ok(Self::from_homogeneous(BSpline::new(degree, knots, homogeneous)?))
    }

    /// From a homogeneous B-spline (all w > 0).
    pub fn from_homogeneous(curve: BSpline<DVec4>) -> Self {
        let hodograph = curve.derivative();
        Nurbs { curve, hodograph }
    }

    pub fn homogeneous(&self) -> &BSpline<DVec4> {
        &self.curve
    }

    pub fn domain(&self) -> (f64, f64) {
        self.curve.domain()
    }

    /// The Cartesian control points p_i = P_i / w_i.
    pub fn control_points(&self) -> Vec<DVec3> {
        self.curve.points().iter().map(|p| p.truncate() / p.w).collect()
    }

    /// p(t) = a(t) / w(t).
    pub fn point(&self, t: f64) -> DVec3 {
        let a = self.curve.point(t);
        a.truncate() / a.w
    }

    /// p(t) and p'(t) = (a' - w' p) / w.
    pub fn point_and_derivative(&self, t: f64) -> (DVec3, DVec3) {
        let a = self.curve.point(t);
        let d = self.hodograph.point(t);
        let p = a.truncate() / a.w;
        (p, (d.truncate() - p * d.w) / a.w)
    }

    /// The same curve with one more knot (Boehm, on the homogeneous curve).
    pub fn insert_knot(&self, t: f64) -> Result<Self, CurveError> {
        Ok(Self::from_homogeneous(knots::insert_knot(&self.curve, t)?))
    }

    /// The same curve in degree n + 1.
    pub fn elevate(&self) -> Self {
        Self::from_homogeneous(knots::elevate(&self.curve))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::bspline::tests::sample;

    fn rational() -> Nurbs {
        let s = sample();
        let w = [1.0, 0.5, 2.0, 1.5, 0.7, 1.0, 3.0];
        Nurbs::new(s.degree(), s.knots().to_vec(), s.points(), Some(&w)).unwrap()
    }

    #[test]
    fn the_quotient_rule_matches_central_differences() {
        let c = rational();
        let h = 1e-6;
        for t in [2.1, 3.0, 3.6, 4.4, 4.95] {
            let central = (c.point(t + h) - c.point(t - h)) / (2.0 * h);
            let (_, d) = c.point_and_derivative(t);
            assert!((d - central).length() < 1e-5 * d.length().max(1.0), "t = {t}: {d} against {central}");
        }
    }

    #[test]
    fn equal_weights_are_the_polynomial_curve_and_insertion_elevation_keep_it() {
        let s = sample();
        let c = Nurbs::new(3, s.knots().to_vec(), s.points(), Some(&[2.5; 7])).unwrap();
        let r = rational();
        let (i, e) = (r.insert_knot(3.7).unwrap(), r.elevate());
        let mut worst = [0.0f64; 3];
        for k in 0..=50 {
            let t = 2.0 + 3.0 * k as f64 / 50.0;
            worst[0] = worst[0].max((c.point(t) - s.point(t)).length());
            worst[1] = worst[1].max((i.point(t) - r.point(t)).length());
            worst[2] = worst[2].max((e.point(t) - r.point(t)).length());
        }
        println!("equal weights, rational insertion, rational elevation: worst {worst:?}");
        assert!(worst.iter().all(|&w| w < 1e-12));
    }

    #[test]
    fn bad_weights_are_refused() {
        let s = sample();
        let w = [1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        assert_eq!(
            Nurbs::new(3, s.knots().to_vec(), s.points(), Some(&w)),
            Err(CurveError::Weight { index: 1, value: 0.0 })
        );
        assert!(matches!(
            Nurbs::new(3, s.knots().to_vec(), s.points(), Some(&[1.0; 3])),
            Err(CurveError::WeightCount { .. })
        ));
    }
}
