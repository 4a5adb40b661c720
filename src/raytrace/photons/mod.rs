//! Photon mapping (lecture section 57) for the Whitted tracer: a caustic
//! map shot from the lights in compute and searched at the tracer's
//! diffuse hits, four passes of the frame graph (it derives every
//! barrier):
//! 1. `photons_shoot.comp`: N photons from the lights by their emission
//!    profiles (point: the uniform sphere, or its cosine lobe; spot:
//!    within the outer cone with the raster path's smoothstep falloff, by
//!    rejection; directional: a disc across the scene's bounding sphere),
//!    each light given a share of N by its power ([`emitters`]) and each
//!    photon carrying Φ = the light's power / its share; traced through
//!    the BVH, the analytic spheres, the CSG solids and (with
//!    `true_surfaces`) the Bézier patches, as the Whitted tracer meets
//!    them (trace_scene.glsl's `solids_meet`), glass reflecting or refracting by
//!    Russian roulette on the exact Fresnel reflectance, mirrors
//!    reflecting with probability their mean reflectance; stored at the
//!    first diffuse surface after at least one specular bounce.
//! 2. `photons_count.comp`: the hashed uniform grid (cell edge 2r, a
//!    table of a power of two buckets): counts per bucket by atomics, a
//!    photon's rank in its bucket.
//! 3. `photons_scan.comp`: the counts' prefix sum, the buckets' starts.
//! 4. `photons_scatter.comp`: the photons sorted by bucket.
//!
//! `photon_gather.glsl` then gives E ≈ ΣΦ/(πr²) over the photons within
//! r whose normal agrees; whitted.comp adds c/π·E at diffuse hits.
//!
//! Only a caustic map (L S+ D paths) is built: a photon ends at its first
//! diffuse surface, since Whitted's direct light and ambient term already
//! stand for L D paths, and a global map's indirect light would need a
//! final gather this tracer does not make. Photons follow the
//! inverse-square law (settings/photons.rs refuses another attenuation).
//!
//! Oracle: tests/photons.rs, against `reference::photons` (its own f64
//! shooting and estimator): the caustic's centroid, peak and power; the
//! stored power against the lights'; none stored without specular
//! surfaces; the Whitted image with and without photons.

pub mod probe;

use super::trace_scene::TraceScene;
use crate::graph::{Access, BufferHandle, FrameGraph};
use crate::scene::{LightKind, Scene};
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Error};
use ash::vk;
use glam::Vec3;
use std::f32::consts::PI;
use std::sync::Arc;

/// The most photons a frame shoots (`--photons`): 48 MiB of records.
pub const MAX_PHOTONS: u32 = 1 << 20;
/// The most specular bounces a photon takes before it is dropped.
pub const MAX_BOUNCES: u32 = 8;
/// A photon record's bytes (photon_grid.glsl's Photon).
pub const PHOTON_BYTES: u64 = 48;
/// The default radius's share of the scene's bounding box diagonal.
pub const DEFAULT_RADIUS_SHARE: f32 = 1.0 / 200.0;
/// The fewest buckets (photons_scan.comp runs 256 invocations over them).
const MIN_TABLE: u32 = 1024;

/// The photon map of a frame plan: photons shot, search radius r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhotonSettings {
    pub count: u32,
    pub radius: f32,
}

/// `DEFAULT_RADIUS_SHARE` of the scene's bounding box diagonal.
pub fn default_radius(scene: &Scene) -> f32 {
    crate::scene::framing::scene_bounds(scene).map_or(0.01, |b| DEFAULT_RADIUS_SHARE * b.aabb.lo.distance(b.aabb.hi))
}

/// One light's share of the photons.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Emitter {
    pub light: usize,
    pub first: u32,
    pub count: u32,
    /// Each photon's flux (W, RGB).
    pub power: Vec3,
    /// A directional light's disc: centre and radius (the scene's
    /// bounding sphere).
    pub disc: (Vec3, f32),
}

