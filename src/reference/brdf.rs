//! The lighting models in f64 (lecture sections 41, 42, 44–46): the CPU
//! twin of `shaders/common/brdf.glsl`, the oracle the deferred and forward
//! paths are checked against. The two follow the same lecture formulas
//! with the same choices, side by side, so a shared mistake would pass the
//! GPU-against-CPU tests; what checks this file against physics instead is
//! its own tests: the white furnace (directional albedo ≤ 1 for every
//! incident angle over a grid of the accepted parameters; exactly the
//! albedo for Lambert), Helmholtz reciprocity (ρ(l, v) = ρ(v, l)) with
//! Phong documented as the model that breaks it, D's normalisation
//! ∫ D ⟨n,h⟩ dω = 1 for every distribution, and Fresnel's F₀ and F(90°).
//!
//! Choices the lecture leaves open, made so that every albedo is bounded:
//! - Phong: W = ⟨n,l⟩/⟨n,v⟩, so ρ_s = s (m+1)/(2π) ⟨r,v⟩^m / ⟨n,v⟩. With
//!   W ≡ 1 (ρ_s ∝ ⟨r,v⟩^m/⟨n,l⟩) the albedo grows without bound as the
//!   light grazes; this W keeps it ≤ s for every angle (the integral of
//!   ⟨r,v⟩^m over the sphere is 2π/(m+1)) and is not symmetric in l and v,
//!   so Phong stays the lecture's non-reciprocal example.
//! - Blinn–Phong: W = ⟨n,l⟩·Z with Z = (e+1)/(8π) / max(⟨n,l⟩, ⟨n,v⟩)
//!   symmetric (the lecture's condition for reciprocity), e = 2m. Through
//!   the half-vector Jacobian dω_v = 4⟨l,h⟩dω_h the albedo is at most
//!   (e+1)/(2π) ∫⟨n,h⟩^e dω_h = 1.
//! - Anisotropic Blinn–Phong: the same, times a (the lobe is about 1/a
//!   wider across the scratches); the furnace test checks the bound.
//! - Cook–Torrance: m_u = max(roughness, MIN_ROUGHNESS), m_v = max(a·m_u,
//!   MIN_ROUGHNESS) along the scratch direction t and n × t; F₀ =
//!   ((η−1)/(η+1))² for a dielectric, the base colour for a metal (mixed by
//!   metallic); exact F takes η per channel back from F₀.
//! - The lecture's ν (l and v on one side of the surface) zeroes the
//!   specular lobes when the viewer is behind the shading normal (a normal
//!   map can tilt it away) but keeps the diffuse part, as the forward
//!   pass always has: it then depends on the light alone.
//! - Ambient light is reflected by the diffuse part, k_d c_d.
//! - Diffuse colour c_d = base · (1 − metallic); the Phong family's
//!   specular colour s = mix(1, base, metallic) (grey for dielectrics, as
//!   the lecture says s usually is).

use crate::scene::lighting::{Distribution, Fresnel, Hemisphere, Model, MIN_ROUGHNESS};
use glam::DVec3;
use std::f64::consts::PI;

/// What the models read at a surface point.
#[derive(Debug, Clone, Copy)]
pub struct Surface {
    /// Unit shading normal, toward the viewer's side.
    pub n: DVec3,
    /// Unit scratch direction, orthogonal to n (anisotropic models).
    pub t: DVec3,
    pub base: DVec3,
    pub metallic: f64,
    pub model: Model,
    pub distribution: Distribution,
    pub fresnel: Fresnel,
    pub specular: f64,
    pub exponent: f64,
    pub roughness: f64,
    pub anisotropy: f64,
    pub ior: f64,
}

impl Surface {
    pub fn diffuse_color(&self) -> DVec3 {
        self.base * (1.0 - self.metallic)
    }

    fn specular_color(&self) -> DVec3 {
        DVec3::ONE.lerp(self.base, self.metallic)
    }

