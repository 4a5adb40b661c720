//! The environment's precompute, one frame graph run once per scene:
//! 1. the radiance cube's level 0 from the equirectangular image (4×4
//!    bilinear samples a texel), its mip chain by 2×2 box filtering, all in
//!    one storage buffer, copied into the cube image;
//! 2. the irradiance cube by section 48's golden-angle quadrature (N =
//!    6000 on 16-texel faces; the lecture's default is 1500, which puts
//!    three samples on the sky's sun), reading the radiance cube's mips;
//! 3. the 9-polynomial fit of section 49 over the radiance cube's 64×64
//!    (or smaller) level: one workgroup;
//! 4. the prefiltered cube, one level per roughness k / (levels − 1), by
//!    section 50's cell quadrature over each lobe's support;
//! 5. glTF's 2D split-sum table and the lecture's 1D M0/M1 table.
//!
//! Compute shaders write storage buffers; transfer passes copy them into
//! the images (the graph places every barrier). Shaders:
//! shaders/environment/. Oracle: tests/ibl.rs.

use super::Error;
use crate::graph::{Access, BufferHandle, FrameGraph, ImageHandle, Timings};
use crate::scene::environment::EquirectImage;
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::{Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Image, ImageDesc};
use ash::vk;
use std::sync::Arc;

/// llvmpipe (Mesa 22.3) ends a shader's loop after 65535 iterations per
/// invocation, counted over all passes of the loops around it: measured
/// here, a 512 × 256-cell quadrature came back with a third of its cells.
/// Every per-texel sample count stays within it (`Sizes`' test).
const LOOP_LIMIT: u32 = 65535;

/// Every image and texel buffer is RGBA32F (what the compute shaders write).
const FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
const TEXEL: u64 = 16;

/// The sizes of what the precompute makes, and its sample counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// The radiance cube's level-0 face side (a power of two).
    pub radiance: u32,
    pub irradiance: u32,
    /// The golden-angle quadrature's N.
    pub quadrature_points: u32,
    /// The prefiltered cube's level-0 face side and its levels.
    pub prefiltered: u32,
    pub prefiltered_levels: u32,
    /// The prefilter's cells in λ and θ (a quarter of them in each
    /// direction at the mirror level).
    pub prefilter_cells: (u32, u32),
    /// glTF's table: cos θ_v × roughness texels, n × n half vectors each.
    pub ggx_table: (u32, u32),
    pub ggx_samples: u32,
    /// The M0/M1 table's texels and its cells in λ and θ.
    pub moments_table: u32,
    pub moments_cells: (u32, u32),
}

impl Sizes {
    /// The placeholders of a scene without an environment.
    pub const NONE: Sizes = Sizes {
        radiance: 1,
        irradiance: 1,
        quadrature_points: 1,
        prefiltered: 1,
        prefiltered_levels: 1,
        prefilter_cells: (1, 1),
        ggx_table: (1, 1),
        ggx_samples: 1,
        moments_table: 1,
        moments_cells: (1, 1),
    };

    /// For an image `width` texels around: a radiance face of a quarter of
    /// that (the same angle per texel at the equator), 16 to 512.
    pub fn for_image(image: &EquirectImage) -> Sizes {
        let radiance = (image.width / 4).clamp(16, 512).next_power_of_two().min(512);
        Sizes {
            radiance,
            irradiance: 16,
            quadrature_points: 6000,
            prefiltered: 64,
            prefiltered_levels: 6,
            prefilter_cells: (64, 32),
            ggx_table: (32, 32),
            ggx_samples: 128,
            moments_table: 64,
            moments_cells: (256, 128),
        }
    }
}

impl Sizes {
    /// The largest loop count per invocation any shader runs.
    fn largest_loop(&self) -> u32 {
        [
            self.quadrature_points,
            self.prefilter_cells.0 * self.prefilter_cells.1,
            self.ggx_samples * self.ggx_samples,
            self.moments_cells.0 * self.moments_cells.1,
        ]
        .into_iter()
        .max()
        .unwrap_or(0)
    }
}

