//! Tensor-product Bézier patches of any degree (n, m) (lecture section 26):
//! p(u, v) by curves, each row in v and then the results in u, by
//! de Casteljau; p_u from the last de Casteljau step in u, p_v from the
//! rows' derivatives combined in u.
//!
//! Oracle: the tests check it against the B-spline patch over Bézier knots
//! (de Boor, another code path) and the partials against central
//! differences.

use super::Surface;
use crate::geom::bezier::{de_casteljau, point_and_derivative};
use glam::DVec3;

#[derive(Debug, Clone, PartialEq)]
pub struct BezierPatch {
    /// net[i][j], i along u (n + 1 rows), j along v (m + 1 columns).
    net: Vec<Vec<DVec3>>,
}

impl BezierPatch {
    /// None unless the net is a non-empty rectangle.
    pub fn new(net: Vec<Vec<DVec3>>) -> Option<Self> {
        let m = net.first()?.len();
        (m > 0 && net.iter().all(|r| r.len() == m)).then_some(BezierPatch { net })
    }
}

impl Surface for BezierPatch {
    fn domain(&self) -> [(f64, f64); 2] {
        [(0.0, 1.0), (0.0, 1.0)]
    }

    fn breakpoints(&self) -> [Vec<f64>; 2] {
        [vec![0.0, 1.0], vec![0.0, 1.0]]
    }

    fn eval(&self, u: f64, v: f64) -> [DVec3; 3] {
        let (q, qv): (Vec<DVec3>, Vec<DVec3>) = self.net.iter().map(|row| point_and_derivative(row, v)).unzip();
        let (p, pu) = point_and_derivative(&q, u);
        [p, pu, de_casteljau(&qv, u)]
    }
}
