//! G in row blocks (lecture section 51.6, the solve's G x): the GPU-built
//! CSR (`matrix.rs`) repacked once into blocks of 8 consecutive rows, each
//! the union of its rows' columns in chunks of 8, with per chunk and row
//! the row's 8 weights (0 where it has no entry there): a dense 8-row slab
//! over the block's columns (shaders/radiosity/blocks.glsl builds it,
//! gather_blocks.comp reads it; the oracles keep reading the CSR).
//! Neighbouring elements see nearly the same macroelements, so the union
//! is little more than each row: `Blocks::fill` says how much.
//!
//! Why: a subgroup of 8 lanes takes a block, a lane a row. Lane s gathers
//! a chunk's column s and its x, and the lanes share the 8 x by shuffles,
//! so a row pays for its own weights only (two RGBA32F texels a chunk):
//! four gathers for 64 slots, where packets (`packets.rs`) cost six for a
//! row's four entries (the columns, the weights and four of x). Columns
//! are u32, so m is bounded only by x's image (4096 ×
//! `maxImageDimension2D` macroelements).
//!
//! The build first counts every 16th block's chunks and entries for an
//! estimate of the fill (`Blocks::new`, `MIN_FILL`: below it the solve
//! reads packets); then it counts each block's chunks (blocks_count.comp),
//! reads the counts back, cuts the blocks into pages that fit an image (a
//! page is a run of whole blocks within one page of G) and writes each
//! page's chunks from their prefix sums (blocks.comp). All need subgroups
//! of 8 lanes (`Blocks::supported`).
//!
//! [`Blocks::copy_ms`] times a copy of the blocks as stored (the bytes a
//! step reads: 32 bytes a row and chunk of weights, 32 a chunk of
//! columns, 4.5 bytes a slot).
//!
//! Oracle: tests/radiosity.rs: the solve on blocks, through many pages of
//! G and of blocks, against the CPU's f64 iteration on the CSR.

use super::matrix::Matrix;
use super::packets::{copy_images_ms, PACKET_ROW};
use super::BakeError;
use crate::graph::{Access, FrameGraph};
use crate::vk::bytes::{of_u32, word};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Image, ImageDesc};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::ops::Range;
use std::sync::Arc;

/// Rows a block (`ROWS` in shaders/radiosity/blocks.glsl: a subgroup's
/// lanes; the build's and the gather's workgroups hold 8 blocks).
pub const BLOCK_ROWS: usize = 8;

/// Columns a chunk (8 in shaders/radiosity/blocks.glsl).
const CHUNK: u64 = 8;

/// The least share of the slots holding an entry at which the solve reads
/// blocks rather than packets, set from measurements, not derived: the
/// blocks' bytes an entry (4.5 a slot over the fill) pass the packets' 6
/// below a fill of 0.75, yet their fewer gathers still won down to 0.56.
/// On the Cornell box (`umbra bake cornell`, `--hemicube 36 --macro 4`
/// for the large sizes): at 5118 elements a fill of 0.72 and a step 0.75
/// of the packets'; at 98,667 elements 0.56, a step 0.8 of theirs but
/// t_solve 6.2 s against 5.9 (the build: a sampled count, a count and a
/// write, each a merge, against the packets' one pass); at 170,684
/// elements 0.45, a step 1.48 of theirs. Where packets cannot run (past
/// their u16 columns) the solve reads blocks whatever the fill.
pub const MIN_FILL: f64 = 0.6;

/// Every how manyth block `Blocks::new` counts for its estimate of the
/// fill.
const SAMPLE: usize = 16;

/// The invocations of the build's and the gather's workgroups (their
/// `local_size_x`): 8 blocks of `BLOCK_ROWS`.
pub const WORKGROUP: u32 = 64;

/// The most chunks a page of blocks holds: 16 weight texels a chunk (two a
/// row) within an image of `PACKET_ROW` by at most 16384 texels (1 GiB);
/// the columns' image (8 texels a chunk) is then half as high.
fn page_chunks(ctx: &Context) -> u64 {
    let limits = unsafe { ctx.instance.get_physical_device_properties(ctx.physical) }.limits;
    let rows = u64::from(limits.max_image_dimension2_d.min(16384));
    u64::from(PACKET_ROW) * rows / (2 * BLOCK_ROWS as u64)
}

/// The blocks of one page.
pub struct BlockPage {
    pub rows: Range<usize>,
    /// Per block its first chunk in the page, and the page's chunks last.
    pub first: Buffer,
    pub weights: Image,
    pub columns: Image,
    pub chunks: u64,
}

/// G's rows in blocks.
pub struct Blocks {
    pub pages: Vec<BlockPage>,
}

