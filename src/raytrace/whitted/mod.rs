//! The Whitted ray tracer (`--path raytrace`; lecture sections 57, 59, 45
//! and 47), one compute pass of the frame graph
//! (`shaders/raytrace/whitted.comp`) writing the HDR radiance image that
//! the post chain takes. Per pixel: the primary ray from the camera
//! through the pixel's centre, then the ray tree searched depth-first on
//! an explicit stack (`ray_tree.rs`: its depth, its pruning weight), as
//! `reference::whitted` describes; the scene's buffers are `trace_scene.rs`'s:
//! triangles, analytic spheres (section 59), CSG solids (section 61) and,
//! with `true_surfaces`, Bézier patches (section 60), the nearest of them;
//! a triangle's base colour is the material's × its base-colour texture
//! (level 0, its magnification filter) × its vertex colour, as
//! `reference::whitted` reads it.
//!
//! Why primary rays from the camera, not from the G-buffer (section 63):
//! the G-buffer's points are the rasterised tessellation's, which would
//! put a sphere's primary hits on its facets while its reflections and
//! refractions meet the analytic sphere; and the CPU reference casts the
//! same pinhole ray per pixel centre, so the two compare pixel for pixel.
//! The camera's rays are affine in the pixel position (`camera.rs`),
//! given to the shader as six vectors.
//!
//! The environment is read as the raster paths read it (the IBL's
//! precomputed set, `render::environment`, bound as set 5): a primary ray
//! that meets nothing shows the background, a reflected or refracted one
//! the radiance cube's level 0, and every opaque hit (a mirror's unmirrored
//! share too) adds the environment's reflected radiance by the forward
//! path's term, unshadowed (no occlusion, as forward without SSAO): c/π
//! times the irradiance for a Lambertian surface, the split sum for a
//! glossy lobe. So a scene is lit the same way on raytrace as on forward.
//!
//! With photons on (`--photons N`), the photon map's passes
//! (`raytrace::photons`) run first and the tracer adds c/π·E at diffuse
//! hits (photon_gather.glsl); off, it binds the map's stand-ins.
//!
//! Oracle: tests/raytrace.rs (the GPU image against `reference::whitted`'s
//! by FLIP on the mirror, glass and CSG scenes, and on the teapot's
//! patches against the reference's fine tessellation; the shader's
//! Fresnel and its solids' hits through probe shaders; validation silent;
//! tests/raytrace_environment.rs: a mirror and a diffuse sphere under the
//! studio image against the reference, and the white furnace).

pub mod probe;

use super::photons::{PhotonMap, PhotonSettings};
use super::trace_scene::TraceScene;
use crate::graph::{BufferHandle, FrameGraph, ImageHandle};
use crate::render::environment::EnvironmentInputs;
use crate::render::{RenderOptions, HDR_FORMAT};
use crate::scene::lighting::Model;
use crate::scene::Camera;
use crate::settings::plan::RayTree;
use crate::vk::bytes::of_u32;
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Context, Error, ImageDesc};
use std::sync::Arc;

/// The shader's word for "no lighting override".
const NO_OVERRIDE: u32 = u32::MAX;

/// The tracer's pipeline and the scene's buffers.
pub struct Whitted {
    pipeline: Pipeline,
    scene: TraceScene,
    lights: u32,
    photons: PhotonMap,
}

impl Whitted {
    /// The tracer of `scene`, its Bézier surfaces hit as such when
    /// `true_surfaces` (else their tessellation), with its photon map.
    pub fn new(
        ctx: &Arc<Context>,
        scene: &crate::scene::Scene,
        photons: Option<PhotonSettings>,
        true_surfaces: bool,
    ) -> Result<Whitted, Error> {
        let pipeline = Pipeline::compute(ctx, "ray tracer: Whitted", &shaders::RAYTRACE_WHITTED_COMP)?;
        let lights = scene.lights.len() as u32;
        let photons = PhotonMap::new(ctx, scene, photons)?;
        Ok(Whitted { pipeline, scene: TraceScene::new(ctx, scene, true, true_surfaces)?, lights, photons })
    }

    /// Declare the trace of a frame seen by `camera`, lit by the scene's
    /// light block `lights` and its environment, with `lighting`
    /// overriding every material's model; returns its radiance (HDR_FORMAT).
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        (lights, environment): (BufferHandle, &EnvironmentInputs),
        (camera, options): (&Camera, &RenderOptions),
        tree: RayTree,
        lighting: Option<Model>,
    ) -> ImageHandle {
        let (w, h) = (options.width, options.height);
        // The w components: the ray offset, the pruning weight, unused.
        let extra = [self.scene.offset, crate::raytrace::ray_tree::PRUNE_WEIGHT as f32, 0.0, 0.0, 0.0, 0.0];
        let mut constants = super::camera::ray_constants(camera, (w, h), extra);
        // A model's code is its place in Model::ALL (Lighting::code).
        let model = lighting.map_or(NO_OVERRIDE, |m| Model::ALL.iter().position(|&k| k == m).unwrap_or(0) as u32);
        constants.extend(of_u32(&[w, h, tree.depth, u32::from(tree.shadow_rays)]));
        constants.extend(of_u32(&[self.lights, self.scene.sphere_count, model, 0]));
        let uploaded = Some(crate::graph::Access::TransferDst);
        let bvh: Vec<BufferHandle> = self.scene.set0().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let triangles = graph.import_buffer(&self.scene.triangles, uploaded, None);
        let materials = graph.import_buffer(&self.scene.materials, uploaded, None);
        let spheres = graph.import_buffer(&self.scene.spheres, uploaded, None);
        let grid = self.photons.declare(graph, lights, &self.scene);
        let radiance = graph.create_image("ray traced radiance", ImageDesc::new(w, h, HDR_FORMAT));
        let mut pass = graph.compute_pass("ray tracer: Whitted", &self.pipeline).read(lights);
        for b in bvh {
            pass = pass.read(b);
        }
        let pass = pass.read(triangles).read(materials).read(spheres).write(radiance);
        let pass = pass.read(grid.header).read(grid.starts).read(grid.sorted).binds(environment.binds());
        pass.constants(&constants).dispatch([w, h, 1]);
        radiance
    }
}
