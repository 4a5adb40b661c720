//! The assembly of a frame's graph from its plan (DESIGN.md, render/):
//! the technique's passes are built once (`Techniques::new`), and each
//! frame matches on the plan's path and shadows to declare them, room by
//! room: the depth pre-pass (`depth_prepass.rs`), forward shading
//! (`forward.rs`), shadow maps (`shadow_maps.rs`), shadow volumes
//! (`shadow_volumes.rs`), the MSAA resolve (`resolve.rs`), or the G-buffer
//! and deferred lighting (`deferred.rs`), or a ray tracer's compute pass
//! (`raytrace/whitted`, `raytrace/pathtrace`) after the depth pre-pass;
//! the post chain and display follow (`post/`).
//! Oracle: the golden and reference tests of every technique (tests/).

use super::deferred::{DeferredLighting, GBuffer};
use super::draw::constants::DrawConstants;
use super::draw::variants::{depth_format, Pipelines};
use super::draw::{Draws, FrameRuns, Inputs, SceneGpu};
use super::post::ssao::Ssao;
use super::shadow_maps::ShadowMaps;
use super::shadow_volumes::ShadowVolumes;
use super::{depth_prepass, forward, resolve, Error, RenderOptions};
use crate::graph::{FrameGraph, ImageHandle};
use crate::raytrace::pathtrace::PathTracer;
use crate::raytrace::whitted::Whitted;
use crate::scene::bounds::Frustum;
use crate::scene::{Camera, Scene};
use crate::settings::plan::{ForwardLighting, ForwardShadows, Path, RayTree};
use crate::settings::{ShadowMapSettings, Technique};
use crate::vk::Context;
use std::sync::Arc;

/// What one technique draws with: the variants' pipelines and the
/// technique's own objects, shaped as its path.
pub struct Techniques {
    pub technique: Technique,
    pipelines: Pipelines,
    built: Built,
}

/// The objects of a plan's path, as `settings::plan::Path` is shaped.
enum Built {
    Forward(ForwardBuilt),
    Deferred {
        lighting: Box<DeferredLighting>,
        maps: Option<ShadowMaps>,
        ssao: Option<Box<Ssao>>,
    },
    /// The ray tracer, with its tree; the depth pre-pass stays for the
    /// depth view and the post chain.
    Raytrace(Box<Whitted>, RayTree),
    /// The path tracer and its samples a pixel a frame (the depth
    /// pre-pass stays too).
    Pathtrace(Box<PathTracer>, u32),
}

enum ForwardBuilt {
    /// No shadows, or shadow maps.
    Lit(Option<ShadowMaps>),
    Volumes(Box<ShadowVolumes>),
}

/// What every geometry pass of one frame shares.
pub struct Geometry<'a> {
    pub draws: Draws<'a>,
    pub scene: &'a Scene,
    /// The view (the scene's camera, or one eye of a stereo pair).
    pub camera: Camera,
    pub inputs: Inputs,
    pub runs: FrameRuns,
    /// The frame's constants with no lights and no base term.
    pub constants: DrawConstants,
    pub extent: (u32, u32),
    /// Samples a pixel of the geometry passes' attachments (MSAA; 1: off).
    pub samples: u32,
}

impl Geometry<'_> {
    /// The push constants for lights `first..first + count`, with or
    /// without emission and ambient.
    pub fn push(&self, lights: (usize, usize), base: bool) -> Vec<u8> {
        DrawConstants { lights, base, ..self.constants }.bytes()
    }

    /// Every light, with emission and ambient.
    pub fn every_light(&self) -> Vec<u8> {
        self.push((0, self.scene.lights.len()), true)
    }
}

/// What the geometry passes produce.
pub struct GeometryImages {
    /// Depth of the pre-pass or the G-buffer (with shadow volumes, its stencil).
    pub depth: ImageHandle,
    /// Linear radiance (HDR_FORMAT).
    pub radiance: ImageHandle,
    /// The deferred path's G-buffer.
    pub gbuffer: Option<GBuffer>,
}

/// The post chain reads single-sample images: with MSAA, `radiance` and
/// `depth` resolved.
fn resolved(
    graph: &mut FrameGraph<'_>,
    geometry: &Geometry<'_>,
    radiance: ImageHandle,
    depth: ImageHandle,
) -> (ImageHandle, ImageHandle) {
    if geometry.samples > 1 {
        resolve::declare(graph, radiance, depth)
    } else {
        (radiance, depth)
    }
}