    fn f0(&self) -> DVec3 {
        let dielectric = ((self.ior - 1.0) / (self.ior + 1.0)).powi(2);
        DVec3::splat(dielectric).lerp(self.base, self.metallic)
    }
}

/// ρ(l, v) for unit l (toward the light) and v (toward the viewer), RGB,
/// 1/sr. Zero when the light is behind the surface; specular lobes are
/// zero when the viewer is (the lecture's ν).
pub fn brdf(s: &Surface, l: DVec3, v: DVec3) -> DVec3 {
    let (diffuse, specular) = brdf_parts(s, l, v);
    diffuse + specular
}

/// `brdf` as its diffuse and specular parts (ambient occlusion darkens
/// only the first).
pub fn brdf_parts(s: &Surface, l: DVec3, v: DVec3) -> (DVec3, DVec3) {
    let (cl, cv) = (s.n.dot(l), s.n.dot(v));
    if cl <= 0.0 {
        return (DVec3::ZERO, DVec3::ZERO);
    }
    let diffuse = s.diffuse_color() / PI;
    match s.model {
        Model::Lambert | Model::Hemispherical => (diffuse, DVec3::ZERO),
        Model::OrenNayar => (diffuse * oren_nayar(s, l, v), DVec3::ZERO),
        Model::MetallicRoughness if cv <= 0.0 => (diffuse, DVec3::ZERO),
        Model::MetallicRoughness => metallic_roughness(s, l, v),
        _ if cv <= 0.0 => (diffuse * (1.0 - s.specular), DVec3::ZERO),
        model => {
            let lobe = match model {
                Model::Phong => s.specular_color() * phong(s, l, v),
                Model::BlinnPhong => s.specular_color() * blinn_phong(s, s.n, (l + v).normalize(), 1.0, cl, cv),
                Model::AnisotropicBlinnPhong => {
                    let w = l + v;
                    let b = s.n.cross(s.t);
                    let h = (s.n * s.n.dot(w) + s.t * s.t.dot(w) + b * (s.anisotropy * b.dot(w))).normalize();
                    s.specular_color() * blinn_phong(s, s.n, h, s.anisotropy, cl, cv)
                }
                _ => cook_torrance(s, l, v),
            };
            (diffuse * (1.0 - s.specular), lobe * s.specular)
        }
    }
}

/// (m+1)/(2π) ⟨r,v⟩^m / ⟨n,v⟩, r the mirror of l.
fn phong(s: &Surface, l: DVec3, v: DVec3) -> f64 {
    let r = s.n * (2.0 * s.n.dot(l)) - l;
    let m = s.exponent;
    (m + 1.0) / (2.0 * PI) * r.dot(v).max(0.0).powf(m) / s.n.dot(v)
}

/// scale (e+1)/(8π) ⟨n,h⟩^e / max(⟨n,l⟩, ⟨n,v⟩), e = 2m.
fn blinn_phong(s: &Surface, n: DVec3, h: DVec3, scale: f64, cl: f64, cv: f64) -> f64 {
    let e = 2.0 * s.exponent;
    scale * (e + 1.0) / (8.0 * PI) * n.dot(h).max(0.0).powf(e) / cl.max(cv)
}

/// The microfacet distribution D(h): Beckmann–Spizzichino or
/// Trowbridge–Reitz, m_u along the scratch direction t, m_v across it.
fn distribution(s: &Surface, h: DVec3) -> f64 {
    let mu = s.roughness.max(MIN_ROUGHNESS as f64);
    let mv = (mu * s.anisotropy).max(MIN_ROUGHNESS as f64);
    let b = s.n.cross(s.t);
    // tan²θ (c²/m_u² + s²/m_v²) = x / ⟨n,h⟩².
    let x = (h.dot(s.t) / mu).powi(2) + (h.dot(b) / mv).powi(2);
    let nh2 = s.n.dot(h).powi(2);
    match s.distribution {
        Distribution::Beckmann => (-x / nh2).exp() / (PI * mu * mv * nh2 * nh2),
        // 1 / (π m_u m_v cos⁴θ (1 + tan²θ(…))²) = 1 / (π m_u m_v (cos²θ + x)²).
        Distribution::TrowbridgeReitz => 1.0 / (PI * mu * mv * (nh2 + x).powi(2)),
    }
}