/// The widest (and highest) equirectangular image uploaded: four texels
/// per texel of the largest radiance cube's face (512) at the equator. A
/// larger one
/// (an 8K HDR is 512 MiB as RGBA32F, past lavapipe's 128 MiB storage
/// buffer range) is halved on the CPU first, which loses nothing the cube
/// keeps.
pub const MAX_UPLOAD_SIDE: u32 = 2048;

/// `image`, halved by 2×2 boxes (an odd last row or column averaged with
/// itself) until it is at most `width` texels wide and high.
pub fn within_side(image: &EquirectImage, width: u32) -> std::borrow::Cow<'_, EquirectImage> {
    let mut out = std::borrow::Cow::Borrowed(image);
    while out.width > width || out.height > width {
        let (w, h) = (out.width.div_ceil(2), out.height.div_ceil(2));
        let at = |x: u32, y: u32| out.texels[(y.min(out.height - 1) * out.width + x.min(out.width - 1)) as usize];
        let texels = (0..w * h)
            .map(|i| {
                let (x, y) = (2 * (i % w), 2 * (i / w));
                let q = [at(x, y), at(x + 1, y), at(x, y + 1), at(x + 1, y + 1)];
                std::array::from_fn(|c| q.iter().map(|t| t[c]).sum::<f32>() / 4.0)
            })
            .collect();
        out = std::borrow::Cow::Owned(EquirectImage { name: out.name.clone(), width: w, height: h, texels });
    }
    out
}

/// Mip levels of a cube face side: down to 1×1.
fn levels_of(side: u32) -> u32 {
    32 - side.leading_zeros()
}

/// Each level's first texel in a cube buffer of `levels` levels from `side`.
fn level_offsets(side: u32, levels: u32) -> Vec<u32> {
    let mut offsets = vec![0];
    for level in 0..levels {
        let s = (side >> level).max(1);
        offsets.push(offsets[level as usize] + 6 * s * s);
    }
    offsets
}

/// What the precompute makes.
pub struct Precomputed {
    pub radiance: Image,
    pub irradiance: Image,
    pub prefiltered: Image,
    pub ggx_table: Image,
    pub moments_table: Image,
    /// The 9-polynomial's coefficients: 9 × vec4 (RGB).
    pub polynomial: Buffer,
    /// The precompute's passes and their GPU times.
    pub timings: Timings,
}

impl Precomputed {
    /// The images, in the order set 5 binds them (2 to 6).
    pub fn images(&self) -> [&Image; 5] {
        [&self.radiance, &self.irradiance, &self.prefiltered, &self.ggx_table, &self.moments_table]
    }
}

struct Pipelines {
    from_equirect: Pipeline,
    downsample: Pipeline,
    irradiance: Pipeline,
    polynomial: Pipeline,
    prefilter: Pipeline,
    ggx_table: Pipeline,
    moments_table: Pipeline,
}

impl Pipelines {
    fn new(ctx: &Arc<Context>) -> Result<Pipelines, Error> {
        let compute = |name, shader| Pipeline::compute(ctx, name, shader);
        Ok(Pipelines {
            from_equirect: compute("cube from equirect", &shaders::ENVIRONMENT_CUBE_FROM_EQUIRECT_COMP)?,
            downsample: compute("cube downsample", &shaders::ENVIRONMENT_CUBE_DOWNSAMPLE_COMP)?,
            irradiance: compute("irradiance", &shaders::ENVIRONMENT_IRRADIANCE_COMP)?,
            polynomial: compute("polynomial fit", &shaders::ENVIRONMENT_POLYNOMIAL_FIT_COMP)?,
            prefilter: compute("prefilter", &shaders::ENVIRONMENT_PREFILTER_COMP)?,
            ggx_table: compute("ggx table", &shaders::ENVIRONMENT_GGX_TABLE_COMP)?,
            moments_table: compute("moments table", &shaders::ENVIRONMENT_MOMENTS_TABLE_COMP)?,
        })
    }
}

/// A sampler filtering linearly within and between mip levels, clamped
/// at the edges (cube maps filter across their faces regardless).
pub fn trilinear(ctx: &Arc<Context>, name: &str) -> Result<Sampler, Error> {
    let info = Sampler::nearest_info()
        .mag_filter(vk::Filter::LINEAR)
        .min_filter(vk::Filter::LINEAR)
        .mipmap_mode(vk::SamplerMipmapMode::LINEAR)
        .max_lod(vk::LOD_CLAMP_NONE);
    Ok(Sampler::new(ctx, name, &info)?)
}

