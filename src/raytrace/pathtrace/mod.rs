//! The progressive path tracer (`--path pathtrace --spp N`; the rendering
//! equation of lecture section 44 by Monte Carlo), one compute pass of the
//! frame graph (`shaders/raytrace/pathtrace.comp`) writing the HDR
//! radiance the post chain takes. It follows `reference::pathtrace`, its
//! oracle, with its own code:
//! - one camera ray through each pixel's centre (`camera.rs`), its hit
//!   found once, every sample of the pixel continuing from it; hits on
//!   triangles (the spheres' tessellations), CSG solids and, with
//!   `true_surfaces`, Bézier patches (`trace_scene.rs`);
//! - each material's BRDF (brdf.glsl; Lambertian: c/π, c = base colour ×
//!   base-colour texture × vertex colour × (1 − metallic), the texture at
//!   level 0 by its magnification filter, as `reference::pathtrace` reads
//!   it; a glossy lobe's base colour the same) at the face's own normal, seen from the path's
//!   previous vertex; back faces of single-sided materials end the path;
//! - emissive triangles as area lights: next-event estimation to a point
//!   drawn uniformly by area over all of them (one shadow ray a vertex),
//!   and emission met by a bounce, combined by the balance heuristic (a
//!   solid's or patch's emission, which NEE does not draw, is the
//!   bounce's in full);
//!   point, spot and directional lights by a shadow ray each, unless the
//!   scene's lights stand for its emitters (the Cornell box's 16 samples
//!   of its light quad: then its quad is the light, not them);
//! - the environment (`environment.rs`): a camera ray that escapes shows
//!   the background (the environment unless the scene sets a colour), a
//!   bounce that escapes gathers the environment's radiance, and each
//!   vertex draws one direction from the environment's importance
//!   distribution (luminance × sin θ over its image) with a shadow ray,
//!   the two combined by the balance heuristic as for the emitters
//!   (`PathTracer::sample_environment` turns the draw off, for the tests'
//!   comparison with escapes alone);
//! - cosine-weighted bounces (throughput × f π; c for Lambert: unbiased
//!   for any lobe, noisy for a sharp one), Russian roulette from the fourth vertex
//!   (survival max(throughput), at most 0.95), at most `MAX_VERTICES`;
//! - PCG random numbers per pixel, seeded by the pixel, the frame and
//!   the tracer's seed.
//!
//! `spp` samples a pixel each frame (in dispatches of at most
//! `SAMPLES_PER_DISPATCH`), summed into an accumulation image
//! kept across frames (rgb the sum, a the count) whose mean is the frame's
//! radiance: a still render (`umbra render`) is one frame of `spp`
//! samples; the viewer's frames accumulate until the camera moves or the
//! size changes (then it starts again). Ray offsets: 10⁻⁴ of the scene's
//! diagonal along the face normal.
//!
//! Oracle: tests/pathtrace.rs (the Cornell box's image mean within 1% of
//! `reference::pathtrace`'s at equal samples, with Lambertian and with
//! glossy blocks, and of assets/csg.toml's CSG solid; the error against a long
//! accumulation falling as 1/√spp, validation silent over an accumulation);
//! tests/raytrace_environment.rs (the white furnace; the sky and an image
//! environment against the reference; MIS against escapes alone).

mod environment;

pub use environment::EnvironmentLight;

use crate::graph::{Access, BufferHandle, FrameGraph, ImageHandle};
use crate::raytrace::trace_scene::TraceScene;
use crate::render::{RenderOptions, HDR_FORMAT};
use crate::scene::{Camera, Scene};
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Error, Image, ImageDesc};
use ash::vk;
use glam::Vec4;
use std::sync::{Arc, Mutex};

/// Samples a pixel a frame (`--spp`).
pub const SPP: std::ops::RangeInclusive<u32> = 1..=4096;
/// The most vertices of a path (`MAX_VERTICES` in pathtrace.comp).
pub const MAX_VERTICES: u32 = 64;
/// The most samples one dispatch traces a pixel: a frame of more is
/// several dispatches. Measured on lavapipe 22.3 (tests/pathtrace.rs):
/// in one invocation, paths past about the 190th on the Cornell box add
/// nothing (the mean of 256 in one dispatch came out 26% dark, of 512
/// 63%), as llvmpipe's loop limiter ends a shader's loops after 65535
/// iterations; 32 stays well inside it.
pub const SAMPLES_PER_DISPATCH: u32 = 32;

