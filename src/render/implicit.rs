//! Implicit surfaces polygonised in compute (lecture sections 67–68; naga
//! reads no geometry shaders), the twin of geom/implicit/march.rs on the
//! same samples and tables, so it gives the same mesh: the same vertices
//! in the same order (to f32 rounding: the CPU interpolates in f64) and
//! the same index lists.
//!
//! Two graph runs (shaders/implicit/):
//! 1. `edges.comp` flags every crossing edge and `cells.comp` counts each
//!    cell's triangles from its case's row of the table; a prefix sum of
//!    each (radiosity's `PrefixSum`) numbers the vertices in edge-id order
//!    and places each cell's triangles; `totals.comp` hands the host both
//!    counts.
//! 2. with outputs of exactly those sizes, `vertices.comp` places each
//!    crossing edge's vertex at its number and `triangles.comp` writes
//!    each cell's indices, the edges' numbers, so cells sharing an edge
//!    share its vertex.
//!
//! The renderer draws implicit surfaces from this mesh
//! (`polygonised_on_gpu`, called when it takes a scene); the CPU reference
//! and the software path draw the CPU twin's.
//!
//! Oracle: tests/implicit.rs (a sampled sphere by both methods against the
//! CPU twin, closed in the half-edge check), tests/geometry.rs
//! (assets/implicit.toml drawn from this mesh against a golden image of
//! the CPU reference's, from the twin's).

use super::Error;
use crate::geom::implicit::{table, Grid, Method, Surface};
use crate::graph::{Access, FrameGraph};
use crate::radiosity::prefix_sum::PrefixSum;
use crate::scene::{ImplicitSurface, Scene};
use crate::vk::bytes::{of_f32, of_u32, word};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context};
use ash::vk;
use glam::DVec3;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// lavapipe's maxStorageBufferRange: no buffer here may be larger.
const MAX_BUFFER: u64 = 128 << 20;

/// The bytes of one vertex as `vertices.comp` writes it: position and
/// normal as vec4s.
const VERTEX_BYTES: u64 = 32;

/// `scene` with each of its implicit surfaces polygonised again here, in
/// compute, and drawn from that mesh by every object that drew the CPU's.
pub fn polygonised_on_gpu(ctx: &Arc<Context>, mut scene: Scene) -> Result<Scene, Error> {
    for surface in std::mem::take(&mut scene.implicit) {
        let mesh = Arc::new(crate::scene::Mesh::from(&polygonise(ctx, &surface.grid, surface.method)?));
        for o in scene.objects.iter_mut().filter(|o| Arc::ptr_eq(&o.mesh, &surface.mesh)) {
            o.mesh = mesh.clone();
        }
        scene.implicit.push(ImplicitSurface { mesh, ..surface });
    }
    Ok(scene)
}

