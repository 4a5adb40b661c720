//! Sampled textures: linear RGBA texels in 32-bit float (16-bit where the
//! device cannot filter 32-bit floats), their mip chain made on the CPU
//! (`mip_chain`: each level what a linear blit of the one above makes),
//! uploaded by one transfer pass of a frame graph that copies every level
//! from a staging buffer and leaves the image ready for shaders to sample.
//!
//! Float rather than 8-bit formats: llvmpipe filters 8-bit texels in 8-bit
//! arithmetic, 1e-3 to 2e-2 from the exact bilinear result (the CPU
//! reference) on the textured asset, and its float path was also 19×
//! faster there. Colour textures are sRGB-decoded by the caller before
//! upload, which is where an `_SRGB` format would decode them. Textures
//! never change after upload, so they live outside the frames' graphs;
//! the upload's own graph waits for its copy before it returns.
//!
//! The mips are made on the CPU, not by blits from level to level, because
//! the frame graph tracks an image as a whole (one layout), and a blit
//! chain needs each level in its own layout.
//!
//! Oracle: the unit tests below (levels of an even texture are its 2 × 2
//! means; an odd side samples as a linear blit does, at the level's texel
//! centres), and the textured scenes against the CPU reference
//! (tests/materials.rs, tests/conformance.rs), with validation on.

use crate::graph::{Access, FrameGraph};
use crate::vk::{Buffer, Context, Error, Image, ImageDesc};
use ash::vk;
use rayon::prelude::*;
use std::sync::Arc;

/// The texture format: RGBA32F where the device filters it linearly
/// (Vulkan does not require that), else RGBA16F (which it requires).
fn texture_format(ctx: &Context) -> vk::Format {
    let props =
        unsafe { ctx.instance.get_physical_device_format_properties(ctx.physical, vk::Format::R32G32B32A32_SFLOAT) };
    if props.optimal_tiling_features.contains(vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR) {
        vk::Format::R32G32B32A32_SFLOAT
    } else {
        vk::Format::R16G16B16A16_SFLOAT
    }
}

/// One level of a mip chain: its size and texels, rows top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Level {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
}

/// The level below `level` (each side halved, at least 1): at each of its
/// texel centres, the bilinear sample of `level` there, edges clamped, as
/// a linear blit between the two sizes samples. An even side gives the
/// mean of 2 × 2 texels; an odd one weights its texels by distance.
fn halve(level: &Level) -> Level {
    let (w, h) = ((level.width / 2).max(1), (level.height / 2).max(1));
    let at = |x: i64, y: i64| {
        let (x, y) = (x.clamp(0, level.width as i64 - 1), y.clamp(0, level.height as i64 - 1));
        level.texels[y as usize * level.width as usize + x as usize]
    };
    let texels = (0..w * h)
        .into_par_iter()
        .map(|k| (k % w, k / w))
        .map(|(i, j)| {
            // The texel centre in the level above's texel coordinates.
            let x = (i as f64 + 0.5) * level.width as f64 / w as f64 - 0.5;
            let y = (j as f64 + 0.5) * level.height as f64 / h as f64 - 0.5;
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = (x - x0, y - y0);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let weights =
                [(0, 0, (1.0 - fx) * (1.0 - fy)), (1, 0, fx * (1.0 - fy)), (0, 1, (1.0 - fx) * fy), (1, 1, fx * fy)];
            let mut sum = [0.0f64; 4];
            for (dx, dy, wt) in weights {
                let t = at(x0 + dx, y0 + dy);
                for k in 0..4 {
                    sum[k] += wt * t[k] as f64;
                }
            }
            sum.map(|s| s as f32)
        })
        .collect();
    Level { width: w, height: h, texels }
}

/// Level 0 (`texels`, `width` × `height`) and, when `mipmaps`, every level
/// below it down to 1 × 1.
pub fn mip_chain(width: u32, height: u32, mipmaps: bool, texels: &[[f32; 4]]) -> Vec<Level> {
    let mut levels = vec![Level { width, height, texels: texels.to_vec() }];
    while mipmaps && levels.last().is_some_and(|l| l.width > 1 || l.height > 1) {
        let next = halve(levels.last().expect("level 0 is there"));
        levels.push(next);
    }
    levels
}

