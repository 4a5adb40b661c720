//! Free-form deformation (lecture section 69, Sederberg and Parry 1986): a
//! trivariate Bézier volume over a box (a parallelepiped with edge vectors
//! S, T, U from an origin) of (l+1)(m+1)(n+1) control points deforms
//! every point embedded in it, and its normals by the inverse transpose of
//! the deformation's Jacobian (section 3).
//!
//! - A point x has local coordinates (s, t, u) = [S T U]⁻¹ (x − origin);
//!   its image is Σ f_ijk Bᵢˡ(s) Bⱼᵐ(t) Bₖⁿ(u), evaluated by de Casteljau
//!   along u, then t, then s (`geom::bezier`).
//! - The Bernstein map is a polynomial, applied to every point: outside
//!   the box it extrapolates smoothly (nothing tears), so keep an object
//!   inside its lattice for the classical deformation.
//! - The Jacobian is ∂f/∂(s,t,u) · [S T U]⁻¹, the partials from the
//!   difference lattices Δ₁, Δ₂, Δ₃ (the hodograph in each direction).
//!
//! EFFD (section 70), lattices of other shapes, is `effd.rs`.
//!
//! Oracle: the tests (the undisplaced lattice is the identity to 1e-12; a
//! displaced one against the Bernstein sum written out term by term; the
//! Jacobian against central differences; the volume change of a linear
//! stretch and of a nonlinear bulge against the Jacobian's integral by
//! Gauss–Legendre quadrature, with the deformed mesh's volume by the
//! divergence theorem).

use super::bezier::{de_casteljau, hodograph};
use glam::{DMat3, DVec3};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FfdError {
    #[error("the lattice's degree in each direction must be at least 1 (got {0:?})")]
    Degree([usize; 3]),
    #[error(
        "the lattice's edge vectors are degenerate (their box has no volume): give three independent, non-zero edges"
    )]
    Degenerate,
    #[error("control point index {index:?} is out of range: the lattice has indices up to {max:?}")]
    Index { index: [usize; 3], max: [usize; 3] },
    #[error("a control point's move must be finite")]
    NonFinite,
}

/// A trivariate Bézier volume: control points f_ijk of degrees (l, m, n),
/// over (s, t, u) in [0, 1]³.
#[derive(Debug, Clone, PartialEq)]
pub struct BezierVolume {
    degrees: [usize; 3],
    /// f_ijk at (i (m+1) + j) (n+1) + k.
    points: Vec<DVec3>,
}

impl BezierVolume {
    /// The volume whose control point (i, j, k) is `point(i, j, k)`.
    pub fn new(degrees: [usize; 3], point: impl Fn(usize, usize, usize) -> DVec3) -> Result<BezierVolume, FfdError> {
        if degrees.contains(&0) {
            return Err(FfdError::Degree(degrees));
        }
        let [l, m, n] = degrees;
        let mut points = Vec::with_capacity((l + 1) * (m + 1) * (n + 1));
        for i in 0..=l {
            for j in 0..=m {
                for k in 0..=n {
                    points.push(point(i, j, k));
                }
            }
        }
        Ok(BezierVolume { degrees, points })
    }

    pub fn degrees(&self) -> [usize; 3] {
        self.degrees
    }

