//! GPU passes and the assembly of a frame's graph from settings.
//!
//! The default frame (DESIGN.md, render/): depth pre-pass → forward shading
//! (or G-buffer → deferred lighting, `deferred.rs`) → tonemap (or the depth
//! view) → readback or present blit, all frame-graph passes. Oracle: the CPU ray caster in `reference/raycast.rs`,
//! through the golden images and the radiance tests in `tests/render.rs`
//! and `tests/scene_files.rs`.

pub mod aov;
pub mod deferred;
pub mod depth_view;
pub mod forward;
pub mod fullscreen;
pub mod instances;
pub mod lightmap;
pub mod materials;
pub mod output;
pub mod present;
pub mod readback;
pub mod shadow_casters;
pub mod shadow_maps;
pub mod shadow_volumes;
pub mod stereo;
pub mod tonemap;

use crate::graph::{FrameGraph, ImageHandle, Timings};
use crate::scene::Scene;
use crate::vk::bytes::f32s;
use crate::vk::{self, Buffer, Context};
use ash::vk as raw;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// The HDR radiance target: linear RGB, 32-bit float.
pub const HDR_FORMAT: raw::Format = raw::Format::R32G32B32A32_SFLOAT;
/// The display target: sRGB-encoded by the tonemap shader itself, so the
/// format is UNORM (no second encoding on store).
pub const LDR_FORMAT: raw::Format = raw::Format::R8G8B8A8_UNORM;
pub const DEPTH_FORMAT: raw::Format = raw::Format::D32_SFLOAT;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Vulkan(#[from] vk::Error),
    #[error("scene `{scene}` has {count} lights; the forward pass takes at most {max}: remove some")]
    TooManyLights { scene: String, count: usize, max: usize },
    #[error("cannot write {path}: {message}")]
    Output { path: String, message: String },
    #[error("{0}")]
    Options(String),
    #[error(transparent)]
    Casters(#[from] shadow_casters::CasterError),
}

/// Which image the display shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Show {
    /// The tonemapped radiance.
    #[default]
    Final,
    /// The depth buffer of the depth pre-pass (the shading pass is then
    /// culled: nothing reads its output).
    Depth,
}

impl Show {
    pub const ALL: [Show; 2] = [Show::Final, Show::Depth];

    pub fn name(self) -> &'static str {
        match self {
            Show::Final => "final",
            Show::Depth => "depth",
        }
    }

    pub fn parse(s: &str) -> Option<Show> {
        Show::ALL.into_iter().find(|v| v.name() == s)
    }
}

/// What to render: the settings the CLI and the viewer share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    pub width: u32,
    pub height: u32,
    /// Multiplies radiance before the tonemapping operator.
    pub exposure: f32,
    pub show: Show,
    /// Also read back the linear HDR radiance.
    pub read_hdr: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { width: 512, height: 512, exposure: DEFAULT_EXPOSURE, show: Show::Final, read_hdr: false }
    }
}

/// The images a declared frame produces.
#[derive(Debug, Clone)]
pub struct FrameImages {
    /// Linear radiance (HDR_FORMAT).
    pub radiance: ImageHandle,
    /// What the display shows (LDR_FORMAT, sRGB-encoded).
    pub display: ImageHandle,
    /// The depth pre-pass's buffer (with shadow volumes, their stencil).
    pub depth: ImageHandle,
    /// Objects drawn and culled.
    pub counts: forward::DrawCounts,
    /// The deferred path's G-buffer.
    pub gbuffer: Option<deferred::GBuffer>,
}

/// The default exposure: puts the Cornell box's directly lit floor near the
/// middle of the display range.
pub const DEFAULT_EXPOSURE: f32 = 2.0;

/// A rendered frame, read back.
#[derive(Debug, Clone)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Display sRGB, RGBA8, rows top to bottom.
    pub ldr: Vec<u8>,
    /// Linear radiance, RGBA32F, when asked for.
    pub hdr: Option<Vec<f32>>,
    pub timings: Timings,
    pub counts: forward::DrawCounts,
}

