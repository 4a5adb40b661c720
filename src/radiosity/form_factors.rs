//! Form factors on the GPU (lecture section 51.5): for a block of elements,
//! one raster pass draws the bake's triangles from each element's
//! collocation point through the five cameras of its hemicube into the
//! element's tile of a block-wide R32_UINT image (a viewport per face), each
//! pixel recording the macroelement it sees (shaders/radiosity/
//! hemicube.vert, .frag); then one compute dispatch, a workgroup per
//! element, adds each pixel's weight into the element's dense row of m
//! sums at the macroelement it sees, marking and counting the columns it
//! touches first (shaders/radiosity/reduce.comp); one workgroup
//! prefix-sums the block's row lengths into CSR row starts
//! (row_starts.comp), and a last dispatch walks each row's touched columns
//! in order into their place in the matrix's current page, clearing the
//! dense row for the next block (scatter.comp): G is assembled on the GPU,
//! where the solve reads it; the host learns only each block's total, to
//! open a new page when the next block might not fit.
//!
//! The lecture sorts each tile's (id, weight) pairs and sums the runs; here
//! the reduction counts instead: on lavapipe a block of 64 Cornell-box
//! elements took 330 ms to sort (a bitonic sort of 4096 pairs has 45
//! workgroup barriers per element, each a switch through all of the
//! workgroup's invocations) and takes 1.5 ms to count. The
//! weights are fixed point, units of 2^-30 (`FIXED_POINT`), and integer
//! atomics add them exactly, in any order, so a row is the f32 rounding of
//! the exact sum of its pixels' rounded weights and does not depend on the
//! GPU's scheduling; no float atomics are needed. The dense rows take
//! 4 m bytes per element of the block, and the block shrinks to keep them
//! within `DENSE_BYTES`.
//!
//! One depth range per face instead of the lecture's two: reversed depth
//! (1 at the near plane, 0 at the far, compared GREATER) in D32 float keeps
//! a relative precision of about 1e-7 at every distance, where standard
//! depth with near = texel / 1000 cannot tell the Cornell box's light quad
//! from the ceiling 0.1 mm above it (they fought, and the floor went dark).
//!
//! Oracle: `reference::form_factors::hemicube_row`, a ray per pixel centre
//! through the same weights, and the closed forms, in tests/radiosity.rs.