    /// The control points, f_ijk at `index([i, j, k])`.
    pub fn points(&self) -> &[DVec3] {
        &self.points
    }

    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        let [_, m, n] = self.degrees;
        (i * (m + 1) + j) * (n + 1) + k
    }

    /// Move control point (i, j, k) by `by`.
    pub fn displace(&mut self, ijk: [usize; 3], by: DVec3) -> Result<(), FfdError> {
        if ijk.iter().zip(&self.degrees).any(|(i, d)| i > d) {
            return Err(FfdError::Index { index: ijk, max: self.degrees });
        }
        if !by.is_finite() {
            return Err(FfdError::NonFinite);
        }
        let i = self.index(ijk);
        self.points[i] += by;
        Ok(())
    }

    /// The point at (s, t, u), and its partials ∂/∂s, ∂/∂t, ∂/∂u (as
    /// columns), by de Casteljau on the lattice and its differences.
    pub fn eval(&self, stu: DVec3) -> (DVec3, DMat3) {
        let [l, m, n] = self.degrees;
        // Along u: an (l+1) x (m+1) net, and its u-derivative.
        let mut net = Vec::with_capacity((l + 1) * (m + 1));
        let mut net_u = Vec::with_capacity((l + 1) * (m + 1));
        for row in self.points.chunks_exact(n + 1) {
            net.push(de_casteljau(row, stu.z));
            net_u.push(de_casteljau(&hodograph(row), stu.z));
        }
        // Along t: l+1 points (and their t- and u-derivatives).
        let mut curve = Vec::with_capacity(l + 1);
        let mut curve_t = Vec::with_capacity(l + 1);
        let mut curve_u = Vec::with_capacity(l + 1);
        for (column, column_u) in net.chunks_exact(m + 1).zip(net_u.chunks_exact(m + 1)) {
            curve.push(de_casteljau(column, stu.y));
            curve_t.push(de_casteljau(&hodograph(column), stu.y));
            curve_u.push(de_casteljau(column_u, stu.y));
        }
        let p = de_casteljau(&curve, stu.x);
        let ds = de_casteljau(&hodograph(&curve), stu.x);
        let dt = de_casteljau(&curve_t, stu.x);
        let du = de_casteljau(&curve_u, stu.x);
        (p, DMat3::from_cols(ds, dt, du))
    }

    /// The lattice's lines: each pair of control points that differ by one
    /// in one index.
    pub fn lattice_edges(&self) -> Vec<(DVec3, DVec3)> {
        let [l, m, n] = self.degrees;
        let mut edges = Vec::new();
        for i in 0..=l {
            for j in 0..=m {
                for k in 0..=n {
                    let here = self.points[self.index([i, j, k])];
                    for (step, ok) in [([i + 1, j, k], i < l), ([i, j + 1, k], j < m), ([i, j, k + 1], k < n)] {
                        if ok {
                            edges.push((here, self.points[self.index(step)]));
                        }
                    }
                }
            }
        }
        edges
    }
}

/// The lattice over a box (Sederberg–Parry).
#[derive(Debug, Clone, PartialEq)]
pub struct Ffd {
    origin: DVec3,
    /// Columns S, T, U.
    axes: DMat3,
    inverse: DMat3,
    volume: BezierVolume,
}

impl Ffd {
    /// The undisplaced lattice f_ijk = origin + i/l S + j/m T + k/n U,
    /// which is the identity map.
    pub fn new(origin: DVec3, axes: [DVec3; 3], degrees: [usize; 3]) -> Result<Ffd, FfdError> {
        let m = DMat3::from_cols(axes[0], axes[1], axes[2]);
        let scale = axes[0].length() * axes[1].length() * axes[2].length();
        if !(scale.is_finite() && origin.is_finite() && m.determinant().abs() > 1e-12 * scale && scale > 0.0) {
            return Err(FfdError::Degenerate);
        }
        let [l, mm, n] = degrees.map(|d| d.max(1) as f64);
        let volume =
            BezierVolume::new(degrees, |i, j, k| origin + m * DVec3::new(i as f64 / l, j as f64 / mm, k as f64 / n))?;
        Ok(Ffd { origin, axes: m, inverse: m.inverse(), volume })
    }

    /// The control points.
    pub fn volume(&self) -> &BezierVolume {
        &self.volume
    }

    /// Move control point (i, j, k) by `by`.
    pub fn displace(&mut self, ijk: [usize; 3], by: DVec3) -> Result<(), FfdError> {
        self.volume.displace(ijk, by)
    }

    /// (s, t, u) of a point: [S T U]⁻¹ (x − origin).
    pub fn local(&self, x: DVec3) -> DVec3 {
        self.inverse * (x - self.origin)
    }

    /// The deformed point.
    pub fn apply(&self, x: DVec3) -> DVec3 {
        self.volume.eval(self.local(x)).0
    }

    /// The deformed point and the deformation's Jacobian ∂f/∂x there.
    pub fn apply_with_jacobian(&self, x: DVec3) -> (DVec3, DMat3) {
        let (p, j) = self.volume.eval(self.local(x));
        (p, j * self.inverse)
    }

    /// The box's edge vectors S, T, U (as columns).
    pub fn axes(&self) -> DMat3 {
        self.axes
    }
}

