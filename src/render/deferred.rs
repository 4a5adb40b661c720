//! Deferred shading (lecture section 52): a G-buffer pass stores, per
//! pixel, what the lighting models need of the nearest opaque surface;
//! one fullscreen lighting pass then shades every pixel once, for every
//! light. Blended materials are drawn forward on top, against the
//! G-buffer's depth (with forward.rs's shading pass). The frame
//! (`declare`): the G-buffer pass over the opaque and masked runs, the
//! shadow maps if any, SSAO's passes if the plan has it (`post/ssao.rs`:
//! its factor scales the lighting's ambient term, so they run before the
//! lighting pass, and its bounced light after), the lighting pass, then
//! the blended runs.
//!
//! The attachments (shaders/common/gbuffer.glsl writes them):
//!
//! | # | name | format | holds |
//! | --- | --- | --- | --- |
//! | 0 | albedo | RGBA16 UNORM | base colour (linear); ambient occlusion |
//! | 1 | normal | RGBA16 SNORM | shading normal, scratch direction (octahedral, `geom/octahedral.rs`) |
//! | 2 | material | RGBA16F | exponent or roughness, metallic, specular k_s, anisotropy a |
//! | 3 | emissive | RGBA16F | emitted radiance; index of refraction |
//! | 4 | model | R8 UINT | lighting model code (`scene/lighting.rs`) |
//! | 5 | id | R32 UINT | object index + 1, 0 for the background |
//! | 6 | position | RGBA32F | world position (`[render] position = "stored"` only) |
//!
//! plus the D32 depth buffer. The world position is reconstructed from depth
//! by default: `tests/deferred.rs` measures it against the stored one, and
//! the closing note of issue 4 gives the figures.
//!
//! With MSAA (`[render] msaa`) every attachment is multisampled, the
//! lighting pass runs once per sample (each sample's own surface, at its
//! own position: edges shaded per sample, interiors too: the per-pixel
//! shortcut where a pixel's samples agree is not taken), the blended
//! objects draw into the multisampled radiance, and `resolve.rs` averages
//! it before the post chain. The G-buffer handed on stays multisampled
//! (the plan refuses its views and AOVs with MSAA).
//!
//! The lighting pass is a fullscreen fragment pass rather than compute: it
//! writes the radiance attachment that the blended forward pass then draws
//! into, with no copy, and reads the G-buffer with texelFetch (one texel per
//! pixel, no filtering). Shaders: shaders/deferred/, common/deferred_lighting.glsl.
//! Oracle: tests/deferred.rs evaluates the read-back G-buffer with
//! `reference/brdf.rs` in f64, and compares the whole path with the CPU ray
//! caster's image.

use super::draw::variants::Stage;
use super::environment::EnvironmentInputs;
use super::forward::{declare_blended, Target};
use super::frame::Geometry;
use super::post::ssao::{Ssao, SsaoImages};
use super::shadow_maps::FrameMaps;
use super::{Error, HDR_FORMAT};
use crate::graph::{Bind, BufferHandle, FrameGraph, ImageHandle, Load, PassBuilder};
use crate::settings::PositionSource;
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::{GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Context, ImageDesc};
use ash::vk;
use std::sync::Arc;

/// The colour attachments in order, with their names (also the AOV names).
pub const ATTACHMENTS: [(&str, vk::Format); 6] = [
    // 16 bits: an 8-bit sRGB albedo errs by up to 1% in dark channels
    // (measured 0.9% against the CPU reference on assets/materials.toml,
    // mean FLIP 0.005, five times the golden threshold), and lavapipe's
    // _SRGB decoding by 0.4% more.
    ("albedo", vk::Format::R16G16B16A16_UNORM),
    ("normal", vk::Format::R16G16B16A16_SNORM),
    ("material", vk::Format::R16G16B16A16_SFLOAT),
    ("emissive", vk::Format::R16G16B16A16_SFLOAT),
    ("model", vk::Format::R8_UINT),
    ("id", vk::Format::R32_UINT),
];
pub const POSITION_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// The G-buffer's colour formats for a position source.
pub fn color_formats(position: PositionSource) -> Vec<vk::Format> {
    let mut formats: Vec<vk::Format> = ATTACHMENTS.iter().map(|(_, f)| *f).collect();
    if position == PositionSource::Stored {
        formats.push(POSITION_FORMAT);
    }
    formats
}