/// A light's emitted power (W, RGB): point 4πI (a cosine lobe πI), spot
/// 2πI ∫ falloff dμ over the cone = 2πI ((cos θᵢ − cos θₒ)/2 + 1 − cos θᵢ)
/// (the smoothstep's integral is half its interval), directional E·πR²
/// over the disc of radius R.
pub fn light_power(light: &crate::scene::Light, disc_radius: f32) -> Vec3 {
    match light.kind {
        LightKind::Point { lobe_axis: None } => light.intensity * 4.0 * PI,
        LightKind::Point { lobe_axis: Some(_) } => light.intensity * PI,
        LightKind::Spot { inner, outer, .. } => {
            let (ci, co) = (inner.cos(), outer.cos());
            light.intensity * 2.0 * PI * (0.5 * (ci - co) + 1.0 - ci)
        }
        LightKind::Directional { .. } => light.intensity * PI * disc_radius * disc_radius,
    }
}

/// The lights' shares of `count` photons, by their mean power (rounded
/// cumulatively, so the shares sum to `count`); lights with no share are
/// left out.
pub fn emitters(scene: &Scene, count: u32) -> Vec<Emitter> {
    let bounds = crate::scene::framing::scene_bounds(scene);
    let disc = bounds.map_or((Vec3::ZERO, 1.0), |b| (b.centre, 0.5 * b.aabb.lo.distance(b.aabb.hi)));
    let powers: Vec<Vec3> = scene.lights.iter().map(|l| light_power(l, disc.1)).collect();
    let total: f64 = powers.iter().map(|p| p.element_sum() as f64).sum();
    let mut out = Vec::new();
    let mut sum = 0.0;
    for (light, power) in powers.iter().enumerate() {
        let first = (count as f64 * sum / total.max(f64::MIN_POSITIVE)).round() as u32;
        sum += power.element_sum() as f64;
        let end = (count as f64 * sum / total.max(f64::MIN_POSITIVE)).round() as u32;
        if end > first {
            out.push(Emitter { light, first, count: end - first, power: *power / (end - first) as f32, disc });
        }
    }
    out
}

/// The hash table's size for `count` photons: a power of two, at least
/// MIN_TABLE.
fn table_size(count: u32) -> u32 {
    count.next_power_of_two().clamp(MIN_TABLE, MAX_PHOTONS)
}

/// The map's buffers as a frame's graph holds them, in photon_gather.glsl's
/// binding order (header, starts, sorted), and the photons as shot.
#[derive(Debug, Clone, Copy)]
pub struct Grid {
    pub header: BufferHandle,
    pub starts: BufferHandle,
    pub sorted: BufferHandle,
    /// Slot i: photon i's record (w = 0 where it stored nothing); None
    /// when photons are off.
    pub photons: Option<BufferHandle>,
}

struct Passes {
    shoot: Pipeline,
    count: Pipeline,
    scan: Pipeline,
    scatter: Pipeline,
    emitters: Buffer,
    emitter_count: u32,
    settings: PhotonSettings,
    table: u32,
}

/// The photon map's pipelines and constant buffers; with photons off only
/// a header saying so and one-word stand-ins for the grid.
pub struct PhotonMap {
    passes: Option<Passes>,
    header: Buffer,
    /// Off: the stand-ins for the starts and the sorted photons.
    empty: [Buffer; 2],
}

