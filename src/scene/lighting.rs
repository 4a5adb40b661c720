//! Local lighting models a material chooses (lecture sections 41, 42, 44,
//! 45 and 46), with their parameters. The BRDFs themselves live in
//! `shaders/common/brdf.glsl` (GPU) and `reference/brdf.rs` (CPU, f64, the
//! oracle); this module only names and validates what a scene asks for.
//!
//! Every model but Lambert, hemispherical and Oren–Nayar splits the
//! reflectance as the lecture does (section 44): ρ = k_d ρ_d + k_s ρ_s with
//! k_s = `specular` and k_d = 1 − k_s, so a directional albedo ≤ 1 follows
//! from each lobe's own (the white-furnace tests check it).

/// Which BRDF shades a material.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Model {
    /// ρ = c_d / π.
    #[default]
    Lambert,
    /// The lecture's Phong lobe (r·v)^m, with W = ⟨n,l⟩/⟨n,v⟩: bounded
    /// albedo, not reciprocal (reference/brdf.rs says why).
    Phong,
    /// (n·h)^(2m), made reciprocal by W = ⟨n,l⟩ / max(⟨n,l⟩, ⟨n,v⟩).
    BlinnPhong,
    /// Blinn–Phong with the half vector projected: ĥ ∝ P₀w + P₁w + a·P₂w.
    AnisotropicBlinnPhong,
    /// Lambert, with the ambient term from a sky and a ground hemisphere
    /// (section 42) instead of the uniform ambient.
    Hemispherical,
    /// Microfacets: D (Beckmann or Trowbridge–Reitz, isotropic or not),
    /// the V-groove G, F exact or Schlick.
    CookTorrance,
    /// Rough diffuse (first-order Oren–Nayar), σ = roughness in radians.
    OrenNayar,
    /// glTF 2.0's metallic-roughness BRDF (its specification's Appendix B):
    /// Trowbridge–Reitz D with α = roughness², the height-correlated Smith
    /// visibility, Schlick F with F₀ = mix(((η−1)/(η+1))², base, metallic),
    /// and Lambert diffuse c_diff = base (1 − metallic) weighted by (1 − F).
    /// The default for glTF materials.
    MetallicRoughness,
}

impl Model {
    pub const ALL: [Model; 8] = [
        Model::Lambert,
        Model::Phong,
        Model::BlinnPhong,
        Model::AnisotropicBlinnPhong,
        Model::Hemispherical,
        Model::CookTorrance,
        Model::OrenNayar,
        Model::MetallicRoughness,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Model::Lambert => "lambert",
            Model::Phong => "phong",
            Model::BlinnPhong => "blinn-phong",
            Model::AnisotropicBlinnPhong => "anisotropic-blinn-phong",
            Model::Hemispherical => "hemispherical",
            Model::CookTorrance => "cook-torrance",
            Model::OrenNayar => "oren-nayar",
            Model::MetallicRoughness => "metallic-roughness",
        }
    }

    pub fn parse(s: &str) -> Option<Model> {
        Model::ALL.into_iter().find(|m| m.name() == s)
    }

    /// The names, for error messages.
    pub fn names() -> String {
        Model::ALL.map(Model::name).join(", ")
    }

    /// Whether the model has a specular lobe weighted by `specular` (the
    /// metallic-roughness model weighs its own by Fresnel).
    pub fn has_specular(self) -> bool {
        matches!(self, Model::Phong | Model::BlinnPhong | Model::AnisotropicBlinnPhong | Model::CookTorrance)
    }
}

/// Cook–Torrance's microfacet distribution D.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Distribution {
    #[default]
    Beckmann,
    /// GGX.
    TrowbridgeReitz,
}

/// Cook–Torrance's Fresnel factor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Fresnel {
    /// The unpolarised Fresnel equations, η per channel from F₀.
    #[default]
    Exact,
    Schlick,
}

