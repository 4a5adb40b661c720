//! Executing a compiled frame graph on the GPU: the transients' memory
//! requirements (queried from their create infos, no object made) feed the
//! compiler's aliasing; each memory slot, with its members bound into it,
//! is leased from the [`TransientCache`] (`cache.rs`) or made; then every
//! pass is recorded with its barrier batch, a debug label, a timestamp pair
//! and, for raster passes, dynamic rendering over its attachments. One
//! submission, waited for; the report gives each pass's GPU time
//! (timestamps) and CPU recording time, and the Vulkan objects created and
//! allocations made meanwhile.

use super::cache::{Lease, SlotKey, Transient, TransientCache};
use super::compile::{compile, Barrier, Compiled, MemoryNeeds};
use super::{Access, FrameGraph, Load, PassKind, RawResource, ResourceKind};
use crate::vk::commands::Commands;
use crate::vk::descriptors::{DescriptorArena, DescriptorSet};
use crate::vk::memory::aspect_of;
use crate::vk::pipeline::PipelineLayout;
use crate::vk::timestamps::Timestamps;
use crate::vk::{Buffer, Context, Counts, Error, Image, ImageDesc};
use ash::vk;
use std::cell::RefCell;
use std::ffi::CString;
use std::fmt;
use std::sync::Arc;
use std::time::Instant;

/// The Vulkan handles of a graph's resources while its passes record.
pub struct Resources {
    device: ash::Device,
    entries: Vec<Option<Entry>>,
    descriptors: RefCell<DescriptorArena>,
}

#[derive(Clone, Copy)]
enum Entry {
    Image { image: vk::Image, view: vk::ImageView, sampled_view: vk::ImageView, extent: vk::Extent2D },
    Buffer(vk::Buffer),
}

impl Resources {
    /// The device, to record commands with.
    pub fn device(&self) -> &ash::Device {
        &self.device
    }

    /// A descriptor set for this frame only: it is valid until the frame's
    /// recording is dropped, after the GPU has finished with it, so a pass
    /// never rewrites a set an earlier frame in flight still reads (a later
    /// frame may be handed the same set again, to rewrite).
    pub fn descriptor_set(&self, name: &str, layout: &PipelineLayout, set: u32) -> Result<DescriptorSet, Error> {
        self.descriptors.borrow_mut().allocate(name, layout, set)
    }

    /// (image, view, extent) of an image in use; a handle of a culled
    /// pass's image, or of a buffer, is a bug in the pass.
    fn image_entry(&self, h: super::ImageHandle) -> (vk::Image, vk::ImageView, vk::ImageView, vk::Extent2D) {
        match self.entries[h.0 .0] {
            Some(Entry::Image { image, view, sampled_view, extent }) => (image, view, sampled_view, extent),
            _ => panic!("image handle {h:?} has no image in this frame (was its pass culled?)"),
        }
    }

    pub fn image(&self, h: super::ImageHandle) -> vk::Image {
        self.image_entry(h).0
    }

    /// The view attachments use (every aspect).
    pub fn view(&self, h: super::ImageHandle) -> vk::ImageView {
        self.image_entry(h).1
    }

    /// The view shaders sample (a depth-stencil image's depth alone).
    pub fn sampled_view(&self, h: super::ImageHandle) -> vk::ImageView {
        self.image_entry(h).2
    }

    pub fn extent(&self, h: super::ImageHandle) -> vk::Extent2D {
        self.image_entry(h).3
    }

    pub fn buffer(&self, h: super::BufferHandle) -> vk::Buffer {
        match self.entries[h.0 .0] {
            Some(Entry::Buffer(b)) => b,
            _ => panic!("buffer handle {:?} has no buffer", h),
        }
    }
}

/// One pass's times.
#[derive(Debug, Clone)]
pub struct PassTiming {
    pub name: String,
    pub gpu_ms: f64,
    pub cpu_record_ms: f64,
}

/// The per-pass report of one execution.
#[derive(Debug, Clone, Default)]
pub struct Timings {
    pub passes: Vec<PassTiming>,
    /// How many transient memory blocks the frame used, and for how many
    /// transients.
    pub memory_blocks: usize,
    pub transients: usize,
    /// Vulkan objects created and memory allocations made while the frame
    /// was recorded ([`FrameGraph::execute`]: also its command pool and
    /// query pool): 0 and 0 for a steady frame with a warm cache.
    pub objects_created: u64,
    pub allocations: u64,
}

