//! The Whitted ray tracer (`--path raytrace`; lecture sections 57, 59, 45
//! and 47), one compute pass of the frame graph
//! (`shaders/raytrace/whitted.comp`) writing the HDR radiance image that
//! the post chain takes. Per pixel: the primary ray from the camera
//! through the pixel's centre, then the ray tree searched depth-first on
//! an explicit stack (`ray_tree.rs`: its depth, its pruning weight), as
//! `reference::whitted` describes; the scene's buffers are `upload.rs`'s.
//!
//! Why primary rays from the camera, not from the G-buffer (section 63):
//! the G-buffer's points are the rasterised tessellation's, which would
//! put a sphere's primary hits on its facets while its reflections and
//! refractions meet the analytic sphere; and the CPU reference casts the
//! same pinhole ray per pixel centre, so the two compare pixel for pixel.
//! The camera's rays are affine in the pixel position (origin and
//! unnormalised direction), given to the shader as six vectors.
//!
//! Oracle: tests/raytrace.rs (the GPU image against `reference::whitted`'s
//! by FLIP on the mirror and glass scenes; the shader's Fresnel through a
//! probe shader; validation silent).

pub mod probe;
mod upload;

use crate::graph::{BufferHandle, FrameGraph, ImageHandle};
use crate::render::{RenderOptions, HDR_FORMAT};
use crate::scene::lighting::Model;
use crate::scene::{Camera, Projection};
use crate::settings::plan::RayTree;
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Context, Error, ImageDesc};
use glam::DVec3;
use std::sync::Arc;
pub use upload::TraceScene;

/// The shader's word for "no lighting override".
const NO_OVERRIDE: u32 = u32::MAX;

/// The tracer's pipeline and the scene's buffers.
pub struct Whitted {
    pipeline: Pipeline,
    scene: TraceScene,
    lights: u32,
}

/// The camera's rays as affine maps of the image point (x, y) in pixels
/// from the top left: origin o₀ + x oₓ + y o_y, direction (unnormalised)
/// d₀ + x dₓ + y d_y, from the view volume's window [l, r] × [b, t] at the
/// near distance n (perspective: from the eye through it; parallel: along
/// the viewing direction through it, sheared for an oblique one).
pub fn camera_rays(camera: &Camera, width: u32, height: u32) -> [DVec3; 6] {
    let forward = camera.direction.as_dvec3().normalize();
    let right = forward.cross(camera.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let projection = camera.projection(width, height);
    let f = projection.volume();
    // The window point at (x, y): corner + x across + y down.
    let corner = right * f.l + up * f.t;
    let (across, down) = (right * ((f.r - f.l) / width as f64), -up * ((f.t - f.b) / height as f64));
    let eye = camera.position.as_dvec3();
    match projection {
        Projection::Perspective(_) => [eye, DVec3::ZERO, DVec3::ZERO, forward * f.n + corner, across, down],
        Projection::Orthographic(_) => [eye + corner, across, down, forward, DVec3::ZERO, DVec3::ZERO],
        Projection::Oblique { shear: [sx, sy], anchor, .. } => {
            let slant = right * sx + up * sy;
            [eye + corner + slant * anchor, across, down, forward - slant, DVec3::ZERO, DVec3::ZERO]
        }
    }
}

impl Whitted {
    pub fn new(ctx: &Arc<Context>, scene: &crate::scene::Scene) -> Result<Whitted, Error> {
        let pipeline = Pipeline::compute(ctx, "ray tracer: Whitted", &shaders::RAYTRACE_WHITTED_COMP)?;
        let lights = scene.lights.len() as u32;
        Ok(Whitted { pipeline, scene: TraceScene::new(ctx, scene)?, lights })
    }

    /// Declare the trace of a frame seen by `camera`, lit by the scene's
    /// light block `lights`, with `lighting` overriding every material's
    /// model; returns its radiance (HDR_FORMAT).
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        lights: BufferHandle,
        (camera, options): (&Camera, &RenderOptions),
        tree: RayTree,
        lighting: Option<Model>,
    ) -> ImageHandle {
        let (w, h) = (options.width, options.height);
        let rays = camera_rays(camera, w, h);
        // The w components: the ray offset, the pruning weight, unused.
        let extra = [self.scene.offset, crate::raytrace::ray_tree::PRUNE_WEIGHT as f32, 0.0, 0.0, 0.0, 0.0];
        let mut constants: Vec<u8> =
            (rays.iter().zip(extra)).flat_map(|(v, w)| of_f32(&v.as_vec3().extend(w).to_array())).collect();
        // A model's code is its place in Model::ALL (Lighting::code).
        let model = lighting.map_or(NO_OVERRIDE, |m| Model::ALL.iter().position(|&k| k == m).unwrap_or(0) as u32);
        constants.extend(of_u32(&[w, h, tree.depth, u32::from(tree.shadow_rays)]));
        constants.extend(of_u32(&[self.lights, self.scene.sphere_count, model, 0]));
        let uploaded = Some(crate::graph::Access::TransferDst);
        let bvh: Vec<BufferHandle> = self.scene.bvh.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let triangles = graph.import_buffer(&self.scene.triangles, uploaded, None);
        let materials = graph.import_buffer(&self.scene.materials, uploaded, None);
        let spheres = graph.import_buffer(&self.scene.spheres, uploaded, None);
        let radiance = graph.create_image("ray traced radiance", ImageDesc::new(w, h, HDR_FORMAT));
        let mut pass = graph.compute_pass("ray tracer: Whitted", &self.pipeline).read(lights);
        for b in bvh {
            pass = pass.read(b);
        }
        pass.read(triangles).read(materials).read(spheres).write(radiance).constants(&constants).dispatch([w, h, 1]);
        radiance
    }
}
