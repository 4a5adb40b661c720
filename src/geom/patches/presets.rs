//! The exact NURBS sphere and torus (lecture sections 31 and 32): the
//! spherical product of the three-arc unit circle (the equator) with a
//! half circle of two quarter arcs (the sphere's meridian) or with a full
//! circle of radius r at distance R from the axis (the torus'), all
//! rational quadratic arcs of weight cos φ. Centred on the origin, y up.
//!
//! Oracle: the tests (every evaluated point at radius r from the centre,
//! or at distance r from the torus' core circle, to 1e-12).

use super::tensor::NurbsSurface;
use crate::geom::curves::arcs::{circle, half_circle};
use crate::geom::sweep::spherical_product::spherical_product;
use glam::DVec3;

pub fn sphere(radius: f64) -> NurbsSurface {
    spherical_product(&circle(DVec3::ZERO, 1.0), &half_circle(DVec3::ZERO, radius))
}

pub fn torus(major: f64, minor: f64) -> NurbsSurface {
    spherical_product(&circle(DVec3::ZERO, 1.0), &circle(DVec3::new(major, 0.0, 0.0), minor))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::patches::Surface;

    #[test]
    fn points_on_the_nurbs_sphere_and_torus_are_at_their_radii() {
        let (s, t) = (sphere(1.7), torus(2.0, 0.5));
        let (mut ws, mut wt) = (0.0f64, 0.0f64);
        for a in 0..=40 {
            for b in 0..=40 {
                let (u, v) = (a as f64 / 40.0, b as f64 / 40.0);
                let [p, pu, pv] = s.eval(u, v);
                ws = ws.max((p.length() - 1.7).abs());
                if b > 0 && b < 40 {
                    assert!(pu.cross(pv).dot(p) > 0.0, "outward at ({u}, {v})");
                }
                let [q, qu, qv] = t.eval(u, v);
                let core = DVec3::new(q.x, 0.0, q.z).normalize() * 2.0;
                wt = wt.max(((q - core).length() - 0.5).abs());
                assert!(qu.cross(qv).dot(q - core) > 0.0);
            }
        }
        println!("NURBS sphere r = 1.7: worst | |p| - r | = {ws:.1e}; torus: worst {wt:.1e}");
        assert!(ws < 1e-12 && wt < 1e-12);
    }
}
