//! GPU passes and the assembly of a frame's graph from its plan.
//!
//! Rooms, one per technique: the scene's uploads and the draw plumbing
//! (`draw/`), the depth pre-pass (`depth_prepass.rs`), forward shading
//! (`forward.rs`), G-buffer and deferred lighting (`deferred.rs`), shadow
//! maps (`shadow_maps.rs`), shadow volumes (`shadow_volumes.rs`), the post
//! chain and display (`post/`), readback or present (`readback.rs`,
//! `present.rs`); `frame.rs` assembles them by matching on the plan
//! (`settings::plan`). A `Renderer` keeps the scene's uploads across
//! technique changes and rebuilds only the technique's pipelines.
//! Oracle: the CPU ray caster in `reference/raycast.rs`, through the golden
//! images and the radiance tests in `tests/render.rs` and
//! `tests/scene_files.rs`.

pub mod aov;
pub mod cpu_image;
pub mod deferred;
pub mod depth_prepass;
pub mod draw;
pub mod environment;
pub mod forward;
pub mod frame;
pub mod implicit;
pub mod instances;
pub mod lightmap;
pub mod line_overlay;
pub mod materials;
pub mod output;
pub mod post;
pub mod present;
pub mod readback;
pub mod resolve;
pub mod shadow_casters;
pub mod shadow_maps;
pub mod shadow_volumes;
pub mod stereo;
pub mod texture_upload;

pub use crate::settings::{RenderOptions, Show, DEFAULT_EXPOSURE};
pub use draw::DrawCounts;

use crate::graph::{FrameGraph, ImageHandle, Timings};
use crate::scene::{Camera, Scene};
use crate::settings::{PlanError, PositionSource, Settings, Technique};
use crate::vk::bytes::f32s;
use crate::vk::{self, Buffer, Context};
use ash::vk as raw;
use frame::Techniques;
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
    #[error("cannot write {path}: {message}")]
    Output { path: String, message: String },
    #[error("{0}")]
    Options(String),
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error(transparent)]
    Casters(#[from] shadow_casters::CasterError),
}

/// The images a declared frame produces.
#[derive(Debug, Clone)]
pub struct FrameImages {
    /// Linear radiance (HDR_FORMAT), after the post chain.
    pub radiance: ImageHandle,
    /// What the display shows (LDR_FORMAT, sRGB-encoded).
    pub display: ImageHandle,
    /// The depth pre-pass's buffer (with shadow volumes, their stencil).
    pub depth: ImageHandle,
    /// Objects drawn and culled.
    pub counts: DrawCounts,
    /// The deferred path's G-buffer.
    pub gbuffer: Option<deferred::GBuffer>,
}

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
    pub counts: DrawCounts,
}

/// A scene on the GPU with the pipelines of one technique.
pub struct Renderer {
    ctx: Arc<Context>,
    pub scene: Scene,
    gpu: draw::SceneGpu,
    techniques: Techniques,
    post: post::Post,
}

/// Where a frame's results go.
pub struct Readbacks<'b> {
    pub ldr: &'b Buffer,
    pub hdr: Option<&'b Buffer>,
}

impl Renderer {
    /// `scene` uploaded, drawn with `technique` (a validated plan's),
    /// shading with `baked` (`lightmap.rs`) where the technique says so.
    pub fn new(
        ctx: &Arc<Context>,
        scene: Scene,
        technique: &Technique,
        baked: Option<&crate::scene::lightmap::Baked>,
    ) -> Result<Renderer, Error> {
        let scene = implicit::polygonised_on_gpu(ctx, scene)?;
        let (gpu, techniques) = Self::build(ctx, &scene, technique, baked)?;
        let post = post::Post::new(ctx)?;
        Ok(Renderer { ctx: ctx.clone(), scene, gpu, techniques, post })
    }

    /// The scene's uploads and the technique's passes.
    fn build(
        ctx: &Arc<Context>,
        scene: &Scene,
        technique: &Technique,
        baked: Option<&crate::scene::lightmap::Baked>,
    ) -> Result<(draw::SceneGpu, Techniques), Error> {
        if technique.baked() != baked.is_some() {
            return Err(Error::Options(format!(
                "scene `{}`: the plan {} a lightmap and the renderer was {} one",
                scene.name,
                if technique.baked() { "shades with" } else { "has no" },
                if baked.is_some() { "given" } else { "not given" }
            )));
        }
        let mut gpu = draw::SceneGpu::new(ctx, scene, baked, technique.anisotropy)?;
        gpu.set_clip_planes(technique)?;
        let techniques = Techniques::new(ctx, scene, &gpu, technique)?;
        Ok((gpu, techniques))
    }

