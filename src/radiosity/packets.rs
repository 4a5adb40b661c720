//! G in packets (lecture section 51.6, the solve's G x): the GPU-built CSR
//! (`matrix.rs`) repacked once, page by page, into runs of four entries,
//! which the solve's gather reads (shaders/radiosity/gather_packets.comp;
//! the oracles keep reading the CSR). Row i of a page starts at packet
//! ⌈(s_i + 3 r)/4⌉, with s_i its first entry's offset in the page and r its
//! rank in the page: with Q_r = s_i + 3 r, ⌈Q_r/4⌉ + ⌈len_i/4⌉ ≤ ⌈Q_{r+1}/4⌉
//! since ⌈Q/4⌉·4 + len ≤ Q + len + 3 = Q_{r+1}, so rows never overlap and
//! no prefix sum is needed; a row's last packet is padded with zero
//! weights (column 0). The gaps (under six entries a row) are never read.
//! A packet is a texel of two images, weights RGBA32F and columns RGBA16UI
//! (so m ≤ 65536), `PACKET_ROW` texels a row.
//!
//! Why: on llvmpipe 22.3 (8 lanes) a storage-buffer load at a per-lane
//! offset is a loop over the lanes, an image load one vector gather, and
//! the loop over a row's entries costs by itself; a packet is two gathers
//! and a quarter of the trips (benches/solve.rs measures it against a copy
//! of the same bytes). The solve reads packets where it cannot read row
//! blocks (`blocks.rs`, which need 8-lane subgroups) or where their fill
//! is too low to pay (`blocks::MIN_FILL`).
//!
//! [`Packets::copy_ms`] times a copy of the packets as stored (the bytes a
//! step reads: 24 bytes a packet, 6 an entry, against the CSR's 8).
//!
//! Oracle: tests/radiosity.rs: the solve on packets, through many pages,
//! against the CPU's f64 iteration on the CSR.

use super::matrix::Matrix;
use super::BakeError;
use crate::graph::{Access, FrameGraph};
use crate::vk::bytes::of_u32;
use crate::vk::commands::copy_image_to_buffer;
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Image, ImageDesc};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::ops::Range;
use std::sync::Arc;

/// Texels a row of a packet image (`PACKET_ROW_BITS` in
/// shaders/radiosity/packet_texel.glsl).
pub const PACKET_ROW: u32 = 1 << 12;

/// The most macroelements a packet's u16 columns address.
pub const MAX_COLUMNS: usize = 1 << 16;

/// The packets of one page of G.
pub struct PacketPage {
    pub rows: Range<usize>,
    /// The offset of the page's first entry in G's CSR.
    pub base: u32,
    pub values: Image,
    pub columns: Image,
}

/// G's pages in packets.
pub struct Packets {
    pub pages: Vec<PacketPage>,
}

impl Packets {
    /// Whether `g`'s pages fit packet images on this device (their height
    /// within `maxImageDimension2D`; where not, the solve reads the CSR).
    pub fn fit(ctx: &Context, g: &Matrix) -> bool {
        let limits = unsafe { ctx.instance.get_physical_device_properties(ctx.physical) }.limits;
        g.pages.iter().all(|p| height(p.used, p.rows.len()) <= limits.max_image_dimension2_d)
    }

