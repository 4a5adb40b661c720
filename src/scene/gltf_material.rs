//! glTF 2.0 materials into umbra's (`material.rs`): the metallic-roughness
//! factors and textures, each slot's texCoord and KHR_texture_transform,
//! KHR_materials_emissive_strength and KHR_materials_ior, alpha modes and
//! sidedness, samplers; shaded with glTF's own BRDF
//! (`Model::MetallicRoughness`). Part of the loader in `gltf.rs`. Oracle:
//! tests/conformance.rs (factors, textures, two UV sets, transforms, ior
//! and emissive strength against the CPU reference and the specification).

use super::gltf::{label, GltfError};
use super::lighting::{Lighting, Model, MAX_IOR};
use super::material::{AlphaMode, Filter, Material, Sampler, Slot, UvMap, Wrap};
use glam::{Vec2, Vec3};

/// A glTF material: its factors, its five texture slots (each with its
/// UV set and KHR_texture_transform), alpha mode and sidedness, emissive
/// strength and ior; errors name the material.
pub(super) fn material(m: &gltf::Material, err: &dyn Fn(&str, String) -> GltfError) -> Result<Material, GltfError> {
    let what = label("material", m.index().unwrap_or(0), m.name());
    let mut uv_maps = [UvMap::IDENTITY; 5];
    // A slot's texture, its UV set and transform recorded in `uv_maps`.
    let mut slot = |slot: Slot, which: &str, texture: Option<(usize, u32, Option<Transform>)>| {
        let Some((index, tex_coord, transform)) = texture else { return Ok(None) };
        uv_maps[slot as usize] =
            uv_map(tex_coord, transform).map_err(|m| err(&what, format!("its {which} texture {m}")))?;
        Ok::<_, GltfError>(Some(index))
    };
    let pbr = m.pbr_metallic_roughness();
    let info = |i: Option<gltf::texture::Info>| {
        i.map(|i| (i.texture().index(), i.tex_coord(), i.texture_transform().map(|t| Transform::of(&t))))
    };
    let base = pbr.base_color_factor();
    let strength = m.emissive_strength().unwrap_or(1.0);
    let normal = m.normal_texture();
    let occlusion = m.occlusion_texture();
    let base_color_texture = slot(Slot::BaseColor, "base colour", info(pbr.base_color_texture()))?;
    let metallic_roughness_texture =
        slot(Slot::MetallicRoughness, "metallic-roughness", info(pbr.metallic_roughness_texture()))?;
    let normal_texture = slot(
        Slot::Normal,
        "normal",
        normal
            .as_ref()
            .map(|n| (n.texture().index(), n.tex_coord(), Transform::of_json(n.extension_value(TEXTURE_TRANSFORM)))),
    )?
    .map(|t| (t, normal.as_ref().map_or(1.0, |n| n.scale())));
    let occlusion_texture = slot(
        Slot::Occlusion,
        "occlusion",
        occlusion
            .as_ref()
            .map(|o| (o.texture().index(), o.tex_coord(), Transform::of_json(o.extension_value(TEXTURE_TRANSFORM)))),
    )?
    .map(|t| (t, occlusion.as_ref().map_or(1.0, |o| o.strength())));
    let emissive_texture = slot(Slot::Emissive, "emissive", info(m.emissive_texture()))?;
    let material = Material {
        albedo: Vec3::new(base[0], base[1], base[2]),
        alpha: base[3],
        emission: Vec3::from_array(m.emissive_factor()) * strength,
        metallic: pbr.metallic_factor(),
        roughness: pbr.roughness_factor(),
        base_color_texture,
        metallic_roughness_texture,
        normal_texture,
        occlusion_texture,
        emissive_texture,
        bump: None,
        alpha_mode: match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask { cutoff: m.alpha_cutoff().unwrap_or(0.5) },
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        },
        double_sided: m.double_sided(),
        lighting: Lighting { ior: ior(m.ior()).map_err(|e| err(&what, e))?, ..gltf_lighting() },
        uv_maps,
        optics: crate::scene::Optics::Opaque,
    };
    let numbers = [material.alpha, material.metallic, material.roughness, strength];
    if !material.albedo.is_finite() || !material.emission.is_finite() || !numbers.iter().all(|x| x.is_finite()) {
        return Err(err(&what, "has non-finite factors".into()));
    }
    Ok(material)
}

