//! Macroelements on the GPU (lecture section 51.3, GPU preprocessing step
//! 4): every used texel gets a provisional id from its chart and its
//! checkerboard cell (`macro_keys.comp`; unused texels NONE), the (id,
//! texel) pairs are sorted by id with a bitonic network (`sort_step.comp`,
//! a frame-graph pass per step), the first pair of each run of equal ids
//! is flagged (`macro_flags.comp`), the flags are prefix-summed
//! (`prefix_sum.rs`), and each texel takes its
//! run's number (`macro_numbers.comp`): m is the last sum. Ids are ordered
//! as (chart, cell x, cell y), so the numbers are the CPU's.
//!
//! Elements keep their texel order (i = w y + x) rather than the sort's:
//! the numbering is what the form factors and A need.
//!
//! Oracle: `elements::number_macroelements`, equal number for number
//! (tests/radiosity.rs).

use super::atlas::Atlas;
use super::elements::Elements;
use super::prefix_sum::PrefixSum;
use super::BakeError;
use crate::graph::{Access, FrameGraph};
use crate::vk::bytes::{of_u32, word};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

const NONE: u32 = u32::MAX;

struct Kernels {
    keys: Pipeline,
    sort: Pipeline,
    flags: Pipeline,
    numbers: Pipeline,
}

/// Number `e`'s macroelements (cells of `macro_size` texels a side, at
/// least 1) on the GPU.
pub fn on_gpu(ctx: &Arc<Context>, atlas: &Atlas, e: &mut Elements, macro_size: u32) -> Result<(), BakeError> {
    let macro_size = macro_size.max(1);
    let texels = e.texel_element.len() as u32;
    let pairs = texels.next_power_of_two().max(2);
    let chart_of: Vec<u32> = (e.texel_element.iter())
        .map(|t| t.map_or(NONE, |i| atlas.triangles[e.elements[i as usize].triangle].chart as u32))
        .collect();
    let mut rects = Vec::with_capacity(4 * atlas.charts.len());
    let mut first_cell = 0u64;
    for c in &atlas.charts {
        let (across, down) = (c.width / macro_size + 1, c.height / macro_size + 1);
        rects.extend([c.x, c.y, down, first_cell as u32]);
        first_cell += u64::from(across) * u64::from(down);
    }
    if first_cell >= u64::from(NONE) {
        return Err(BakeError::Options(format!(
            "{first_cell} macroelement cells do not fit 32-bit ids: use larger macroelements"
        )));
    }
    let k = Kernels {
        keys: Pipeline::compute(ctx, "macroelement ids", &shaders::RADIOSITY_MACRO_KEYS_COMP)?,
        sort: Pipeline::compute(ctx, "bitonic sort step", &shaders::RADIOSITY_SORT_STEP_COMP)?,
        flags: Pipeline::compute(ctx, "first-occurrence flags", &shaders::RADIOSITY_MACRO_FLAGS_COMP)?,
        numbers: Pipeline::compute(ctx, "macroelement numbers", &shaders::RADIOSITY_MACRO_NUMBERS_COMP)?,
    };
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let chart_table = Buffer::with_data(ctx, "texel charts", storage, &of_u32(&chart_of))?;
    let rect_table = Buffer::with_data(ctx, "chart rectangles", storage, &of_u32(&rects))?;
    let device = |name: &str, words: u32| Buffer::new(ctx, name, 4 * words as u64, storage, MemoryLocation::GpuOnly);
    let pair_buffer = device("macroelement pairs", 2 * pairs)?;
    let prefix = PrefixSum::new(ctx, "macroelement flags", pairs)?;
    let host = |name: &str, words: u32| {
        let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
        Buffer::new(ctx, name, 4 * words as u64, usage, MemoryLocation::GpuToCpu)
    };
    let mut numbers = host("texel macroelements", texels.max(1))?;
    let mut count = host("macroelement count", 1)?;
    {
        let mut graph = FrameGraph::new();
        let uploaded = Some(Access::TransferDst);
        let (charts, rects) =
            (graph.import_buffer(&chart_table, uploaded, None), graph.import_buffer(&rect_table, uploaded, None));
        let pair_h = graph.import_buffer(&pair_buffer, None, None);
        let level_h = prefix.import(&mut graph);
        let numbers_h = graph.import_buffer(&numbers, None, Some(Access::HostRead));
        let count_h = graph.import_buffer(&count, None, Some(Access::HostRead));
        let k = &k;
        let sizes = [atlas.width, texels, pairs, macro_size];
        (graph.compute_pass("macroelements: provisional ids", &k.keys))
            .read(charts)
            .read(rects)
            .write(pair_h)
            .constants(&of_u32(&sizes))
            .dispatch([pairs, 1, 1]);
        let mut size = 2;
        while size <= pairs {
            let mut stride = size / 2;
            while stride > 0 {
                (graph.compute_pass(&format!("macroelements: sort {size}/{stride}"), &k.sort))
                    .read_write(pair_h)
                    .constants(&of_u32(&[size, stride, pairs / 2, 0]))
                    .dispatch([pairs / 2, 1, 1]);
                stride /= 2;
            }
            size *= 2;
        }
        let flags_h = level_h[0];
        (graph.compute_pass("macroelements: first occurrences", &k.flags))
            .read(pair_h)
            .write(flags_h)
            .constants(&of_u32(&[pairs, 0, 0, 0]))
            .dispatch([pairs, 1, 1]);
        prefix.declare(&mut graph, &level_h);
        graph.fill_buffer("macroelements: clear numbers", numbers_h, NONE);
        (graph.compute_pass("macroelements: numbers", &k.numbers))
            .read(pair_h)
            .read(flags_h)
            .write(numbers_h)
            .write(count_h)
            .constants(&of_u32(&[pairs, 0, 0, 0]))
            .dispatch([pairs, 1, 1]);
        graph.execute(ctx)?;
    }
    let numbers = numbers.read()?;
    for x in &mut e.elements {
        x.macroelement = word(&numbers, (x.y * atlas.width + x.x) as usize) as usize;
    }
    e.macroelements = word(&count.read()?, 0) as usize;
    Ok(())
}