/// What the accumulation has summed so far.
struct Accumulation {
    /// The sums (RGBA32F: rgb the radiance summed, a the samples).
    image: Option<Image>,
    /// Images of earlier sizes that frames in flight may still read: the
    /// last `demo::FRAMES_IN_FLIGHT` replaced (a frame's work ends before
    /// the frame that many later is recorded, and an image is replaced at
    /// most once a frame).
    retired: Vec<Image>,
    /// Frames summed into `image` (0: the next one starts again).
    frames: u32,
    /// The view and size they were traced for.
    view: Option<(Camera, u32, u32)>,
    seed: u32,
}

/// The tracer's pipeline, the scene's buffers and the accumulation.
pub struct PathTracer {
    ctx: Arc<Context>,
    pipeline: Pipeline,
    scene: TraceScene,
    emitters: Buffer,
    emitter_count: u32,
    emitter_area: f32,
    lights: u32,
    /// The environment's image and its distribution (`environment.rs`).
    environment: [Buffer; 2],
    /// Whether next-event estimation draws the environment.
    sample_environment: std::sync::atomic::AtomicBool,
    accumulation: Mutex<Accumulation>,
}

/// The emissive triangles of `scene` (5 × vec4 each: the corners, w the
/// area and the running total of the areas; the unit front normal; the
/// radiance), and their total area.
fn emitters(scene: &Scene) -> (Vec<Vec4>, u32, f32) {
    let (mut records, mut total, mut count) = (Vec::new(), 0.0f64, 0);
    for o in scene.objects.iter().filter(|o| o.material.emission != glam::Vec3::ZERO) {
        let world: Vec<glam::Vec3> = o.world_positions().collect();
        for t in world.chunks_exact(3) {
            let cross = (t[1] - t[0]).cross(t[2] - t[0]);
            let area = cross.as_dvec3().length() / 2.0;
            if area > 0.0 {
                total += area;
                count += 1;
                records.extend([
                    t[0].extend(area as f32),
                    t[1].extend(total as f32),
                    t[2].extend(0.0),
                    cross.normalize().extend(0.0),
                    o.material.emission.extend(0.0),
                ]);
            }
        }
    }
    (records, count, total as f32)
}

impl PathTracer {
    /// The tracer of `scene`, its Bézier surfaces hit as such when
    /// `true_surfaces` (else their tessellation).
    pub fn new(ctx: &Arc<Context>, scene: &Scene, true_surfaces: bool) -> Result<PathTracer, Error> {
        let pipeline = Pipeline::compute(ctx, "path tracer", &shaders::RAYTRACE_PATHTRACE_COMP)?;
        let (records, emitter_count, emitter_area) = emitters(scene);
        let flat: Vec<f32> = records.iter().flat_map(|v| v.to_array()).collect();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let emitters = Buffer::with_data(ctx, "path tracer: emitters", storage, &of_f32(&flat))?;
        let lights = if scene.lights_stand_for_emitters { 0 } else { scene.lights.len() as u32 };
        let light = EnvironmentLight::new(scene.environment.as_ref());
        let texels: Vec<f32> = light.texels.iter().flat_map(|v| v.to_array()).collect();
        let environment = [
            Buffer::with_data(ctx, "path tracer: environment texels", storage, &of_f32(&texels))?,
            Buffer::with_data(ctx, "path tracer: environment rows", storage, &of_f32(&light.rows))?,
        ];
        let accumulation = Accumulation { image: None, retired: Vec::new(), frames: 0, view: None, seed: 0 };
        Ok(PathTracer {
            ctx: ctx.clone(),
            pipeline,
            scene: TraceScene::new(ctx, scene, false, true_surfaces)?,
            emitters,
            emitter_count,
            emitter_area,
            lights,
            environment,
            sample_environment: true.into(),
            accumulation: Mutex::new(accumulation),
        })
    }

    /// Start the accumulation again at the next frame, its random numbers
    /// from `seed` (independent of another seed's).
    pub fn restart(&self, seed: u32) {
        let mut a = self.accumulation.lock().unwrap_or_else(|e| e.into_inner());
        (a.frames, a.seed) = (0, seed);
    }

    /// Draw the environment by next-event estimation (the default), or
    /// meet it by escaping bounces alone (the tests' comparison); the
    /// accumulation starts again.
    pub fn sample_environment(&self, on: bool) {
        self.sample_environment.store(on, std::sync::atomic::Ordering::Relaxed);
        self.accumulation.lock().unwrap_or_else(|e| e.into_inner()).frames = 0;
    }