/// A material's lighting model and the parameters the models read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    pub model: Model,
    pub distribution: Distribution,
    pub fresnel: Fresnel,
    /// k_s in [0, 1]: the specular lobe's share (k_d = 1 − k_s).
    pub specular: f32,
    /// The Phong exponent m in [1, MAX_EXPONENT] (Blinn–Phong uses 2m, as
    /// the lecture prints it).
    pub exponent: f32,
    /// a in (0, 1]: 1 is isotropic; the anisotropic Blinn–Phong's
    /// parameter, and Cook–Torrance's m_v = a·m_u.
    pub anisotropy: f32,
    /// The scratch direction's angle from the surface tangent about the
    /// normal, radians.
    pub anisotropy_angle: f32,
    /// Index of refraction of a dielectric (F₀ = ((η−1)/(η+1))²).
    pub ior: f32,
}

/// The largest index of refraction a material may have.
pub const MAX_IOR: f32 = 4.0;
/// The largest Phong exponent a scene may ask for.
pub const MAX_EXPONENT: f32 = 1000.0;
/// Roughness below this is taken as this (a narrower microfacet lobe is a
/// mirror, which a point light cannot show).
pub const MIN_ROUGHNESS: f32 = 0.03;

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            model: Model::Lambert,
            distribution: Distribution::Beckmann,
            fresnel: Fresnel::Exact,
            specular: 0.5,
            exponent: 32.0,
            anisotropy: 1.0,
            anisotropy_angle: 0.0,
            ior: 1.5,
        }
    }
}

impl Lighting {
    /// Whether every parameter lies in the range the models accept; the
    /// message names the first that does not.
    pub fn check(&self) -> Result<(), String> {
        let checks = [
            ((0.0..=1.0).contains(&self.specular), "specular must lie in [0, 1]"),
            ((1.0..=MAX_EXPONENT).contains(&self.exponent), "exponent must lie in [1, 1000]"),
            (self.anisotropy > 0.0 && self.anisotropy <= 1.0, "anisotropy must lie in (0, 1] (1 is isotropic)"),
            (self.anisotropy_angle.is_finite(), "anisotropy_deg must be finite"),
            ((1.0..=MAX_IOR).contains(&self.ior), "ior must lie in [1, 4]"),
        ];
        match checks.iter().find(|(ok, _)| !ok) {
            Some((_, message)) => Err(message.to_string()),
            None => Ok(()),
        }
    }

    /// The model code the shaders switch on (MODEL_*, D_* and F_* in
    /// shaders/common/brdf.glsl).
    pub fn code(&self) -> u32 {
        let model = Model::ALL.iter().position(|&m| m == self.model).expect("every model is listed") as u32;
        let ggx = u32::from(self.distribution == Distribution::TrowbridgeReitz) << 3;
        let schlick = u32::from(self.fresnel == Fresnel::Schlick) << 4;
        model | ggx | schlick
    }

    /// The model and its options from a code (the inverse of `code`).
    pub fn from_code(code: u32) -> Option<(Model, Distribution, Fresnel)> {
        let model = *Model::ALL.get((code & 7) as usize)?;
        let distribution = if code & 8 != 0 { Distribution::TrowbridgeReitz } else { Distribution::Beckmann };
        let fresnel = if code & 16 != 0 { Fresnel::Schlick } else { Fresnel::Exact };
        (code < 32).then_some((model, distribution, fresnel))
    }
}

/// The sky and ground of hemispherical lighting (section 42): radiance from
/// the hemisphere about `zenith` and from the one opposite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hemisphere {
    pub sky: glam::Vec3,
    pub ground: glam::Vec3,
    /// Unit.
    pub zenith: glam::Vec3,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_codes_round_trip() {
        for model in Model::ALL {
            for distribution in [Distribution::Beckmann, Distribution::TrowbridgeReitz] {
                for fresnel in [Fresnel::Exact, Fresnel::Schlick] {
                    let l = Lighting { model, distribution, fresnel, ..Default::default() };
                    assert_eq!(Lighting::from_code(l.code()), Some((model, distribution, fresnel)));
                }
            }
        }
        assert_eq!(Lighting::from_code(32), None);
    }
}