/// glTF's default material (a primitive without one): every property at
/// its default, so white, fully metallic and fully rough (metallicFactor
/// and roughnessFactor default to 1), opaque, one-sided, shaded with
/// glTF's BRDF.
pub(super) fn default_material() -> Material {
    Material { metallic: 1.0, roughness: 1.0, lighting: gltf_lighting(), ..Material::lambert(Vec3::ONE, Vec3::ZERO) }
}

/// glTF materials' lighting: the specification's metallic-roughness BRDF.
fn gltf_lighting() -> Lighting {
    Lighting { model: Model::MetallicRoughness, ..Lighting::default() }
}

/// KHR_materials_ior's index of refraction as `Lighting::ior` (default
/// 1.5). The extension allows [1, ∞) and 0 (F₀ = 1, for layers under
/// the dielectric); umbra's models take [1, 4], so 0 and values above 4
/// are refused by name.
fn ior(ior: Option<f32>) -> Result<f32, String> {
    match ior {
        None => Ok(Lighting::default().ior),
        Some(x) if (1.0..=MAX_IOR).contains(&x) => Ok(x),
        Some(0.0) => Err("KHR_materials_ior: ior = 0 (F0 = 1) is not supported: give an ior in [1, 4], or make the material metallic".into()),
        Some(x) => Err(format!("KHR_materials_ior: ior = {x} is outside [1, {MAX_IOR}], the range umbra shades")),
    }
}

const TEXTURE_TRANSFORM: &str = "KHR_texture_transform";

/// A texture reference's KHR_texture_transform.
struct Transform {
    offset: [f32; 2],
    rotation: f32,
    scale: [f32; 2],
    tex_coord: Option<u32>,
}

impl Transform {
    fn of(t: &gltf::texture::TextureTransform) -> Transform {
        Transform { offset: t.offset(), rotation: t.rotation(), scale: t.scale(), tex_coord: t.tex_coord() }
    }

    /// From the extension's JSON (normal and occlusion textures, whose
    /// transforms gltf 1.4 does not parse); a malformed one is the
    /// identity, as gltf 1.4 would default its fields.
    fn of_json(value: Option<&gltf::json::Value>) -> Option<Transform> {
        let t: gltf::json::extensions::texture::TextureTransform =
            gltf::json::deserialize::from_value(value?.clone()).unwrap_or_default();
        Some(Transform { offset: t.offset.0, rotation: t.rotation.0, scale: t.scale.0, tex_coord: t.tex_coord })
    }
}

/// A slot's `UvMap` from its texCoord and transform (whose texCoord, when
/// given, overrides the texture's); the error completes "its X texture ".
fn uv_map(tex_coord: u32, transform: Option<Transform>) -> Result<UvMap, String> {
    let set = transform.as_ref().and_then(|t| t.tex_coord).unwrap_or(tex_coord);
    if set >= UvMap::SETS {
        return Err(format!("reads TEXCOORD_{set}; umbra reads TEXCOORD_0 and TEXCOORD_1 only"));
    }
    let map = match transform {
        None => UvMap { set, ..UvMap::IDENTITY },
        Some(t) => {
            UvMap { set, offset: Vec2::from_array(t.offset), rotation: t.rotation, scale: Vec2::from_array(t.scale) }
        }
    };
    let finite = map.offset.is_finite() && map.rotation.is_finite() && map.scale.is_finite();
    if !finite {
        return Err("has a non-finite KHR_texture_transform".into());
    }
    Ok(map)
}

pub(super) fn sampler(s: &gltf::texture::Sampler) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::Repeat => Wrap::Repeat,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
    };
    let (min, mipmap) = match s.min_filter() {
        None => (Filter::Linear, Some(Filter::Linear)),
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) => (Filter::Linear, Some(Filter::Linear)),
    };
    Sampler {
        mag: match s.mag_filter() {
            Some(MagFilter::Nearest) => Filter::Nearest,
            _ => Filter::Linear,
        },
        min,
        mipmap,
        wrap_u: wrap(s.wrap_s()),
        wrap_v: wrap(s.wrap_t()),
    }
}