impl fmt::Display for Timings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let w = self.passes.iter().map(|p| p.name.len()).max().unwrap_or(4).max(5);
        writeln!(f, "{:<w$}  {:>9}  {:>14}", "pass", "GPU ms", "CPU record ms")?;
        for p in &self.passes {
            writeln!(f, "{:<w$}  {:>9.3}  {:>14.3}", p.name, p.gpu_ms, p.cpu_record_ms)?;
        }
        let gpu: f64 = self.passes.iter().map(|p| p.gpu_ms).sum();
        let cpu: f64 = self.passes.iter().map(|p| p.cpu_record_ms).sum();
        writeln!(f, "{:<w$}  {:>9.3}  {:>14.3}", "total", gpu, cpu)?;
        write!(
            f,
            "created during the frame: {} Vulkan objects, {} memory allocations",
            self.objects_created, self.allocations
        )
    }
}

fn needs_of(req: vk::MemoryRequirements) -> MemoryNeeds {
    MemoryNeeds { size: req.size, alignment: req.alignment, type_bits: req.memory_type_bits }
}

impl<'a> FrameGraph<'a> {
    /// Compile against the device's memory requirements (for `umbra graph`
    /// too); creates nothing.
    pub fn compile_for(&self, ctx: &Arc<Context>) -> Result<Compiled, Error> {
        compile(&self.resources, &self.passes, &mut |_, decl, usage| {
            needs_of(match &decl.kind {
                ResourceKind::Image(desc) => Image::requirements_of(ctx, desc, usage.image),
                ResourceKind::Buffer { size } => Buffer::requirements_of(ctx, *size, usage.buffer),
            })
        })
        .map_err(|e| Error::Mismatch(format!("frame graph: {e}")))
    }

    /// Compile, record, submit and wait, with transients that live only
    /// for this call. Returns the per-pass timings.
    pub fn execute(self, ctx: &Arc<Context>) -> Result<Timings, Error> {
        self.execute_in(ctx, &TransientCache::new(ctx))
    }

    /// [`FrameGraph::execute`] with transients and descriptor sets from
    /// `cache`, which keeps them for the next call.
    pub fn execute_in(self, ctx: &Arc<Context>, cache: &TransientCache) -> Result<Timings, Error> {
        let before = ctx.counters();
        let commands = Commands::new(ctx, "frame graph")?;
        let cmd = commands.begin()?;
        let mut timestamps = None;
        let recording = self.record(ctx, cache, cmd, &mut timestamps)?;
        commands.submit_and_wait()?;
        let mut timings = recording.timings(timestamps.as_ref().expect("record creates the pool"))?;
        let created = ctx.counters().since(before);
        (timings.objects_created, timings.allocations) = (created.objects_created, created.allocations);
        Ok(timings)
    }

