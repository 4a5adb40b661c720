//! Screen-space ambient occlusion (lecture section 54) on the deferred
//! path: the hemisphere of radius r on each pixel's tangent-plane side,
//! probed in N cosine-weighted directions against the G-buffer's depth and
//! normals (`shaders/common/ssao.glsl` states the estimator), a bilateral
//! depth- and normal-aware blur, and the resulting factor on the ambient
//! and environment diffuse terms of the lighting pass; with a bounce
//! weight, the lecture's second use: the occluded directions' lit radiance
//! added as one bounce of light (`shaders/ssao/bounce.frag`).
//!
//! Where it runs: the factor must reach the lighting pass, so the AO and
//! blur passes run between the G-buffer and the lighting (declared by
//! `deferred::declare`, not as a `PostStage`, which runs after lighting);
//! the bounce needs the lit radiance, so it runs after the lighting pass
//! and before the blended forward draws. The forward path has no G-buffer
//! normals: the plan refuses SSAO there, naming both settings.
//!
//! Oracle: tests/ssao.rs: the unoccluded fraction against rays of length
//! r cast by the CPU ray caster from the points rebuilt from the read-back
//! depth (mean and 95th-percentile differences bounded), a flat floor
//! alone (no occlusion) and an inside corner (the analytic value); the blur
//! against the same filter in f64; the lighting's ambient term scaled by
//! the factor.

use super::super::deferred::GBuffer;
use super::super::{Error, FrameImages, Renderer, HDR_FORMAT};
use crate::graph::{Bind, FrameGraph, ImageHandle};
use crate::render::aov::{self, Aov};
use crate::settings::SsaoSettings;
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::{GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::{shaders, Shader};
use crate::vk::{Context, ImageDesc};
use ash::vk;
use std::sync::Arc;

/// The unoccluded fraction's and the factor's format.
pub const FORMAT: vk::Format = vk::Format::R16_SFLOAT;

/// A frame's SSAO images.
#[derive(Debug, Clone, Copy)]
pub struct SsaoImages {
    /// The unoccluded fraction per pixel, before the blur (1: the background).
    pub unoccluded: ImageHandle,
    /// The ambient factor: 1 − strength (1 − the blurred fraction).
    pub factor: ImageHandle,
}

/// The SSAO passes' pipelines for one setting.
pub struct Ssao {
    pub settings: SsaoSettings,
    occlusion: Stage,
    blur: Stage,
    bounce: Option<Stage>,
    sampler: Sampler,
}

/// One fullscreen pass: its name, the image it makes and the pipeline.
struct Stage {
    pass: &'static str,
    image: &'static str,
    format: vk::Format,
    pipeline: Pipeline,
}

impl Stage {
    fn new(
        ctx: &Arc<Context>,
        (pass, image): (&'static str, &'static str),
        fragment: &Shader,
        format: vk::Format,
    ) -> Result<Stage, Error> {
        let desc = GraphicsDesc::fullscreen(&shaders::SSAO_SSAO_VERT, fragment, std::slice::from_ref(&format));
        Ok(Stage { pass, image, format, pipeline: Pipeline::graphics(ctx, pass, &desc)? })
    }
}

impl Ssao {
    pub fn new(ctx: &Arc<Context>, settings: SsaoSettings) -> Result<Ssao, Error> {
        let bounce = (settings.bounce > 0.0)
            .then(|| Stage::new(ctx, ("ssao bounce", "radiance (bounced)"), &shaders::SSAO_BOUNCE_FRAG, HDR_FORMAT))
            .transpose()?;
        Ok(Ssao {
            settings,
            occlusion: Stage::new(ctx, ("ssao", "ssao unoccluded"), &shaders::SSAO_OCCLUSION_FRAG, FORMAT)?,
            blur: Stage::new(ctx, ("ssao blur", "ssao factor"), &shaders::SSAO_BLUR_FRAG, FORMAT)?,
            bounce,
            sampler: Sampler::nearest(ctx, "ssao sampler")?,
        })
    }

    /// The passes' push constants (shaders/common/ssao.glsl).
    fn constants(&self, clip_to_world: glam::Mat4, (w, h): (u32, u32)) -> Vec<u8> {
        let s = &self.settings;
        let mut bytes = of_f32(&clip_to_world.to_cols_array());
        bytes.extend(of_f32(&[w as f32, h as f32, s.radius, s.strength]));
        bytes.extend(of_u32(&[s.directions, 0, 0, 0]));
        bytes.extend(of_f32(&[s.bounce, 0.0, 0.0, 0.0]));
        bytes
    }

    /// Declare `stage`'s pass over `g`'s depth and normals, then `inputs`
    /// (bound in that order), seen through `clip_to_world` ((PV)⁻¹).
    fn declare_stage<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        stage: &'a Stage,
        (g, inputs): (&GBuffer, &[ImageHandle]),
        clip_to_world: glam::Mat4,
        (w, h): (u32, u32),
    ) -> ImageHandle {
        let push = self.constants(clip_to_world, (w, h));
        let mut declared =
            vec![Bind::read(g.depth), Bind::read(g.attachment("normal")), Bind::sampler(self.sampler.raw)];
        declared.extend(inputs.iter().map(|&i| Bind::read(i)));
        let out = (stage.image, ImageDesc::new(w, h, stage.format));
        super::fullscreen::declare_pass(graph, stage.pass, out, &stage.pipeline, &declared, push)
    }

    /// Declare the AO pass and its blur over `g`; returns their images.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        g: &GBuffer,
        clip_to_world: glam::Mat4,
        extent: (u32, u32),
    ) -> SsaoImages {
        let unoccluded = self.declare_stage(graph, &self.occlusion, (g, &[]), clip_to_world, extent);
        let factor = self.declare_stage(graph, &self.blur, (g, &[unoccluded]), clip_to_world, extent);
        SsaoImages { unoccluded, factor }
    }

    /// Declare the bounced light over the lit `radiance`, if the settings
    /// ask for it; returns the radiance to go on with.
    pub fn declare_bounce<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        g: &GBuffer,
        radiance: ImageHandle,
        clip_to_world: glam::Mat4,
        extent: (u32, u32),
    ) -> ImageHandle {
        let Some(bounce) = &self.bounce else { return radiance };
        let inputs = [radiance, g.attachment("albedo")];
        self.declare_stage(graph, bounce, (g, &inputs), clip_to_world, extent)
    }
}