/// An image the shaders sample, written by copies.
fn sampled_image(ctx: &Arc<Context>, name: &str, desc: ImageDesc) -> Result<Image, Error> {
    let usage = vk::ImageUsageFlags::SAMPLED | vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC;
    Ok(Image::new(ctx, name, &desc, usage)?)
}

/// Which way a level copy goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Copy {
    BufferToImage,
    ImageToBuffer,
}

/// The regions of every level of `desc` packed in a buffer: levels one
/// after another, each layer after layer, rows of the level's width.
fn level_regions(desc: &ImageDesc) -> Vec<vk::BufferImageCopy> {
    let mut offset = 0u64;
    (0..desc.mip_levels)
        .map(|level| {
            let (w, h) = ((desc.width >> level).max(1), (desc.height >> level).max(1));
            let layers = vk::ImageSubresourceLayers::default()
                .aspect_mask(vk::ImageAspectFlags::COLOR)
                .mip_level(level)
                .layer_count(desc.layers());
            let region = vk::BufferImageCopy::default()
                .buffer_offset(offset)
                .image_subresource(layers)
                .image_extent(vk::Extent3D { width: w, height: h, depth: 1 });
            offset += u64::from(w * h * desc.layers()) * TEXEL;
            region
        })
        .collect()
}

/// The bytes of every level of `desc` packed as `level_regions` packs them.
pub fn packed_bytes(desc: &ImageDesc) -> u64 {
    (0..desc.mip_levels)
        .map(|l| u64::from((desc.width >> l).max(1) * (desc.height >> l).max(1) * desc.layers()))
        .sum::<u64>()
        * TEXEL
}

/// Declare a copy between `buffer` and every level and layer of `image`.
pub fn declare_copy(
    graph: &mut FrameGraph<'_>,
    name: &str,
    (buffer, image): (BufferHandle, ImageHandle),
    desc: &ImageDesc,
    direction: Copy,
) {
    let regions = level_regions(desc);
    graph.add_pass(name, |p| {
        let (image_access, buffer_access) = match direction {
            Copy::BufferToImage => (Access::TransferDst, Access::TransferSrc),
            Copy::ImageToBuffer => (Access::TransferSrc, Access::TransferDst),
        };
        match direction {
            Copy::BufferToImage => {
                p.read(buffer, buffer_access);
                p.write(image, image_access);
            }
            Copy::ImageToBuffer => {
                p.read(image, image_access);
                p.write(buffer, buffer_access);
            }
        }
        p.transfer(move |cmd, res| {
            let (device, raw_image, raw_buffer) = (res.device(), res.image(image), res.buffer(buffer));
            let layout = image_access.info().layout;
            unsafe {
                match direction {
                    Copy::BufferToImage => {
                        device.cmd_copy_buffer_to_image(cmd, raw_buffer, raw_image, layout, &regions)
                    }
                    Copy::ImageToBuffer => {
                        device.cmd_copy_image_to_buffer(cmd, raw_image, layout, raw_buffer, &regions)
                    }
                }
            }
        });
    });
}

