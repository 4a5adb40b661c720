//! A scene's materials on the GPU: each distinct material is one uniform
//! block (`Material` in shaders/common/material.glsl, std140) and one
//! descriptor set (set 2) with its five textures and their samplers.
//! Textures are uploaded once per (texture, colour space) as linear float
//! texels (`render/texture_upload.rs` says why), colour slots sRGB-decoded here, each
//! with its full mip chain; empty slots read a 1×1 white texture (a flat
//! normal for normal maps). A bump map's displacement (`scene/bump.rs`)
//! sits in the normal slot, its height in the normal scale's place.
//! Texture filtering (issue 16 item 5,
//! `sampler_info`): with the anisotropy setting on (the default, where the
//! device has `samplerAnisotropy`), linear minification is trilinear and
//! anisotropic (16× on lavapipe); off, each sampler is the file's. The
//! other sampled images: the environment's cubes are prefiltered per mip
//! level (`environment/`), the lightmap is magnified (bilinear, no mips),
//! shadow maps and the G-buffer are read texel by texel. Oracle:
//! `reference/texture.rs` samples the same way on the CPU (level 0, the
//! file's samplers: the tests comparing with it turn anisotropy off), and
//! tests/msaa.rs measures the filtering's steadier distant floor.

use super::Error;
use crate::render::texture_upload::upload_texture;
use crate::scene::material::{Filter, Sampler as SamplerDesc, Wrap};
use crate::scene::{AlphaMode, Material, Scene, Texture};
use crate::vk::bytes::of_f32;
use crate::vk::descriptors::{Descriptor, DescriptorSet};
use crate::vk::pipeline::{PipelineLayout, Sampler};
use crate::vk::{Buffer, Context, Image};
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;

/// The material descriptor set (`set = 2` in material.glsl).
pub const MATERIAL_SET: u32 = 2;
/// The default textures: images 0 and 1.
const WHITE: usize = 0;
const FLAT_NORMAL: usize = 1;
/// Bytes of the `Material` block.
const BLOCK_SIZE: usize = 256;

pub struct Materials {
    /// The distinct materials, in first-use order; draws refer to them by index.
    pub list: Vec<Material>,
    pub sets: Vec<DescriptorSet>,
    /// The textures (sampled, in SHADER_READ_ONLY_OPTIMAL after upload)
    /// and uniform blocks the sets refer to, for the passes to declare.
    pub images: Vec<Image>,
    pub blocks: Vec<Buffer>,
    /// Kept alive for the sets that refer to them.
    _samplers: Vec<Sampler>,
}

/// The `Material` uniform block.
fn block(m: &Material) -> Vec<u8> {
    let (cutoff, blended) = match m.alpha_mode {
        AlphaMode::Opaque => (0.0, 0.0),
        AlphaMode::Mask { cutoff } => (cutoff, 0.0),
        AlphaMode::Blend => (0.0, 1.0),
    };
    // A bump map's height per unit of d takes the normal scale's place.
    let normal_scale = m.bump.map_or(m.normal_texture.map_or(1.0, |(_, s)| s), |b| b.scale);
    let occlusion = m.occlusion_texture.map_or(0.0, |(_, s)| s);
    let mut words = m.base_color().to_array().to_vec();
    words.extend_from_slice(&m.emission.extend(0.0).to_array());
    words.extend_from_slice(&[m.metallic, m.roughness, normal_scale, occlusion]);
    words.extend_from_slice(&[cutoff, blended, 0.0, 0.0]);
    let l = &m.lighting;
    words.extend_from_slice(&[l.specular, l.exponent, l.anisotropy, l.anisotropy_angle]);
    words.extend_from_slice(&[l.ior, 0.0, 0.0, 0.0]);
    // Each slot's UV map: its matrix's two rows, the first's w its UV set.
    for map in &m.uv_maps {
        let [r0, r1] = map.rows();
        words.extend_from_slice(&[r0[0], r0[1], r0[2], map.set as f32, r1[0], r1[1], r1[2], 0.0]);
    }
    let bytes = of_f32(&words);
    debug_assert_eq!(bytes.len(), BLOCK_SIZE);
    bytes
}

