//! The GPU BVH query harness (lecture section 63: ray queries in compute,
//! no ray-query extension on lavapipe): shaders/raytrace/query.comp reads
//! a buffer of rays and writes each one's closest hit (bvh_closest_hit)
//! and any-hit flag (bvh_any_hit), one frame-graph compute pass (the graph
//! derives the barriers), the BVH uploaded once by `Bvh::gpu_buffers`.
//!
//! Oracle: tests/raytrace_bvh.rs (every asset's GPU hits against brute
//! force in f64); benches/raytrace.rs times it.

use super::bvh::Bvh;
use super::traverse::Hit;
use crate::graph::{Access, FrameGraph};
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Error};
use ash::vk;
use glam::Vec3;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// A ray o + t d, 0 < t < t_max.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    pub o: Vec3,
    pub d: Vec3,
    pub t_max: f32,
}

/// Which queries a run makes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Queries {
    Closest = 1,
    Any = 2,
    Both = 3,
}

/// One ray's answers (`closest` None when not asked or missed; `any`
/// false when not asked) and, from a counting query, what they cost:
/// nodes visited, boxes tested, triangles tested, instances entered (as
/// `traverse::Stats` counts them), summed over the queries asked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Answer {
    pub closest: Option<Hit>,
    pub any: bool,
    pub counts: [u32; 4],
}

/// A BVH on the GPU and the pipeline that queries it.
pub struct Query {
    ctx: Arc<Context>,
    pipeline: Pipeline,
    bvh: Vec<Buffer>,
}

impl Query {
    pub fn new(ctx: &Arc<Context>, bvh: &Bvh) -> Result<Query, Error> {
        Query::with(ctx, bvh, &shaders::RAYTRACE_QUERY_COMP)
    }

    /// A query that also counts each ray's cost (shaders/raytrace/
    /// query_stats.comp: bvh.glsl with BVH_STATS).
    pub fn counting(ctx: &Arc<Context>, bvh: &Bvh) -> Result<Query, Error> {
        Query::with(ctx, bvh, &shaders::RAYTRACE_QUERY_STATS_COMP)
    }

    fn with(ctx: &Arc<Context>, bvh: &Bvh, shader: &crate::vk::reflect::Shader) -> Result<Query, Error> {
        let pipeline = Pipeline::compute(ctx, "BVH query", shader)?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let bvh = (bvh.gpu_buffers().iter())
            .map(|(name, bytes)| Buffer::with_data(ctx, name, storage, bytes))
            .collect::<Result<_, _>>()?;
        Ok(Query { ctx: ctx.clone(), pipeline, bvh })
    }

    /// The answers for `rays`, and the query pass's GPU milliseconds.
    pub fn run(&self, rays: &[Ray], queries: Queries) -> Result<(Vec<Answer>, f64), Error> {
        let ctx = &self.ctx;
        let records: Vec<f32> =
            (rays.iter()).flat_map(|r| [r.o.x, r.o.y, r.o.z, r.t_max, r.d.x, r.d.y, r.d.z, 0.0]).collect();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let ray_buffer = Buffer::with_data(ctx, "BVH query rays", storage, &of_f32(&records))?;
        let size = (48 * rays.len()).max(48) as u64;
        let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
        let mut out = Buffer::new(ctx, "BVH query hits", size, usage, MemoryLocation::GpuToCpu)?;
        let timings = {
            let mut graph = FrameGraph::new();
            let uploaded = Some(Access::TransferDst);
            let bvh: Vec<_> = self.bvh.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
            let rays_h = graph.import_buffer(&ray_buffer, uploaded, None);
            let out_h = graph.import_buffer(&out, None, Some(Access::HostRead));
            let pass = bvh.into_iter().fold(graph.compute_pass("BVH query", &self.pipeline), |p, h| p.read(h));
            pass.read(rays_h).write(out_h).constants(&of_u32(&[rays.len() as u32, queries as u32, 0, 0])).dispatch([
                rays.len() as u32,
                1,
                1,
            ]);
            graph.execute(ctx)?
        };
        let gpu_ms = timings.passes.iter().filter(|p| p.name == "BVH query").map(|p| p.gpu_ms).sum();
        let words: Vec<u32> = out.read()?.chunks_exact(4).map(|b| u32::from_le_bytes(b.try_into().unwrap())).collect();
        let answers = (words.chunks_exact(12).take(rays.len()))
            .map(|w| Answer {
                closest: (w[1] != u32::MAX).then(|| Hit {
                    t: f32::from_bits(w[0]),
                    triangle: w[1],
                    u: f32::from_bits(w[2]),
                    v: f32::from_bits(w[3]),
                    front: w[4] != 0,
                }),
                any: w[5] != 0,
                counts: [w[8], w[9], w[10], w[11]],
            })
            .collect();
        Ok((answers, gpu_ms))
    }
}