use super::atlas::Atlas;
use super::elements::Elements;
use super::hemicube::{FaceView, Hemicube};
use super::matrix::Matrix;
use super::BakeError;
use crate::graph::{Access, Bind, FrameGraph, Load, TransientCache};
use crate::scene::{Frustum, Projection};
use crate::vk::bytes::{of_f32, of_u32, word};
use crate::vk::pipeline::{Blend, DepthState, GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use glam::{DMat4, DVec3};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// A pixel that sees no macroelement.
pub const NONE: u32 = u32::MAX;
/// The largest hemicube: a tile is r × 3r pixels, and a block of
/// `MAX_BLOCK` elements, 16 tiles a row, is 192 r pixels tall, within the
/// 16384 an image may have (a row's fixed-point sum stays below 2^32 at any
/// size; the lecture's 36 was its reduction's shared memory).
pub const MAX_RESOLUTION: u32 = 84;
/// The most elements per hemicube block: row_starts.comp scans the block's
/// row lengths in one workgroup (its local size, 1024); 16 tiles a row of
/// 108 rows each keep the id image within 16384 pixels.
pub const MAX_BLOCK: usize = shaders::RADIOSITY_ROW_STARTS_COMP.reflection.workgroup_size[0] as usize;
/// Units per unit of weight in reduce.comp's sums (its `UNIT` is the inverse).
const FIXED_POINT: f64 = (1u64 << 30) as f64;
/// The most bytes the block's dense rows take (block × m sums).
const DENSE_BYTES: u64 = 64 << 20;
/// Tiles per row of a block's image.
const TILES_PER_ROW: usize = 16;
const ID_FORMAT: vk::Format = vk::Format::R32_UINT;
const DEPTH_FORMAT: vk::Format = vk::Format::D32_SFLOAT;

/// Vulkan clip space with its depth reversed: z' = w − z, so depth' = 1 − depth.
const REVERSED_DEPTH: DMat4 = DMat4::from_cols_array(&[
    1.0, 0.0, 0.0, 0.0, //
    0.0, 1.0, 0.0, 0.0, //
    0.0, 0.0, -1.0, 0.0, //
    0.0, 0.0, 1.0, 1.0,
]);

pub struct FormFactors {
    ctx: Arc<Context>,
    cube: Hemicube,
    raster: Pipeline,
    reduce: Pipeline,
    row_starts: Pipeline,
    scatter: Pipeline,
    positions: Buffer,
    lightmap: Buffer,
    vertex_count: u32,
    /// Per texel, its element's macroelement (NONE where unused), for the
    /// fragment shader.
    table: Buffer,
    weights: Buffer,
    sampler: Sampler,
    lightmap_size: (u32, u32),
    /// Per element: collocation point and normal.
    elements: Vec<(DVec3, DVec3)>,
    /// m, the most entries a row can have.
    macroelements: usize,
    near: f64,
    far: f64,
}

impl FormFactors {
    pub fn new(
        ctx: &Arc<Context>,
        atlas: &Atlas,
        elements: &Elements,
        cube: Hemicube,
    ) -> Result<FormFactors, BakeError> {
        debug_assert!(cube.resolution <= MAX_RESOLUTION, "BakeOptions::check bounds the hemicube");
        let raster = Pipeline::graphics(
            ctx,
            "hemicube",
            &GraphicsDesc {
                vertex: &shaders::RADIOSITY_HEMICUBE_VERT,
                fragment: Some(&shaders::RADIOSITY_HEMICUBE_FRAG),
                color_formats: &[ID_FORMAT],
                depth_format: Some(DEPTH_FORMAT),
                depth: DepthState { test: true, write: true, compare: vk::CompareOp::GREATER },
                cull: vk::CullModeFlags::NONE,
                blend: Blend::Off,
                stencil: None,
                depth_bias: None,
                samples: 1,
            },
        )?;
        let reduce = Pipeline::compute(ctx, "hemicube reduction", &shaders::RADIOSITY_REDUCE_COMP)?;
        let row_starts = Pipeline::compute(ctx, "G row starts", &shaders::RADIOSITY_ROW_STARTS_COMP)?;
        let scatter = Pipeline::compute(ctx, "G entries", &shaders::RADIOSITY_SCATTER_COMP)?;
        let corners: Vec<[f32; 3]> =
            atlas.triangles.iter().flat_map(|t| t.world.map(|p| p.as_vec3().to_array())).collect();
        let uvs: Vec<[f32; 2]> =
            atlas.triangles.iter().flat_map(|t| t.lightmap.map(|p| p.as_vec2().to_array())).collect();
        let vertex = vk::BufferUsageFlags::VERTEX_BUFFER;
        let positions = Buffer::with_data(ctx, "bake positions", vertex, &of_f32(&corners.concat()))?;
        let lightmap = Buffer::with_data(ctx, "bake lightmap positions", vertex, &of_f32(&uvs.concat()))?;
        let table: Vec<u32> = (elements.texel_element.iter())
            .map(|e| e.map_or(NONE, |i| elements.elements[i as usize].macroelement as u32))
            .collect();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let table = Buffer::with_data(ctx, "texel macroelements", storage, &of_u32(&table))?;
        let weights = Buffer::with_data(ctx, "hemicube weights", storage, &of_u32(&fixed_point(&cube.tile_weights())))?;
        let (lo, hi) = atlas
            .triangles
            .iter()
            .flat_map(|t| t.world)
            .fold((DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)), |(lo, hi), p| (lo.min(p), hi.max(p)));
        Ok(FormFactors {
            ctx: ctx.clone(),
            cube,
            raster,
            reduce,
            row_starts,
            scatter,
            positions,
            lightmap,
            vertex_count: corners.len() as u32,
            table,
            weights,
            sampler: Sampler::nearest(ctx, "hemicube id sampler")?,
            lightmap_size: (atlas.width, atlas.height),
            elements: elements.elements.iter().map(|e| (e.point, e.normal)).collect(),
            macroelements: elements.macroelements,
            near: atlas.texel * 1e-3,
            far: 2.0 * (hi - lo).length().max(atlas.texel),
        })
    }

    /// World to Vulkan clip space of face `v` of element `e`'s hemicube.
    fn face_matrix(&self, e: usize, v: &FaceView) -> DMat4 {
        let (point, normal) = self.elements[e];
        let f = self.cube.element_frame(normal, e);
        let eye = point + normal * (self.near * 1e-2);
        let view = DMat4::look_to_rh(eye, f * v.forward, f * v.up);
        let [l, r, b, t] = v.window.map(|x| x * self.near);
        REVERSED_DEPTH * Projection::Perspective(Frustum { l, r, b, t, n: self.near, f: self.far }).vulkan() * view
    }

    /// G on the GPU, `block` rows at a time, in pages of at most
    /// `page_limit` entries (`Matrix::page_entries` for the most the device
    /// takes); `progress` hears the fraction done. Also the GPU
    /// milliseconds of the hemicube raster passes.
    pub fn matrix(
        &self,
        block: usize,
        page_limit: u64,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(Matrix, f64), BakeError> {
        let ctx = &self.ctx;
        let n = self.elements.len();
        let m = self.macroelements.max(1) as u64;
        let block = block.clamp(1, n.clamp(1, MAX_BLOCK)).min((DENSE_BYTES / (4 * m)).max(1) as usize);
        // A row has at most an entry per pixel, and per macroelement.
        let widest = u64::from(self.cube.tile_size().0 * self.cube.tile_size().1).min(self.macroelements as u64);
        let page_limit = page_limit.min(Matrix::page_entries(ctx)).max(block as u64 * widest);
        let mut g = Matrix::empty(ctx, n)?;
        let device = |name: &str, size: u64| {
            let usage = vk::BufferUsageFlags::STORAGE_BUFFER;
            Buffer::new(ctx, name, size, usage, MemoryLocation::GpuOnly)
        };
        let usage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let cleared = usage | vk::BufferUsageFlags::TRANSFER_DST;
        let mut scratch = Scratch {
            dense: Buffer::new(ctx, "G block dense rows", block as u64 * m * 4, cleared, MemoryLocation::GpuOnly)?,
            touched: Buffer::new(
                ctx,
                "G block touched columns",
                block as u64 * m.div_ceil(32) * 4,
                cleared,
                MemoryLocation::GpuOnly,
            )?,
            counts: device("G block counts", block as u64 * 4)?,
            total: Buffer::new(ctx, "G block total", 4, usage, MemoryLocation::GpuToCpu)?,
            transients: TransientCache::new(ctx),
            used: false,
        };
        let mut draw_ms = 0.0;
        let mut first = 0;
        while first < n {
            let rows = block.min(n - first);
            let worst = rows as u64 * widest;
            if g.pages.last().is_none_or(|p| p.used + worst > p.capacity) {
                // Room for the rest of the rows at their worst, within the page limit.
                g.add_page(ctx, first, page_limit.min((n - first) as u64 * widest))?;
            }
            draw_ms += self.block(first, rows, &mut g, &mut scratch)?;
            first += rows;
            progress(first as f64 / n as f64);
        }
        Ok((g, draw_ms))
    }

    /// Rows `first..first + n`: the hemicube pass, the reduction, the row
    /// starts and the entries into the last page of `g`; the total comes
    /// back. Returns the raster pass's GPU milliseconds.
    fn block(&self, first: usize, n: usize, g: &mut Matrix, scratch: &mut Scratch) -> Result<f64, BakeError> {
        let ctx = &self.ctx;
        let per_row = TILES_PER_ROW.min(n);
        let (tw, th) = self.cube.tile_size();
        let (iw, ih) = (per_row as u32 * tw, n.div_ceil(per_row) as u32 * th);
        let draw_ms;
        let views = self.cube.face_views();
        let size = [self.lightmap_size.0, self.lightmap_size.1, 0, 0];
        let draws: Vec<(Vec<u8>, vk::Viewport, vk::Rect2D)> = (0..n)
            .flat_map(|k| views.iter().map(move |v| (k, *v)))
            .map(|(k, v)| {
                let mut push = of_f32(&self.face_matrix(first + k, &v).as_mat4().to_cols_array());
                push.extend(of_u32(&size));
                let (x, y) = ((k % per_row) as u32 * tw, (k / per_row) as u32 * th + v.tile_row);
                let viewport = vk::Viewport {
                    x: x as f32,
                    y: y as f32,
                    width: v.cols as f32,
                    height: v.rows as f32,
                    min_depth: 0.0,
                    max_depth: 1.0,
                };
                let extent = vk::Extent2D { width: v.cols, height: v.rows };
                (push, viewport, vk::Rect2D { offset: vk::Offset2D { x: x as i32, y: y as i32 }, extent })
            })
            .collect();
        {
            let mut graph = FrameGraph::new();
            let uploaded = Some(Access::TransferDst);
            let positions = graph.import_buffer(&self.positions, uploaded, None);
            let lightmap = graph.import_buffer(&self.lightmap, uploaded, None);
            let table = graph.import_buffer(&self.table, uploaded, None);
            let weights = graph.import_buffer(&self.weights, uploaded, None);
            // The previous block's compute passes read and wrote these.
            let before = scratch.used.then_some(Access::StorageReadWriteCompute);
            let dense = graph.import_buffer(&scratch.dense, before, None);
            let touched = graph.import_buffer(&scratch.touched, before, None);
            let counts = graph.import_buffer(&scratch.counts, before, None);
            if !scratch.used {
                // Zero once: scatter.comp clears what each block touched.
                graph.fill_buffer("G dense rows: clear", dense, 0);
                graph.fill_buffer("G touched columns: clear", touched, 0);
            }
            let total = graph.import_buffer(&scratch.total, None, Some(Access::HostRead));
            let written = Some(g.written_by);
            let start = graph.import_buffer(&g.start, written, None);
            let page = g.pages.last().expect("FormFactors::matrix adds a page first");
            let before = (!page.rows.is_empty()).then_some(Access::StorageWriteCompute);
            let column = graph.import_buffer(&page.column, before, None);
            let value = graph.import_buffer(&page.value, before, None);
            let base = page.base;
            let ids = graph.add_pass("hemicubes", |p| {
                let ids = p.create_image("hemicube ids", ImageDesc::new(iw, ih, ID_FORMAT));
                let depth = p.create_image("hemicube depth", ImageDesc::new(iw, ih, DEPTH_FORMAT));
                p.color(ids, Load::Clear([f32::from_bits(NONE); 4]));
                p.depth(depth, Load::ClearDepth(0.0));
                p.read(positions, Access::VertexRead);
                p.read(lightmap, Access::VertexRead);
                let bindings = p.bind(&self.raster, &[Bind::read(table)]);
                p.raster(move |cmd, res| {
                    let device = res.device();
                    bindings.bind(cmd, res);
                    let buffers = [res.buffer(positions), res.buffer(lightmap)];
                    unsafe { device.cmd_bind_vertex_buffers(cmd, 0, &buffers, &[0, 0]) };
                    for (push, viewport, scissor) in &draws {
                        self.raster.layout.push(cmd, push);
                        unsafe {
                            device.cmd_set_viewport(cmd, 0, &[*viewport]);
                            device.cmd_set_scissor(cmd, 0, &[*scissor]);
                            device.cmd_draw(cmd, self.vertex_count, 1, 0, 0);
                        }
                    }
                });
                ids
            });
            // A workgroup per element for the reduction and the scatter; one
            // for the row starts (row_starts.comp scans the block in it).
            let one_per_element = [n as u32, 1, 1];
            let (m, words) = (self.macroelements as u32, self.macroelements.div_ceil(32) as u32);
            (graph.compute_pass("hemicube reduction", &self.reduce))
                .read(ids)
                .sampler(&self.sampler)
                .read(weights)
                .read_write(dense)
                .read_write(touched)
                .write(counts)
                .constants(&of_u32(&[tw, th, per_row as u32, 0, m, words, 0, 0]))
                .dispatch_groups(one_per_element);
            (graph.compute_pass("G row starts", &self.row_starts))
                .read(counts)
                .read_write(start)
                .write(total)
                .constants(&of_u32(&[first as u32, n as u32, 0, 0]))
                .dispatch_groups([1, 1, 1]);
            (graph.compute_pass("G entries", &self.scatter))
                .read_write(dense)
                .read_write(touched)
                .read(start)
                .write(column)
                .write(value)
                .constants(&of_u32(&[first as u32, base, m, words]))
                .dispatch_groups(one_per_element);
            let timings = graph.execute_in(ctx, &scratch.transients)?;
            draw_ms = timings.passes.iter().filter(|p| p.name == "hemicubes").map(|p| p.gpu_ms).sum();
        }
        scratch.used = true;
        g.written_by = Access::StorageReadWriteCompute;
        let total = u64::from(word(&scratch.total.read()?, 0));
        let page = g.pages.last_mut().expect("the block's page");
        page.rows.end = first + n;
        page.used = total - u64::from(page.base);
        Ok(draw_ms)
    }
}

/// Pixel weights in reduce.comp's fixed point, rounded, at least 1 unit
/// (the first add to a column must find it at 0).
fn fixed_point(weights: &[f32]) -> Vec<u32> {
    let units: Vec<u32> = weights.iter().map(|&w| ((w as f64 * FIXED_POINT).round() as u32).max(1)).collect();
    debug_assert!(units.iter().map(|&u| u as u64).sum::<u64>() <= u32::MAX as u64, "a row's sum overflows");
    units
}

/// The buffers a block's passes share, reused from block to block.
struct Scratch {
    /// Per element of the block, m fixed-point sums, zero between blocks.
    dense: Buffer,
    /// Per element of the block, a bit per column it touched, zero between
    /// blocks.
    touched: Buffer,
    /// Per element of the block, its row's length.
    counts: Buffer,
    /// The matrix's entries after the block, for the host.
    total: Buffer,
    /// The id and depth images, kept from block to block.
    transients: TransientCache,
    /// Whether a block has run (and its passes must come before the next's).
    used: bool,
}