/// A material texture's sampler. `max_anisotropy` (the device's
/// `maxSamplerAnisotropy`, when the anisotropy setting is on): a texture
/// minified with a linear filter is filtered trilinearly (between its mip
/// levels, even where the file asked for level 0 only, as glTF's `LINEAR`
/// min filter does) and anisotropically up to that ratio; a nearest min
/// filter stays nearest (texels meant to stay sharp). None: the file's
/// sampler as given.
pub fn sampler_info(s: &SamplerDesc, max_anisotropy: Option<f32>) -> vk::SamplerCreateInfo<'static> {
    let filtered = max_anisotropy.filter(|_| s.min == Filter::Linear);
    let s = &SamplerDesc { mipmap: if filtered.is_some() { Some(Filter::Linear) } else { s.mipmap }, ..*s };
    let filter = |f: Filter| match f {
        Filter::Nearest => vk::Filter::NEAREST,
        Filter::Linear => vk::Filter::LINEAR,
    };
    let wrap = |w: Wrap| match w {
        Wrap::Repeat => vk::SamplerAddressMode::REPEAT,
        Wrap::MirroredRepeat => vk::SamplerAddressMode::MIRRORED_REPEAT,
        Wrap::ClampToEdge => vk::SamplerAddressMode::CLAMP_TO_EDGE,
    };
    let (mipmap_mode, max_lod) = match s.mipmap {
        None => (vk::SamplerMipmapMode::NEAREST, 0.0),
        Some(Filter::Nearest) => (vk::SamplerMipmapMode::NEAREST, vk::LOD_CLAMP_NONE),
        Some(Filter::Linear) => (vk::SamplerMipmapMode::LINEAR, vk::LOD_CLAMP_NONE),
    };
    vk::SamplerCreateInfo::default()
        .mag_filter(filter(s.mag))
        .min_filter(filter(s.min))
        .mipmap_mode(mipmap_mode)
        .address_mode_u(wrap(s.wrap_u))
        .address_mode_v(wrap(s.wrap_v))
        .address_mode_w(vk::SamplerAddressMode::REPEAT)
        .max_lod(max_lod)
        .anisotropy_enable(filtered.is_some())
        .max_anisotropy(filtered.unwrap_or(1.0))
}

/// sRGB-encoded 8-bit colour to linear (the exact inverse transfer
/// function, as an `_SRGB` format decodes texels before filtering).
fn srgb_to_linear(code: u8) -> f32 {
    let x = code as f64 / 255.0;
    let linear = if x <= 0.04045 { x / 12.92 } else { ((x + 0.055) / 1.055).powf(2.4) };
    linear as f32
}

/// A texture's texels as linear RGBA: colour slots decoded from sRGB,
/// data slots (and alpha) as the 8-bit values over 255.
pub(crate) fn linear_texels(texture: &Texture, srgb: bool) -> Vec<[f32; 4]> {
    texture
        .rgba
        .chunks_exact(4)
        .map(|p| {
            let colour = |c: u8| if srgb { srgb_to_linear(c) } else { c as f32 / 255.0 };
            [colour(p[0]), colour(p[1]), colour(p[2]), p[3] as f32 / 255.0]
        })
        .collect()
}

/// Distinct materials in first-use order, found by value in O(1): the key
/// is the material's `Debug` text, which prints every float exactly
/// (shortest round-trip form), so equal keys are equal materials.
#[derive(Default)]
pub struct Interned {
    pub list: Vec<Material>,
    index: HashMap<String, usize>,
}

impl Interned {
    /// The index of `m`, appending it when new.
    pub fn index(&mut self, m: &Material) -> usize {
        let next = self.list.len();
        let i = *self.index.entry(format!("{m:?}")).or_insert(next);
        if i == next {
            self.list.push(*m);
        }
        i
    }
}