    /// Compile and record into `cmd` (begun, not ended), with timestamps in
    /// `timestamps`, replaced by a larger pool when it is too small, and
    /// transients and descriptor sets leased from `cache`. The returned
    /// recording holds the lease: keep it until the GPU has finished, then
    /// read its timings and drop it, which gives the lease back.
    pub fn record(
        mut self,
        ctx: &Arc<Context>,
        cache: &TransientCache,
        cmd: vk::CommandBuffer,
        timestamps: &mut Option<Timestamps>,
    ) -> Result<Recording, Error> {
        let before = ctx.counters();
        let compiled = self.compile_for(ctx)?;
        let mut lease = cache.lease();
        for (i, slot) in compiled.slots.iter().enumerate() {
            lease.add_block(i, slot, SlotKey::of(slot, &self.resources, &compiled.usage))?;
        }
        let mut entries: Vec<Option<Entry>> = self
            .resources
            .iter()
            .map(|decl| {
                let imported = decl.imported.as_ref()?;
                Some(match imported.raw {
                    RawResource::Image { image, view } => {
                        let extent = match &decl.kind {
                            ResourceKind::Image(d) => d.extent(),
                            ResourceKind::Buffer { .. } => vk::Extent2D::default(),
                        };
                        Entry::Image { image, view, sampled_view: view, extent }
                    }
                    RawResource::Buffer(b) => Entry::Buffer(b),
                })
            })
            .collect();
        for (slot, (_, block)) in compiled.slots.iter().zip(&lease.blocks) {
            for (r, object) in slot.members.iter().zip(&block.objects) {
                entries[r.0] = Some(match object {
                    Transient::Image(i) => Entry::Image {
                        image: i.raw,
                        view: i.view,
                        sampled_view: i.sampled_view,
                        extent: i.desc.extent(),
                    },
                    Transient::Buffer(b) => Entry::Buffer(b.raw),
                });
            }
        }
        let arena = lease.arena.take().expect("a lease starts with an arena");
        let resources = Resources { device: ctx.device.clone(), descriptors: RefCell::new(arena), entries };

        let queries = 2 * compiled.order.len() as u32;
        if timestamps.as_ref().is_none_or(|t| t.count < queries) {
            *timestamps = Some(Timestamps::new(ctx, "pass timestamps", queries)?);
        }
        let timestamps = timestamps.as_ref().expect("just made");
        timestamps.reset(cmd);
        let mut cpu_ms = Vec::with_capacity(compiled.order.len());
        for (pos, &p) in compiled.order.iter().enumerate() {
            let start = Instant::now();
            let pass = &self.passes[p];
            let label = CString::new(pass.name.replace('\0', " ")).unwrap_or_default();
            if let Some(d) = &ctx.debug_device {
                let info = vk::DebugUtilsLabelEXT::default().label_name(&label);
                unsafe { d.cmd_begin_debug_utils_label(cmd, &info) };
            }
            timestamps.write(cmd, vk::PipelineStageFlags2::TOP_OF_PIPE, 2 * pos as u32);
            record_barriers(ctx, cmd, &self.resources, &resources, &compiled.barriers[pos]);
            let record = self.records[p].take();
            if pass.kind == PassKind::Raster {
                begin_rendering(ctx, cmd, pass, &self.resources, &resources)?;
            }
            if let Some(record) = record {
                record(cmd, &resources);
            }
            if pass.kind == PassKind::Raster {
                unsafe { ctx.device.cmd_end_rendering(cmd) };
            }
            timestamps.write(cmd, vk::PipelineStageFlags2::BOTTOM_OF_PIPE, 2 * pos as u32 + 1);
            if let Some(d) = &ctx.debug_device {
                unsafe { d.cmd_end_debug_utils_label(cmd) };
            }
            cpu_ms.push(start.elapsed().as_secs_f64() * 1e3);
        }
        record_barriers(ctx, cmd, &self.resources, &resources, &compiled.final_barriers);
        lease.arena = Some(resources.descriptors.into_inner());
        Ok(Recording {
            names: compiled.order.iter().map(|&p| self.passes[p].name.clone()).collect(),
            cpu_ms,
            memory_blocks: compiled.slots.len(),
            transient_count: compiled.slots.iter().map(|s| s.members.len()).sum(),
            created: ctx.counters().since(before),
            _lease: lease,
        })
    }
}

/// A recorded frame: holds its transients and descriptor sets until
/// dropped (after the GPU is done with them), which gives them back to the
/// cache, and reads its timings back.
pub struct Recording {
    names: Vec<String>,
    cpu_ms: Vec<f64>,
    memory_blocks: usize,
    transient_count: usize,
    /// During [`FrameGraph::record`].
    created: Counts,
    _lease: Lease,
}

impl Recording {
    /// The per-pass report; the submission must have completed.
    pub fn timings(&self, timestamps: &Timestamps) -> Result<Timings, Error> {
        let ns = timestamps.read_ns(2 * self.names.len() as u32)?;
        let passes = self
            .names
            .iter()
            .enumerate()
            .map(|(pos, name)| PassTiming {
                name: name.clone(),
                gpu_ms: (ns[2 * pos + 1] - ns[2 * pos]) / 1e6,
                cpu_record_ms: self.cpu_ms[pos],
            })
            .collect();
        Ok(Timings {
            passes,
            memory_blocks: self.memory_blocks,
            transients: self.transient_count,
            objects_created: self.created.objects_created,
            allocations: self.created.allocations,
        })
    }
}

