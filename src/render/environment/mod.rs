//! Image-based lighting on the GPU (lecture sections 48–50): the scene's
//! environment (`scene::environment`) precomputed once per scene
//! (`precompute.rs`) into a radiance cube with its mips, an irradiance
//! cube by the golden-angle quadrature, the 9-polynomial fit, a cube of
//! prefiltered radiance (one level per roughness) and the two split-sum
//! tables; shaded by shaders/common/environment.glsl in the forward and
//! deferred passes (set 5), and shown as the background.
//!
//! A scene without an environment gets 1×1 black images and intensity 0,
//! so every shading pipeline binds the same set and no shader branches on
//! it. Oracle: tests/ibl.rs (the white furnace; each table and
//! cube against reference/ibl.rs in f64; a sphere grid against the CPU
//! reference's integration of the same environment).

pub mod background;
mod precompute;

pub use precompute::{within_side, Precomputed, Sizes, MAX_UPLOAD_SIDE};

use super::Error;
use crate::graph::{Access, Bind, BufferHandle, FrameGraph, ImageHandle, PassBuilder};
use crate::scene::environment::{DiffuseMethod, Environment};
use crate::vk::bytes::of_f32;
use crate::vk::descriptors::{Descriptor, DescriptorSet};
use crate::vk::pipeline::{PipelineLayout, Sampler};
use crate::vk::{Buffer, Context};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// The environment's descriptor set (shaders/common/environment.glsl).
pub const ENVIRONMENT_SET: u32 = 5;

/// The environment on the GPU, kept for the scene's lifetime.
pub struct EnvironmentGpu {
    /// What the precompute made, with its passes' GPU times.
    pub precomputed: Precomputed,
    params: Buffer,
    sampler: Sampler,
    /// The set the forward passes bind.
    pub set: DescriptorSet,
}

/// The environment's resources imported into a frame's graph (the
/// deferred lighting pass binds them by declaration).
#[derive(Debug, Clone, Copy)]
pub struct EnvironmentInputs {
    params: BufferHandle,
    polynomial: BufferHandle,
    images: [ImageHandle; 5],
    sampler: vk::Sampler,
}

impl EnvironmentInputs {
    /// Declare a shading pass's reads of them (forward passes bind the
    /// persistent set, `EnvironmentGpu::set`).
    pub fn declare_reads(&self, p: &mut PassBuilder<'_, '_>) {
        p.read(self.params, Access::UniformRead);
        p.read(self.polynomial, Access::StorageReadFragment);
        for image in self.images {
            p.read(image, Access::SampledFragment);
        }
    }

    /// The bindings of set 5, in order.
    pub fn binds(&self) -> Vec<Bind> {
        let mut binds = vec![Bind::read(self.params), Bind::read(self.polynomial)];
        binds.extend(self.images.map(Bind::read));
        binds.push(Bind::sampler(self.sampler));
        binds
    }
}