    /// Draw `scene` from now on (shading with `baked` where `technique`
    /// says so: a lightmap switched on or off): its uploads and the
    /// technique's passes built anew, the post chain kept; on an error the
    /// old ones stay. Waits for the GPU first.
    pub fn set_scene(
        &mut self,
        scene: Scene,
        technique: &Technique,
        baked: Option<&crate::scene::lightmap::Baked>,
    ) -> Result<(), Error> {
        self.ctx.wait_idle()?;
        let scene = implicit::polygonised_on_gpu(&self.ctx, scene)?;
        let (gpu, techniques) = Self::build(&self.ctx, &scene, technique, baked)?;
        (self.scene, self.gpu, self.techniques) = (scene, gpu, techniques);
        Ok(())
    }

    /// `scene` drawn as `settings` say (validated here into their plan;
    /// no lightmap).
    pub fn planned(ctx: &Arc<Context>, scene: Scene, settings: &Settings) -> Result<Renderer, Error> {
        let plan = settings.plan(&scene)?;
        Renderer::new(ctx, scene, &plan.technique, None)
    }

    /// The path tracer, when the technique's path is its (to restart its
    /// accumulation, or count its frames).
    pub fn path_tracer(&self) -> Option<&crate::raytrace::pathtrace::PathTracer> {
        self.techniques.path_tracer()
    }

    /// The technique the renderer draws with.
    pub fn technique(&self) -> &Technique {
        &self.techniques.technique
    }

    /// Draw with `technique` from now on, rebuilding only what it changes:
    /// its pipelines and passes when its path differs (the scene's uploads
    /// kept; on an error the old technique stays), the clip planes' buffer
    /// when they differ; the lighting override and the gamut are read per
    /// frame. Waits for the GPU before replacing what frames in flight use.
    pub fn set_technique(&mut self, technique: &Technique) -> Result<(), Error> {
        let old = &self.techniques.technique;
        let rebuild = technique.path != old.path || technique.msaa.value != old.msaa.value;
        let clip = technique.clip_planes != old.clip_planes;
        let anisotropy = technique.anisotropy != old.anisotropy;
        if rebuild || clip || anisotropy {
            self.ctx.wait_idle()?;
        }
        // Refused before anything changes (Techniques::new checks it too).
        technique.check_device(&self.ctx.info)?;
        if anisotropy {
            self.gpu.set_anisotropy(&self.ctx, &self.scene, technique.anisotropy)?;
        }
        if rebuild {
            self.techniques = Techniques::new(&self.ctx, &self.scene, &self.gpu, technique)?;
        } else {
            self.techniques.technique = technique.clone();
        }
        if clip {
            self.gpu.set_clip_planes(technique)?;
        }
        Ok(())
    }