/// D G F / (4 ⟨n,l⟩⟨n,v⟩).
fn cook_torrance(s: &Surface, l: DVec3, v: DVec3) -> DVec3 {
    let h = (l + v).normalize();
    let (nh, cl, cv) = (s.n.dot(h), s.n.dot(l), s.n.dot(v));
    let d = distribution(s, h);
    let g = 1.0f64.min(2.0 * nh * cv / v.dot(h)).min(2.0 * nh * cl / l.dot(h));
    let c = l.dot(h).clamp(0.0, 1.0);
    let f = s.f0().to_array().map(|f0| match s.fresnel {
        Fresnel::Schlick => f0 + (1.0 - f0) * (1.0 - c).powi(5),
        Fresnel::Exact => fresnel_exact(f0, c),
    });
    DVec3::from_array(f) * (d * g / (4.0 * cl * cv))
}

/// glTF 2.0's metallic-roughness BRDF (Appendix B of its specification):
/// f = (1 − F) c_diff/π + F D V with α = roughness² (roughness at least
/// MIN_ROUGHNESS), D the Trowbridge–Reitz α²/(π((n·h)²(α²−1)+1)²), V the
/// height-correlated Smith visibility G/(4⟨n,l⟩⟨n,v⟩) =
/// ½ / (⟨n,l⟩√(⟨n,v⟩²(1−α²)+α²) + ⟨n,v⟩√(⟨n,l⟩²(1−α²)+α²)) (the Khronos
/// sample viewer's; the specification prints the separable form), and
/// Schlick's F at ⟨v,h⟩. Isotropic: the scratch direction is unused. Its
/// diffuse and specular parts.
fn metallic_roughness(s: &Surface, l: DVec3, v: DVec3) -> (DVec3, DVec3) {
    let h = (l + v).normalize();
    let (nh, cl, cv) = (s.n.dot(h), s.n.dot(l), s.n.dot(v));
    let alpha = s.roughness.max(MIN_ROUGHNESS as f64).powi(2);
    let a2 = alpha * alpha;
    let d = a2 / (PI * (nh * nh * (a2 - 1.0) + 1.0).powi(2));
    let visibility = 0.5 / (cl * (cv * cv * (1.0 - a2) + a2).sqrt() + cv * (cl * cl * (1.0 - a2) + a2).sqrt());
    let schlick = (1.0 - v.dot(h).clamp(0.0, 1.0)).powi(5);
    let f = s.f0() + (DVec3::ONE - s.f0()) * schlick;
    ((DVec3::ONE - f) * s.diffuse_color() / PI, f * (d * visibility))
}

/// The unpolarised Fresnel reflectance at cos c, η from F₀ = ((η−1)/(η+1))².
pub fn fresnel_exact(f0: f64, c: f64) -> f64 {
    let root = f0.clamp(0.0, 0.999).sqrt();
    let eta = (1.0 + root) / (1.0 - root);
    let g = (eta * eta + c * c - 1.0).sqrt();
    let ratio = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    0.5 * ((g - c) / (g + c)).powi(2) * (1.0 + ratio * ratio)
}

