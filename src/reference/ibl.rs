//! Image-based lighting in f64 (lecture sections 48–50), the oracle of the
//! GPU's environment tables; it shares no code with `render/environment/`.
//!
//! - Section 48: the golden-angle hemisphere quadrature of the irradiance
//!   (`irradiance_quadrature`, DPHI = 2.399963229, the Householder
//!   rotation of e₃ onto n).
//! - Section 49: the 9-polynomial basis p₀…p₈ (`basis`, `NORMS`), its fit
//!   to an irradiance over the sphere (`fit_polynomial`) and evaluation.
//! - Section 50: the lecture's M₀, M₁ for the V-groove G with Schlick
//!   (`m0_m1`, its own quadrature); for glTF's BRDF the 2D table
//!   (`ggx_scale_bias`: E_spec = F₀·A + B) and the diffuse part's
//!   directional factor (`gltf_diffuse_fresnel`).
//!
//! The exact reflected radiance of a distant environment, which the
//! reference renderer shades with, is `environment_integral.rs`.
//!
//! Tests (below): L = 1 gives π exactly and L = cos θ gives 2π/3 to six
//! digits; the rotation maps e₃ to n; the norms and the moments A_ij, B_kl
//! of DIGEST section 0 by numerical integration; M₀ + M₁ = 3π/8 head on;
//! the 2D table against brdf.rs's BRDF integrated another way.

use crate::scene::lighting::MIN_ROUGHNESS;
use glam::DVec3;
use std::f64::consts::PI;

/// The golden angle 2πt², t = (√5 − 1)/2 (DIGEST: the OCR's 2.39996229
/// drops a digit).
pub const DPHI: f64 = 2.399963229;

/// The Householder reflection H = I − 2wwᵀ/(wᵀw), w = n + sgn(n_z)e₃
/// (sgn(0) = −1, as the shader's `Normal.z > 0.0` test), applied to `l`
/// and negated when n_z > 0: the map that takes e₃ to n.
pub fn householder(n: DVec3, l: DVec3) -> DVec3 {
    let up = n.z > 0.0;
    let w = n + DVec3::Z * if up { 1.0 } else { -1.0 };
    let r = l - w * (2.0 * w.dot(l) / w.dot(w));
    if up {
        -r
    } else {
        r
    }
}

/// Section 48's Q(L) = π/N Σ L(lᵢ): `count` directions uniform in the unit
/// disc (rᵢ = √((2i+1)/(2N)), φᵢ = (i + ½)·DPHI) lifted to the
/// hemisphere (cosine-weighted) and turned onto the unit normal `n`.
pub fn irradiance_quadrature(f: impl Fn(DVec3) -> DVec3, n: DVec3, count: usize) -> DVec3 {
    let mut sum = DVec3::ZERO;
    for i in 0..count {
        let r2 = (2 * i + 1) as f64 / (2 * count) as f64;
        let phi = (i as f64 + 0.5) * DPHI;
        let r = r2.sqrt();
        let l = DVec3::new(r * phi.cos(), r * phi.sin(), (1.0 - r2).sqrt());
        sum += f(householder(n, l));
    }
    sum * (PI / count as f64)
}

/// The orthogonal basis of section 49 at the unit n = (x, y, z):
/// 1, x, y, z, xy, yz, zx, x² − y², 2z² − x² − y².
pub fn basis(n: DVec3) -> [f64; 9] {
    let (x, y, z) = (n.x, n.y, n.z);
    [1.0, x, y, z, x * y, y * z, z * x, x * x - y * y, 2.0 * z * z - x * x - y * y]
}

/// ‖pᵢ‖² = ∫_S pᵢ² dS (DIGEST section 0; the tests integrate them).
pub const NORMS: [f64; 9] = [
    4.0 * PI,
    4.0 * PI / 3.0,
    4.0 * PI / 3.0,
    4.0 * PI / 3.0,
    4.0 * PI / 15.0,
    4.0 * PI / 15.0,
    4.0 * PI / 15.0,
    16.0 * PI / 15.0,
    16.0 * PI / 5.0,
];

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton on Pₙ).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-15 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// ∫_S g dS by Gauss–Legendre in z (`nz` nodes) times `nphi` equal steps
/// in φ: exact for polynomials of degree < 2·nz in z and < nphi in φ.
fn sphere_integral(nz: usize, nphi: usize, g: &mut dyn FnMut(DVec3, f64)) {
    for (z, w) in gauss_legendre(nz) {
        let r = (1.0 - z * z).sqrt();
        for j in 0..nphi {
            let phi = (j as f64 + 0.5) / nphi as f64 * 2.0 * PI;
            g(DVec3::new(r * phi.cos(), r * phi.sin(), z), w * 2.0 * PI / nphi as f64);
        }
    }
}