impl Blocks {
    /// Whether the device's compute subgroups are 8 lanes with arithmetic
    /// and shuffles, which the build (a block's merge) and the gather
    /// take for a block's rows: lavapipe's are. Their pipelines require
    /// full subgroups, so a workgroup of 64 (a multiple of the subgroup
    /// size, as `REQUIRE_FULL_SUBGROUPS` asks) is 8 subgroups of 8.
    pub fn supported(ctx: &Context) -> bool {
        let mut subgroups = vk::PhysicalDeviceSubgroupProperties::default();
        let mut properties = vk::PhysicalDeviceProperties2::default().push_next(&mut subgroups);
        unsafe { ctx.instance.get_physical_device_properties2(ctx.physical, &mut properties) };
        let operations = vk::SubgroupFeatureFlags::ARITHMETIC | vk::SubgroupFeatureFlags::SHUFFLE;
        subgroups.subgroup_size == 8
            && subgroups.supported_stages.contains(vk::ShaderStageFlags::COMPUTE)
            && subgroups.supported_operations.contains(operations)
    }

    /// Repack `g` (a subgroup a block), in pages as large as the device
    /// allows, where their step beats the packets': where an estimate of
    /// the fill from every `SAMPLE`th block is at least `MIN_FILL`; else
    /// `None` (the solve reads packets).
    pub fn new(ctx: &Arc<Context>, g: &Matrix) -> Result<Option<Blocks>, BakeError> {
        require_support(ctx)?;
        let sampled = count(ctx, g, SAMPLE)?;
        let (entries, chunks) =
            sampled.iter().fold((0u64, 0u64), |(e, c), s| (e + u64::from(s[1]), c + u64::from(s[0])));
        let slots = CHUNK * BLOCK_ROWS as u64 * chunks;
        if slots == 0 || (entries as f64) < MIN_FILL * slots as f64 {
            return Ok(None);
        }
        Self::in_pages_of(ctx, g, page_chunks(ctx)).map(Some)
    }

    /// Repack `g` in pages of at most `limit` chunks (at most what the
    /// device allows; tests take fewer, to have several pages of blocks in
    /// one page of G), whatever the fill.
    pub fn in_pages_of(ctx: &Arc<Context>, g: &Matrix, limit: u64) -> Result<Blocks, BakeError> {
        require_support(ctx)?;
        let limit = limit.min(page_chunks(ctx));
        let write = Pipeline::compute_full_subgroups(ctx, "radiosity: G into blocks", &shaders::RADIOSITY_BLOCKS_COMP)?;
        debug_assert_eq!(write.workgroup_size()[0], WORKGROUP);
        let counts = count(ctx, g, 1)?;
        let written = Some(g.written_by);
        let blocks_of = |rows: &Range<usize>| rows.len().div_ceil(BLOCK_ROWS);
        // Each page of G cut into pages of whole blocks within `limit`.
        let mut cuts: Vec<(usize, Range<usize>, Vec<u32>)> = Vec::new();
        let mut slot = 0;
        for (k, csr) in g.pages.iter().enumerate() {
            let mut first = vec![0u32];
            let mut start = csr.rows.start;
            for b in 0..blocks_of(&csr.rows) {
                let chunks = u64::from(counts[slot + b][0]);
                let row = csr.rows.start + b * BLOCK_ROWS;
                if u64::from(*first.last().expect("a start")) + chunks > limit && row > start {
                    cuts.push((k, start..row, std::mem::replace(&mut first, vec![0])));
                    start = row;
                }
                if chunks > limit {
                    return Err(BakeError::Options(format!(
                        "a block of G's rows {row}.. has {chunks} chunks, past a page's {limit}: bake with larger macroelements"
                    )));
                }
                first.push(first.last().expect("a start") + chunks as u32);
            }
            if start < csr.rows.end {
                cuts.push((k, start..csr.rows.end, first));
            }
            slot += blocks_of(&csr.rows);
        }
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_SRC;
        let mut pages = Vec::new();
        for (k, (_, rows, first)) in cuts.iter().enumerate() {
            let chunks = u64::from(*first.last().expect("a start"));
            let image = |texels: u64, format| {
                let height = texels.div_ceil(u64::from(PACKET_ROW)).max(1) as u32;
                ImageDesc::new(PACKET_ROW, height, format)
            };
            let weights = image(chunks * 2 * BLOCK_ROWS as u64, vk::Format::R32G32B32A32_SFLOAT);
            let columns = image(chunks * CHUNK, vk::Format::R32_UINT);
            let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
            pages.push(BlockPage {
                rows: rows.clone(),
                first: Buffer::with_data(ctx, &format!("G blocks {k} first chunks"), storage, &of_u32(first))?,
                weights: Image::new(ctx, &format!("G blocks {k} weights"), &weights, usage)?,
                columns: Image::new(ctx, &format!("G blocks {k} columns"), &columns, usage)?,
                chunks,
            });
        }
        let mut graph = FrameGraph::new();
        let start = graph.import_buffer(&g.start, written, None);
        for (k, ((g_page, rows, _), page)) in cuts.iter().zip(&pages).enumerate() {
            let csr = &g.pages[*g_page];
            let (column, value) =
                (graph.import_buffer(&csr.column, written, None), graph.import_buffer(&csr.value, written, None));
            let kept = Some(Access::StorageWriteCompute);
            let first = graph.import_buffer(&page.first, Some(Access::TransferDst), None);
            let weights = graph.import_image(&page.weights, None, kept);
            let columns = graph.import_image(&page.columns, None, kept);
            (graph.compute_pass(&format!("radiosity: G blocks {k}"), &write))
                .read(start)
                .read(column)
                .read(value)
                .read(first)
                .write(weights)
                .write(columns)
                .constants(&of_u32(&[rows.start as u32, rows.len() as u32, csr.base, 0, 1, 0, 0, 0]))
                .dispatch_groups([(blocks_of(rows) as u32).div_ceil(WORKGROUP / BLOCK_ROWS as u32), 1, 1]);
        }
        graph.execute(ctx)?;
        Ok(Blocks { pages })
    }