impl PhotonMap {
    pub fn new(ctx: &Arc<Context>, scene: &Scene, settings: Option<PhotonSettings>) -> Result<PhotonMap, Error> {
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let table = settings.map_or(MIN_TABLE, |s| table_size(s.count));
        let info = settings.map_or([0.0; 4], |s| [s.radius, 2.0 * s.radius, f32::from_bits(table), 1.0]);
        let header = Buffer::with_data(ctx, "photon map: header", storage, &of_f32(&info))?;
        let empty = [
            Buffer::with_data(ctx, "photon map: no starts", storage, &of_u32(&[0, 0]))?,
            Buffer::with_data(ctx, "photon map: no photons", storage, &[0; PHOTON_BYTES as usize])?,
        ];
        let passes = match settings {
            None => None,
            Some(settings) => {
                let records: Vec<f32> = (emitters(scene, settings.count).iter())
                    .flat_map(|e| {
                        let (p, (c, r)) = (e.power, e.disc);
                        let bits = |u: u32| f32::from_bits(u);
                        [p.x, p.y, p.z, bits(e.first), bits(e.count), r, bits(e.light as u32), 0.0, c.x, c.y, c.z, 0.0]
                    })
                    .collect();
                let emitter_count = (records.len() / 12) as u32;
                let records = if records.is_empty() { vec![0.0; 12] } else { records };
                Some(Passes {
                    shoot: Pipeline::compute(ctx, "photon map: shoot", &shaders::RAYTRACE_PHOTONS_SHOOT_COMP)?,
                    count: Pipeline::compute(ctx, "photon map: count", &shaders::RAYTRACE_PHOTONS_COUNT_COMP)?,
                    scan: Pipeline::compute(ctx, "photon map: scan", &shaders::RAYTRACE_PHOTONS_SCAN_COMP)?,
                    scatter: Pipeline::compute(ctx, "photon map: scatter", &shaders::RAYTRACE_PHOTONS_SCATTER_COMP)?,
                    emitters: Buffer::with_data(ctx, "photon map: emitters", storage, &of_f32(&records))?,
                    emitter_count,
                    settings,
                    table,
                })
            }
        };
        Ok(PhotonMap { passes, header, empty })
    }

    /// Declare the map's passes over `scene` lit by the light block
    /// `lights` (none when photons are off); returns the grid to gather
    /// from.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, lights: BufferHandle, scene: &'a TraceScene) -> Grid {
        let uploaded = Some(Access::TransferDst);
        let header = graph.import_buffer(&self.header, uploaded, None);
        let Some(p) = &self.passes else {
            let starts = graph.import_buffer(&self.empty[0], uploaded, None);
            let sorted = graph.import_buffer(&self.empty[1], uploaded, None);
            return Grid { header, starts, sorted, photons: None };
        };
        let (n, table) = (p.settings.count, p.table);
        let photons = graph.create_buffer("photon map: photons", PHOTON_BYTES * n as u64);
        let bvh: Vec<BufferHandle> = scene.set0().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let triangles = graph.import_buffer(&scene.triangles, uploaded, None);
        let materials = graph.import_buffer(&scene.materials, uploaded, None);
        let spheres = graph.import_buffer(&scene.spheres, uploaded, None);
        let emitters = graph.import_buffer(&p.emitters, uploaded, None);
        let mut constants = of_u32(&[n, p.emitter_count, scene.sphere_count, MAX_BOUNCES]);
        constants.extend(of_f32(&[scene.offset, 0.0, 0.0, 0.0]));
        let shoot =
            bvh.into_iter().fold(graph.compute_pass("photon map: shoot", &p.shoot).read(lights), |s, b| s.read(b));
        (shoot.read(triangles).read(materials).read(spheres).read(emitters).write(photons))
            .constants(&constants)
            .dispatch([n, 1, 1]);
        let counts = graph.create_buffer("photon map: counts", 4 * table as u64);
        graph.fill_buffer("photon map: clear counts", counts, 0);
        let mut grid = of_u32(&[n, table, 0, 0]);
        grid.extend(of_f32(&[2.0 * p.settings.radius, 0.0, 0.0, 0.0]));
        (graph.compute_pass("photon map: count", &p.count))
            .read_write(photons)
            .read_write(counts)
            .constants(&grid)
            .dispatch([n, 1, 1]);
        let starts = graph.create_buffer("photon map: starts", 4 * (table as u64 + 1));
        (graph.compute_pass("photon map: scan", &p.scan))
            .read(counts)
            .write(starts)
            .constants(&of_u32(&[table, 0, 0, 0]))
            .dispatch_groups([1, 1, 1]);
        let sorted = graph.create_buffer("photon map: sorted", PHOTON_BYTES * n as u64);
        (graph.compute_pass("photon map: scatter", &p.scatter))
            .read(photons)
            .read(starts)
            .write(sorted)
            .constants(&of_u32(&[n, 0, 0, 0]))
            .dispatch([n, 1, 1]);
        Grid { header, starts, sorted, photons: Some(photons) }
    }
}
