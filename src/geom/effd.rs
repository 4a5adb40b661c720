//! Extended free-form deformation (lecture section 70, Coquillart 1990):
//! f = g ∘ h⁻¹ for two trivariate Bézier volumes, h the undeformed lattice
//! of any shape and g the same lattice with control points moved. An
//! ordinary FFD is the case of an affine h (`ffd.rs`).
//!
//! The lattice built here is a cylindrical sector: control points at
//! radii from `inner` to `outer` (index i), heights 0 to `height` along the
//! axis (index j) and angles across `angle` centred on the +x direction
//! (index k), about the y axis through `origin`. Its Bézier volume is a
//! curved slab close to the annular sector (exactly it in the radial and
//! axial directions; the angular control polygon's Bézier curve lies
//! inside the arc). With inner > 0 and angle < 360° h is injective and
//! its Jacobian regular, so no points are glued.
//!
//! A point is frozen (its parameters found) by Newton's method on
//! h(s, t, u) = p from the nearest of a grid of samples of h; a point
//! whose solution falls outside [0, 1]³, or for which Newton does not
//! converge, lies outside the lattice and is left where it is.
//!
//! Oracle: the tests (the round trip h(h⁻¹(p)) = p and h⁻¹(h(x)) = x, the
//! undisplaced lattice as the identity, a displaced one moving h(x) to
//! g(x) by the Bernstein sum, the Jacobian J_g J_h⁻¹ against central
//! differences, points outside left alone).

use super::ffd::{BezierVolume, FfdError};
use glam::{DMat3, DVec3};

/// Samples per axis of the starting grid for Newton's method.
const SAMPLES: usize = 9;

#[derive(Debug, Clone, PartialEq)]
pub struct Effd {
    h: BezierVolume,
    g: BezierVolume,
    /// (parameters, h there) on a SAMPLES³ grid.
    samples: Vec<(DVec3, DVec3)>,
    /// The lattice's size, for Newton's tolerance.
    scale: f64,
}

impl Effd {
    /// The undisplaced cylindrical-sector lattice (see the module docs);
    /// `angle` in radians.
    pub fn sector(
        origin: DVec3,
        [inner, outer]: [f64; 2],
        height: f64,
        angle: f64,
        degrees: [usize; 3],
    ) -> Result<Effd, FfdError> {
        let ok = [inner, outer, height, angle].iter().all(|x| x.is_finite())
            && origin.is_finite()
            && 0.0 < inner
            && inner < outer
            && height > 0.0
            && 0.0 < angle
            && angle < std::f64::consts::TAU;
        if !ok {
            return Err(FfdError::Degenerate);
        }
        let [l, m, n] = degrees.map(|d| d.max(1) as f64);
        let h = BezierVolume::new(degrees, |i, j, k| {
            let r = inner + (outer - inner) * i as f64 / l;
            let theta = angle * (k as f64 / n - 0.5);
            origin + DVec3::new(r * theta.cos(), height * j as f64 / m, -r * theta.sin())
        })?;
        let mut samples = Vec::with_capacity(SAMPLES.pow(3));
        for a in 0..SAMPLES {
            for b in 0..SAMPLES {
                for c in 0..SAMPLES {
                    let stu = DVec3::new(a as f64, b as f64, c as f64) / (SAMPLES - 1) as f64;
                    samples.push((stu, h.eval(stu).0));
                }
            }
        }
        let scale = outer + height;
        Ok(Effd { g: h.clone(), h, samples, scale })
    }

    /// The moved lattice g.
    pub fn volume(&self) -> &BezierVolume {
        &self.g
    }

    /// Move control point (i, j, k) of g by `by`.
    pub fn displace(&mut self, ijk: [usize; 3], by: DVec3) -> Result<(), FfdError> {
        self.g.displace(ijk, by)
    }

    /// h⁻¹(p): the parameters in [0, 1]³ that h maps to p, by Newton's
    /// method; `None` outside the lattice.
    pub fn freeze(&self, p: DVec3) -> Option<DVec3> {
        let (mut x, _) =
            self.samples.iter().min_by(|a, b| a.1.distance_squared(p).total_cmp(&b.1.distance_squared(p)))?;
        for _ in 0..50 {
            let (q, j) = self.h.eval(x);
            let residual = q - p;
            if residual.length() <= 1e-13 * self.scale {
                let inside = x.cmpge(DVec3::splat(-1e-9)).all() && x.cmple(DVec3::splat(1.0 + 1e-9)).all();
                return inside.then_some(x);
            }
            if j.determinant().abs() < 1e-300 {
                return None;
            }
            x -= j.inverse() * residual;
            if !x.is_finite() || x.abs().max_element() > 4.0 {
                return None;
            }
        }
        None
    }

