//! Materials and textures: glTF 2.0's metallic-roughness material as the
//! forward pass uses it (lecture section 41: the Lambertian term), with its
//! textures, samplers, alpha modes and sidedness.
//!
//! The forward pass shades the diffuse part of the glTF BRDF: reflectance
//! `base colour × (1 − metallic)`, occlusion applied to the ambient term
//! only (as glTF specifies), emission added. Roughness is carried for the
//! deferred lighting models. Oracle: `reference/raycast.rs` and
//! `reference/texture.rs` evaluate the same material in f64.

use glam::{Vec3, Vec4};

/// How a texture is filtered between texels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filter {
    Nearest,
    Linear,
}

/// How texture coordinates outside [0, 1] wrap.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wrap {
    Repeat,
    MirroredRepeat,
    ClampToEdge,
}

/// A glTF sampler: magnification and minification filters, the filter
/// between mip levels (None: no mipmaps, level 0 only) and wrap modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sampler {
    pub mag: Filter,
    pub min: Filter,
    pub mipmap: Option<Filter>,
    pub wrap_u: Wrap,
    pub wrap_v: Wrap,
}

impl Default for Sampler {
    /// glTF's default when a texture names no sampler: linear, trilinear,
    /// repeat.
    fn default() -> Self {
        Sampler {
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmap: Some(Filter::Linear),
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
        }
    }
}

/// A decoded image with its sampler: RGBA8, rows top to bottom (glTF's
/// UV origin is the top-left corner, as Vulkan's).
#[derive(Debug, Clone, PartialEq)]
pub struct Texture {
    pub name: String,
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
    pub sampler: Sampler,
}

/// Which texture a material slot reads (an index into `Scene::textures`).
/// Every slot reads TEXCOORD_0.
pub type TextureIndex = usize;

/// How a material's alpha (base colour alpha × texture alpha × vertex
/// colour alpha) is used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AlphaMode {
    /// Alpha ignored.
    Opaque,
    /// Fragments with alpha below the cutoff are discarded.
    Mask { cutoff: f32 },
    /// Composited over what is behind, after the opaque objects, back to
    /// front by object.
    Blend,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Base colour (reflectance when metallic is 0), linear RGB in [0, 1].
    pub albedo: Vec3,
    /// Base colour alpha.
    pub alpha: f32,
    /// Emitted radiance, linear RGB (multiplied by the emissive texture).
    pub emission: Vec3,
    pub metallic: f32,
    pub roughness: f32,
    pub base_color_texture: Option<TextureIndex>,
    /// Green: roughness, blue: metallic (glTF), multiplying the factors.
    pub metallic_roughness_texture: Option<TextureIndex>,
    /// Tangent-space normal map and its scale of x and y.
    pub normal_texture: Option<(TextureIndex, f32)>,
    /// Red: ambient occlusion, and its strength.
    pub occlusion_texture: Option<(TextureIndex, f32)>,
    pub emissive_texture: Option<TextureIndex>,
    pub alpha_mode: AlphaMode,
    /// Back faces drawn too, shaded with the normal flipped toward the
    /// viewer; otherwise back faces are culled.
    pub double_sided: bool,
    /// The lighting model and its parameters (the deferred and forward
    /// paths' BRDF).
    pub lighting: crate::scene::lighting::Lighting,
}

impl Material {
    /// An opaque, single-sided, untextured Lambertian material.
    pub fn lambert(albedo: Vec3, emission: Vec3) -> Material {
        Material {
            albedo,
            alpha: 1.0,
            emission,
            metallic: 0.0,
            roughness: 1.0,
            base_color_texture: None,
            metallic_roughness_texture: None,
            normal_texture: None,
            occlusion_texture: None,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            lighting: Default::default(),
        }
    }

    /// Base colour and alpha as one vector.
    pub fn base_color(&self) -> Vec4 {
        self.albedo.extend(self.alpha)
    }

    /// The textures this material reads, with whether each holds colour
    /// (sRGB-encoded: base colour and emissive) or data (linear).
    pub fn textures(&self) -> impl Iterator<Item = (TextureIndex, bool)> {
        [
            self.base_color_texture.map(|t| (t, true)),
            self.metallic_roughness_texture.map(|t| (t, false)),
            self.normal_texture.map(|(t, _)| (t, false)),
            self.occlusion_texture.map(|(t, _)| (t, false)),
            self.emissive_texture.map(|t| (t, true)),
        ]
        .into_iter()
        .flatten()
    }
}
