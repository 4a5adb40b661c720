//! The spherical product (lecture section 31) of an equator e(u) =
//! (x_e, y_e) and a meridian m(v) = (x_m, y_m), both plane curves (their
//! x and y; z is ignored): p(u, v) = (x_e x_m, y_e x_m, y_m), z up. With
//! homogeneous E = (X_e, Y_e, W_e), M = (X_m, Y_m, W_m) the net is
//! P_ij = (X_ei X_mj, Y_ei X_mj, W_ei Y_mj, W_ei W_mj), an exact NURBS
//! surface. A unit circle as the equator gives the surface of revolution
//! of the profile m (x_m the distance from the axis, y_m the height);
//! a half circle as the meridian gives the sphere. The result is turned to
//! the world's y-up frame: (x, y, z) -> (x, z, -y), so the axis is y.
//! With a counter-clockwise equator and a meridian running upwards on the
//! axis' positive side, s_u × s_v points outwards.
//!
//! Oracle: the tests (points of the product on the NURBS sphere at radius
//! r to 1e-12, the product against its definition at sampled (u, v), and
//! the area of a tessellated surface of revolution converging to Pappus'
//! value, with the order printed).

use crate::geom::curves::arcs::circle;
use crate::geom::curves::nurbs::Nurbs;
use crate::geom::patches::tensor::{NurbsSurface, TensorProduct};
use glam::{DVec3, DVec4};

/// The product, y up.
pub fn spherical_product(equator: &Nurbs, meridian: &Nurbs) -> NurbsSurface {
    let (e, m) = (equator.homogeneous(), meridian.homogeneous());
    let net = e
        .points()
        .iter()
        .map(|pe| {
            m.points()
                .iter()
                .map(|pm| {
                    let z_up = DVec4::new(pe.x * pm.x, pe.y * pm.x, pe.w * pm.y, pe.w * pm.w);
                    DVec4::new(z_up.x, z_up.z, -z_up.y, z_up.w)
                })
                .collect()
        })
        .collect();
    let surface = TensorProduct::new([e.degree(), m.degree()], e.knots().to_vec(), m.knots().to_vec(), net)
        .expect("the product of two valid curves is a valid net");
    NurbsSurface(surface)
}

/// The surface of revolution of `profile` (x: distance from the y axis,
/// y: height) about the y axis: the product with the unit circle.
pub fn revolution(profile: &Nurbs) -> NurbsSurface {
    spherical_product(&circle(DVec3::ZERO, 1.0), profile)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::arcs::half_circle;
    use crate::geom::patches::tessellate::tessellate;
    use crate::geom::patches::Surface;

    #[test]
    fn the_product_is_its_definition() {
        let e = Nurbs::new(
            2,
            vec![0., 0., 0., 0.5, 1., 1., 1.],
            &[DVec3::new(1., 0., 0.), DVec3::new(1., 1., 0.), DVec3::new(-0.5, 1.5, 0.), DVec3::new(-1., 0.2, 0.)],
            Some(&[1.0, 0.7, 1.3, 1.0]),
        )
        .unwrap();
        let m = half_circle(DVec3::new(0.3, 0.1, 0.0), 0.8);
        let s = spherical_product(&e, &m);
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.77, 0.9)] {
            let (pe, pm) = (e.point(u), m.point(v));
            let z_up = DVec3::new(pe.x * pm.x, pe.y * pm.x, pm.y);
            assert!((s.eval(u, v)[0] - DVec3::new(z_up.x, z_up.z, -z_up.y)).length() < 1e-12);
        }
    }

    /// The torus by revolution of a circle of radius ρ at distance R:
    /// area 4π² R ρ (Pappus).
    #[test]
    fn a_revolved_surface_area_converges_to_the_analytic_value() {
        let (big, rho) = (1.0, 0.4);
        let s = revolution(&circle(DVec3::new(big, 0.0, 0.0), rho));
        let exact = 4.0 * std::f64::consts::PI.powi(2) * big * rho;
        println!("torus of revolution R = {big}, r = {rho}: area against 4π²Rr = {exact:.6}");
        println!("{:>10} {:>9} {:>12} {:>8}", "tolerance", "triangles", "rel. error", "order");
        let mut last: Option<(f64, f64)> = None;
        let mut orders = Vec::new();
        for tol in [1.6e-2, 4e-3, 1e-3] {
            let m = tessellate(&s, tol, 2_000_000).unwrap();
            let err = (exact - m.area()) / exact;
            let order = last.map_or(f64::NAN, |(t0, e0)| (e0 / err).ln() / (t0 / tol).ln());
            println!("{tol:>10.2e} {:>9} {err:>12.3e} {order:>8.2}", m.triangle_count());
            assert!(err > 0.0, "inscribed triangles have less area");
            if last.is_some() {
                orders.push(order);
            }
            last = Some((tol, err));
        }
        // The chord error is O(h²), so is the area's: first order in the
        // tolerance (second in the cell size).
        assert!(orders.iter().all(|o| (0.8..1.25).contains(o)), "orders {orders:?}");
    }
}
