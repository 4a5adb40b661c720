//! Sampled textures: linear RGBA texels in 32-bit float (16-bit where the
//! device cannot filter 32-bit floats) uploaded through a staging buffer,
//! the mip chain made by successive linear blits (each level the
//! box-filtered half of the one above), left in SHADER_READ_ONLY_OPTIMAL
//! for fragment shaders.
//!
//! Float rather than 8-bit formats: llvmpipe filters 8-bit texels in 8-bit
//! arithmetic, 1e-3 to 2e-2 from the exact bilinear result (the CPU
//! reference) on the textured asset, and its float path was also 19×
//! faster there. Colour textures are sRGB-decoded by the caller before
//! upload, which is where an `_SRGB` format would decode them. Textures
//! never change after upload, so they stay outside the frame graph; the
//! timeline semaphore orders the upload before every later submission.

use super::commands::one_shot;
use super::memory::subresource_range;
use super::{Buffer, Context, Error, Image, ImageDesc};
use ash::vk;
use std::sync::Arc;

/// A barrier on mip levels `levels` of a colour image.
fn level_barrier(
    image: vk::Image,
    levels: std::ops::Range<u32>,
    from: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
    to: (vk::PipelineStageFlags2, vk::AccessFlags2, vk::ImageLayout),
) -> vk::ImageMemoryBarrier2<'static> {
    vk::ImageMemoryBarrier2::default()
        .image(image)
        .subresource_range(
            subresource_range(vk::ImageAspectFlags::COLOR)
                .base_mip_level(levels.start)
                .level_count(levels.len() as u32),
        )
        .src_stage_mask(from.0)
        .src_access_mask(from.1)
        .old_layout(from.2)
        .dst_stage_mask(to.0)
        .dst_access_mask(to.1)
        .new_layout(to.2)
}

/// The texture format: RGBA32F where the device filters it linearly
/// (Vulkan does not require that), else RGBA16F (which it requires).
fn texture_format(ctx: &Context) -> vk::Format {
    let props =
        unsafe { ctx.instance.get_physical_device_format_properties(ctx.physical, vk::Format::R32G32B32A32_SFLOAT) };
    let needed = vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR
        | vk::FormatFeatureFlags::BLIT_SRC
        | vk::FormatFeatureFlags::BLIT_DST;
    if props.optimal_tiling_features.contains(needed) {
        vk::Format::R32G32B32A32_SFLOAT
    } else {
        vk::Format::R16G16B16A16_SFLOAT
    }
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
    let bytes: Vec<u8> = match format {
        vk::Format::R32G32B32A32_SFLOAT => texels.iter().flatten().flat_map(|x| x.to_le_bytes()).collect(),
        _ => texels.iter().flatten().flat_map(|&x| half::f16::from_f32(x).to_le_bytes()).collect(),
    };
    let mut desc = ImageDesc::new(width, height, format);
    if mipmaps {
        desc = desc.with_full_mips();
    }
    let desc = &desc;
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
    let image = Image::new(ctx, name, desc, usage)?;
    let staging = Buffer::staging(ctx, name, &bytes)?;
    let transfer_dst = (
        vk::PipelineStageFlags2::ALL_TRANSFER,
        vk::AccessFlags2::TRANSFER_WRITE,
        vk::ImageLayout::TRANSFER_DST_OPTIMAL,
    );
    let transfer_src =
        (vk::PipelineStageFlags2::ALL_TRANSFER, vk::AccessFlags2::TRANSFER_READ, vk::ImageLayout::TRANSFER_SRC_OPTIMAL);
    let sampled = (
        vk::PipelineStageFlags2::FRAGMENT_SHADER,
        vk::AccessFlags2::SHADER_SAMPLED_READ,
        vk::ImageLayout::SHADER_READ_ONLY_OPTIMAL,
    );
    let undefined = (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE, vk::ImageLayout::UNDEFINED);
    let levels = desc.mip_levels;
    let device = &ctx.device;
    let barrier = |cmd: vk::CommandBuffer, barriers: &[vk::ImageMemoryBarrier2]| unsafe {
        device.cmd_pipeline_barrier2(cmd, &vk::DependencyInfo::default().image_memory_barriers(barriers));
    };
    one_shot(ctx, &format!("upload {name}"), |cmd| unsafe {
        barrier(cmd, &[level_barrier(image.raw, 0..levels, undefined, transfer_dst)]);
        let layers = vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1);
        let copy = vk::BufferImageCopy::default().image_subresource(layers).image_extent(vk::Extent3D {
            width: desc.width,
            height: desc.height,
            depth: 1,
        });
        device.cmd_copy_buffer_to_image(cmd, staging.raw, image.raw, vk::ImageLayout::TRANSFER_DST_OPTIMAL, &[copy]);
        let size = |level: u32| vk::Offset3D {
            x: (desc.width >> level).max(1) as i32,
            y: (desc.height >> level).max(1) as i32,
            z: 1,
        };
        for level in 1..levels {
            barrier(cmd, &[level_barrier(image.raw, level - 1..level, transfer_dst, transfer_src)]);
            let blit = vk::ImageBlit::default()
                .src_subresource(layers.mip_level(level - 1))
                .src_offsets([vk::Offset3D::default(), size(level - 1)])
                .dst_subresource(layers.mip_level(level))
                .dst_offsets([vk::Offset3D::default(), size(level)]);
            device.cmd_blit_image(
                cmd,
                image.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                image.raw,
                vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                &[blit],
                vk::Filter::LINEAR,
            );
        }
        barrier(
            cmd,
            &[
                level_barrier(image.raw, 0..levels - 1, transfer_src, sampled),
                level_barrier(image.raw, levels - 1..levels, transfer_dst, sampled),
            ][usize::from(levels == 1)..],
        );
    })?;
    Ok(image)
}