impl Techniques {
    /// Build `technique`'s pipelines and passes for the scene uploaded as `gpu`.
    pub fn new(ctx: &Arc<Context>, scene: &Scene, gpu: &SceneGpu, technique: &Technique) -> Result<Techniques, Error> {
        technique.check_device(&ctx.info)?;
        let pipelines = Pipelines::new(ctx, &gpu.variants, technique)?;
        let maps = |m: Option<ShadowMapSettings>| m.map(|m| ShadowMaps::new(ctx, gpu.bounds(), m)).transpose();
        let built = match technique.path {
            Path::Deferred { position, maps: m, ssao, .. } => {
                let msaa = technique.msaa.value;
                let lighting = Box::new(DeferredLighting::new(ctx, position, m.is_some(), ssao.is_some(), msaa)?);
                let ssao = ssao.map(|s| Ssao::new(ctx, s).map(Box::new)).transpose()?;
                Built::Deferred { lighting, maps: maps(m)?, ssao }
            }
            Path::Forward { lighting: ForwardLighting::Gouraud, .. } => Built::Forward(ForwardBuilt::Lit(None)),
            Path::Forward { lighting: ForwardLighting::PerPixel { shadows, .. }, .. } => match shadows {
                ForwardShadows::None => Built::Forward(ForwardBuilt::Lit(None)),
                ForwardShadows::Maps(m) => Built::Forward(ForwardBuilt::Lit(maps(Some(m))?)),
                ForwardShadows::Volumes { counting, open_casters } => Built::Forward(ForwardBuilt::Volumes(Box::new(
                    ShadowVolumes::new(ctx, scene, (counting, open_casters), technique.msaa.value)?,
                ))),
            },
            Path::Raytrace(tree) => {
                Built::Raytrace(Box::new(Whitted::new(ctx, scene, tree.photons, tree.true_surfaces)?), tree)
            }
            Path::Pathtrace { spp, true_surfaces } => {
                Built::Pathtrace(Box::new(PathTracer::new(ctx, scene, true_surfaces)?), spp)
            }
        };
        Ok(Techniques { technique: technique.clone(), pipelines, built })
    }

    /// The path tracer, on its path.
    pub fn path_tracer(&self) -> Option<&PathTracer> {
        match &self.built {
            Built::Pathtrace(tracer, _) => Some(tracer),
            _ => None,
        }
    }

    /// Declare the geometry passes of a frame of `scene` seen by `camera`.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        (gpu, scene): (&'a SceneGpu, &'a Scene),
        camera: &Camera,
        options: &RenderOptions,
    ) -> (GeometryImages, super::draw::DrawCounts) {
        let (w, h) = (options.width, options.height);
        // Shadow volumes draw with the far plane at infinity, and cut at the
        // camera's far distance by a clip distance instead; culling takes
        // the finite volume.
        let finite = camera.view_proj(w, h);
        let volumes = matches!(self.built, Built::Forward(ForwardBuilt::Volumes(_)));
        // Only for volumes; None for a parallel projection, which the plan
        // refuses them.
        let infinite = volumes.then(|| camera.view_proj_infinite_far(w, h)).flatten();
        let (clip, depth_limit) = match infinite {
            Some(infinite) => (infinite, camera.far as f32),
            None => (finite, f32::MAX),
        };
        let runs = gpu.frame_runs(scene, &Frustum::from_clip(finite), camera.position);
        let counts = runs.counts;
        let technique = &self.technique;
        let geometry = Geometry {
            draws: Draws { scene: gpu, pipelines: &self.pipelines, technique },
            scene,
            camera: *camera,
            inputs: gpu.import(graph),
            runs,
            constants: DrawConstants {
                view_proj: clip,
                eye: Camera::centre_of_projection(finite.as_dmat4(), camera.direction.as_dvec3()).as_vec4(),
                lights: (0, 0),
                base: false,
                pcf_radius: technique.shadow_maps().map_or(0, |m| (m.pcf - 1) / 2),
                depth_limit,
                shading: technique.shading(),
                baked: technique.baked(),
            },
            extent: (w, h),
            samples: technique.msaa.value,
        };
        let images = match &self.built {
            Built::Deferred { lighting, maps, ssao } => {
                let maps = maps.as_ref().map(|m| m.declare(graph, &geometry));
                let (gbuffer, radiance) = super::deferred::declare(graph, &geometry, lighting, maps, ssao.as_deref());
                let (radiance, depth) = resolved(graph, &geometry, radiance, gbuffer.depth);
                GeometryImages { depth, radiance, gbuffer: Some(gbuffer) }
            }
            Built::Forward(built) => {
                let depth = depth_prepass::declare(graph, &geometry, depth_format(technique));
                let radiance = match built {
                    ForwardBuilt::Volumes(volumes) => volumes.declare_lit(graph, &geometry, depth),
                    ForwardBuilt::Lit(maps) => {
                        let maps = maps.as_ref().map(|m| m.declare(graph, &geometry));
                        forward::declare(graph, &geometry, depth, maps)
                    }
                };
                let (radiance, depth) = resolved(graph, &geometry, radiance, depth);
                GeometryImages { depth, radiance, gbuffer: None }
            }
            Built::Raytrace(whitted, tree) => {
                let depth = depth_prepass::declare(graph, &geometry, depth_format(technique));
                let lit = (geometry.inputs.lights, &geometry.inputs.environment);
                let radiance = whitted.declare(graph, lit, (camera, options), *tree, technique.lighting);
                GeometryImages { depth, radiance, gbuffer: None }
            }
            Built::Pathtrace(tracer, spp) => {
                let depth = depth_prepass::declare(graph, &geometry, depth_format(technique));
                let radiance = tracer.declare(graph, geometry.inputs.lights, (camera, options), *spp);
                GeometryImages { depth, radiance, gbuffer: None }
            }
        };
        (images, counts)
    }
}
