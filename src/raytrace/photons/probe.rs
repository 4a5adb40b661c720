//! The photon map read back for tests (tests/photons.rs): the map of a
//! scene built on the GPU as a frame builds it, then
//! `photons_query.comp` gives the irradiance estimate at given points by
//! `photon_gather.glsl`, the search whitted.comp makes; with the stored
//! photons and the grid's total, for the energy checks.

use super::{PhotonMap, PhotonSettings, PHOTON_BYTES};
use crate::graph::{Access, FrameGraph};
use crate::raytrace::trace_scene::TraceScene;
use crate::scene::Scene;
use crate::vk::bytes::{f32s, of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Error};
use ash::vk;
use glam::Vec3;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// A photon as stored: where, its surface normal, its flux.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stored {
    pub position: Vec3,
    pub normal: Vec3,
    pub power: Vec3,
}

/// What the GPU's map gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Readback {
    /// The estimate E at each query point.
    pub irradiance: Vec<Vec3>,
    /// The photons stored, in shooting order.
    pub stored: Vec<Stored>,
    /// The grid's count of photons (the prefix sum's last entry).
    pub gridded: u32,
}

/// The map of `scene` with `settings`, and its estimate at each (point,
/// unit normal) of `points`.
pub fn photons_on_gpu(
    ctx: &Arc<Context>,
    scene: &Scene,
    settings: PhotonSettings,
    points: &[(Vec3, Vec3)],
) -> Result<Readback, Error> {
    let map = PhotonMap::new(ctx, scene, Some(settings))?;
    let traced = TraceScene::new(ctx, scene, true, true)?;
    let query = Pipeline::compute(ctx, "photon map: query", &shaders::RAYTRACE_PHOTONS_QUERY_COMP)?;
    let lights = crate::scene::light_block::lights_block(scene);
    let lights = Buffer::with_data(ctx, "photon map: lights", vk::BufferUsageFlags::UNIFORM_BUFFER, &lights)?;
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let records: Vec<f32> = points.iter().flat_map(|(p, n)| [p.x, p.y, p.z, 0.0, n.x, n.y, n.z, 0.0]).collect();
    let point_buffer = Buffer::with_data(ctx, "photon map: query points", storage, &of_f32(&records))?;
    let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
    let host = MemoryLocation::GpuToCpu;
    let n = points.len().max(1) as u64;
    let mut out = Buffer::new(ctx, "photon map: query irradiance", 16 * n, usage, host)?;
    let photon_bytes = PHOTON_BYTES * settings.count as u64;
    let mut shot = Buffer::new(ctx, "photon map: photons read back", photon_bytes, usage, host)?;
    let table_bytes = 4 * (super::table_size(settings.count) as u64 + 1);
    let mut starts = Buffer::new(ctx, "photon map: starts read back", table_bytes, usage, host)?;
    {
        let mut graph = FrameGraph::new();
        let lights_h = graph.import_buffer(&lights, Some(Access::TransferDst), None);
        let grid = map.declare(&mut graph, lights_h, &traced);
        let points_h = graph.import_buffer(&point_buffer, Some(Access::TransferDst), None);
        let out_h = graph.import_buffer(&out, None, Some(Access::HostRead));
        (graph.compute_pass("photon map: query", &query))
            .read(grid.header)
            .read(grid.starts)
            .read(grid.sorted)
            .read(points_h)
            .write(out_h)
            .constants(&of_u32(&[points.len() as u32, 0, 0, 0]))
            .dispatch([points.len() as u32, 1, 1]);
        let shot_h = graph.import_buffer(&shot, None, Some(Access::HostRead));
        let photons = grid.photons.expect("photons are on");
        graph.copy_buffer("photon map: read back photons", photons, shot_h, photon_bytes);
        let starts_h = graph.import_buffer(&starts, None, Some(Access::HostRead));
        graph.copy_buffer("photon map: read back starts", grid.starts, starts_h, table_bytes);
        graph.execute(ctx)?;
    }
    let e = f32s(&out.read()?);
    let irradiance = (0..points.len()).map(|i| Vec3::from_slice(&e[4 * i..4 * i + 3])).collect();
    let stored = (f32s(&shot.read()?).chunks_exact(12))
        .filter(|r| r[3] != 0.0)
        .map(|r| Stored {
            position: Vec3::from_slice(&r[0..3]),
            power: Vec3::from_slice(&r[4..7]),
            normal: Vec3::from_slice(&r[8..11]),
        })
        .collect();
    let words = starts.read()?;
    let gridded = u32::from_le_bytes(words[words.len() - 4..].try_into().expect("a word"));
    Ok(Readback { irradiance, stored, gridded })
}