/// One `vkCmdPipelineBarrier2` for a batch.
fn record_barriers(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    decls: &[super::ResourceDecl],
    resources: &Resources,
    batch: &[Barrier],
) {
    if batch.is_empty() {
        return;
    }
    let mut images = Vec::new();
    let mut buffers = Vec::new();
    for b in batch {
        match (resources.entries[b.resource.0], &decls[b.resource.0].kind) {
            (Some(Entry::Image { image, .. }), ResourceKind::Image(desc)) => images.push(
                vk::ImageMemoryBarrier2::default()
                    .src_stage_mask(b.src_stage)
                    .src_access_mask(b.src_access)
                    .dst_stage_mask(b.dst_stage)
                    .dst_access_mask(b.dst_access)
                    .old_layout(b.old_layout)
                    .new_layout(b.new_layout)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .image(image)
                    .subresource_range(desc.full_range()),
            ),
            (Some(Entry::Buffer(buffer)), _) => buffers.push(
                vk::BufferMemoryBarrier2::default()
                    .src_stage_mask(b.src_stage)
                    .src_access_mask(b.src_access)
                    .dst_stage_mask(b.dst_stage)
                    .dst_access_mask(b.dst_access)
                    .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
                    .buffer(buffer)
                    .size(vk::WHOLE_SIZE),
            ),
            _ => unreachable!("barriers are placed only on resources in use"),
        }
    }
    let info = vk::DependencyInfo::default().image_memory_barriers(&images).buffer_memory_barriers(&buffers);
    unsafe { ctx.device.cmd_pipeline_barrier2(cmd, &info) };
}

fn begin_rendering(
    ctx: &Context,
    cmd: vk::CommandBuffer,
    pass: &super::PassDecl,
    decls: &[super::ResourceDecl],
    resources: &Resources,
) -> Result<(), Error> {
    let mut colors = Vec::new();
    let mut depth = None;
    let mut extent = None;
    for at in &pass.attachments {
        let desc: &ImageDesc = match &decls[at.resource.0].kind {
            ResourceKind::Image(d) => d,
            ResourceKind::Buffer { .. } => unreachable!("attachments are images"),
        };
        let access = pass.accesses.iter().find(|(r, _)| *r == at.resource).map(|(_, a)| *a).expect("declared");
        let (load_op, clear) = match at.load {
            Load::Clear(c) => {
                (vk::AttachmentLoadOp::CLEAR, vk::ClearValue { color: vk::ClearColorValue { float32: c } })
            }
            Load::ClearDepth(d) => (
                vk::AttachmentLoadOp::CLEAR,
                vk::ClearValue { depth_stencil: vk::ClearDepthStencilValue { depth: d, stencil: 0 } },
            ),
            Load::Keep => (vk::AttachmentLoadOp::LOAD, vk::ClearValue::default()),
            Load::DontCare => (vk::AttachmentLoadOp::DONT_CARE, vk::ClearValue::default()),
        };
        let store_op = if access.info().writes { vk::AttachmentStoreOp::STORE } else { vk::AttachmentStoreOp::NONE };
        let mut info = vk::RenderingAttachmentInfo::default()
            .image_view(resources.view(super::ImageHandle(at.resource)))
            .image_layout(access.info().layout)
            .load_op(load_op)
            .store_op(store_op)
            .clear_value(clear);
        let aspect = aspect_of(desc.format);
        if let Some(&(_, into)) = pass.resolves.iter().find(|(from, _)| *from == at.resource) {
            let (mode, kind) = if aspect.contains(vk::ImageAspectFlags::DEPTH) {
                (vk::ResolveModeFlags::SAMPLE_ZERO, Access::DepthResolve)
            } else {
                (vk::ResolveModeFlags::AVERAGE, Access::ColorResolve)
            };
            info = info
                .resolve_mode(mode)
                .resolve_image_view(resources.view(super::ImageHandle(into)))
                .resolve_image_layout(kind.info().layout);
        }
        match extent {
            None => extent = Some(desc.extent()),
            Some(e) if e != desc.extent() => {
                return Err(Error::Mismatch(format!("pass `{}`: attachments differ in size", pass.name)))
            }
            _ => {}
        }
        if aspect.contains(vk::ImageAspectFlags::DEPTH) {
            depth = Some((info, aspect.contains(vk::ImageAspectFlags::STENCIL)));
        } else {
            colors.push(info);
        }
    }
    let extent = extent.ok_or_else(|| Error::Mismatch(format!("raster pass `{}` has no attachments", pass.name)))?;
    let area = vk::Rect2D { offset: vk::Offset2D::default(), extent };
    let mut rendering = vk::RenderingInfo::default().render_area(area).layer_count(1).color_attachments(&colors);
    if let Some((d, has_stencil)) = depth.as_ref() {
        rendering = rendering.depth_attachment(d);
        if *has_stencil {
            // The same image and view, loaded and stored alike.
            rendering = rendering.stencil_attachment(d);
        }
    }
    unsafe {
        ctx.device.cmd_begin_rendering(cmd, &rendering);
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        ctx.device.cmd_set_viewport(cmd, 0, &[viewport]);
        ctx.device.cmd_set_scissor(cmd, 0, &[area]);
    }
    Ok(())
}