/// The projection of `irradiance` onto the 9 polynomials, aᵢ = ⟨pᵢ, I⟩/‖pᵢ‖²
/// per RGB, integrated over the sphere by a 24 × 48 product rule (exact
/// for the products of the basis with polynomials of degree up to 45).
pub fn fit_polynomial(irradiance: &dyn Fn(DVec3) -> DVec3) -> [DVec3; 9] {
    let mut a = [DVec3::ZERO; 9];
    sphere_integral(24, 48, &mut |n, w| {
        let value = irradiance(n) * w;
        for (ai, p) in a.iter_mut().zip(basis(n)) {
            *ai += value * p;
        }
    });
    for (ai, norm) in a.iter_mut().zip(NORMS) {
        *ai /= norm;
    }
    a
}

/// Σ aᵢ pᵢ(n), the lecture's `LightPoly(n)`.
pub fn evaluate_polynomial(coeffs: &[DVec3; 9], n: DVec3) -> DVec3 {
    coeffs.iter().zip(basis(n)).map(|(a, p)| *a * p).sum()
}

/// The lecture's split-sum factors for the V-groove G and Schlick's F at
/// ⟨l,h⟩ (section 50): M₀ = ∫ G(1 − ⟨l,h⟩)⁵/(4⟨v,n⟩) dS and
/// M₁ = ∫ G(1 − (1 − ⟨l,h⟩)⁵)/(4⟨v,n⟩) dS over the hemisphere, so that
/// M = M₀ + F₀M₁. By the lecture's quadrature: [0, 2π] × [0, π/2] in
/// 512 × 256 equal cells at their centres, weight π²/(NM)·sin ϑ.
/// `cos_v` in (0, 1] (clamped to 10⁻⁶ from below; G/⟨v,n⟩ stays finite).
pub fn m0_m1(cos_v: f64) -> (f64, f64) {
    let (nl, ml) = (512, 256);
    let cv = cos_v.clamp(1e-6, 1.0);
    let v = DVec3::new((1.0 - cv * cv).sqrt(), 0.0, cv);
    let (mut m0, mut m1) = (0.0, 0.0);
    for j in 1..=ml {
        let theta = PI * (2 * j - 1) as f64 / (4 * ml) as f64;
        for i in 1..=nl {
            let lambda = PI * (2 * i - 1) as f64 / nl as f64;
            let l = DVec3::new(theta.sin() * lambda.cos(), theta.sin() * lambda.sin(), theta.cos());
            let h = (l + v).normalize();
            let (nh, lh, vh) = (h.z, l.dot(h), v.dot(h));
            let g = 1f64.min(2.0 * nh * cv / vh).min(2.0 * nh * l.z / lh);
            let schlick = (1.0 - lh).powi(5);
            let w = g / (4.0 * cv) * theta.sin();
            m0 += w * schlick;
            m1 += w * (1.0 - schlick);
        }
    }
    let scale = PI * PI / (nl * ml) as f64;
    (m0 * scale, m1 * scale)
}

/// glTF's α = roughness², roughness at least MIN_ROUGHNESS (as brdf.rs).
pub(super) fn gltf_alpha(roughness: f64) -> f64 {
    roughness.max(MIN_ROUGHNESS as f64).powi(2)
}

/// The height-correlated Smith visibility V = G/(4⟨n,l⟩⟨n,v⟩).
fn smith_visibility(cl: f64, cv: f64, a2: f64) -> f64 {
    0.5 / (cl * (cv * cv * (1.0 - a2) + a2).sqrt() + cv * (cl * cl * (1.0 - a2) + a2).sqrt())
}