    /// Declare the frame of a stereo pair around the scene's camera: each
    /// eye's frame, then their anaglyph (the viewer's stereo view; the
    /// images are the left eye's but for the display).
    pub fn declare_anaglyph<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        options: &RenderOptions,
        stereo: &crate::scene::stereo::Stereo,
    ) -> FrameImages {
        let [left, right] = stereo.rig.cameras(&self.scene.camera).map(|eye| self.declare_view(graph, options, &eye));
        let display = self.post.anaglyph.declare(graph, (left.display, right.display), options);
        FrameImages { display, ..left }
    }

    /// Build every pipeline again (after a shader's hot reload: pipelines
    /// made from now on read the overrides); on an error the old ones
    /// stay. Waits for the GPU first: frames in flight use the old ones.
    pub fn rebuild_pipelines(&mut self) -> Result<(), Error> {
        self.ctx.wait_idle()?;
        let techniques = Techniques::new(&self.ctx, &self.scene, &self.gpu, &self.techniques.technique)?;
        let mut post = post::Post::new(&self.ctx)?;
        std::mem::swap(&mut post.stages, &mut self.post.stages);
        (self.techniques, self.post) = (techniques, post);
        Ok(())
    }

    /// Move objects: each `(object, world transform)` of an animation's
    /// pose (`SceneAnimation::pose`) written into the scene, its instance
    /// blocks and its culling bounds, nothing rebuilt. The scene must have
    /// an animation (its blocks are then host-visible, double-buffered);
    /// call at most once a frame, after waiting for the frame before the
    /// last one submitted (the viewer's two frames in flight). Shadow
    /// volumes keep the casters they were built with.
    pub fn set_object_transforms(&mut self, transforms: &[(usize, glam::Mat4)]) -> Result<(), Error> {
        self.gpu.set_object_transforms(&self.scene.nodes, transforms)?;
        for &(object, m) in transforms {
            self.scene.objects[object].transform = m;
        }
        Ok(())
    }

    /// Shade the environment's diffuse light by `method` from now on (its
    /// parameters block rewritten, nothing rebuilt). Waits for the GPU
    /// first: frames in flight read the block.
    pub fn set_environment_diffuse(&mut self, method: crate::scene::environment::DiffuseMethod) -> Result<(), Error> {
        self.ctx.wait_idle()?;
        self.gpu.environment.set_diffuse(method)?;
        if let Some(e) = self.scene.environment.as_mut() {
            e.diffuse = method;
        }
        Ok(())
    }

    /// The scene's environment as precomputed on the GPU.
    pub fn environment(&self) -> &environment::EnvironmentGpu {
        &self.gpu.environment
    }

    /// The post chain, for stages to be added to.
    pub fn post_mut(&mut self) -> &mut post::Post {
        &mut self.post
    }

    /// Distinct meshes uploaded, the bytes of their positions (objects
    /// that share a mesh share its vertices), and the textures uploaded
    /// (the two 1×1 defaults included).
    pub fn uploaded(&self) -> (usize, u64, usize) {
        self.gpu.uploaded()
    }

    /// Declare the passes that make the frame's images into `graph`.
    pub fn declare_frame<'a>(&'a self, graph: &mut FrameGraph<'a>, options: &RenderOptions) -> FrameImages {
        self.declare_view(graph, options, &self.scene.camera)
    }

    /// Declare a frame seen by `camera` (one eye of a stereo pair).
    pub fn declare_view<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        options: &RenderOptions,
        camera: &Camera,
    ) -> FrameImages {
        let (images, counts) = self.techniques.declare(graph, (&self.gpu, &self.scene), camera, options);
        let mut frame = post::PostFrame {
            radiance: images.radiance,
            depth: images.depth,
            gbuffer: images.gbuffer.as_ref(),
            scene: &self.scene,
            camera,
            technique: &self.techniques.technique,
            options,
        };
        let display = self.post.declare(graph, &mut frame);
        FrameImages { radiance: frame.radiance, display, depth: images.depth, counts, gbuffer: images.gbuffer }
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
        let Some(position) = self.technique().deferred() else {
            return Err(Error::Options(format!(
                "scene `{}`: AOVs are the deferred path's G-buffer: render with path = \"deferred\"",
                self.scene.name
            )));
        };
        if self.technique().msaa.value > 1 {
            return Err(Error::Options(format!(
                "scene `{}`: AOVs read a single-sample G-buffer, which MSAA ({}) multisamples: use msaa = 1",
                self.scene.name,
                self.technique().msaa.origin
            )));
        }
        let pixels = options.width as u64 * options.height as u64;
        let sources = |images: &FrameImages| {
            let g = images.gbuffer.as_ref().expect("the deferred path declares a g-buffer");
            aovs.iter().map(|&a| aov::readback_source(a, g, pixels)).collect()
        };
        let (frame, bytes) = self.render_reading(options, &sources)?;
        let view_proj = self.scene.camera.view_proj_f64(options.width, options.height);
        let stored = position == PositionSource::Stored;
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
    counts: DrawCounts,
) -> Result<Frame, Error> {
    let hdr = match hdr {
        Some(b) => Some(f32s(&b.read()?)),
        None => None,
    };
    Ok(Frame { width: options.width, height: options.height, ldr: ldr.read()?, hdr, timings, counts })
}