/// A scene on the GPU with the pipelines that draw it.
pub struct Renderer {
    ctx: Arc<Context>,
    pub scene: Scene,
    forward: forward::Forward,
    tonemap: tonemap::Tonemap,
    depth_view: depth_view::DepthView,
}

/// Where a frame's results go.
pub struct Readbacks<'b> {
    pub ldr: &'b Buffer,
    pub hdr: Option<&'b Buffer>,
}

impl Renderer {
    pub fn new(ctx: &Arc<Context>, scene: Scene) -> Result<Renderer, Error> {
        Self::with_lightmap(ctx, scene, None)
    }

    /// A renderer that shades with a baked lightmap (`lightmap.rs`).
    pub fn with_lightmap(ctx: &Arc<Context>, scene: Scene, baked: Option<&lightmap::Baked>) -> Result<Renderer, Error> {
        let forward = forward::Forward::new(ctx, &scene, baked)?;
        let tonemap = tonemap::Tonemap::new(ctx)?;
        let depth_view = depth_view::DepthView::new(ctx)?;
        Ok(Renderer { ctx: ctx.clone(), scene, forward, tonemap, depth_view })
    }

    /// Distinct meshes uploaded, the bytes of their positions (objects
    /// that share a mesh share its vertices), and the textures uploaded
    /// (the two 1×1 defaults included).
    pub fn uploaded(&self) -> (usize, u64, usize) {
        self.forward.uploaded()
    }

    pub fn check(options: &RenderOptions) -> Result<(), Error> {
        const MAX: u32 = 16384;
        if options.width == 0 || options.height == 0 || options.width > MAX || options.height > MAX {
            return Err(Error::Options(format!(
                "image size {}x{} is out of range: width and height must be 1..={MAX}",
                options.width, options.height
            )));
        }
        if !options.exposure.is_finite() || options.exposure <= 0.0 {
            return Err(Error::Options(format!("exposure {} must be a positive number", options.exposure)));
        }
        Ok(())
    }