impl Materials {
    /// Upload `list` (each distinct material once) with the textures of
    /// `scene` they use; sets are allocated from `layout` (the shading
    /// pipeline's); samplers filter anisotropically where `anisotropic`
    /// and the device can.
    pub fn new(
        ctx: &Arc<Context>,
        scene: &Scene,
        list: Vec<Material>,
        layout: &PipelineLayout,
        anisotropic: bool,
    ) -> Result<Self, Error> {
        let anisotropy = ctx.info.max_anisotropy.filter(|_| anisotropic);
        // (0.5, 0.5, 1) decodes to exactly (0, 0, 1): the normal unchanged.
        let flat_normal = [0.5, 0.5, 1.0, 1.0];
        let mut images = vec![
            upload_texture(ctx, "white texture", 1, 1, false, &[[1.0; 4]])?,
            upload_texture(ctx, "flat normal texture", 1, 1, false, &[flat_normal])?,
        ];
        let mut samplers =
            vec![Sampler::new(ctx, "default sampler", &sampler_info(&SamplerDesc::default(), anisotropy))?];
        let mut image_of: HashMap<(usize, bool), usize> = HashMap::new();
        let mut sampler_of: HashMap<usize, usize> = HashMap::new();
        for m in &list {
            for (t, srgb) in m.textures() {
                let texture = scene.textures.get(t).ok_or_else(|| {
                    Error::Options(format!(
                        "scene `{}`: a material refers to texture {t}, which is missing",
                        scene.name
                    ))
                })?;
                if let std::collections::hash_map::Entry::Vacant(e) = image_of.entry((t, srgb)) {
                    // Every texture gets its mip chain (its sampler may
                    // read level 0 only).
                    let (w, h, mips) = (texture.width, texture.height, true);
                    images.push(upload_texture(ctx, &texture.name, w, h, mips, &linear_texels(texture, srgb))?);
                    e.insert(images.len() - 1);
                }
                if let std::collections::hash_map::Entry::Vacant(e) = sampler_of.entry(t) {
                    samplers.push(Sampler::new(
                        ctx,
                        &format!("{} sampler", texture.name),
                        &sampler_info(&texture.sampler, anisotropy),
                    )?);
                    e.insert(samplers.len() - 1);
                }
            }
        }
        let (mut sets, mut blocks) = (Vec::new(), Vec::new());
        for (i, m) in list.iter().enumerate() {
            let name = format!("{} material {i}", scene.name);
            let buffer = Buffer::with_data(ctx, &name, vk::BufferUsageFlags::UNIFORM_BUFFER, &block(m))?;
            let set = DescriptorSet::new(ctx, &name, layout, MATERIAL_SET)?;
            set.write(0, Descriptor::Buffer(buffer.raw))?;
            // A bump map's displacement is read through the normal slot.
            let slots = [
                m.base_color_texture.map(|t| (t, true)),
                m.metallic_roughness_texture.map(|t| (t, false)),
                m.normal_texture.map(|(t, _)| t).or(m.bump.map(|b| b.texture)).map(|t| (t, false)),
                m.occlusion_texture.map(|(t, _)| (t, false)),
                m.emissive_texture.map(|t| (t, true)),
            ];
            for (slot, texture) in slots.into_iter().enumerate() {
                let default = if slot == 2 { FLAT_NORMAL } else { WHITE };
                let (image, sampler) = texture.map_or((default, 0), |(t, srgb)| (image_of[&(t, srgb)], sampler_of[&t]));
                let layout = vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL;
                set.write(1 + slot as u32, Descriptor::Image(images[image].view, layout))?;
                set.write(6 + slot as u32, Descriptor::Sampler(samplers[sampler].raw))?;
            }
            sets.push(set);
            blocks.push(buffer);
        }
        Ok(Materials { list, sets, images, blocks, _samplers: samplers })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn equal_materials_intern_to_one_index_and_different_ones_do_not() {
        let mut interned = Interned::default();
        let red = Material::lambert(Vec3::new(0.8, 0.1, 0.1), Vec3::ZERO);
        let redder = Material::lambert(Vec3::new(0.8 + 1e-7, 0.1, 0.1), Vec3::ZERO);
        assert_eq!([interned.index(&red), interned.index(&redder), interned.index(&red)], [0, 1, 0]);
        assert_eq!(interned.list, [red, redder]);
    }
}
