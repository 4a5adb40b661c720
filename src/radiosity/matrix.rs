//! Sparse matrices (lecture section 51.4): `Sparse`, CSR on the host, and
//! `Matrix`, CSR on the GPU, as the form factors assemble G block by block
//! (`form_factors.rs`) and the solve reads it (`solve.rs`), without a trip
//! through the host. Its row starts are one array of n + 1 u32 offsets;
//! its entries lie in pages, each a run of whole rows in two buffers
//! (columns, values) within the device's `maxStorageBufferRange`: 128 MiB
//! on lavapipe, 32M entries a page, where the Cornell box at 171k elements
//! has 301M.
//!
//! `Matrix::copy_ms` times a copy of its entries (columns and values),
//! the floor a step of the solve is measured against; the solve reads
//! them repacked (`packets.rs`, whose `Packets::copy_ms` copies the
//! packets as stored): `umbra bake` prints both copies.
//!
//! Oracle: tests/radiosity.rs: an uploaded `Sparse` reads back the same,
//! the assembled rows equal ray-cast ones, and the solve through several
//! pages equals the CPU's iteration.

use super::BakeError;
use crate::graph::{Access, FrameGraph};
use crate::vk::bytes::{of_f32, of_u32, word};
use crate::vk::{Buffer, Context};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::ops::Range;
use std::sync::Arc;

/// A row of a sparse matrix on the host: (column, value), by column (a row
/// of G: per macroelement, its weight).
pub type Row = Vec<(u32, f32)>;

/// A sparse matrix by rows (CSR).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Sparse {
    /// Row i's entries are start[i]..start[i + 1].
    pub start: Vec<u32>,
    pub column: Vec<u32>,
    pub value: Vec<f32>,
}

impl Sparse {
    pub fn from_rows(rows: &[Row]) -> Sparse {
        let mut s = Sparse { start: vec![0], ..Default::default() };
        for row in rows {
            for &(c, v) in row {
                s.column.push(c);
                s.value.push(v);
            }
            s.start.push(s.column.len() as u32);
        }
        s
    }

    pub fn rows(&self) -> usize {
        self.start.len() - 1
    }

    pub fn nonzeros(&self) -> usize {
        self.column.len()
    }

    /// Row i as (column, value) pairs.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.start[i] as usize..self.start[i + 1] as usize;
        range.map(|k| (self.column[k] as usize, self.value[k] as f64))
    }

    /// Row i as a `Row`.
    pub fn row_entries(&self, i: usize) -> Row {
        self.row(i).map(|(c, v)| (c as u32, v as f32)).collect()
    }
}

/// A run of whole rows of a `Matrix` and their entries.
pub struct Page {
    pub rows: Range<usize>,
    /// The offset of its first entry in the matrix.
    pub base: u32,
    /// Entries it has room for, and holds.
    pub capacity: u64,
    pub used: u64,
    pub column: Buffer,
    pub value: Buffer,
}

/// A CSR matrix on the GPU.
pub struct Matrix {
    /// n + 1 offsets; row i's entries are start[i]..start[i + 1].
    pub start: Buffer,
    pub pages: Vec<Page>,
    rows: usize,
    /// How its buffers were last written, for the next graph's barriers.
    pub written_by: Access,
    /// Its entries repacked for the solve (`packets.rs`), once built.
    pub packets: Option<super::packets::Packets>,
    /// Its rows in blocks for the solve (`blocks.rs`), once built.
    pub blocks: Option<super::blocks::Blocks>,
}

const STORAGE: vk::BufferUsageFlags = vk::BufferUsageFlags::STORAGE_BUFFER;

fn device_buffer(ctx: &Arc<Context>, name: &str, bytes: u64) -> Result<Buffer, BakeError> {
    let usage = STORAGE | vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST;
    Ok(Buffer::new(ctx, name, bytes.max(4), usage, MemoryLocation::GpuOnly)?)
}

impl Matrix {
    /// The most entries one page may hold on this device.
    pub fn page_entries(ctx: &Context) -> u64 {
        (ctx.info.max_storage_buffer_range as u64).min(1 << 30) / 4
    }

