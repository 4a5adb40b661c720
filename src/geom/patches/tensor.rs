//! Tensor-product B-spline patches and NURBS surfaces (lecture sections 26
//! and 27): s(u, v) = Σ Σ d_ij N_i^p(u) N_j^q(v). Evaluated by curves: each
//! row i is a B-spline in v (with its derivative curve), giving q_i(v) and
//! q_i'(v); the q_i are then a B-spline in u, giving s and s_u, and the
//! q_i' give s_v. A NURBS surface runs this on homogeneous points
//! (w d_ij, w) and divides: s = a / w, s_u = (a_u - w_u s) / w, likewise s_v.
//!
//! Oracle: the tests check the B-spline patch over Bézier knots against
//! the Bézier patch (de Casteljau), the partials against central
//! differences, and equal weights against the polynomial patch.

use super::Surface;
use crate::geom::bezier::Point;
use crate::geom::curves::bspline::BSpline;
use crate::geom::curves::CurveError;
use glam::{DVec3, DVec4};

/// The polynomial surface over points P (DVec3: a B-spline patch; DVec4:
/// the homogeneous surface of a NURBS surface).
#[derive(Debug, Clone, PartialEq)]
pub struct TensorProduct<P> {
    /// Row i as a B-spline in v, and its derivative.
    rows: Vec<(BSpline<P>, BSpline<P>)>,
    /// The basis in u (its points are the row indices, unused).
    u: BSpline<f64>,
}

impl<P: Point> TensorProduct<P> {
    /// `net[i][j]`, i along u; knots as for curves in each direction.
    pub fn new(
        degree: [usize; 2],
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        net: Vec<Vec<P>>,
    ) -> Result<Self, (usize, CurveError)> {
        if degree[0] == 0 || degree[1] == 0 {
            return Err((if degree[0] == 0 { 0 } else { 1 }, CurveError::Degree(0)));
        }
        let u = BSpline::new(degree[0], knots_u, (0..net.len()).map(|i| i as f64).collect()).map_err(|e| (0, e))?;
        let rows = net
            .into_iter()
            .map(|row| {
                let s = BSpline::new(degree[1], knots_v.clone(), row)?;
                let d = s.derivative();
                Ok((s, d))
            })
            .collect::<Result<Vec<_>, CurveError>>()
            .map_err(|e| (1, e))?;
        Ok(TensorProduct { rows, u })
    }

    /// [s, s_u, s_v] of the polynomial surface.
    pub fn eval_polynomial(&self, u: f64, v: f64) -> [P; 3] {
        let (q, qv): (Vec<P>, Vec<P>) = self.rows.iter().map(|(s, d)| (s.point(v), d.point(v))).unzip();
        let cu = self.u.with_points(q);
        [cu.point(u), cu.derivative().point(u), self.u.with_points(qv).point(u)]
    }

    fn domain(&self) -> [(f64, f64); 2] {
        [self.u.domain(), self.rows[0].0.domain()]
    }

    fn breakpoints(&self) -> [Vec<f64>; 2] {
        [self.u.breakpoints(), self.rows[0].0.breakpoints()]
    }
}

/// A B-spline patch.
impl Surface for TensorProduct<DVec3> {
    fn domain(&self) -> [(f64, f64); 2] {
        TensorProduct::domain(self)
    }

    fn breakpoints(&self) -> [Vec<f64>; 2] {
        TensorProduct::breakpoints(self)
    }

    fn eval(&self, u: f64, v: f64) -> [DVec3; 3] {
        self.eval_polynomial(u, v)
    }
}

/// A NURBS surface: the homogeneous tensor product, divided.
#[derive(Debug, Clone, PartialEq)]
pub struct NurbsSurface(pub TensorProduct<DVec4>);