    /// Frames summed so far (the ones declared).
    pub fn frames(&self) -> u32 {
        self.accumulation.lock().unwrap_or_else(|e| e.into_inner()).frames
    }

    /// Declare one frame of `spp` samples a pixel seen by `camera`, lit by
    /// the scene's light block `lights`, summed into the accumulation;
    /// returns the mean so far (HDR_FORMAT).
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        lights: BufferHandle,
        (camera, options): (&Camera, &RenderOptions),
        spp: u32,
    ) -> ImageHandle {
        let (w, h) = (options.width, options.height);
        let mut a = self.accumulation.lock().unwrap_or_else(|e| e.into_inner());
        if a.view != Some((*camera, w, h)) {
            a.frames = 0;
        }
        let fits = a.image.as_ref().is_some_and(|i| (i.desc.width, i.desc.height) == (w, h));
        if !fits {
            let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_DST;
            let desc = ImageDesc::new(w, h, HDR_FORMAT);
            // The plan bounds the size (settings/raytrace.rs): failing here
            // is the device out of memory.
            let image = Image::new(&self.ctx, "path tracer: accumulation", &desc, usage)
                .unwrap_or_else(|e| panic!("the path tracer's {w}x{h} accumulation image: {e}"));
            if let Some(old) = a.image.replace(image) {
                a.retired.push(old);
                let spent = a.retired.len().saturating_sub(crate::demo::FRAMES_IN_FLIGHT);
                a.retired.drain(..spent);
            }
            a.frames = 0;
        }
        let image = a.image.as_ref().expect("made above");
        // Left in the compute shader's read-write layout after each frame;
        // a new image is cleared first (its sums are read, if not used).
        let kept = Some(Access::StorageReadWriteCompute);
        let accumulated = graph.import_image(image, if fits { kept } else { None }, kept);
        if !fits {
            graph.add_pass("path tracer: clear the accumulation", |p| {
                p.write(accumulated, Access::TransferDst);
                p.transfer(move |cmd, res| {
                    let range = crate::vk::memory::subresource_range(vk::ImageAspectFlags::COLOR);
                    let layout = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
                    let black = vk::ClearColorValue { float32: [0.0; 4] };
                    unsafe {
                        res.device().cmd_clear_color_image(cmd, res.image(accumulated), layout, &black, &[range])
                    };
                });
            });
        }
        let drawn = f32::from(u8::from(self.sample_environment.load(std::sync::atomic::Ordering::Relaxed)));
        let extra = [self.scene.offset, self.emitter_area, 0.0, drawn, 0.0, 0.0];
        let rays = super::camera::ray_constants(camera, (w, h), extra);
        // (samples, the dispatch's number in the frame) per dispatch.
        let chunks: Vec<(u32, u32)> = (0..spp.div_ceil(SAMPLES_PER_DISPATCH))
            .map(|k| ((spp - k * SAMPLES_PER_DISPATCH).min(SAMPLES_PER_DISPATCH), k))
            .collect();
        let (frame, seed) = (a.frames, a.seed);
        a.frames += 1;
        a.view = Some((*camera, w, h));
        drop(a);
        let uploaded = Some(Access::TransferDst);
        let bvh: Vec<BufferHandle> = self.scene.set0().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let triangles = graph.import_buffer(&self.scene.triangles, uploaded, None);
        let materials = graph.import_buffer(&self.scene.materials, uploaded, None);
        let emitters = graph.import_buffer(&self.emitters, uploaded, None);
        let [texels, rows] = self.environment.each_ref().map(|b| graph.import_buffer(b, uploaded, None));
        let radiance = graph.create_image("path traced radiance", ImageDesc::new(w, h, HDR_FORMAT));
        for (samples, k) in chunks {
            let mut constants = rays.clone();
            constants.extend(of_u32(&[w, h, samples, frame]));
            constants.extend(of_u32(&[self.lights, self.emitter_count, seed, k]));
            let name = if k == 0 {
                "path tracer".to_string()
            } else {
                format!("path tracer, samples {}+", k * SAMPLES_PER_DISPATCH)
            };
            let mut pass = graph.compute_pass(&name, &self.pipeline).read(lights);
            for &b in &bvh {
                pass = pass.read(b);
            }
            (pass.read(triangles).read(materials).read(emitters))
                .read_write(accumulated)
                .write(radiance)
                .read(texels)
                .read(rows)
                .constants(&constants)
                .dispatch([w, h, 1]);
        }
        radiance
    }
}