    /// Repack `g` (each page one dispatch, a row an invocation).
    pub fn new(ctx: &Arc<Context>, g: &Matrix) -> Result<Packets, BakeError> {
        let repack = Pipeline::compute(ctx, "radiosity: G into packets", &shaders::RADIOSITY_PACKETS_COMP)?;
        let usage = vk::ImageUsageFlags::STORAGE | vk::ImageUsageFlags::TRANSFER_SRC;
        let mut pages = Vec::new();
        for (k, p) in g.pages.iter().enumerate() {
            let height = height(p.used, p.rows.len());
            let image = |what: &str, format| {
                Image::new(
                    ctx,
                    &format!("G page {k} packets, {what}"),
                    &ImageDesc::new(PACKET_ROW, height, format),
                    usage,
                )
            };
            pages.push(PacketPage {
                rows: p.rows.clone(),
                base: p.base,
                values: image("weights", vk::Format::R32G32B32A32_SFLOAT)?,
                columns: image("columns", vk::Format::R16G16B16A16_UINT)?,
            });
        }
        let mut graph = FrameGraph::new();
        let written = Some(g.written_by);
        let start = graph.import_buffer(&g.start, written, None);
        for (k, (csr, packed)) in g.pages.iter().zip(&pages).enumerate() {
            let kept = Some(Access::StorageWriteCompute);
            let (column, value) =
                (graph.import_buffer(&csr.column, written, None), graph.import_buffer(&csr.value, written, None));
            let (values, columns) =
                (graph.import_image(&packed.values, None, kept), graph.import_image(&packed.columns, None, kept));
            let rows = csr.rows.len() as u32;
            (graph.compute_pass(&format!("radiosity: G page {k} into packets"), &repack))
                .read(start)
                .read(column)
                .read(value)
                .write(values)
                .write(columns)
                .constants(&of_u32(&[csr.rows.start as u32, rows, csr.base, 0]))
                .dispatch([rows, 1, 1]);
        }
        graph.execute(ctx)?;
        Ok(Packets { pages })
    }

    /// How the pages were last written, for the next graph's barriers.
    pub fn written_by(&self) -> Access {
        Access::StorageWriteCompute
    }

    /// GPU milliseconds of one copy of the packets as stored: the memory
    /// floor of a step on packets.
    pub fn copy_ms(&self, ctx: &Arc<Context>) -> Result<f64, BakeError> {
        let images: Vec<&Image> = self.pages.iter().flat_map(|p| [&p.values, &p.columns]).collect();
        copy_images_ms(ctx, "G packets copy", &images, self.written_by())
    }
}

/// GPU milliseconds of one copy of `images` (each into a scratch buffer
/// the size of the largest, through the frame graph), last written as
/// `written_by`: the packets' and the row blocks' copies.
pub(super) fn copy_images_ms(
    ctx: &Arc<Context>,
    name: &str,
    images: &[&Image],
    written_by: Access,
) -> Result<f64, BakeError> {
    let bytes = |i: &Image| u64::from(i.desc.width) * u64::from(i.desc.height) * texel_bytes(i.desc.format);
    let largest = images.iter().map(|i| bytes(i)).max().unwrap_or(0);
    let usage = vk::BufferUsageFlags::TRANSFER_DST;
    let scratch = Buffer::new(ctx, name, largest.max(16), usage, MemoryLocation::GpuOnly)?;
    let mut graph = FrameGraph::new();
    let to = graph.import_buffer(&scratch, None, None);
    for image in images {
        let from = graph.import_image(image, Some(written_by), None);
        graph.add_pass(&format!("copy {}", image.name), |p| {
            p.read(from, Access::TransferSrc);
            p.write(to, Access::TransferDst);
            p.transfer(move |cmd, res| {
                let color = vk::ImageAspectFlags::COLOR;
                copy_image_to_buffer(res.device(), cmd, res.image(from), color, res.extent(from), res.buffer(to))
            });
        });
    }
    Ok(graph.execute(ctx)?.passes.iter().map(|p| p.gpu_ms).sum())
}

/// The rows of a page's packet images: its entries and its rows' padding.
fn height(entries: u64, rows: usize) -> u32 {
    let texels = (entries + 3 * rows as u64).div_ceil(4).max(1);
    texels.div_ceil(u64::from(PACKET_ROW)).min(u64::from(u32::MAX)) as u32
}

fn texel_bytes(format: vk::Format) -> u64 {
    match format {
        vk::Format::R32G32B32A32_SFLOAT => 16,
        vk::Format::R16G16B16A16_UINT => 8,
        _ => 4,
    }
}