impl NurbsSurface {
    /// From Cartesian points and positive weights (`weights[i][j]`).
    pub fn new(
        degree: [usize; 2],
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        points: &[Vec<DVec3>],
        weights: &[Vec<f64>],
    ) -> Result<Self, (usize, CurveError)> {
        let mut net = Vec::new();
        for (i, (row, w)) in points.iter().zip(weights).enumerate() {
            if row.len() != w.len() {
                return Err((1, CurveError::WeightCount { weights: w.len(), points: row.len() }));
            }
            if let Some((j, &value)) = w.iter().enumerate().find(|(_, w)| !(w.is_finite() && **w > 0.0)) {
                return Err((1, CurveError::Weight { index: i * row.len() + j, value }));
            }
            net.push(row.iter().zip(w).map(|(p, &w)| (*p * w).extend(w)).collect());
        }
        if points.len() != weights.len() {
            return Err((0, CurveError::WeightCount { weights: weights.len(), points: points.len() }));
        }
        Ok(NurbsSurface(TensorProduct::new(degree, knots_u, knots_v, net)?))
    }
}

impl Surface for NurbsSurface {
    fn domain(&self) -> [(f64, f64); 2] {
        self.0.domain()
    }

    fn breakpoints(&self) -> [Vec<f64>; 2] {
        self.0.breakpoints()
    }

    fn eval(&self, u: f64, v: f64) -> [DVec3; 3] {
        let [a, au, av] = self.0.eval_polynomial(u, v);
        let p = a.truncate() / a.w;
        [p, (au.truncate() - p * au.w) / a.w, (av.truncate() - p * av.w) / a.w]
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::geom::patches::bezier_patch::BezierPatch;

    pub(crate) fn net(rows: usize, cols: usize) -> Vec<Vec<DVec3>> {
        (0..rows)
            .map(|i| (0..cols).map(|j| DVec3::new(i as f64, ((i * 3 + j * 5) % 7) as f64 * 0.3, j as f64)).collect())
            .collect()
    }

    fn central(s: &dyn Surface, u: f64, v: f64) -> [DVec3; 2] {
        let h = 1e-6;
        [
            (s.eval(u + h, v)[0] - s.eval(u - h, v)[0]) / (2.0 * h),
            (s.eval(u, v + h)[0] - s.eval(u, v - h)[0]) / (2.0 * h),
        ]
    }

    #[test]
    fn over_bezier_knots_de_boor_is_de_casteljau() {
        let n = net(4, 3);
        let bezier = BezierPatch::new(n.clone()).unwrap();
        let b =
            TensorProduct::new([3, 2], vec![0., 0., 0., 0., 1., 1., 1., 1.], vec![0., 0., 0., 1., 1., 1.], n).unwrap();
        let mut worst = 0.0f64;
        for (u, v) in [(0.0, 0.0), (0.3, 0.7), (1.0, 0.5), (0.5, 1.0), (0.9, 0.1)] {
            let (x, y) = (bezier.eval(u, v), b.eval(u, v));
            worst = (0..3).map(|k| (x[k] - y[k]).length()).fold(worst, f64::max);
        }
        println!("Bézier patch by de Casteljau against de Boor: worst {worst:.1e}");
        assert!(worst < 1e-12);
    }

    #[test]
    fn partials_match_central_differences_polynomial_and_rational() {
        let knots_u = vec![0., 0., 0., 0.4, 1., 1., 1.];
        let knots_v = vec![0., 0., 0., 0., 0.5, 1., 1., 1., 1.];
        let b = TensorProduct::new([2, 3], knots_u.clone(), knots_v.clone(), net(4, 5)).unwrap();
        let w: Vec<Vec<f64>> = (0..4).map(|i| (0..5).map(|j| 0.5 + ((i + 2 * j) % 3) as f64 * 0.6).collect()).collect();
        let r = NurbsSurface::new([2, 3], knots_u.clone(), knots_v.clone(), &net(4, 5), &w).unwrap();
        let same = NurbsSurface::new([2, 3], knots_u, knots_v, &net(4, 5), &vec![vec![3.0; 5]; 4]).unwrap();
        for (u, v) in [(0.2, 0.3), (0.5, 0.7), (0.8, 0.45)] {
            for s in [&b as &dyn Surface, &r] {
                let [_, su, sv] = s.eval(u, v);
                let [cu, cv] = central(s, u, v);
                assert!((su - cu).length() < 1e-5 && (sv - cv).length() < 1e-5);
            }
            let (x, y) = (b.eval(u, v), same.eval(u, v));
            assert!((0..3).all(|k| (x[k] - y[k]).length() < 1e-12), "equal weights are polynomial");
        }
    }
}