/// A frame's SSAO, read back (rows top to bottom).
#[derive(Debug, Clone)]
pub struct OcclusionReadback {
    /// The unoccluded fraction before the blur.
    pub unoccluded: Vec<f32>,
    /// The ambient factor after the blur.
    pub factor: Vec<f32>,
    /// The G-buffer's depth.
    pub depth: Vec<f32>,
    /// The G-buffer's shading normals.
    pub normals: Vec<glam::Vec3>,
}

fn halves(bytes: &[u8]) -> Vec<f32> {
    bytes.chunks_exact(2).map(|c| half::f16::from_le_bytes([c[0], c[1]]).to_f32()).collect()
}

impl Renderer {
    /// Render one frame through the deferred path with SSAO and read back
    /// its SSAO images, depth and normals.
    pub fn render_with_occlusion(
        &self,
        options: &crate::settings::RenderOptions,
    ) -> Result<(super::super::Frame, OcclusionReadback), Error> {
        let pixels = options.width as u64 * options.height as u64;
        let colour = vk::ImageAspectFlags::COLOR;
        let sources = |images: &FrameImages| {
            let g = images.gbuffer.as_ref().expect("checked: the deferred path");
            let s = g.ssao.expect("checked: SSAO");
            vec![
                (s.unoccluded, colour, pixels * 2),
                (s.factor, colour, pixels * 2),
                (g.depth, vk::ImageAspectFlags::DEPTH, pixels * 4),
                aov::readback_source(Aov::Normal, g, pixels),
            ]
        };
        if !matches!(self.technique().path, crate::settings::plan::Path::Deferred { ssao: Some(_), .. }) {
            return Err(Error::Options(format!(
                "scene `{}`: the SSAO readback needs the deferred path with SSAO: render with --ssao",
                self.scene.name
            )));
        }
        let (frame, bytes) = self.render_reading(options, &sources)?;
        let size = (options.width, options.height);
        let normals = aov::decode(Aov::Normal, &bytes[3], size, false, glam::DMat4::IDENTITY)?;
        let normals = normals.rgba.chunks_exact(4).map(|n| glam::Vec3::new(n[0], n[1], n[2])).collect();
        let readback = OcclusionReadback {
            unoccluded: halves(&bytes[0]),
            factor: halves(&bytes[1]),
            depth: crate::vk::bytes::f32s(&bytes[2]),
            normals,
        };
        Ok((frame, readback))
    }
}
