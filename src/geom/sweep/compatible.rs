//! Compatible section curves for skinning (lecture section 30): the loft
//! needs every section in one B-spline basis. Each curve is clamped and
//! reparametrised affinely onto [0, 1] (its knots mapped, its shape
//! untouched), elevated to the highest degree among them (`knots::elevate`),
//! and then given every knot of the others by Boehm insertion, each knot up
//! to the largest multiplicity it has in any of them.
//!
//! Oracle: the tests (identical knot vectors afterwards, every curve
//! unchanged to 1e-12 at corresponding parameters).

use crate::geom::curves::bspline::BSpline;
use crate::geom::curves::knots::{clamped, elevate};
use crate::geom::curves::nurbs::Nurbs;
use glam::DVec4;

/// Knots closer than this (after mapping onto [0, 1]) are one knot.
const SAME: f64 = 1e-12;

fn unit_domain(c: &BSpline<DVec4>) -> BSpline<DVec4> {
    let c = clamped(c);
    let (a, b) = c.domain();
    let knots = c.knots().iter().map(|u| ((u - a) / (b - a)).clamp(0.0, 1.0)).collect();
    BSpline::new(c.degree(), knots, c.points().to_vec()).expect("an affine map keeps a valid net")
}

/// (value, multiplicity) of the inner knots.
fn inner(c: &BSpline<DVec4>) -> Vec<(f64, usize)> {
    let mut out: Vec<(f64, usize)> = Vec::new();
    for &u in c.knots().iter().filter(|&&u| u > 0.0 && u < 1.0) {
        match out.last_mut() {
            Some((v, m)) if (u - *v).abs() <= SAME => *m += 1,
            _ => out.push((u, 1)),
        }
    }
    out
}

/// The sections in one basis over [0, 1].
pub fn compatible(curves: &[Nurbs]) -> Vec<BSpline<DVec4>> {
    let mut c: Vec<BSpline<DVec4>> = curves.iter().map(|c| unit_domain(c.homogeneous())).collect();
    let degree = c.iter().map(BSpline::degree).max().unwrap_or(1);
    for s in &mut c {
        while s.degree() < degree {
            *s = elevate(s);
        }
    }
    // Every inner knot with its largest multiplicity.
    let mut all: Vec<(f64, usize)> = Vec::new();
    for s in &c {
        for (u, m) in inner(s) {
            match all.iter_mut().find(|(v, _)| (u - *v).abs() <= SAME) {
                Some((_, k)) => *k = (*k).max(m),
                None => all.push((u, m)),
            }
        }
    }
    for s in &mut c {
        for &(u, m) in &all {
            let have = inner(s).iter().find(|(v, _)| (u - *v).abs() <= SAME).map_or(0, |x| x.1);
            let at = inner(s).iter().find(|(v, _)| (u - *v).abs() <= SAME).map_or(u, |x| x.0);
            for _ in have..m {
                *s = crate::geom::curves::knots::insert_knot(s, at).expect("below the degree's multiplicity");
            }
        }
        // One value per knot, shared by all curves.
        let knots =
            s.knots().iter().map(|&u| all.iter().find(|(v, _)| (u - *v).abs() <= SAME).map_or(u, |x| x.0)).collect();
        *s = BSpline::new(degree, knots, s.points().to_vec()).expect("snapping within 1e-12 keeps the net valid");
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::arcs::circle;
    use glam::DVec3;

    #[test]
    fn sections_share_one_basis_and_keep_their_shapes() {
        let line =
            Nurbs::new(1, vec![2.0, 2.0, 3.0, 5.0, 5.0], &[DVec3::ZERO, DVec3::X, DVec3::new(2.0, 1.0, 0.0)], None)
                .unwrap();
        let cubic = Nurbs::new(
            3,
            vec![0., 0., 0., 0., 0.25, 0.5, 1., 1., 1., 1.],
            &(0..6).map(|i| DVec3::new(i as f64, (i % 2) as f64, 0.0)).collect::<Vec<_>>(),
            Some(&[1.0, 2.0, 1.0, 0.5, 1.0, 1.0]),
        )
        .unwrap();
        let circ = circle(DVec3::ZERO, 1.0);
        let curves = [line, cubic, circ];
        let c = compatible(&curves);
        assert!(c.iter().all(|s| s.knots() == c[0].knots() && s.degree() == 3));
        let mut worst = 0.0f64;
        for (s, orig) in c.iter().zip(&curves) {
            let (a, b) = orig.domain();
            for k in 0..=50 {
                let t = k as f64 / 50.0;
                let h = s.point(t);
                worst = worst.max((h.truncate() / h.w - orig.point(a + (b - a) * t)).length());
            }
        }
        println!("compatible sections: knots {:?}, worst shape change {worst:.1e}", c[0].knots());
        assert!(worst < 1e-12);
    }
}