/// Run the precompute of `image` at `sizes`.
pub fn run(ctx: &Arc<Context>, image: &EquirectImage, sizes: &Sizes) -> Result<Precomputed, Error> {
    if sizes.largest_loop() > LOOP_LIMIT {
        return Err(Error::Options(format!(
            "environment sizes {sizes:?} loop past llvmpipe's {LOOP_LIMIT} iterations"
        )));
    }
    let pipelines = Pipelines::new(ctx)?;
    let image = &within_side(image, MAX_UPLOAD_SIDE);
    let texels: Vec<f32> = image.texels.iter().flat_map(|t| [t[0], t[1], t[2], 0.0]).collect();
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let equirect = Buffer::with_data(ctx, &format!("environment {}", image.name), storage, &of_f32(&texels))?;
    let polynomial = Buffer::new(
        ctx,
        "environment polynomial",
        9 * TEXEL,
        storage | vk::BufferUsageFlags::TRANSFER_SRC,
        gpu_allocator::MemoryLocation::GpuOnly,
    )?;
    let radiance_levels = levels_of(sizes.radiance);
    let radiance_desc = ImageDesc { mip_levels: radiance_levels, ..ImageDesc::cube(sizes.radiance, FORMAT) };
    let irradiance_desc = ImageDesc::cube(sizes.irradiance, FORMAT);
    let prefiltered_desc =
        ImageDesc { mip_levels: sizes.prefiltered_levels, ..ImageDesc::cube(sizes.prefiltered, FORMAT) };
    let ggx_desc = ImageDesc::new(sizes.ggx_table.0, sizes.ggx_table.1, FORMAT);
    let moments_desc = ImageDesc::new(sizes.moments_table, 1, FORMAT);
    let radiance = sampled_image(ctx, "environment radiance", radiance_desc.clone())?;
    let irradiance = sampled_image(ctx, "environment irradiance", irradiance_desc.clone())?;
    let prefiltered = sampled_image(ctx, "environment prefiltered", prefiltered_desc.clone())?;
    let ggx_table = sampled_image(ctx, "environment ggx table", ggx_desc.clone())?;
    let moments_table = sampled_image(ctx, "environment moments table", moments_desc.clone())?;
    let sampler = trilinear(ctx, "environment precompute sampler")?;

    let timings = {
        let mut graph = FrameGraph::new();
        let sampled = Some(Access::SampledFragment);
        let radiance_h = graph.import_image(&radiance, None, sampled);
        let irradiance_h = graph.import_image(&irradiance, None, sampled);
        let prefiltered_h = graph.import_image(&prefiltered, None, sampled);
        let ggx_h = graph.import_image(&ggx_table, None, sampled);
        let moments_h = graph.import_image(&moments_table, None, sampled);
        let equirect_h = graph.import_buffer(&equirect, Some(Access::TransferDst), None);
        let polynomial_h = graph.import_buffer(&polynomial, None, Some(Access::StorageReadFragment));

        // 1. The radiance cube and its mips.
        let offsets = level_offsets(sizes.radiance, radiance_levels);
        let cube = graph.create_buffer("radiance levels", u64::from(offsets[radiance_levels as usize]) * TEXEL);
        let side = sizes.radiance;
        graph
            .compute_pass("radiance cube", &pipelines.from_equirect)
            .read(equirect_h)
            .write(cube)
            .constants(&of_u32(&[image.width, image.height, side, 0]))
            .dispatch([side, side, 6]);
        for level in 1..radiance_levels {
            let s = (side >> level).max(1);
            let push = of_u32(&[offsets[level as usize - 1], offsets[level as usize], s, 0]);
            graph
                .compute_pass(&format!("radiance level {level}"), &pipelines.downsample)
                .read_write(cube)
                .constants(&push)
                .dispatch([s, s, 6]);
        }
        declare_copy(&mut graph, "copy radiance", (cube, radiance_h), &radiance_desc, Copy::BufferToImage);

        // 2. Irradiance by the golden-angle quadrature.
        let n = sizes.irradiance;
        let irradiance_buffer = graph.create_buffer("irradiance texels", u64::from(6 * n * n) * TEXEL);
        graph
            .compute_pass("irradiance", &pipelines.irradiance)
            .read(radiance_h)
            .sampler(&sampler)
            .write(irradiance_buffer)
            .constants(&of_u32(&[n, sizes.quadrature_points, side, 0]))
            .dispatch([n, n, 6]);
        declare_copy(
            &mut graph,
            "copy irradiance",
            (irradiance_buffer, irradiance_h),
            &irradiance_desc,
            Copy::BufferToImage,
        );

        // 3. The 9-polynomial, over the level of at most 64×64 faces.
        let fit_level = levels_of(side / 64.min(side)) - 1;
        let fit_side = (side >> fit_level).max(1);
        graph
            .compute_pass("polynomial fit", &pipelines.polynomial)
            .read(cube)
            .write(polynomial_h)
            .constants(&of_u32(&[offsets[fit_level as usize], fit_side, 0, 0]))
            .dispatch_groups([1, 1, 1]);

        // 4. The prefiltered cube, a roughness per level.
        let p_levels = sizes.prefiltered_levels;
        let p_offsets = level_offsets(sizes.prefiltered, p_levels);
        let prefiltered_buffer =
            graph.create_buffer("prefiltered texels", u64::from(p_offsets[p_levels as usize]) * TEXEL);
        for level in 0..p_levels {
            let s = (sizes.prefiltered >> level).max(1);
            let roughness = if p_levels > 1 { level as f32 / (p_levels - 1) as f32 } else { 0.0 };
            let mut push = of_u32(&[p_offsets[level as usize], s, side, 0]);
            // The mirror level's lobe is one texel: a quarter of the cells
            // in each direction there.
            let (n, m) = sizes.prefilter_cells;
            let shift = if level == 0 { 2 } else { 0 };
            push.extend(of_u32(&[(n >> shift).max(1), (m >> shift).max(1), 0, 0]));
            push.extend(of_f32(&[roughness, 0.0, 0.0, 0.0]));
            // Each level keeps what the ones before it wrote.
            let pass = graph.compute_pass(&format!("prefilter level {level}"), &pipelines.prefilter);
            let pass = pass.read(radiance_h).sampler(&sampler);
            let pass = if level == 0 { pass.write(prefiltered_buffer) } else { pass.read_write(prefiltered_buffer) };
            pass.constants(&push).dispatch([s, s, 6]);
        }
        declare_copy(
            &mut graph,
            "copy prefiltered",
            (prefiltered_buffer, prefiltered_h),
            &prefiltered_desc,
            Copy::BufferToImage,
        );

        // 5. The split-sum tables.
        let (w, h) = sizes.ggx_table;
        let ggx_buffer = graph.create_buffer("ggx table texels", u64::from(w * h) * TEXEL);
        graph
            .compute_pass("ggx table", &pipelines.ggx_table)
            .write(ggx_buffer)
            .constants(&of_u32(&[w, h, sizes.ggx_samples, 0]))
            .dispatch([w, h, 1]);
        declare_copy(&mut graph, "copy ggx table", (ggx_buffer, ggx_h), &ggx_desc, Copy::BufferToImage);
        let m = sizes.moments_table;
        let moments_buffer = graph.create_buffer("moments table texels", u64::from(m) * TEXEL);
        graph
            .compute_pass("moments table", &pipelines.moments_table)
            .write(moments_buffer)
            .constants(&of_u32(&[m, sizes.moments_cells.0, sizes.moments_cells.1, 0]))
            .dispatch([m, 1, 1]);
        declare_copy(&mut graph, "copy moments table", (moments_buffer, moments_h), &moments_desc, Copy::BufferToImage);
        graph.execute(ctx)?
    };
    Ok(Precomputed { radiance, irradiance, prefiltered, ggx_table, moments_table, polynomial, timings })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_loop_stays_within_llvmpipes_limit() {
        let image = EquirectImage::uniform(glam::Vec3::ONE);
        for sizes in [Sizes::NONE, Sizes::for_image(&image)] {
            assert!(sizes.largest_loop() <= LOOP_LIMIT, "{sizes:?}");
        }
    }

    #[test]
    fn large_images_are_halved_by_boxes_to_the_upload_side() {
        let texels: Vec<[f32; 3]> = (0..5 * 3).map(|i| [i as f32, 1.0, 0.0]).collect();
        let image = EquirectImage { name: "wide".into(), width: 5, height: 3, texels };
        let half = within_side(&image, 4);
        assert_eq!((half.width, half.height), (3, 2));
        // Texel (0, 0) averages (0, 0), (1, 0), (0, 1), (1, 1): 0, 1, 5, 6.
        assert_eq!(half.texels[0], [3.0, 1.0, 0.0]);
        // The odd last column and row average with themselves: (4, 2) alone.
        assert_eq!(half.texels[5], [14.0, 1.0, 0.0]);
        assert!(matches!(within_side(&image, 5), std::borrow::Cow::Borrowed(_)));
        // A tall one is halved too.
        assert_eq!(within_side(&image, 2).height, 1);
    }

    #[test]
    fn cube_levels_are_packed_level_after_level() {
        assert_eq!(levels_of(1), 1);
        assert_eq!(levels_of(128), 8);
        assert_eq!(level_offsets(4, 3), vec![0, 96, 120, 126]);
    }
}