    /// How the pages were last written, for the next graph's barriers.
    pub fn written_by(&self) -> Access {
        Access::StorageWriteCompute
    }

    /// The share of the blocks' slots that hold an entry of G (`entries`
    /// of them): 1 where every row of a block has the same columns.
    pub fn fill(&self, entries: u64) -> f64 {
        let slots: u64 = self.pages.iter().map(|p| CHUNK * BLOCK_ROWS as u64 * p.chunks).sum();
        entries as f64 / slots.max(1) as f64
    }

    /// GPU milliseconds of one copy of the blocks as stored (weights and
    /// columns): the memory floor of a step on blocks.
    pub fn copy_ms(&self, ctx: &Arc<Context>) -> Result<f64, BakeError> {
        let images: Vec<&Image> = self.pages.iter().flat_map(|p| [&p.weights, &p.columns]).collect();
        copy_images_ms(ctx, "G blocks copy", &images, self.written_by())
    }
}

/// Every `stride`th block's chunks and entries, of each page of G in turn
/// (blocks_count.comp).
fn count(ctx: &Arc<Context>, g: &Matrix, stride: usize) -> Result<Vec<[u32; 2]>, BakeError> {
    let pipeline =
        Pipeline::compute_full_subgroups(ctx, "radiosity: G's blocks counted", &shaders::RADIOSITY_BLOCKS_COUNT_COMP)?;
    debug_assert_eq!(pipeline.workgroup_size()[0], WORKGROUP);
    let counted = |rows: &Range<usize>| rows.len().div_ceil(BLOCK_ROWS).div_ceil(stride);
    let total: usize = g.pages.iter().map(|p| counted(&p.rows)).sum();
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
    let mut out = Buffer::new(ctx, "G block chunks", 8 * total.max(1) as u64, usage, MemoryLocation::GpuToCpu)?;
    let written = Some(g.written_by);
    {
        let mut graph = FrameGraph::new();
        let start = graph.import_buffer(&g.start, written, None);
        let counts = graph.import_buffer(&out, None, Some(Access::HostRead));
        let mut slot = 0;
        for (k, csr) in g.pages.iter().enumerate().filter(|(_, p)| !p.rows.is_empty()) {
            let (column, value) =
                (graph.import_buffer(&csr.column, written, None), graph.import_buffer(&csr.value, written, None));
            let blocks = counted(&csr.rows) as u32;
            let constants = [csr.rows.start as u32, csr.rows.len() as u32, csr.base, slot, stride as u32, 0, 0, 0];
            (graph.compute_pass(&format!("radiosity: G page {k}'s blocks counted"), &pipeline))
                .read(start)
                .read(column)
                .read(value)
                .write(counts)
                .constants(&of_u32(&constants))
                .dispatch_groups([blocks.div_ceil(WORKGROUP / BLOCK_ROWS as u32), 1, 1]);
            slot += blocks;
        }
        graph.execute(ctx)?;
    }
    let words = out.read()?;
    Ok((0..total).map(|b| [word(&words, 2 * b), word(&words, 2 * b + 1)]).collect())
}

/// An error where `Blocks::supported` says no, before any of the blocks'
/// pipelines is made.
fn require_support(ctx: &Context) -> Result<(), BakeError> {
    match Blocks::supported(ctx) {
        true => Ok(()),
        false => Err(BakeError::Options(format!(
            "G's row blocks need compute subgroups of 8 lanes with arithmetic and shuffles, which {} lacks: the solve reads packets there",
            ctx.info.name
        ))),
    }
}
