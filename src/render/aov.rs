//! Arbitrary output variables: the deferred path's G-buffer attachments,
//! its depth and the world position, read back and decoded to linear RGBA
//! f32 per pixel (`umbra render --aov albedo,normal,...` writes each as an
//! EXR beside the output; `render/output.rs`).
//!
//! Decoding: albedo as stored, linear (A: ambient occlusion); the normal
//! and the scratch direction from their octahedral SNORM pairs to x, y, z
//! (`geom/octahedral.rs`; A: 1);
//! material and emissive as stored (`render/deferred.rs` lists their
//! channels); model code and id as numbers in R; depth in R, G and B; the
//! position stored, or reconstructed from depth in f64 through (PV)⁻¹ when
//! the G-buffer holds none (the background: 0).

use super::deferred::GBuffer;
use super::Error;
use crate::graph::ImageHandle;
use ash::vk;
use glam::{DMat4, DVec4};

pub use crate::settings::Aov;

/// Where each AOV lies in the G-buffer.
trait Source {
    fn source(self, g: &GBuffer) -> (ImageHandle, vk::ImageAspectFlags, u64);
}

impl Source for Aov {
    /// The image this AOV reads, its aspect and bytes per pixel.
    fn source(self, g: &GBuffer) -> (ImageHandle, vk::ImageAspectFlags, u64) {
        let colour = vk::ImageAspectFlags::COLOR;
        let depth = (g.depth, vk::ImageAspectFlags::DEPTH, 4);
        match self {
            Aov::Albedo => (g.colors[0], colour, 8),
            Aov::Normal | Aov::Scratch => (g.colors[1], colour, 8),
            Aov::Material => (g.colors[2], colour, 8),
            Aov::Emissive => (g.colors[3], colour, 8),
            Aov::Model => (g.colors[4], colour, 1),
            Aov::Id => (g.colors[5], colour, 4),
            Aov::Depth => depth,
            Aov::Position => g.position.map_or(depth, |p| (p, colour, 16)),
        }
    }
}

/// A decoded AOV: RGBA f32 per pixel, rows top to bottom.
#[derive(Debug, Clone)]
pub struct AovImage {
    pub aov: Aov,
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<f32>,
}

/// What a frame's AOV readback copies: the image, its aspect, and the
/// buffer size for `pixels` pixels.
pub fn readback_source(aov: Aov, g: &GBuffer, pixels: u64) -> (ImageHandle, vk::ImageAspectFlags, u64) {
    let (image, aspect, bytes) = aov.source(g);
    (image, aspect, bytes * pixels)
}

/// Decode the bytes an AOV's readback holds. `stored_position`: whether
/// the G-buffer stored it (else `bytes` is depth); `view_proj` is the
/// frame's world-to-clip matrix.
pub fn decode(
    aov: Aov,
    bytes: &[u8],
    (width, height): (u32, u32),
    stored_position: bool,
    view_proj: DMat4,
) -> Result<AovImage, Error> {
    let floats = || crate::vk::bytes::f32s(bytes).into_iter();
    let halves = || bytes.chunks_exact(2).map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32());
    let rgba: Vec<f32> = match aov {
        Aov::Albedo => bytes.chunks_exact(2).map(|c| u16::from_le_bytes([c[0], c[1]]) as f32 / 65535.0).collect(),
        Aov::Normal | Aov::Scratch => {
            let at = if aov == Aov::Normal { 0 } else { 4 };
            bytes
                .chunks_exact(8)
                .flat_map(|p| {
                    let n = crate::geom::octahedral::decode_snorm16(
                        i16::from_le_bytes([p[at], p[at + 1]]),
                        i16::from_le_bytes([p[at + 2], p[at + 3]]),
                    );
                    [n.x as f32, n.y as f32, n.z as f32, 1.0]
                })
                .collect()
        }
        Aov::Material | Aov::Emissive => halves().collect(),
        Aov::Model => bytes.iter().flat_map(|&c| [c as f32, 0.0, 0.0, 1.0]).collect(),
        Aov::Id => {
            (0..bytes.len() / 4).flat_map(|i| [crate::vk::bytes::word(bytes, i) as f32, 0.0, 0.0, 1.0]).collect()
        }
        Aov::Depth => floats().flat_map(|d| [d, d, d, 1.0]).collect(),
        Aov::Position if stored_position => floats().collect(),
        Aov::Position => {
            let clip_to_world = view_proj.inverse();
            floats()
                .enumerate()
                .flat_map(|(i, d)| {
                    let (x, y) = ((i as u32 % width) as f64, (i as u32 / width) as f64);
                    if d >= 1.0 {
                        return [0.0; 4];
                    }
                    let p = reconstruct(clip_to_world, (width, height), (x, y), d as f64);
                    [p.x as f32, p.y as f32, p.z as f32, 1.0]
                })
                .collect()
        }
    };
    if rgba.len() != (width * height * 4) as usize {
        return Err(Error::Options(format!("the {} readback has {} values", aov.name(), rgba.len())));
    }
    Ok(AovImage { aov, width, height, rgba })
}

/// The world point at pixel (x, y) (column, row from the top) of depth d:
/// the pixel's centre to Vulkan NDC, then (PV)⁻¹ and the division by w
/// (lecture section 52; Vulkan's z is the depth itself).
pub fn reconstruct(clip_to_world: DMat4, (width, height): (u32, u32), (x, y): (f64, f64), d: f64) -> glam::DVec3 {
    let ndc = DVec4::new((x + 0.5) / width as f64 * 2.0 - 1.0, (y + 0.5) / height as f64 * 2.0 - 1.0, d, 1.0);
    let p = clip_to_world * ndc;
    p.truncate() / p.w
}