/// Upload `texels` (linear RGBA, rows top to bottom) as a new `width` ×
/// `height` sampled image, with its full mip chain when `mipmaps`.
pub fn upload_texture(
    ctx: &Arc<Context>,
    name: &str,
    width: u32,
    height: u32,
    mipmaps: bool,
    texels: &[[f32; 4]],
) -> Result<Image, Error> {
    let expected = width as usize * height as usize;
    if texels.len() != expected {
        return Err(Error::Mismatch(format!("texture {name}: {} texels for {expected}", texels.len())));
    }
    let format = texture_format(ctx);
    let levels = mip_chain(width, height, mipmaps, texels);
    let mut bytes = Vec::new();
    let mut regions = Vec::with_capacity(levels.len());
    let layers = vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1);
    for (k, level) in levels.iter().enumerate() {
        regions.push(
            vk::BufferImageCopy::default()
                .buffer_offset(bytes.len() as u64)
                .image_subresource(layers.mip_level(k as u32))
                .image_extent(vk::Extent3D { width: level.width, height: level.height, depth: 1 }),
        );
        let texel_bytes = level.texels.iter().flatten();
        match format {
            vk::Format::R32G32B32A32_SFLOAT => bytes.extend(texel_bytes.flat_map(|x| x.to_le_bytes())),
            _ => bytes.extend(texel_bytes.flat_map(|&x| half::f16::from_f32(x).to_le_bytes())),
        }
    }
    let mut desc = ImageDesc::new(width, height, format);
    if mipmaps {
        desc = desc.with_full_mips();
    }
    debug_assert_eq!(desc.mip_levels as usize, levels.len());
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST;
    let image = Image::new(ctx, name, &desc, usage)?;
    let staging = Buffer::staging(ctx, name, &bytes)?;
    let mut graph = FrameGraph::new();
    let source = graph.import_buffer(&staging, Some(Access::HostWrite), None);
    let target = graph.import_image(&image, None, Some(Access::SampledFragment));
    graph.add_pass(&format!("upload {name}"), |p| {
        p.read(source, Access::TransferSrc);
        p.write(target, Access::TransferDst);
        p.transfer(move |cmd, res| unsafe {
            let to = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
            res.device().cmd_copy_buffer_to_image(cmd, res.buffer(source), res.image(target), to, &regions)
        });
    });
    graph.execute(ctx)?;
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn level(width: u32, height: u32, f: impl Fn(u32, u32) -> f32) -> Level {
        let texels = (0..height).flat_map(|y| (0..width).map(move |x| (x, y))).map(|(x, y)| [f(x, y); 4]).collect();
        Level { width, height, texels }
    }

    #[test]
    fn an_even_level_halves_into_the_means_of_two_by_two_texels() {
        let l = level(4, 2, |x, y| (x + 10 * y) as f32);
        let half = halve(&l);
        assert_eq!((half.width, half.height), (2, 1));
        // (0 + 1 + 10 + 11) / 4 and (2 + 3 + 12 + 13) / 4.
        assert_eq!(half.texels.iter().map(|t| t[0]).collect::<Vec<_>>(), vec![5.5, 7.5]);
    }

    #[test]
    fn an_odd_side_samples_at_the_smaller_levels_texel_centres() {
        // 5 → 2: centres at 1.25 and 3.75 − 0.5 in texel space, i.e. 0.75
        // of the way from texel 0 to 1, and 0.25 from texel 3 to 4.
        let l = level(5, 1, |x, _| x as f32);
        let half = halve(&l);
        assert_eq!(half.texels.iter().map(|t| t[0]).collect::<Vec<_>>(), vec![0.75, 3.25]);
    }

    #[test]
    fn a_chain_ends_at_one_texel_keeping_the_mean_of_a_power_of_two_texture() {
        let l = level(8, 4, |x, y| ((x * 7 + y * 3) % 5) as f32);
        let mean = l.texels.iter().map(|t| t[0] as f64).sum::<f64>() / 32.0;
        let chain = mip_chain(8, 4, true, &l.texels);
        let sizes: Vec<(u32, u32)> = chain.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, vec![(8, 4), (4, 2), (2, 1), (1, 1)]);
        assert!((chain[3].texels[0][0] as f64 - mean).abs() < 1e-6);
        assert_eq!(mip_chain(8, 4, false, &l.texels).len(), 1);
    }
}