/// Oren–Nayar's first-order factor (C₁ + c C₂ tan β + (1−|c|) C₃ tan((α+β)/2)),
/// σ = roughness.
fn oren_nayar(s: &Surface, l: DVec3, v: DVec3) -> f64 {
    let sigma2 = s.roughness * s.roughness;
    let (cl, cv) = (s.n.dot(l), s.n.dot(v).max(0.0));
    let (theta_l, theta_v) = (cl.min(1.0).acos(), cv.min(1.0).acos());
    let (alpha, beta) = (theta_l.max(theta_v), theta_l.min(theta_v));
    let (lp, vp) = (l - s.n * cl, v - s.n * s.n.dot(v));
    let lengths = lp.length() * vp.length();
    // cos Δφ; irrelevant (its terms vanish) when either is along n.
    let c = if lengths > 1e-6 { lp.dot(vp) / lengths } else { 0.0 };
    let c1 = 1.0 - 0.5 * sigma2 / (sigma2 + 0.33);
    let d = if c >= 0.0 { alpha.sin() } else { alpha.sin() - (2.0 * beta / PI).powi(3) };
    let c2 = 0.45 * sigma2 / (sigma2 + 0.09) * d;
    let c3 = 0.125 * sigma2 / (sigma2 + 0.09) * (4.0 * alpha * beta / (PI * PI)).powi(2);
    c1 + c * c2 * beta.tan() + (1.0 - c.abs()) * c3 * ((alpha + beta) / 2.0).tan()
}

/// The lecture's t (section 42): the ground's share of the projected solid
/// angle a surface with normal n sees, from the side v is on.
pub fn ground_share(zenith: DVec3, n: DVec3, v: DVec3) -> f64 {
    let z = zenith.dot(n);
    if v.dot(n) > 0.0 {
        (1.0 - z) / 2.0
    } else {
        (1.0 + z) / 2.0
    }
}

/// The radiance a surface reflects of the ambient light: hemispherical
/// materials from the sky and the ground, the others `ambient` from all
/// around; times k_d c_d and the ambient occlusion.
pub fn ambient(s: &Surface, v: DVec3, ambient: DVec3, hemisphere: &Hemisphere, ao: f64) -> DVec3 {
    let incident = match s.model {
        Model::Hemispherical => {
            let t = ground_share(hemisphere.zenith.as_dvec3(), s.n, v);
            hemisphere.sky.as_dvec3() * (1.0 - t) + hemisphere.ground.as_dvec3() * t
        }
        _ => ambient,
    };
    let kd = if s.model.has_specular() { 1.0 - s.specular } else { 1.0 };
    s.diffuse_color() * incident * (kd * ao)
}

/// The scratch direction: the tangent t (the mesh's, else `fallback_tangent`)
/// made orthogonal to n and turned by `angle` about n.
pub fn scratch_direction(n: DVec3, t: Option<DVec3>, angle: f64) -> DVec3 {
    let t = t.map_or_else(|| fallback_tangent(n), |t| (t - n * n.dot(t)).normalize());
    t * angle.cos() + n.cross(t) * angle.sin()
}