/// A normal carried through a deformation with Jacobian `j`: j⁻ᵀ n,
/// renormalised (section 3); `None` where j is singular.
pub fn deformed_normal(j: DMat3, n: DVec3) -> Option<DVec3> {
    let m = j.inverse().transpose() * n;
    (j.determinant().abs() > 1e-300 && m.is_finite()).then(|| m.normalize_or_zero()).filter(|m| *m != DVec3::ZERO)
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    fn binomial(n: usize, k: usize) -> f64 {
        (0..k).fold(1.0, |c, i| c * (n - i) as f64 / (i + 1) as f64)
    }

    fn bernstein(n: usize, i: usize, t: f64) -> f64 {
        binomial(n, i) * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32)
    }

    /// Σ f_ijk Bᵢˡ(s) Bⱼᵐ(t) Bₖⁿ(u), term by term.
    pub(in crate::geom) fn bernstein_sum(f: &BezierVolume, stu: DVec3) -> DVec3 {
        let [l, m, n] = f.degrees();
        let mut sum = DVec3::ZERO;
        for i in 0..=l {
            for j in 0..=m {
                for k in 0..=n {
                    let w = bernstein(l, i, stu.x) * bernstein(m, j, stu.y) * bernstein(n, k, stu.z);
                    sum += f.points()[f.index([i, j, k])] * w;
                }
            }
        }
        sum
    }

    fn skew_box() -> Ffd {
        let axes = [DVec3::new(2.0, 0.1, 0.0), DVec3::new(0.3, 1.5, 0.2), DVec3::new(-0.1, 0.2, 1.0)];
        Ffd::new(DVec3::new(-1.0, -0.5, 0.25), axes, [3, 2, 4]).unwrap()
    }

    /// Points of a 5³ grid in and a little around the box.
    fn samples(f: &Ffd) -> Vec<DVec3> {
        let mut out = Vec::new();
        for a in 0..5 {
            for b in 0..5 {
                for c in 0..5 {
                    let stu = DVec3::new(a as f64, b as f64, c as f64) * 0.3 - 0.1;
                    out.push(f.origin + f.axes() * stu);
                }
            }
        }
        out
    }

    #[test]
    fn an_undisplaced_lattice_is_the_identity() {
        let f = skew_box();
        let worst = samples(&f).iter().map(|&x| (f.apply(x) - x).length()).fold(0.0, f64::max);
        let jacobian = samples(&f)
            .iter()
            .map(|&x| {
                (f.apply_with_jacobian(x).1 - DMat3::IDENTITY)
                    .to_cols_array()
                    .iter()
                    .map(|e| e.abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        println!("identity lattice: max |f(x) - x| = {worst:.2e}, max |J - I| = {jacobian:.2e}");
        assert!(worst < 1e-12 && jacobian < 1e-12);
    }

    #[test]
    fn a_displaced_lattice_moves_points_as_the_bernstein_sum_says() {
        let mut f = skew_box();
        f.displace([1, 2, 3], DVec3::new(0.4, -0.3, 0.7)).unwrap();
        f.displace([3, 0, 0], DVec3::new(-0.2, 0.5, 0.1)).unwrap();
        f.displace([2, 1, 4], DVec3::new(0.0, 0.0, -0.6)).unwrap();
        let mut worst: f64 = 0.0;
        let mut moved: f64 = 0.0;
        for x in samples(&f) {
            let y = f.apply(x);
            worst = worst.max((y - bernstein_sum(f.volume(), f.local(x))).length());
            moved = moved.max((y - x).length());
        }
        println!("displaced lattice: max |de Casteljau - Bernstein sum| = {worst:.2e} (points moved up to {moved:.3})");
        assert!(worst < 1e-12 && moved > 0.1);
        // The Jacobian against central differences of the map.
        let h = 1e-5;
        for x in samples(&f) {
            let j = f.apply_with_jacobian(x).1;
            for (axis, e) in [DVec3::X, DVec3::Y, DVec3::Z].into_iter().enumerate() {
                let d = (f.apply(x + e * h) - f.apply(x - e * h)) / (2.0 * h);
                assert!((j.col(axis) - d).length() < 1e-7, "{x}: {} vs {d}", j.col(axis));
            }
        }
        assert_eq!(f.displace([4, 0, 0], DVec3::X), Err(FfdError::Index { index: [4, 0, 0], max: [3, 2, 4] }));
        assert_eq!(f.displace([0, 0, 0], DVec3::NAN), Err(FfdError::NonFinite));
        assert_eq!(Ffd::new(DVec3::ZERO, [DVec3::X, DVec3::Y, DVec3::X], [1, 1, 1]), Err(FfdError::Degenerate));
        assert_eq!(Ffd::new(DVec3::ZERO, [DVec3::X, DVec3::Y, DVec3::Z], [1, 0, 1]), Err(FfdError::Degree([1, 0, 1])));
    }

    /// The unit cube [0, 1]³ subdivided into 2·6·k² triangles,
    /// counter-clockwise from outside.
    fn cube_triangles(k: usize) -> Vec<[DVec3; 3]> {
        let mut out = Vec::new();
        for axis in 0..3 {
            for side in [0.0, 1.0] {
                let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
                let at = |i: usize, j: usize| {
                    let mut p = DVec3::splat(side);
                    p[a] = i as f64 / k as f64;
                    p[b] = j as f64 / k as f64;
                    p
                };
                for i in 0..k {
                    for j in 0..k {
                        let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                        // e_a x e_b = e_axis: counter-clockwise seen from +axis.
                        let tris = [[q[0], q[1], q[2]], [q[0], q[2], q[3]]];
                        out.extend(tris.map(|t| if side == 1.0 { t } else { [t[0], t[2], t[1]] }));
                    }
                }
            }
        }
        out
    }

    /// Volume enclosed by a closed triangle mesh (divergence theorem).
    fn enclosed_volume(tris: &[[DVec3; 3]]) -> f64 {
        tris.iter().map(|t| t[0].dot(t[1].cross(t[2]))).sum::<f64>() / 6.0
    }

    /// ∫ det J over the unit cube by Gauss–Legendre quadrature, 5 points per axis.
    fn jacobian_integral(f: &Ffd) -> f64 {
        let x = [-0.906_179_845_938_664, -0.538_469_310_105_683, 0.0, 0.538_469_310_105_683, 0.906_179_845_938_664];
        let w = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let mut sum = 0.0;
        for (a, wa) in x.iter().zip(w) {
            for (b, wb) in x.iter().zip(w) {
                for (c, wc) in x.iter().zip(w) {
                    let p = (DVec3::new(*a, *b, *c) + 1.0) / 2.0;
                    sum += wa * wb * wc * f.apply_with_jacobian(p).1.determinant();
                }
            }
        }
        sum / 8.0
    }

    #[test]
    fn volume_changes_match_the_jacobian_integral() {
        let unit = Ffd::new(DVec3::ZERO, [DVec3::X, DVec3::Y, DVec3::Z], [2, 2, 2]).unwrap();
        // A linear stretch: the far layer in x moved by 0.5 (det J = 1.5).
        let mut stretch = unit.clone();
        for j in 0..=2 {
            for k in 0..=2 {
                stretch.displace([1, j, k], DVec3::X * 0.25).unwrap();
                stretch.displace([2, j, k], DVec3::X * 0.5).unwrap();
            }
        }
        // A nonlinear bulge: the middle control points of the top face up,
        // the centre out along x.
        let mut bulge = unit.clone();
        bulge.displace([1, 2, 1], DVec3::Y * 0.6).unwrap();
        bulge.displace([1, 1, 1], DVec3::new(0.3, 0.2, -0.1)).unwrap();
        bulge.displace([2, 1, 2], DVec3::new(0.2, 0.0, 0.4)).unwrap();
        println!("deformation   ∫det J (Gauss 5³)   mesh volume, k = 4, 16, 64   |error| at 64");
        for (name, f, exact) in [("stretch", &stretch, Some(1.5)), ("bulge", &bulge, None)] {
            let integral = jacobian_integral(f);
            if let Some(e) = exact {
                assert!((integral - e).abs() < 1e-12, "{name}: {integral}");
            }
            let volumes: Vec<f64> = [4, 16, 64]
                .iter()
                .map(|&k| enclosed_volume(&cube_triangles(k).iter().map(|t| t.map(|p| f.apply(p))).collect::<Vec<_>>()))
                .collect();
            let error = (volumes[2] - integral).abs();
            println!(
                "{name:<12}  {integral:.12}      {:.9} {:.9} {:.9}   {error:.2e}",
                volumes[0], volumes[1], volumes[2]
            );
            // The mesh's error falls at second order in the edge length.
            let (e4, e16) = ((volumes[0] - integral).abs(), (volumes[1] - integral).abs());
            assert!(error < 1e-4 && (e16 < e4 / 8.0 || e4 < 1e-12), "{name}: {volumes:?} vs {integral}");
        }
        assert!((enclosed_volume(&cube_triangles(4)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn normals_follow_the_inverse_transpose() {
        let mut f = skew_box();
        f.displace([1, 1, 2], DVec3::new(0.3, -0.2, 0.5)).unwrap();
        // A plane through x with normal n: tangent vectors t ⟂ n map to J t,
        // which the deformed normal must be orthogonal to.
        let x = f.origin + f.axes() * DVec3::new(0.4, 0.6, 0.3);
        let n = DVec3::new(0.3, 0.8, -0.5).normalize();
        let j = f.apply_with_jacobian(x).1;
        let m = deformed_normal(j, n).unwrap();
        for t in [n.any_orthonormal_vector(), n.cross(n.any_orthonormal_vector())] {
            assert!(m.dot(j * t).abs() < 1e-12);
        }
        assert!((m.length() - 1.0).abs() < 1e-12 && m.dot(j * n) > 0.0);
    }
}
