//! Skinned (lofted) surfaces (lecture section 30): a surface cubic in u
//! through section curves q_0..q_K, s(ū_k, v) = q_k(v), made compatible
//! first (`compatible`), interpolated column by column on the homogeneous
//! points (so rational sections are interpolated exactly). The parameters
//! ū_k are chord lengths (the mean distance between the sections'
//! corresponding control points), normalised to [0, 1]; the knots in u are
//! ū_0 four times, ū_1..ū_(K-1), ū_K four times. Then d_0 = q_0,
//! d_(K+2) = q_K, the free d_1 and d_(K+1) come from end tangents along
//! the chords (d_1 = q_0 + (q_1 - q_0) / 3, likewise at the end), and the
//! rest solve the lecture's tridiagonal system
//! N_(k-3)(u_k) d_(k-3) + N_(k-2)(u_k) d_(k-2) + N_(k-1)(u_k) d_(k-1) = q_k
//! with its closed forms for the three basis values (digest, corrected).
//! Two sections give the ruled surface (degree 1 in u).
//!
//! Oracle: the tests (the surface through every section to 1e-12, by
//! de Boor; the closed-form basis values against the Mansfield-de
//! Boor-Cox recurrence).

use super::compatible::compatible;
use crate::geom::curves::nurbs::Nurbs;
use crate::geom::patches::tensor::{NurbsSurface, TensorProduct};
use glam::DVec4;

/// N_(k-3)(u_k), N_(k-2)(u_k), N_(k-1)(u_k) of a cubic at its simple knot
/// u_k (the digest's closed forms; `u` the whole knot vector).
pub fn cubic_basis_at_knot(u: &[f64], k: usize) -> [f64; 3] {
    let a = (u[k + 1] - u[k]).powi(2) / ((u[k + 1] - u[k - 2]) * (u[k + 1] - u[k - 1]));
    let c = (u[k] - u[k - 1]).powi(2) / ((u[k + 2] - u[k - 1]) * (u[k + 1] - u[k - 1]));
    [a, 1.0 - a - c, c]
}

/// The loft through `sections` (at least two).
pub fn loft(sections: &[Nurbs]) -> NurbsSurface {
    let c = compatible(sections);
    let columns: Vec<&[DVec4]> = c.iter().map(|s| s.points()).collect();
    let (knots_v, degree_v) = (c[0].knots().to_vec(), c[0].degree());
    let big_k = sections.len() - 1;
    // Chord lengths between consecutive sections.
    let mut ubar = vec![0.0];
    for k in 1..=big_k {
        let d: f64 = columns[k]
            .iter()
            .zip(columns[k - 1])
            .map(|(a, b)| (a.truncate() / a.w - b.truncate() / b.w).length())
            .sum::<f64>()
            / columns[k].len() as f64;
        ubar.push(ubar[k - 1] + d.max(1e-9));
    }
    let total = ubar[big_k];
    ubar.iter_mut().for_each(|x| *x /= total);
    if big_k == 1 {
        let net = vec![columns[0].to_vec(), columns[1].to_vec()];
        return NurbsSurface(TensorProduct::new([1, degree_v], vec![0.0, 0.0, 1.0, 1.0], knots_v, net).expect("valid"));
    }
    let mut u = vec![0.0; 4];
    u.extend_from_slice(&ubar[1..big_k]);
    u.extend([1.0; 4]);
    let rows = columns[0].len();
    // d[i][j]: K + 3 rows in u.
    let mut d = vec![vec![DVec4::ZERO; rows]; big_k + 3];
    for j in 0..rows {
        let q = |k: usize| columns[k][j];
        d[0][j] = q(0);
        d[1][j] = q(0) + (q(1) - q(0)) / 3.0;
        d[big_k + 2][j] = q(big_k);
        d[big_k + 1][j] = q(big_k) + (q(big_k - 1) - q(big_k)) / 3.0;
        // Unknowns d_2..d_K: equation k (1..K-1) at u_(k+3) = ū_k reads
        // a d_k + b d_(k+1) + c d_(k+2) = q_k.
        let n = big_k - 1;
        let coef: Vec<[f64; 3]> = (1..=n).map(|k| cubic_basis_at_knot(&u, k + 3)).collect();
        let mut rhs: Vec<DVec4> = (1..=n).map(q).collect();
        rhs[0] -= d[1][j] * coef[0][0];
        rhs[n - 1] -= d[big_k + 1][j] * coef[n - 1][2];
        // Thomas' algorithm.
        let mut cp = vec![0.0; n];
        let mut dp = vec![DVec4::ZERO; n];
        for r in 0..n {
            let [a, b, c] = coef[r];
            let (a, m) = if r == 0 { (0.0, b) } else { (a, b - a * cp[r - 1]) };
            cp[r] = c / m;
            dp[r] = (rhs[r] - if r == 0 { DVec4::ZERO } else { dp[r - 1] * a }) / m;
        }
        for r in (0..n).rev() {
            let x = if r + 1 < n { dp[r] - d[r + 3][j] * cp[r] } else { dp[r] };
            d[r + 2][j] = x;
        }
    }
    NurbsSurface(TensorProduct::new([3, degree_v], u, knots_v, d).expect("the loft's net is valid"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::arcs::circle;
    use crate::geom::curves::bspline::tests::basis;
    use crate::geom::patches::Surface;
    use glam::DVec3;

    #[test]
    fn the_closed_forms_are_the_basis_values() {
        let u = [0.0, 0.0, 0.0, 0.0, 0.2, 0.5, 0.6, 1.0, 1.0, 1.0, 1.0];
        for k in 4..=6 {
            let closed = cubic_basis_at_knot(&u, k);
            for (o, value) in closed.iter().enumerate() {
                assert!((value - basis(&u, k - 3 + o, 3, u[k], 1.0)).abs() < 1e-14);
            }
        }
        let uniform: Vec<f64> = (0..10).map(f64::from).collect();
        let b = cubic_basis_at_knot(&uniform, 5);
        assert!((b[0] - 1.0 / 6.0).abs() < 1e-15 && (b[1] - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn the_loft_passes_through_every_section() {
        let sections = vec![
            circle(DVec3::new(0.0, 0.0, 0.0), 1.0),
            Nurbs::new(
                3,
                vec![0., 0., 0., 0., 0.5, 1., 1., 1., 1.],
                &[
                    DVec3::new(0.5, 0.0, 1.0),
                    DVec3::new(0.5, 0.5, 1.0),
                    DVec3::new(-0.5, 0.5, 1.2),
                    DVec3::new(-0.5, -0.5, 1.0),
                    DVec3::new(0.5, 0.0, 1.0),
                ],
                None,
            )
            .unwrap(),
            circle(DVec3::new(0.2, 0.0, 2.0), 0.7),
            circle(DVec3::new(0.0, 0.3, 3.5), 1.2),
        ];
        let s = loft(&sections);
        let [(u0, u1), _] = s.domain();
        assert_eq!((u0, u1), (0.0, 1.0));
        let ubar: Vec<f64> = s.breakpoints()[0].clone();
        assert_eq!(ubar.len(), 4);
        let mut worst = 0.0f64;
        for (k, c) in sections.iter().enumerate() {
            for i in 0..=40 {
                let v = i as f64 / 40.0;
                worst = worst.max((s.eval(ubar[k], v)[0] - c.point(v)).length());
            }
        }
        println!("loft through 4 sections (rational and polynomial): worst distance {worst:.1e}");
        assert!(worst < 1e-12);
        let two = loft(&sections[..2]);
        assert!((two.eval(1.0, 0.3)[0] - sections[1].point(0.3)).length() < 1e-12);
    }
}