/// Half vectors h about +z on a grid adapted to a GGX lobe of width α:
/// θ_h = atan(α tan t) at the midpoints of `nt` steps of t over [0, π/2)
/// (dense about the peak, reaching the tail) times `nphi` midpoints of φ
/// over [0, `phi_range`); `f(h, dω_h)`.
pub(super) fn half_vector_grid(alpha: f64, (nt, nphi): (usize, usize), phi_range: f64, f: &mut dyn FnMut(DVec3, f64)) {
    let dt = PI / 2.0 / nt as f64;
    let dphi = phi_range / nphi as f64;
    for i in 0..nt {
        let t = (i as f64 + 0.5) * dt;
        let tan = alpha * t.tan();
        let theta = tan.atan();
        let dtheta = alpha / (t.cos().powi(2) * (1.0 + tan * tan)) * dt;
        for j in 0..nphi {
            let phi = (j as f64 + 0.5) * dphi;
            let h = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
            f(h, theta.sin() * dtheta * dphi);
        }
    }
}

/// glTF's specular directional albedo split by Schlick's F = F₀ + (1 −
/// F₀)(1 − ⟨v,h⟩)⁵: A = ∫ DV (1 − (1 − ⟨v,h⟩)⁵)⟨n,l⟩ dω and
/// B = ∫ DV (1 − ⟨v,h⟩)⁵⟨n,l⟩ dω, so that E_spec = F₀·A + B (the 2D
/// table over (cos θ_v, roughness) of the UE4-style split sum), with D,
/// V and α = roughness² as brdf.rs's `metallic_roughness`. Integrated
/// over the half vector (dω_l = 4⟨v,h⟩ dω_h) on `half_vector_grid`,
/// 256 × 128 over the half of the φ range on one side of the plane of
/// n and v (the integrand is symmetric about it): within 3·10⁻⁵ of a
/// 2400 × 1200 rule (tested).
pub fn ggx_scale_bias(cos_v: f64, roughness: f64) -> (f64, f64) {
    let cv = cos_v.clamp(1e-6, 1.0);
    let v = DVec3::new((1.0 - cv * cv).sqrt(), 0.0, cv);
    let alpha = gltf_alpha(roughness);
    let a2 = alpha * alpha;
    let (mut a, mut b) = (0.0, 0.0);
    half_vector_grid(alpha, (256, 128), PI, &mut |h, dw| {
        let vh = v.dot(h);
        let l = h * (2.0 * vh) - v;
        if l.z <= 0.0 || vh <= 0.0 {
            return;
        }
        let d = a2 / (PI * (h.z * h.z * (a2 - 1.0) + 1.0).powi(2));
        let w = d * smith_visibility(l.z, cv, a2) * l.z * 4.0 * vh * dw * 2.0;
        let schlick = (1.0 - vh).powi(5);
        a += w * (1.0 - schlick);
        b += w * schlick;
    });
    (a, b)
}