/// A tangent for surfaces without one: along the circles of latitude about
/// the world's y axis (about x where n is within 2.6° of ±y).
pub fn fallback_tangent(n: DVec3) -> DVec3 {
    let axis = if n.y.abs() < 0.999 { DVec3::Y } else { DVec3::X };
    axis.cross(n).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface(model: Model) -> Surface {
        Surface {
            n: DVec3::Z,
            t: DVec3::X,
            base: DVec3::ONE,
            metallic: 0.0,
            model,
            distribution: Distribution::Beckmann,
            fresnel: Fresnel::Exact,
            specular: 1.0,
            exponent: 32.0,
            roughness: 0.3,
            anisotropy: 1.0,
            ior: 1.5,
        }
    }

    /// Directional albedo ∫ ρ(l, v) ⟨n,v⟩ dω_v, integrated over the half
    /// vector h (v = 2⟨l,h⟩h − l, dω_v = 4⟨l,h⟩ dω_h) with θ_h = (π/2)u²,
    /// which puts the samples where narrow lobes are.
    fn albedo(s: &Surface, theta_l: f64) -> DVec3 {
        let l = DVec3::new(theta_l.sin(), 0.0, theta_l.cos());
        let (nu, nphi) = (160, 160);
        let mut sum = DVec3::ZERO;
        for i in 0..nu {
            let u = (i as f64 + 0.5) / nu as f64;
            let theta = PI / 2.0 * u * u;
            let weight = theta.sin() * PI * u / nu as f64 * 2.0 * PI / nphi as f64;
            for j in 0..nphi {
                let phi = (j as f64 + 0.5) / nphi as f64 * 2.0 * PI;
                let h = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
                let lh = l.dot(h);
                let v = h * (2.0 * lh) - l;
                if lh <= 0.0 || v.z <= 0.0 {
                    continue;
                }
                sum += brdf(s, l, v) * v.z * 4.0 * lh * weight;
            }
        }
        sum
    }

    const ANGLES: [f64; 5] = [0.0, 30.0, 60.0, 80.0, 89.0];

    #[test]
    fn the_quadrature_integrates_lambert_to_its_albedo() {
        for deg in ANGLES {
            let a = albedo(&surface(Model::Lambert), deg.to_radians());
            assert!((a.x - 1.0).abs() < 2e-3, "Lambert at {deg}°: {a}");
        }
    }

    /// Every model with a white base over its accepted parameter range
    /// reflects at most what arrives, from every direction.
    #[test]
    fn white_furnace_every_albedo_is_at_most_one() {
        let mut cases: Vec<Surface> = Vec::new();
        for metallic in [0.0, 1.0] {
            for specular in [0.5, 1.0] {
                let base = Surface { metallic, specular, ..surface(Model::Lambert) };
                for model in [Model::Phong, Model::BlinnPhong, Model::AnisotropicBlinnPhong] {
                    for exponent in [1.0, 8.0, 100.0, 1000.0] {
                        for anisotropy in [0.1, 0.5, 1.0] {
                            cases.push(Surface { model, exponent, anisotropy, ..base });
                        }
                    }
                }
                for distribution in [Distribution::Beckmann, Distribution::TrowbridgeReitz] {
                    for fresnel in [Fresnel::Exact, Fresnel::Schlick] {
                        for roughness in [0.03, 0.1, 0.3, 0.6, 1.0] {
                            for anisotropy in [0.2, 1.0] {
                                for ior in [1.2, 4.0] {
                                    let model = Model::CookTorrance;
                                    cases.push(Surface {
                                        model,
                                        distribution,
                                        fresnel,
                                        roughness,
                                        anisotropy,
                                        ior,
                                        ..base
                                    });
                                }
                            }
                        }
                    }
                }
            }
        }
        // glTF's dielectrics are checked below, to the angle they conserve.
        for roughness in [0.03, 0.1, 0.3, 0.6, 1.0] {
            cases.push(Surface { metallic: 1.0, roughness, ..surface(Model::MetallicRoughness) });
        }
        for roughness in [0.0, 0.3, 0.6, 1.0, 1.5] {
            cases.push(Surface { roughness, ..surface(Model::OrenNayar) });
        }
        cases.push(surface(Model::Hemispherical));
        let mut worst = (0.0, String::new());
        for s in &cases {
            for deg in ANGLES {
                let a = albedo(s, deg.to_radians()).max_element();
                if a > worst.0 {
                    worst = (a, format!("{:?} at {deg}°", s));
                }
            }
        }
        println!("{} cases; the largest albedo is {:.4}: {}", cases.len() * ANGLES.len(), worst.0, worst.1);
        // The quadrature's own error on Lambert is below 2e-3.
        assert!(worst.0 <= 1.0 + 2e-3, "albedo {} > 1: {}", worst.0, worst.1);
    }

    /// glTF's BRDF weighs its diffuse part by 1 − F(⟨v,h⟩), which the
    /// specular lobe's own albedo does not make room for as the light
    /// grazes: every renderer that follows the specification reflects more
    /// than arrives there (here up to 1.37 at 80°). It conserves energy up
    /// to 45° from the normal for every roughness and η, which this checks,
    /// and the excess past it is printed, not hidden.
    #[test]
    fn gltf_dielectrics_conserve_energy_to_45_degrees() {
        let mut worst = (0.0, String::new());
        for roughness in [0.03, 0.1, 0.3, 0.6, 1.0] {
            for ior in [1.2, 1.5, 4.0] {
                for metallic in [0.0, 0.5] {
                    let s = Surface { metallic, roughness, ior, ..surface(Model::MetallicRoughness) };
                    for deg in [0.0, 15.0, 30.0, 45.0] {
                        let a = albedo(&s, f64::to_radians(deg)).max_element();
                        if a > worst.0 {
                            worst = (a, format!("roughness {roughness}, η {ior}, metallic {metallic} at {deg}°"));
                        }
                    }
                    let grazing = albedo(&s, f64::to_radians(80.0)).max_element();
                    println!("roughness {roughness}, η {ior}, metallic {metallic}: albedo {grazing:.3} at 80°");
                }
            }
        }
        println!("the largest albedo to 45° is {:.4}: {}", worst.0, worst.1);
        assert!(worst.0 <= 1.0 + 2e-3, "albedo {} > 1: {}", worst.0, worst.1);
    }

    fn random_unit(random: &mut crate::test_random::Lcg) -> DVec3 {
        let (z, phi) = (random.unit(), random.unit() * 2.0 * PI);
        let r = (1.0 - z * z).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z.max(0.05)).normalize()
    }

    #[test]
    fn every_model_but_phong_is_reciprocal() {
        let mut seed = crate::test_random::Lcg(7);
        let t = DVec3::new(1.0, 1.0, 0.0).normalize();
        for model in Model::ALL {
            for distribution in [Distribution::Beckmann, Distribution::TrowbridgeReitz] {
                for fresnel in [Fresnel::Exact, Fresnel::Schlick] {
                    let s = Surface {
                        model,
                        distribution,
                        fresnel,
                        t,
                        base: DVec3::new(0.9, 0.5, 0.2),
                        metallic: 0.3,
                        specular: 0.6,
                        exponent: 12.0,
                        anisotropy: 0.3,
                        ..surface(model)
                    };
                    for _ in 0..200 {
                        let (l, v) = (random_unit(&mut seed), random_unit(&mut seed));
                        let (a, b) = (brdf(&s, l, v), brdf(&s, v, l));
                        let scale = a.max_element().max(1e-12);
                        if model == Model::Phong {
                            // The lobe alone (a metal has no diffuse part):
                            // ρ(l, v)⟨n,v⟩ = ρ(v, l)⟨n,l⟩, equal only where
                            // the two angles are.
                            let metal = Surface { metallic: 1.0, ..s };
                            let (a, b) = (brdf(&metal, l, v), brdf(&metal, v, l));
                            assert!((a * v.z - b * l.z).abs().max_element() <= 1e-12 * scale.max(a.max_element()));
                        } else {
                            assert!((a - b).abs().max_element() <= 1e-12 * scale, "{model:?}: {a} vs {b}");
                        }
                    }
                }
            }
        }
        let s = Surface { specular: 1.0, exponent: 4.0, metallic: 1.0, ..surface(Model::Phong) };
        let (l, v) = (DVec3::new(0.6, 0.0, 0.8), DVec3::new(-0.28, 0.0, 0.96));
        let (a, b) = (brdf(&s, l, v).x, brdf(&s, v, l).x);
        assert!((a / b - 0.8 / 0.96).abs() < 1e-12, "Phong's ρ(l,v)/ρ(v,l) = {} = ⟨n,l⟩/⟨n,v⟩", a / b);
    }

    #[test]
    fn fresnel_exact_gives_f0_head_on_and_one_at_grazing_and_schlick_is_close() {
        let f0 = 0.04;
        assert!((fresnel_exact(f0, 1.0) - f0).abs() < 1e-12);
        assert!((fresnel_exact(f0, 0.0) - 1.0).abs() < 1e-12);
        // η = 1.5 gives F₀ = 0.04 (DIGEST.md).
        let eta: f64 = 1.5;
        assert!((((eta - 1.0) / (eta + 1.0)).powi(2) - f0).abs() < 1e-12);
        let worst = (0..=90)
            .map(|deg| {
                let c = (deg as f64).to_radians().cos();
                (fresnel_exact(f0, c) - (f0 + (1.0 - f0) * (1.0 - c).powi(5))).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst < 0.04, "Schlick departs from the exact F by {worst}");
    }

    #[test]
    fn every_distribution_is_normalised_and_the_anisotropic_ones_reduce_to_the_isotropic() {
        for d in [Distribution::Beckmann, Distribution::TrowbridgeReitz] {
            for anisotropy in [1.0, 0.3] {
                let s = Surface { distribution: d, anisotropy, roughness: 0.4, ..surface(Model::CookTorrance) };
                // ∫ D(h) ⟨n,h⟩ dω_h = 1 (the lecture's normalisation).
                let n = 400;
                let mut sum = 0.0f64;
                for i in 0..n {
                    let u = (i as f64 + 0.5) / n as f64;
                    let theta = PI / 2.0 * u * u;
                    for j in 0..n {
                        let phi = (j as f64 + 0.5) / n as f64 * 2.0 * PI;
                        let h = DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos());
                        sum += distribution(&s, h) * h.z * theta.sin() * PI * u / n as f64 * 2.0 * PI / n as f64;
                    }
                }
                assert!((sum - 1.0f64).abs() < 5e-3, "{d:?} a = {anisotropy}: ∫D cos = {sum}");
            }
        }
        // With a = 1 the anisotropic forms are the lecture's isotropic ones,
        // in any tangent direction.
        let (m, h) = (0.4f64, DVec3::new(0.3, 0.2, 0.9).normalize());
        let c2 = h.z * h.z;
        let tan2 = (1.0 - c2) / c2;
        for t in [DVec3::X, DVec3::new(1.0, 1.0, 0.0).normalize()] {
            let s = |d| Surface { distribution: d, t, roughness: m, ..surface(Model::CookTorrance) };
            let beckmann = (-tan2 / (m * m)).exp() / (PI * m * m * c2 * c2);
            let ggx = m * m / (PI * (1.0 + (m * m - 1.0) * c2).powi(2));
            assert!((distribution(&s(Distribution::Beckmann), h) / beckmann - 1.0).abs() < 1e-12);
            assert!((distribution(&s(Distribution::TrowbridgeReitz), h) / ggx - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn hemispherical_lighting_is_all_sky_facing_the_zenith_and_all_ground_facing_away() {
        let z = DVec3::Y;
        assert_eq!(ground_share(z, DVec3::Y, DVec3::Y), 0.0);
        assert_eq!(ground_share(z, -DVec3::Y, -DVec3::Y), 1.0);
        assert_eq!(ground_share(z, DVec3::X, DVec3::X), 0.5);
    }

    #[test]
    fn the_scratch_direction_is_a_unit_tangent_turned_about_the_normal() {
        let n = DVec3::new(0.3, 0.4, 0.5).normalize();
        for angle in [0.0, 0.7, 2.0] {
            let t = scratch_direction(n, Some(DVec3::X), angle);
            assert!((t.length() - 1.0).abs() < 1e-12 && t.dot(n).abs() < 1e-12);
            assert!((t.dot(scratch_direction(n, Some(DVec3::X), 0.0)) - angle.cos()).abs() < 1e-12);
        }
        assert!(fallback_tangent(DVec3::Y).dot(DVec3::Y).abs() < 1e-12);
    }
}
