//! An inclusive prefix sum over any number of u32s in compute (lecture
//! section 51.3: the elements' count n and the macroelements' numbers
//! come from prefix sums of flags): each level's blocks of 1024 scanned in
//! a workgroup (shaders/radiosity/scan_blocks.comp), their totals into the
//! next level, down to one block; then, from the coarsest level up, each
//! block adds its predecessors' total (scan_add.comp).
//!
//! Also numbers implicit surfaces' vertices and places their triangles
//! (src/render/implicit.rs).
//!
//! Oracle: the counts and numbers it gives, against the CPU's, in
//! tests/radiosity.rs and tests/implicit.rs.

use crate::graph::{BufferHandle, FrameGraph};
use crate::vk::bytes::of_u32;
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// Values a workgroup of scan_blocks.comp scans: its local size, which
/// scan_add.comp shares (a workgroup adds its block's predecessors' total).
const BLOCK: u32 = shaders::RADIOSITY_SCAN_BLOCKS_COMP.reflection.workgroup_size[0];
const _: () = assert!(shaders::RADIOSITY_SCAN_ADD_COMP.reflection.workgroup_size[0] == BLOCK);

pub struct PrefixSum {
    scan: Pipeline,
    add: Pipeline,
    /// The values, then each level's block totals, to one word.
    pub levels: Vec<Buffer>,
    sizes: Vec<u32>,
}

impl PrefixSum {
    /// A prefix sum of `n` values; `levels[0]` holds them.
    pub fn new(ctx: &Arc<Context>, name: &str, n: u32) -> Result<PrefixSum, crate::vk::Error> {
        let mut sizes = vec![n.max(1)];
        while *sizes.last().expect("a level") > 1 {
            sizes.push(sizes.last().expect("a level").div_ceil(BLOCK));
        }
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let levels = (sizes.iter().enumerate())
            .map(|(l, &n)| {
                Buffer::new(ctx, &format!("{name}: level {l}"), 4 * n as u64, storage, MemoryLocation::GpuOnly)
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PrefixSum {
            scan: Pipeline::compute(ctx, "prefix sum blocks", &shaders::RADIOSITY_SCAN_BLOCKS_COMP)?,
            add: Pipeline::compute(ctx, "prefix sum add", &shaders::RADIOSITY_SCAN_ADD_COMP)?,
            levels,
            sizes,
        })
    }

    /// Import the levels into `graph`; the first is the values.
    pub fn import(&self, graph: &mut FrameGraph) -> Vec<BufferHandle> {
        self.levels.iter().map(|b| graph.import_buffer(b, None, None)).collect()
    }

    /// The passes that scan `levels[0]` in place.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, levels: &[BufferHandle]) {
        let depth = levels.len() - 1;
        for l in 0..depth {
            let (values, totals, n) = (levels[l], levels[l + 1], self.sizes[l]);
            (graph.compute_pass(&format!("prefix sum: level {l} blocks"), &self.scan))
                .read_write(values)
                .write(totals)
                .constants(&of_u32(&[n, 0, 0, 0]))
                .dispatch([n, 1, 1]);
        }
        for l in (0..depth.saturating_sub(1)).rev() {
            let (values, totals, n) = (levels[l], levels[l + 1], self.sizes[l]);
            (graph.compute_pass(&format!("prefix sum: level {l} add"), &self.add))
                .read_write(values)
                .read(totals)
                .constants(&of_u32(&[n, 0, 0, 0]))
                .dispatch([n, 1, 1]);
        }
    }
}