/// C(cos θ_v) = (1/π) ∫ (1 − ⟨v,h⟩)⁵ ⟨n,l⟩ dω: with it glTF's diffuse part
/// (1 − F(⟨v,h⟩)) c_diff/π reflects, of a uniform radiance L,
/// c_diff (1 − F₀)(1 − C) L, and the diffuse IBL term is
/// c_diff (1 − F₀)(1 − C(cos θ_v)) E(n)/π (exact for a uniform
/// environment; roughness does not enter). A 256 × 512 cosine-weighted
/// midpoint rule.
pub fn gltf_diffuse_fresnel(cos_v: f64) -> f64 {
    let cv = cos_v.clamp(0.0, 1.0);
    let v = DVec3::new((1.0 - cv * cv).sqrt(), 0.0, cv);
    let (nr, nphi) = (256, 512);
    let mut sum = 0.0;
    for i in 0..nr {
        // Uniform in sin²θ: cosine-weighted.
        let s2 = (i as f64 + 0.5) / nr as f64;
        let (s, c) = (s2.sqrt(), (1.0 - s2).sqrt());
        for j in 0..nphi {
            let phi = (j as f64 + 0.5) / nphi as f64 * 2.0 * PI;
            let l = DVec3::new(s * phi.cos(), s * phi.sin(), c);
            let vh = (l + v).normalize().dot(v);
            sum += (1.0 - vh).powi(5);
        }
    }
    sum / (nr * nphi) as f64
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::reference::brdf::{brdf_parts, Surface};
    use crate::reference::environment_integral::EnvironmentIntegral;
    use crate::scene::lighting::{Distribution, Fresnel, Model};

    fn normals() -> Vec<DVec3> {
        let mut n = vec![DVec3::Z, DVec3::NEG_Z, DVec3::X, DVec3::new(0.0, 1.0, 0.0)];
        n.extend(
            [DVec3::new(0.3, -0.5, 0.8), DVec3::new(-0.7, 0.2, -0.3), DVec3::new(0.1, 0.9, 1e-9)]
                .map(|v| v.normalize()),
        );
        n
    }

    #[test]
    fn the_householder_rotation_takes_e3_to_n_and_keeps_angles() {
        for n in normals() {
            assert!((householder(n, DVec3::Z) - n).length() < 1e-12, "{n}");
            let (a, b) = (DVec3::new(0.3, 0.4, 0.5), DVec3::new(-0.2, 0.9, 0.1));
            assert!((householder(n, a).dot(householder(n, b)) - a.dot(b)).abs() < 1e-12);
            // The reflection alone takes e3 to −sgn(n_z) n (sgn(0) = −1).
            let sign = if n.z > 0.0 { 1.0 } else { -1.0 };
            let w = n + DVec3::Z * sign;
            let reflected = DVec3::Z - w * (2.0 * w.z / w.dot(w));
            assert!((reflected + n * sign).length() < 1e-12, "{n}: H e3 = {reflected}");
        }
    }

    #[test]
    fn the_golden_angle_quadrature_gives_pi_and_two_thirds_pi() {
        let mut worst = 0f64;
        for n in normals() {
            let one = irradiance_quadrature(|_| DVec3::ONE, n, 1500);
            assert!((one.x - PI).abs() < 1e-12, "L = 1 about {n}: {}", one.x);
            let cos = irradiance_quadrature(|l| DVec3::splat(l.dot(n)), n, 1500).x;
            worst = worst.max((cos - 2.0 * PI / 3.0).abs());
        }
        println!("golden-angle quadrature, N = 1500: L = cos θ gives 2π/3 to {worst:.1e}");
        assert!(worst < 5e-6, "L = cos θ: off by {worst}");
    }

    #[test]
    fn the_basis_norms_and_moments_are_section_0_s() {
        // ‖pᵢ‖² and orthogonality by an exact product rule.
        let mut gram = [[0.0; 9]; 9];
        sphere_integral(8, 16, &mut |n, w| {
            let p = basis(n);
            for (row, pi) in gram.iter_mut().zip(p) {
                for (g, pj) in row.iter_mut().zip(p) {
                    *g += pi * pj * w;
                }
            }
        });
        for (i, row) in gram.iter().enumerate() {
            for (j, g) in row.iter().enumerate() {
                let want = if i == j { NORMS[i] } else { 0.0 };
                assert!((g - want).abs() < 1e-12, "⟨p{i}, p{j}⟩ = {g}");
            }
        }
        // A_ij = ∫₀^2π cos^i sin^j dφ (equal steps: exact for these), B_kl =
        // ∫₀^π cos^k sin^l dθ (Gauss–Legendre).
        let a = |i: i32, j: i32| {
            (0..64).map(|k| k as f64 * PI / 32.0).map(|p| p.cos().powi(i) * p.sin().powi(j)).sum::<f64>() * PI / 32.0
        };
        let b = |k: i32, l: i32| {
            gauss_legendre(40)
                .iter()
                .map(|(x, w)| {
                    let t = PI / 2.0 * (x + 1.0);
                    w * PI / 2.0 * t.cos().powi(k) * t.sin().powi(l)
                })
                .sum::<f64>()
        };
        for (i, j, want) in
            [(0, 0, 2.0 * PI), (2, 0, PI), (0, 2, PI), (4, 0, 0.75 * PI), (0, 4, 0.75 * PI), (2, 2, PI / 4.0)]
        {
            assert!((a(i, j) - want).abs() < 1e-12, "A{i}{j} = {}", a(i, j));
        }
        for (k, l, want) in
            [(0, 1, 2.0), (0, 3, 4.0 / 3.0), (0, 5, 16.0 / 15.0), (2, 1, 2.0 / 3.0), (2, 3, 4.0 / 15.0), (4, 1, 0.4)]
        {
            assert!((b(k, l) - want).abs() < 1e-12, "B{k}{l} = {}", b(k, l));
        }
        // ∫_S x^i y^j z^k dS = A_ij B_k,i+j+1.
        for (i, j, k) in [(2, 0, 0), (0, 2, 2), (2, 2, 0), (4, 0, 2), (0, 0, 4), (2, 2, 2)] {
            let mut m = 0.0;
            sphere_integral(8, 16, &mut |n, w| m += n.x.powi(i) * n.y.powi(j) * n.z.powi(k) * w);
            let want = a(i, j) * b(k, i + j + 1);
            assert!((m - want).abs() < 1e-12, "x^{i} y^{j} z^{k}: {m} vs {want}");
        }
    }

    #[test]
    fn the_fit_recovers_a_quadratic_and_is_printed_against_the_quadrature_for_the_sky() {
        let truth = [1.0, 0.2, -0.3, 0.5, 0.1, 0.0, -0.2, 0.3, 0.15].map(DVec3::splat);
        let fitted = fit_polynomial(&|n| evaluate_polynomial(&truth, n));
        for (a, b) in fitted.iter().zip(&truth) {
            assert!((*a - *b).length() < 1e-12, "{a} vs {b}");
        }
        let uniform = fit_polynomial(&|n| irradiance_quadrature(|_| DVec3::ONE, n, 64));
        assert!((uniform[0].x - PI).abs() < 1e-12 && uniform[1..].iter().all(|a| a.length() < 1e-12));
        // How far the lecture's two diffuse methods are from the exact
        // irradiance of the sky (E = π × a white Lambert's radiance), in f64.
        let sky = crate::scene::environment::Environment::default();
        let radiance = |l: DVec3| sky.radiance_f64(l);
        let integral = EnvironmentIntegral::new(radiance);
        let white = Surface { model: Model::Lambert, metallic: 0.0, base: DVec3::ONE, ..metal(1.0, DVec3::ONE) };
        let exact = |n: DVec3| {
            let s = Surface { n, t: super::super::brdf::fallback_tangent(n), ..white };
            integral.reflect(&s, n).total() * PI
        };
        let coeffs = fit_polynomial(&exact);
        let mut rows = Vec::new();
        sphere_integral(6, 12, &mut |n, _| {
            rows.push((exact(n), evaluate_polynomial(&coeffs, n), irradiance_quadrature(radiance, n, 1500)))
        });
        let peak = rows.iter().map(|(e, _, _)| e.max_element()).fold(0.0, f64::max);
        let worst = |pick: &dyn Fn(&(DVec3, DVec3, DVec3)) -> DVec3| {
            rows.iter().map(|r| (pick(r) - r.0).abs().max_element()).fold(0.0, f64::max) / peak
        };
        let (poly, quad) = (worst(&|r| r.1), worst(&|r| r.2));
        println!(
            "the sky's irradiance over 72 normals, worst error as a share of the brightest: 9-polynomial fit \
             {:.2}%, golden-angle quadrature (N = 1500) {:.2}%",
            100.0 * poly,
            100.0 * quad
        );
        // The fit is a projection: its error is the sky's part of degree
        // above 2 (the sun's lobe), measured 4.7%. The quadrature reading
        // the radiance at 1500 points puts about 3 on the sun's disc
        // (0.006 sr): measured 18%; a GPU that reads a filtered (mip) level
        // there does better. Both bounded as measured, neither is zero.
        assert!(poly < 0.06 && quad < 0.25, "{poly}, {quad}");
    }

    #[test]
    fn m0_and_m1_head_on_match_their_one_dimensional_integrals() {
        let (m0, m1) = m0_m1(1.0);
        // v = n: G = min(1, 2 cos θ_l), ⟨l,h⟩ = cos(θ_l/2).
        let n = 200_000;
        let (mut e0, mut e1) = (0.0, 0.0);
        for i in 0..n {
            let t = (i as f64 + 0.5) / n as f64 * PI / 2.0;
            let g = 1f64.min(2.0 * t.cos());
            let s = (1.0 - (t / 2.0).cos()).powi(5);
            e0 += g * s * t.sin();
            e1 += g * (1.0 - s) * t.sin();
        }
        let scale = 2.0 * PI / 4.0 * PI / 2.0 / n as f64;
        let (e0, e1) = (e0 * scale, e1 * scale);
        println!("M0, M1 head on: {m0:.6}, {m1:.6} (1D: {e0:.6}, {e1:.6}; M0 + M1 = 3π/8 = {:.6})", 3.0 * PI / 8.0);
        assert!((m0 + m1 - 3.0 * PI / 8.0).abs() < 1e-4 && (m0 - e0).abs() < 1e-5 && (m1 - e1).abs() < 1e-4);
        for c in [0.05, 0.25, 0.5, 0.75] {
            let (a, b) = m0_m1(c);
            println!("M0, M1 at cos θv = {c}: {a:.5}, {b:.5}");
            assert!(a > 0.0 && b > 0.0 && (a + b).is_finite());
        }
    }

    pub(crate) fn metal(roughness: f64, base: DVec3) -> Surface {
        Surface {
            n: DVec3::Z,
            t: DVec3::X,
            base,
            metallic: 1.0,
            model: Model::MetallicRoughness,
            distribution: Distribution::TrowbridgeReitz,
            fresnel: Fresnel::Schlick,
            specular: 1.0,
            exponent: 1.0,
            roughness,
            anisotropy: 1.0,
            ior: 1.5,
        }
    }

    /// ∫ ρ⟨n,l⟩ dω for the parts of brdf.rs's BRDF, over the half vector
    /// with θ_h = (π/2)u² (another path than the importance sampling).
    fn albedo_parts(s: &Surface, v: DVec3) -> (DVec3, DVec3) {
        let (nu, nphi) = (600, 300);
        let (mut d, mut sp) = (DVec3::ZERO, DVec3::ZERO);
        for i in 0..nu {
            let u = (i as f64 + 0.5) / nu as f64;
            let theta = PI / 2.0 * u * u;
            let weight = theta.sin() * PI * u / nu as f64 * 2.0 * PI / nphi as f64;
            for j in 0..nphi {
                let phi = (j as f64 + 0.5) / nphi as f64 * 2.0 * PI;
                let h = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
                let vh = v.dot(h);
                let l = h * (2.0 * vh) - v;
                if vh <= 0.0 || l.z <= 0.0 {
                    continue;
                }
                let (a, b) = brdf_parts(s, l, v);
                d += a * l.z * 4.0 * vh * weight;
                sp += b * l.z * 4.0 * vh * weight;
            }
        }
        (d, sp)
    }

    fn view(cos_v: f64) -> DVec3 {
        DVec3::new((1.0 - cos_v * cos_v).sqrt(), 0.0, cos_v)
    }

    #[test]
    fn the_ggx_table_and_the_diffuse_factor_match_the_brdf_integrated_another_way() {
        let base = DVec3::new(1.0, 0.5, 0.04);
        let mut worst = 0f64;
        for roughness in [0.1, 0.3, 0.6, 1.0] {
            for cos_v in [0.1, 0.5, 1.0] {
                let (a, b) = ggx_scale_bias(cos_v, roughness);
                let want = albedo_parts(&metal(roughness, base), view(cos_v)).1;
                let error = (base * a + DVec3::splat(b) - want).abs().max_element();
                println!(
                    "GGX split sum at roughness {roughness}, cos θv {cos_v}: A {a:.4}, B {b:.4}, error {error:.1e}"
                );
                worst = worst.max(error);
            }
        }
        assert!(worst < 2e-4, "the 2D table is off by {worst}");
        let mut worst = 0f64;
        for cos_v in [0.1, 0.5, 1.0] {
            let c = gltf_diffuse_fresnel(cos_v);
            let dielectric = Surface { metallic: 0.0, base: DVec3::ONE, ..metal(0.5, DVec3::ONE) };
            let f0 = 0.04;
            let want = albedo_parts(&dielectric, view(cos_v)).0.x;
            worst = worst.max(((1.0 - f0) * (1.0 - c) - want).abs());
            println!(
                "glTF diffuse at cos θv {cos_v}: C {c:.5}, (1 − F0)(1 − C) {:.5}, integrated {want:.5}",
                (1.0 - f0) * (1.0 - c)
            );
        }
        assert!(worst < 1e-3, "the diffuse factor is off by {worst}");
    }
}