/// Polygonise `grid`'s level set by `method` on the GPU.
pub fn polygonise(ctx: &Arc<Context>, grid: &Grid, method: Method) -> Result<Surface, Error> {
    let [px, py, pz] = grid.points().map(|n| n as u32);
    let [cx, cy, cz] = grid.cells.map(|n| n as u32);
    let kinds = method.kinds() as u32;
    let (edges, cells) = (u64::from(kinds) * grid.values.len() as u64, u64::from(cx * cy * cz));
    if 4 * edges > MAX_BUFFER {
        return Err(Error::Options(format!(
            "a grid of {:?} cells has {edges} edges, more than a {MAX_BUFFER}-byte buffer numbers: use fewer cells",
            grid.cells
        )));
    }
    let (edges, cells) = (edges as u32, cells as u32);
    let compute = |name, shader| Pipeline::compute(ctx, name, shader);
    let edges_pipeline = compute("implicit edges", &shaders::IMPLICIT_EDGES_COMP)?;
    let cells_pipeline = compute("implicit cells", &shaders::IMPLICIT_CELLS_COMP)?;
    let totals_pipeline = compute("implicit totals", &shaders::IMPLICIT_TOTALS_COMP)?;
    let vertices_pipeline = compute("implicit vertices", &shaders::IMPLICIT_VERTICES_COMP)?;
    let triangles_pipeline = compute("implicit triangles", &shaders::IMPLICIT_TRIANGLES_COMP)?;
    let mut constants = of_u32(&[px, py, pz, kinds, table::ROW as u32, 0, 0, 0]);
    let (o, s) = (grid.min.as_vec3(), grid.spacing.as_vec3());
    constants.extend(of_f32(&[o.x, o.y, o.z, 0.0, s.x, s.y, s.z, 0.0]));

    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let samples = Buffer::with_data(ctx, "implicit samples", storage, &of_f32(&grid.values))?;
    let table = Buffer::with_data(ctx, "implicit case table", storage, &of_u32(&table::table(method).words()))?;
    let numbers = PrefixSum::new(ctx, "implicit edge flags", edges)?;
    let ends = PrefixSum::new(ctx, "implicit cell triangles", cells)?;
    let host = |name: &str, bytes: u64| Buffer::new(ctx, name, bytes.max(16), storage, MemoryLocation::GpuToCpu);
    let mut totals = host("implicit totals", 8)?;
    {
        let mut graph = FrameGraph::new();
        let uploaded = Some(Access::TransferDst);
        let (samples_h, table_h) =
            (graph.import_buffer(&samples, uploaded, None), graph.import_buffer(&table, uploaded, None));
        let (numbers_h, ends_h) = (numbers.import(&mut graph), ends.import(&mut graph));
        let totals_h = graph.import_buffer(&totals, None, Some(Access::HostRead));
        (graph.compute_pass("implicit: crossing edges", &edges_pipeline))
            .read(samples_h)
            .write(numbers_h[0])
            .constants(&constants)
            .dispatch([kinds * px, py, pz]);
        numbers.declare(&mut graph, &numbers_h);
        (graph.compute_pass("implicit: cell triangle counts", &cells_pipeline))
            .read(samples_h)
            .read(table_h)
            .write(ends_h[0])
            .constants(&constants)
            .dispatch([cx, cy, cz]);
        ends.declare(&mut graph, &ends_h);
        (graph.compute_pass("implicit: totals", &totals_pipeline))
            .read(numbers_h[0])
            .read(ends_h[0])
            .write(totals_h)
            .constants(&of_u32(&[edges, cells, 0, 0]))
            .dispatch([1, 1, 1]);
        graph.execute(ctx)?;
    }
    let counts = totals.read()?;
    let (vertex_count, triangle_count) = (u64::from(word(&counts, 0)), u64::from(word(&counts, 1)));
    if VERTEX_BYTES * vertex_count > MAX_BUFFER || 12 * triangle_count > MAX_BUFFER {
        return Err(Error::Options(format!(
            "the surface has {vertex_count} vertices and {triangle_count} triangles, more than {MAX_BUFFER}-byte buffers hold: use fewer cells"
        )));
    }
    if triangle_count == 0 {
        return Ok(Surface::default());
    }
    let mut vertices = host("implicit vertices", VERTEX_BYTES * vertex_count)?;
    let mut indices = host("implicit indices", 12 * triangle_count)?;
    {
        let mut graph = FrameGraph::new();
        let read = Some(Access::StorageReadCompute);
        let (samples_h, table_h) = (graph.import_buffer(&samples, read, None), graph.import_buffer(&table, read, None));
        let numbers_h = graph.import_buffer(&numbers.levels[0], read, None);
        let ends_h = graph.import_buffer(&ends.levels[0], read, None);
        let vertices_h = graph.import_buffer(&vertices, None, Some(Access::HostRead));
        let indices_h = graph.import_buffer(&indices, None, Some(Access::HostRead));
        (graph.compute_pass("implicit: vertices", &vertices_pipeline))
            .read(samples_h)
            .read(numbers_h)
            .write(vertices_h)
            .constants(&constants)
            .dispatch([kinds * px, py, pz]);
        (graph.compute_pass("implicit: triangles", &triangles_pipeline))
            .read(samples_h)
            .read(table_h)
            .read(numbers_h)
            .read(ends_h)
            .write(indices_h)
            .constants(&constants)
            .dispatch([cx, cy, cz]);
        graph.execute(ctx)?;
    }
    let (v, i) = (vertices.read()?, indices.read()?);
    let f = |k: usize| f64::from(f32::from_bits(word(&v, k)));
    let vec = |k: usize| DVec3::new(f(k), f(k + 1), f(k + 2));
    Ok(Surface {
        positions: (0..vertex_count as usize).map(|n| vec(8 * n)).collect(),
        normals: (0..vertex_count as usize).map(|n| vec(8 * n + 4)).collect(),
        indices: (0..3 * triangle_count as usize).map(|k| word(&i, k)).collect(),
    })
}