    /// `rows` rows, all empty, and no pages yet: the form factors fill it.
    pub fn empty(ctx: &Arc<Context>, rows: usize) -> Result<Matrix, BakeError> {
        let usage = STORAGE | vk::BufferUsageFlags::TRANSFER_SRC;
        let start = Buffer::with_data(ctx, "G starts", usage, &vec![0; 4 * (rows + 1)])?;
        Ok(Matrix { start, pages: Vec::new(), rows, written_by: Access::TransferDst, packets: None, blocks: None })
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Entries so far.
    pub fn nonzeros(&self) -> u64 {
        self.pages.iter().map(|p| p.used).sum()
    }

    /// A new page for entries from `row` on, with room for `capacity`.
    pub fn add_page(&mut self, ctx: &Arc<Context>, row: usize, capacity: u64) -> Result<&mut Page, BakeError> {
        let k = self.pages.len();
        let base = self.nonzeros();
        if base + capacity > u32::MAX as u64 {
            return Err(BakeError::Options(format!(
                "G would hold more than {} entries, past its u32 offsets: bake with larger texels or macroelements",
                u32::MAX
            )));
        }
        self.pages.push(Page {
            rows: row..row,
            base: base as u32,
            capacity,
            used: 0,
            column: device_buffer(ctx, &format!("G page {k} columns"), 4 * capacity)?,
            value: device_buffer(ctx, &format!("G page {k} values"), 4 * capacity)?,
        });
        Ok(self.pages.last_mut().expect("just pushed"))
    }

    /// `s` on the GPU, in pages of at most `limit` entries (at most
    /// `page_entries`; tests take fewer, to have several pages).
    pub fn upload(ctx: &Arc<Context>, s: &Sparse, limit: u64) -> Result<Matrix, BakeError> {
        let limit = limit.min(Self::page_entries(ctx));
        let usage = STORAGE | vk::BufferUsageFlags::TRANSFER_SRC;
        let data = |name: String, bytes: Vec<u8>| Buffer::with_data(ctx, &name, usage, &bytes);
        let mut pages = Vec::new();
        let mut row = 0;
        loop {
            let base = s.start[row];
            let mut end = row;
            while end < s.rows() && (s.start[end + 1] - base) as u64 <= limit {
                end += 1;
            }
            if end == row && row < s.rows() {
                return Err(BakeError::Options(format!("row {row} of G has more than {limit} entries")));
            }
            let range = base as usize..s.start[end] as usize;
            let k = pages.len();
            pages.push(Page {
                rows: row..end,
                base,
                capacity: range.len() as u64,
                used: range.len() as u64,
                column: data(format!("G page {k} columns"), of_u32(&s.column[range.clone()]))?,
                value: data(format!("G page {k} values"), of_f32(&s.value[range]))?,
            });
            row = end;
            if row == s.rows() {
                break;
            }
        }
        let start = Buffer::with_data(ctx, "G starts", usage, &of_u32(&s.start))?;
        Ok(Matrix { start, pages, rows: s.rows(), written_by: Access::TransferDst, packets: None, blocks: None })
    }

    /// GPU milliseconds of one copy of its column and value arrays (each
    /// page's, into a scratch buffer the size of the largest, through the
    /// frame graph): the memory floor of a step of the solve, which reads
    /// them once (`umbra bake`'s table prints both).
    pub fn copy_ms(&self, ctx: &Arc<Context>) -> Result<f64, BakeError> {
        let largest = self.pages.iter().map(|p| 4 * p.used).max().unwrap_or(0);
        let scratch = device_buffer(ctx, "G copy", largest)?;
        let mut graph = FrameGraph::new();
        let to = graph.import_buffer(&scratch, None, None);
        for p in self.pages.iter().filter(|p| p.used > 0) {
            for array in [&p.column, &p.value] {
                let from = graph.import_buffer(array, Some(self.written_by), None);
                graph.copy_buffer(&format!("copy {}", array.name), from, to, 4 * p.used);
            }
        }
        Ok(graph.execute(ctx)?.passes.iter().map(|p| p.gpu_ms).sum())
    }

    /// The matrix on the host.
    pub fn read(&self, ctx: &Arc<Context>) -> Result<Sparse, BakeError> {
        let host = |name: &str, bytes: u64| {
            let usage = vk::BufferUsageFlags::TRANSFER_DST;
            Buffer::new(ctx, name, bytes.max(4), usage, MemoryLocation::GpuToCpu)
        };
        let mut start = host("G starts (read)", 4 * (self.rows as u64 + 1))?;
        let mut pages = Vec::new();
        for p in &self.pages {
            pages.push([host("G columns (read)", 4 * p.used)?, host("G values (read)", 4 * p.used)?]);
        }
        {
            let mut graph = FrameGraph::new();
            let copies = std::iter::once((&self.start, &start, 4 * (self.rows as u64 + 1)))
                .chain(
                    self.pages
                        .iter()
                        .zip(&pages)
                        .flat_map(|(p, h)| [(&p.column, &h[0], 4 * p.used), (&p.value, &h[1], 4 * p.used)]),
                )
                .filter(|c| c.2 > 0);
            for (from, to, size) in copies {
                let src = graph.import_buffer(from, Some(self.written_by), None);
                let dst = graph.import_buffer(to, None, Some(Access::HostRead));
                graph.copy_buffer(&format!("read {}", from.name), src, dst, size);
            }
            graph.execute(ctx)?;
        }
        let starts = start.read()?;
        let mut s = Sparse { start: (0..=self.rows).map(|i| word(&starts, i)).collect(), ..Default::default() };
        for (p, h) in self.pages.iter().zip(&mut pages) {
            let (columns, values) = (h[0].read()?, h[1].read()?);
            s.column.extend((0..p.used as usize).map(|k| word(&columns, k)));
            s.value.extend((0..p.used as usize).map(|k| f32::from_bits(word(&values, k))));
        }
        Ok(s)
    }
}