impl EnvironmentGpu {
    /// Precompute `environment` (None: the black placeholders), the set
    /// allocated from `layout`.
    pub fn new(
        ctx: &Arc<Context>,
        environment: Option<&Environment>,
        layout: &PipelineLayout,
    ) -> Result<EnvironmentGpu, Error> {
        let sizes = match environment {
            Some(e) => Sizes::for_image(&e.equirect()),
            None => Sizes::NONE,
        };
        let black = Environment {
            radiance: crate::scene::environment::Radiance::Uniform(glam::Vec3::ZERO),
            ..Default::default()
        };
        let image = environment.unwrap_or(&black).equirect();
        let precomputed = precompute::run(ctx, &image, &sizes)?;
        let mut params = Buffer::new(
            ctx,
            "environment parameters",
            48,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        params.write(&params_block(environment, sizes.prefiltered_levels))?;
        let sampler = precompute::trilinear(ctx, "environment sampler")?;
        let set = DescriptorSet::new(ctx, "environment", layout, ENVIRONMENT_SET)?;
        let sampled = Access::SampledFragment.info().layout;
        set.write(0, Descriptor::Buffer(params.raw))?;
        set.write(1, Descriptor::Buffer(precomputed.polynomial.raw))?;
        for (binding, image) in (2..).zip(precomputed.images()) {
            set.write(binding, Descriptor::Image(image.view, sampled))?;
        }
        set.write(7, Descriptor::Sampler(sampler.raw))?;
        Ok(EnvironmentGpu { precomputed, params, sampler, set })
    }

    /// Import the environment into a frame's graph.
    pub fn import(&self, graph: &mut FrameGraph<'_>) -> EnvironmentInputs {
        let (read, buffer_read) = (Some(Access::SampledFragment), Some(Access::StorageReadFragment));
        let images = self.precomputed.images().map(|image| graph.import_image(image, read, read));
        EnvironmentInputs {
            params: graph.import_buffer(&self.params, Some(Access::UniformRead), Some(Access::UniformRead)),
            polynomial: graph.import_buffer(&self.precomputed.polynomial, buffer_read, buffer_read),
            images,
            sampler: self.sampler.raw,
        }
    }
}

impl EnvironmentGpu {
    /// Shade diffuse light by `method` from now on: the parameters block's
    /// second word (`params_block`) rewritten. The caller makes sure no
    /// frame in flight reads it.
    pub fn set_diffuse(&mut self, method: DiffuseMethod) -> Result<(), Error> {
        let mut block = self.params.read()?;
        block[4..8].copy_from_slice(&f32::from(u8::from(method == DiffuseMethod::Polynomial)).to_le_bytes());
        Ok(self.params.write(&block)?)
    }
}

/// The precomputed images read back, RGBA per texel, every level and
/// layer packed (levels one after another, faces +x −x +y −y +z −z, rows
/// top to bottom); and the 9-polynomial's coefficients.
#[derive(Debug, Clone)]
pub struct ReadBack {
    pub radiance: Vec<[f32; 4]>,
    pub irradiance: Vec<[f32; 4]>,
    pub prefiltered: Vec<[f32; 4]>,
    pub ggx_table: Vec<[f32; 4]>,
    pub moments_table: Vec<[f32; 4]>,
    pub polynomial: [[f32; 3]; 9],
}

impl EnvironmentGpu {
    /// Read every precomputed image and the polynomial back (for the
    /// oracles).
    pub fn read_back(&self, ctx: &Arc<Context>) -> Result<ReadBack, Error> {
        let images = self.precomputed.images();
        let usage = vk::BufferUsageFlags::TRANSFER_DST;
        let mut buffers = images
            .iter()
            .map(|i| {
                Buffer::new(
                    ctx,
                    &format!("{} readback", i.name),
                    precompute::packed_bytes(&i.desc),
                    usage,
                    MemoryLocation::GpuToCpu,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        let mut polynomial = Buffer::new(ctx, "polynomial readback", 9 * 16, usage, MemoryLocation::GpuToCpu)?;
        {
            let mut graph = FrameGraph::new();
            let read = Some(Access::SampledFragment);
            for (image, buffer) in images.iter().zip(&buffers) {
                let h = graph.import_image(image, read, read);
                let b = graph.import_buffer(buffer, None, Some(Access::HostRead));
                let name = format!("read back {}", image.name);
                precompute::declare_copy(&mut graph, &name, (b, h), &image.desc, precompute::Copy::ImageToBuffer);
            }
            let buffer_read = Some(Access::StorageReadFragment);
            let from = graph.import_buffer(&self.precomputed.polynomial, buffer_read, buffer_read);
            let to = graph.import_buffer(&polynomial, None, Some(Access::HostRead));
            graph.copy_buffer("read back the polynomial", from, to, 9 * 16);
            graph.execute(ctx)?;
        }
        let mut texels = buffers.iter_mut().map(|b| {
            b.read().map(|bytes| {
                crate::vk::bytes::f32s(&bytes).chunks_exact(4).map(|t| [t[0], t[1], t[2], t[3]]).collect::<Vec<_>>()
            })
        });
        let mut next = || texels.next().expect("five images").map_err(Error::from);
        let (radiance, irradiance, prefiltered, ggx_table, moments_table) =
            (next()?, next()?, next()?, next()?, next()?);
        let a = crate::vk::bytes::f32s(&polynomial.read()?);
        let polynomial = std::array::from_fn(|i| [a[4 * i], a[4 * i + 1], a[4 * i + 2]]);
        Ok(ReadBack { radiance, irradiance, prefiltered, ggx_table, moments_table, polynomial })
    }
}

/// The parameters block: intensity (0 without an environment), the
/// diffuse method, the prefiltered cube's last level; the rotation's
/// cosine and sine; the background.
fn params_block(environment: Option<&Environment>, prefiltered_levels: u32) -> Vec<u8> {
    let (intensity, polynomial, angle, background) = match environment {
        Some(e) => (
            e.intensity,
            f32::from(u8::from(e.diffuse == DiffuseMethod::Polynomial)),
            e.rotation_deg.to_radians(),
            e.background.map_or([0.0, 0.0, 0.0, 1.0], |b| b.extend(0.0).to_array()),
        ),
        None => (0.0, 0.0, 0.0, [0.0; 4]),
    };
    let last_level = prefiltered_levels.saturating_sub(1) as f32;
    of_f32(&[[intensity, polynomial, last_level, 0.0], [angle.cos(), angle.sin(), 0.0, 0.0], background].concat())
}