/// A frame's G-buffer, as its graph holds it: the colour attachments in
/// `ATTACHMENTS` order, the stored position if any, and the depth.
#[derive(Debug, Clone)]
pub struct GBuffer {
    pub colors: Vec<ImageHandle>,
    pub position: Option<ImageHandle>,
    pub depth: ImageHandle,
    /// SSAO's images, when the frame has it (made from the G-buffer, by
    /// `post/ssao.rs`).
    pub ssao: Option<SsaoImages>,
}

impl GBuffer {
    /// Create the images as the attachments of pass `p`, cleared (id 0:
    /// the background), with `samples` a pixel.
    pub fn create(p: &mut PassBuilder<'_, '_>, (w, h): (u32, u32), position: PositionSource, samples: u32) -> GBuffer {
        let desc = |format| ImageDesc::new(w, h, format).with_samples(samples);
        let mut colors = Vec::new();
        for (name, format) in ATTACHMENTS {
            let image = p.create_image(&format!("g-buffer {name}"), desc(format));
            p.color(image, Load::Clear([0.0; 4]));
            colors.push(image);
        }
        let position = (position == PositionSource::Stored).then(|| {
            let image = p.create_image("g-buffer position", desc(POSITION_FORMAT));
            p.color(image, Load::Clear([0.0; 4]));
            image
        });
        let depth = p.create_image("g-buffer depth", desc(super::DEPTH_FORMAT));
        p.depth(depth, Load::ClearDepth(1.0));
        GBuffer { colors, position, depth, ssao: None }
    }

    /// The colour attachment called `name` in `ATTACHMENTS`.
    pub fn attachment(&self, name: &str) -> ImageHandle {
        let i = ATTACHMENTS.iter().position(|(n, _)| *n == name).expect("an attachment of ATTACHMENTS");
        self.colors[i]
    }
}

/// Declare the deferred path's passes; returns the G-buffer and the radiance.
pub fn declare<'a>(
    graph: &mut FrameGraph<'a>,
    geometry: &Geometry<'a>,
    lighting: &'a DeferredLighting,
    maps: Option<FrameMaps<'a>>,
    ssao: Option<&'a Ssao>,
) -> (GBuffer, ImageHandle) {
    let draws = geometry.draws;
    let inputs = geometry.inputs.clone();
    let push = geometry.every_light();
    let runs = geometry.runs.opaque.clone();
    let size = geometry.extent;
    let (position, samples) = (lighting.position, lighting.samples);
    let mut gbuffer = graph.add_pass("g-buffer", |p| {
        let g = GBuffer::create(p, size, position, samples);
        inputs.declare(p, true, true);
        p.raster(move |cmd, res| {
            draws.bind_streams(cmd, res, &inputs);
            draws.draw_runs(cmd, res, &push, (&runs, Stage::GBuffer), None);
        });
        g
    });
    let constants = geometry.constants;
    let clip_to_world = constants.view_proj.inverse();
    gbuffer.ssao = ssao.map(|s| s.declare(graph, &gbuffer, clip_to_world, size));
    let params = LightingParams {
        clip_to_world,
        eye: constants.eye,
        extent: size,
        light_count: geometry.scene.lights.len(),
        pcf_radius: constants.pcf_radius,
    };
    let inputs = (geometry.inputs.lights, geometry.inputs.environment);
    let mut radiance = lighting.declare(graph, &gbuffer, inputs, maps, params);
    if let Some(s) = ssao {
        radiance = s.declare_bounce(graph, &gbuffer, radiance, clip_to_world, size);
    }
    declare_blended(graph, geometry, Target { radiance, load: Load::Keep, depth: gbuffer.depth });
    (gbuffer, radiance)
}

/// The lighting pass's push constants (shaders/common/lighting_constants.glsl).
#[derive(Debug, Clone, Copy)]
struct LightingParams {
    /// (PV)⁻¹: Vulkan clip space to world.
    pub clip_to_world: glam::Mat4,
    /// The centre of projection, homogeneous.
    pub eye: glam::Vec4,
    pub extent: (u32, u32),
    pub light_count: usize,
    pub pcf_radius: u32,
}

impl LightingParams {
    fn bytes(&self) -> Vec<u8> {
        let mut bytes = of_f32(&self.clip_to_world.to_cols_array());
        bytes.extend(of_f32(&self.eye.to_array()));
        bytes.extend(of_f32(&[self.extent.0 as f32, self.extent.1 as f32, 0.0, 0.0]));
        let words = [0, self.light_count as u32, 0, self.pcf_radius];
        bytes.extend(of_u32(&words));
        bytes
    }
}