    /// Declare the passes that make the frame's images into `graph`.
    pub fn declare_frame<'a>(&'a self, graph: &mut FrameGraph<'a>, options: &RenderOptions) -> FrameImages {
        let forward = self.forward.declare(graph, &self.scene, options);
        let display = match options.show {
            Show::Final => self.tonemap.declare(graph, forward.radiance, options, self.scene.gamut),
            Show::Depth => self.depth_view.declare(graph, forward.depth, &self.scene, options),
        };
        FrameImages {
            radiance: forward.radiance,
            display,
            depth: forward.depth,
            counts: forward.counts,
            gbuffer: forward.gbuffer,
        }
    }

    /// Declare a frame read back into `out`.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        options: &RenderOptions,
        out: &Readbacks<'a>,
    ) -> FrameImages {
        let images = self.declare_frame(graph, options);
        declare_readbacks(graph, &images, out);
        images
    }

    /// Readback buffers for a frame of this size.
    pub fn readbacks(&self, options: &RenderOptions) -> Result<(Buffer, Option<Buffer>), Error> {
        Self::check(options)?;
        let pixels = options.width as u64 * options.height as u64;
        let usage = raw::BufferUsageFlags::TRANSFER_DST;
        let ldr = Buffer::new(&self.ctx, "display readback", pixels * 4, usage, MemoryLocation::GpuToCpu)?;
        let hdr = options
            .read_hdr
            .then(|| Buffer::new(&self.ctx, "radiance readback", pixels * 16, usage, MemoryLocation::GpuToCpu))
            .transpose()?;
        Ok((ldr, hdr))
    }

    /// Render one frame and read it back.
    pub fn render(&self, options: &RenderOptions) -> Result<Frame, Error> {
        Ok(self.render_reading(options, &|_| Vec::new())?.0)
    }

    /// Render one frame and read it back with its depth buffer (Vulkan
    /// depth per pixel, rows top to bottom): what the shadow oracle
    /// reconstructs the points seen from.
    pub fn render_with_depth(&self, options: &RenderOptions) -> Result<(Frame, Vec<f32>), Error> {
        let pixels = options.width as u64 * options.height as u64;
        let aspect = raw::ImageAspectFlags::DEPTH;
        let (frame, mut bytes) = self.render_reading(options, &|images| vec![(images.depth, aspect, pixels * 4)])?;
        Ok((frame, f32s(&bytes.remove(0))))
    }

    /// Render one frame through the deferred path and read back the
    /// G-buffer's `aovs`, decoded (`aov.rs`).
    pub fn render_with_aovs(
        &self,
        options: &RenderOptions,
        aovs: &[aov::Aov],
    ) -> Result<(Frame, Vec<aov::AovImage>), Error> {
        if self.scene.path != crate::scene::RenderPath::Deferred {
            return Err(Error::Options(format!(
                "scene `{}`: AOVs are the deferred path's G-buffer: render with path = \"deferred\"",
                self.scene.name
            )));
        }
        let pixels = options.width as u64 * options.height as u64;
        let sources = |images: &FrameImages| {
            let g = images.gbuffer.as_ref().expect("the deferred path declares a g-buffer");
            aovs.iter().map(|&a| aov::readback_source(a, g, pixels)).collect()
        };
        let (frame, bytes) = self.render_reading(options, &sources)?;
        let view_proj = self.scene.camera.view_proj_f64(options.width, options.height);
        let stored = self.scene.position == crate::scene::PositionSource::Stored;
        let size = (options.width, options.height);
        let images = (aovs.iter().zip(&bytes))
            .map(|(&a, b)| aov::decode(a, b, size, stored, view_proj))
            .collect::<Result<Vec<_>, _>>()?;
        Ok((frame, images))
    }

    /// Render one frame and read it back, with copies of the images
    /// `extra` picks (image, aspect, bytes) into buffers of their own.
    #[allow(clippy::type_complexity)]
    fn render_reading(
        &self,
        options: &RenderOptions,
        extra: &dyn Fn(&FrameImages) -> Vec<(ImageHandle, raw::ImageAspectFlags, u64)>,
    ) -> Result<(Frame, Vec<Vec<u8>>), Error> {
        let (mut ldr, mut hdr) = self.readbacks(options)?;
        let mut buffers = Vec::new();
        let (timings, counts) = {
            let mut graph = FrameGraph::new();
            let images = self.declare_frame(&mut graph, options);
            let copies = extra(&images);
            let usage = raw::BufferUsageFlags::TRANSFER_DST;
            for (i, &(_, _, bytes)) in copies.iter().enumerate() {
                buffers.push(Buffer::new(&self.ctx, &format!("readback {i}"), bytes, usage, MemoryLocation::GpuToCpu)?);
            }
            declare_readbacks(&mut graph, &images, &Readbacks { ldr: &ldr, hdr: hdr.as_ref() });
            for ((image, aspect, _), buffer) in copies.into_iter().zip(&buffers) {
                let name = format!("readback {}", graph.resources[image.0 .0].name);
                readback::declare(&mut graph, &name, image, aspect, buffer);
            }
            (graph.execute(&self.ctx)?, images.counts)
        };
        let bytes = buffers.iter_mut().map(|b| b.read()).collect::<Result<Vec<_>, _>>()?;
        Ok((read_frame(options, &mut ldr, hdr.as_mut(), timings, counts)?, bytes))
    }
}

/// Declare the copies of a frame's images into `out`.
pub fn declare_readbacks<'a>(graph: &mut FrameGraph<'a>, images: &FrameImages, out: &Readbacks<'a>) {
    let colour = raw::ImageAspectFlags::COLOR;
    readback::declare(graph, "readback display", images.display, colour, out.ldr);
    if let Some(buffer) = out.hdr {
        readback::declare(graph, "readback radiance", images.radiance, colour, buffer);
    }
}

/// Read back a frame after its submission completed.
pub fn read_frame(
    options: &RenderOptions,
    ldr: &mut Buffer,
    hdr: Option<&mut Buffer>,
    timings: Timings,
    counts: forward::DrawCounts,
) -> Result<Frame, Error> {
    let hdr = match hdr {
        Some(b) => Some(f32s(&b.read()?)),
        None => None,
    };
    Ok(Frame { width: options.width, height: options.height, ldr: ldr.read()?, hdr, timings, counts })
}