    /// f(p) = g(h⁻¹(p)) and its Jacobian J_g J_h⁻¹; `None` outside the
    /// lattice.
    pub fn apply_with_jacobian(&self, p: DVec3) -> Option<(DVec3, DMat3)> {
        let x = self.freeze(p)?;
        let (q, jg) = self.g.eval(x);
        let jh = self.h.eval(x).1;
        Some((q, jg * jh.inverse()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::ffd::tests::bernstein_sum;

    fn sector() -> Effd {
        Effd::sector(DVec3::new(0.1, -0.2, 0.3), [0.5, 1.5], 0.8, 120f64.to_radians(), [2, 1, 4]).unwrap()
    }

    /// Parameters inside [0.05, 0.95]³.
    fn parameters() -> Vec<DVec3> {
        let mut out = Vec::new();
        for a in 0..6 {
            for b in 0..6 {
                for c in 0..6 {
                    out.push(DVec3::new(a as f64, b as f64, c as f64) * 0.18 + 0.05);
                }
            }
        }
        out
    }

    #[test]
    fn freezing_inverts_the_lattice_and_the_undisplaced_one_is_the_identity() {
        let e = sector();
        let (mut round_trip, mut parameter, mut identity): (f64, f64, f64) = (0.0, 0.0, 0.0);
        for x in parameters() {
            let p = e.h.eval(x).0;
            let frozen = e.freeze(p).expect("inside the lattice");
            round_trip = round_trip.max((e.h.eval(frozen).0 - p).length());
            parameter = parameter.max((frozen - x).length());
            let (q, j) = e.apply_with_jacobian(p).unwrap();
            identity = identity
                .max((q - p).length())
                .max((j - DMat3::IDENTITY).abs().to_cols_array().iter().copied().fold(0.0, f64::max));
        }
        println!("EFFD sector: max |h(h⁻¹(p)) - p| = {round_trip:.1e}, max |h⁻¹(h(x)) - x| = {parameter:.1e}, identity off by {identity:.1e}");
        assert!(round_trip < 1e-12 && parameter < 1e-10 && identity < 1e-10);
        // Outside: the axis, beyond the outer radius, behind the sector.
        for p in [DVec3::new(0.1, 0.0, 0.3), DVec3::new(2.0, 0.1, 0.3), DVec3::new(-1.0, 0.1, 0.3)] {
            assert_eq!(e.freeze(p), None, "{p}");
        }
        assert!(Effd::sector(DVec3::ZERO, [1.0, 0.5], 1.0, 1.0, [1, 1, 1]).is_err());
        assert!(Effd::sector(DVec3::ZERO, [0.5, 1.0], 1.0, 7.0, [1, 1, 1]).is_err());
    }

    #[test]
    fn a_displaced_lattice_maps_h_of_x_to_the_bernstein_sum_of_g() {
        let mut e = sector();
        e.displace([1, 1, 2], DVec3::new(0.0, 0.4, 0.1)).unwrap();
        e.displace([2, 0, 3], DVec3::new(0.2, -0.1, 0.0)).unwrap();
        let mut worst: f64 = 0.0;
        let h = 1e-6;
        for x in parameters() {
            let p = e.h.eval(x).0;
            let (q, j) = e.apply_with_jacobian(p).unwrap();
            worst = worst.max((q - bernstein_sum(e.volume(), x)).length());
            for (axis, d) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                let (a, b) = (e.apply_with_jacobian(p + d * h).unwrap().0, e.apply_with_jacobian(p - d * h).unwrap().0);
                let central = (a - b) / (2.0 * h);
                assert!((j.col(axis) - central).length() < 1e-6, "{x}: {} vs {central}", j.col(axis));
            }
        }
        println!("EFFD sector, displaced: max |f(h(x)) - Σ g_ijk B B B| = {worst:.1e}");
        assert!(worst < 1e-12);
    }
}