/// The lighting pass's pipeline and what it binds.
pub struct DeferredLighting {
    position: PositionSource,
    /// Samples a pixel of the G-buffer and the radiance (MSAA: lit per sample).
    samples: u32,
    pipeline: Pipeline,
    sampler: Sampler,
}

impl DeferredLighting {
    /// The pass taking world positions from `position`, weighing lights by
    /// shadow maps if `shadowed`, scaling the ambient term by SSAO's factor
    /// if `ssao`, over a G-buffer of `samples` a pixel (more than one: lit
    /// per sample, `MSAA` in deferred_lighting.glsl; the plan refuses SSAO
    /// with MSAA, settings/msaa.rs).
    pub fn new(
        ctx: &Arc<Context>,
        position: PositionSource,
        shadowed: bool,
        ssao: bool,
        samples: u32,
    ) -> Result<DeferredLighting, Error> {
        use PositionSource::{Depth, Stored};
        let fragment = match (position, shadowed, samples > 1, ssao) {
            (Depth, false, false, false) => &shaders::DEFERRED_LIGHTING_FRAG,
            (Stored, false, false, false) => &shaders::DEFERRED_LIGHTING_STORED_FRAG,
            (Depth, true, false, false) => &shaders::DEFERRED_LIGHTING_SHADOWED_FRAG,
            (Stored, true, false, false) => &shaders::DEFERRED_LIGHTING_STORED_SHADOWED_FRAG,
            (Depth, false, false, true) => &shaders::DEFERRED_LIGHTING_SSAO_FRAG,
            (Stored, false, false, true) => &shaders::DEFERRED_LIGHTING_STORED_SSAO_FRAG,
            (Depth, true, false, true) => &shaders::DEFERRED_LIGHTING_SHADOWED_SSAO_FRAG,
            (Stored, true, false, true) => &shaders::DEFERRED_LIGHTING_STORED_SHADOWED_SSAO_FRAG,
            // Multisampled: never with SSAO (the plan's rule).
            (Depth, false, true, _) => &shaders::DEFERRED_LIGHTING_MSAA_FRAG,
            (Stored, false, true, _) => &shaders::DEFERRED_LIGHTING_STORED_MSAA_FRAG,
            (Depth, true, true, _) => &shaders::DEFERRED_LIGHTING_SHADOWED_MSAA_FRAG,
            (Stored, true, true, _) => &shaders::DEFERRED_LIGHTING_STORED_SHADOWED_MSAA_FRAG,
        };
        let desc = GraphicsDesc {
            samples,
            ..GraphicsDesc::fullscreen(&shaders::DEFERRED_LIGHTING_VERT, fragment, &[HDR_FORMAT])
        };
        let pipeline = Pipeline::graphics(ctx, "deferred lighting", &desc)?;
        let sampler = Sampler::nearest(ctx, "g-buffer sampler")?;
        Ok(DeferredLighting { position, samples, pipeline, sampler })
    }

    /// Declare the lighting pass over `g`; returns the radiance it writes.
    /// Bound in declared order (`graph/bindings.rs`): the lights (set 0),
    /// the G-buffer's images, its sampler, the stored position and SSAO's
    /// factor (set 1),
    /// the shadow maps (set 3), the environment (set 5).
    fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        g: &GBuffer,
        (lights, environment): (BufferHandle, EnvironmentInputs),
        maps: Option<FrameMaps<'a>>,
        params: LightingParams,
    ) -> ImageHandle {
        let (w, h) = params.extent;
        let mut declared = vec![Bind::read(lights)];
        declared.extend(g.colors.iter().chain([&g.depth]).map(|&image| Bind::read(image)));
        declared.push(Bind::sampler(self.sampler.raw));
        declared.extend(g.position.map(Bind::read));
        declared.extend(g.ssao.map(|s| Bind::read(s.factor)));
        declared.extend(maps.iter().flat_map(FrameMaps::binds));
        declared.extend(environment.binds());
        let radiance = ("radiance", ImageDesc::new(w, h, HDR_FORMAT).with_samples(self.samples));
        super::post::fullscreen::declare_pass(
            graph,
            "deferred lighting",
            radiance,
            &self.pipeline,
            &declared,
            params.bytes(),
        )
    }
}
