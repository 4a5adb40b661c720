//! Translational sweeps (lecture section 29 with constant directors): the
//! section q(v) moved along the guide p(u), s(u, v) = p(u) + q(v). For
//! B-splines the net is s_ij = p_i + q_j (Σ N_j = 1); for rational curves
//! with P_i = (w_i p_i, w_i), Q_j = (ω_j q_j, ω_j) it is
//! S_ij = (ω_j w_i p_i + w_i ω_j q_j, w_i ω_j), which is exact because the
//! denominator factors: Σ Σ N_i M_j w_i ω_j = (Σ N_i w_i)(Σ M_j ω_j).
//! s_u × s_v = p' × q' gives the side the normals face.
//!
//! Oracle: the tests (the net against p(u) + q(v) at sampled parameters).

use crate::geom::curves::nurbs::Nurbs;
use crate::geom::patches::tensor::{NurbsSurface, TensorProduct};
use glam::DVec4;

pub fn translation(guide: &Nurbs, section: &Nurbs) -> NurbsSurface {
    let (p, q) = (guide.homogeneous(), section.homogeneous());
    let net = p
        .points()
        .iter()
        .map(|pi| {
            q.points()
                .iter()
                .map(|qj| (pi.truncate() * qj.w + qj.truncate() * pi.w).extend(pi.w * qj.w))
                .collect::<Vec<DVec4>>()
        })
        .collect();
    NurbsSurface(
        TensorProduct::new([p.degree(), q.degree()], p.knots().to_vec(), q.knots().to_vec(), net)
            .expect("two valid curves make a valid net"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::arcs::circle;
    use crate::geom::patches::Surface;
    use glam::DVec3;

    #[test]
    fn the_sweep_is_the_guide_plus_the_section() {
        let guide = Nurbs::new(
            3,
            vec![0., 0., 0., 0., 0.5, 1., 1., 1., 1.],
            &[
                DVec3::ZERO,
                DVec3::new(0.0, 1.0, 0.5),
                DVec3::new(0.5, 2.0, 0.0),
                DVec3::new(0.0, 3.0, -0.5),
                DVec3::new(0.2, 4.0, 0.0),
            ],
            Some(&[1.0, 2.0, 0.5, 1.0, 1.5]),
        )
        .unwrap();
        let section = circle(DVec3::new(0.1, 0.0, 0.2), 0.5);
        let s = translation(&guide, &section);
        for (u, v) in [(0.0, 0.0), (0.3, 0.6), (0.8, 0.15), (1.0, 1.0)] {
            let expected = guide.point(u) + section.point(v);
            assert!((s.eval(u, v)[0] - expected).length() < 1e-12);
            let [_, su, sv] = s.eval(u, v);
            assert!((su - guide.point_and_derivative(u).1).length() < 1e-9);
            assert!((sv - section.point_and_derivative(v).1).length() < 1e-9);
        }
    }
}
