//! Materials and textures: glTF 2.0's metallic-roughness material, with its
//! textures, samplers, alpha modes and sidedness, and for each texture slot
//! the UV set it reads (TEXCOORD_0 or TEXCOORD_1) and its
//! KHR_texture_transform (`UvMap`).
//!
//! A material's `lighting` chooses its BRDF (`lighting.rs`, lecture sections
//! 41–46). glTF materials default to glTF's own metallic-roughness BRDF
//! (`Model::MetallicRoughness`, its specification's Appendix B); scene-file
//! materials and `Material::lambert` to Lambert, whose reflectance is
//! `base colour × (1 − metallic)`. Occlusion applies to the ambient term
//! only (as glTF specifies); emission is added. Oracle:
//! `reference/raycast.rs` and `reference/texture.rs` evaluate the same
//! material in f64 (texture transforms included, from offset, rotation and
//! scale, not from `UvMap::rows`).

use glam::{Vec2, Vec3, Vec4};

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

/// Which texture a material slot reads (an index into `Scene::textures`);
/// where it reads it is the slot's `UvMap`.
pub type TextureIndex = usize;

/// A material's texture slots, in the order of `Material::uv_maps` (and of
/// the shaders' bindings).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    BaseColor,
    MetallicRoughness,
    Normal,
    Occlusion,
    Emissive,
}

/// The UV set a texture slot reads and KHR_texture_transform's affine map
/// of it: uv' = T(offset) · R(rotation) · S(scale) · uv, rotation in
/// radians counter-clockwise in UV space (the extension's matrices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UvMap {
    /// 0: TEXCOORD_0, 1: TEXCOORD_1.
    pub set: u32,
    pub offset: Vec2,
    pub rotation: f32,
    pub scale: Vec2,
}

impl UvMap {
    /// TEXCOORD_0, untransformed.
    pub const IDENTITY: UvMap = UvMap { set: 0, offset: Vec2::ZERO, rotation: 0.0, scale: Vec2::ONE };
    /// The most UV sets a mesh carries.
    pub const SETS: u32 = 2;

    /// The two rows of the map's 2×3 matrix (for the GPU's material block).
    pub fn rows(&self) -> [[f32; 3]; 2] {
        let (sin, cos) = self.rotation.sin_cos();
        let (s, o) = (self.scale, self.offset);
        [[cos * s.x, sin * s.y, o.x], [-sin * s.x, cos * s.y, o.y]]
    }
}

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
    /// A displacement texture for bump mapping (`scene/bump.rs`), read
    /// through the normal slot's UV map; never with a normal map.
    pub bump: Option<crate::scene::bump::Bump>,
    pub alpha_mode: AlphaMode,
    /// Back faces drawn too, shaded with the normal flipped toward the
    /// viewer; otherwise back faces are culled.
    pub double_sided: bool,
    /// The lighting model and its parameters (the deferred and forward
    /// paths' BRDF).
    pub lighting: crate::scene::lighting::Lighting,
    /// Where each texture slot (indexed by `Slot`) reads its coordinates.
    pub uv_maps: [UvMap; 5],
    /// The ray tracer's perfect mirror or glass (the raster paths shade
    /// the BRDF alone).
    pub optics: Optics,
}

/// What the ray tracer (`raytrace/whitted`, lecture section 57) adds to a
/// material's BRDF: a perfect mirror, or a clear dielectric. Scene files'
/// `mirror` and `glass` keys.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Optics {
    /// The BRDF alone.
    Opaque,
    /// A mirror reflecting this fraction per channel: L = (1 − c) L_local
    /// + c L_reflected, L_local the BRDF's shading.
    Mirror { reflectance: Vec3 },
    /// Glass of this index of refraction in air (1), with no BRDF: the
    /// exact Fresnel reflectance F of section 45 weighs the reflected ray
    /// and (1 − F) × tint the refracted one (total internal reflection
    /// where there is none).
    Glass { ior: f32, tint: Vec3 },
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
            bump: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            lighting: Default::default(),
            uv_maps: [UvMap::IDENTITY; 5],
            optics: Optics::Opaque,
        }
    }

    /// Where slot `s` reads its coordinates.
    pub fn uv_map(&self, s: Slot) -> UvMap {
        self.uv_maps[s as usize]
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
            self.bump.map(|b| (b.texture, false)),
        ]
        .into_iter()
        .flatten()
    }
}
