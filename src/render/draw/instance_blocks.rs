//! The instance blocks on the GPU (`instances.rs` lays them out): a still
//! scene's uploaded once into device-local memory; an animated scene's
//! (`scene::animation`) host-visible, in [`COPIES`] copies that take turns,
//! so a pose written for the next frame never touches the copy a frame
//! still in flight reads. Each copy keeps which of its blocks are behind
//! the latest transforms, and a rewrite brings only those up to date.
//!
//! Oracle: tests/animation.rs (a pose set on the renderer draws the object
//! where the CPU reference draws it posed; the viewer plays the animated
//! cube with zero validation messages, its frames moving while it plays and
//! still while paused).

use super::super::instances::{block_records, INSTANCES_PER_BLOCK};
use super::super::Error;
use super::INSTANCE_SET;
use crate::graph::{Access, BufferHandle, FrameGraph};
use crate::vk::bytes::of_f32;
use crate::vk::descriptors::{Descriptor, DescriptorSet};
use crate::vk::pipeline::PipelineLayout;
use crate::vk::{Buffer, Context};
use ash::vk;
use glam::Mat4;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// Copies of an animated scene's blocks: one more than a frame in flight
/// may read while the next is recorded (the viewer keeps two frames in
/// flight and waits for the older before recording).
pub const COPIES: usize = 2;

pub struct InstanceBlocks {
    /// Per copy, its blocks and their sets (one copy for a still scene).
    copies: Vec<Vec<(Buffer, DescriptorSet)>>,
    /// The copy frames are drawn from.
    current: usize,
    /// Per slot, its transform and object.
    slots: Vec<(Mat4, usize)>,
    /// Per object, its slot.
    object_slots: Vec<usize>,
    /// Per copy and block: written before the latest transforms changed.
    stale: Vec<Vec<bool>>,
}

impl InstanceBlocks {
    /// The blocks of `slots` (transform and object, in slot order), bound
    /// with the clip planes' block; host-visible copies when `animated`.
    pub fn new(
        ctx: &Arc<Context>,
        name: &str,
        layout: &PipelineLayout,
        clip: &Buffer,
        slots: Vec<(Mat4, usize)>,
        animated: bool,
    ) -> Result<InstanceBlocks, Error> {
        let usage = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let mut copies = Vec::new();
        for copy in 0..if animated { COPIES } else { 1 } {
            let mut blocks = Vec::new();
            for (i, chunk) in slots.chunks(INSTANCES_PER_BLOCK).enumerate() {
                let name = if animated {
                    format!("{name} instances {i} (copy {copy})")
                } else {
                    format!("{name} instances {i}")
                };
                let records = of_f32(&block_records(chunk));
                let buffer = if animated {
                    let mut b = Buffer::new(ctx, &name, records.len() as u64, usage, MemoryLocation::CpuToGpu)?;
                    b.write(&records)?;
                    b
                } else {
                    Buffer::with_data(ctx, &name, usage, &records)?
                };
                let set = DescriptorSet::new(ctx, &name, layout, INSTANCE_SET)?;
                set.write(0, Descriptor::Buffer(buffer.raw))?;
                set.write(1, Descriptor::Buffer(clip.raw))?;
                blocks.push((buffer, set));
            }
            copies.push(blocks);
        }
        let mut object_slots = vec![0; slots.len()];
        for (slot, &(_, object)) in slots.iter().enumerate() {
            object_slots[object] = slot;
        }
        let stale = vec![vec![false; copies[0].len()]; copies.len()];
        Ok(InstanceBlocks { copies, current: 0, slots, object_slots, stale })
    }

    /// The set of block `block` in the copy frames are drawn from.
    pub fn set(&self, block: usize) -> &DescriptorSet {
        &self.copies[self.current][block].1
    }

    /// The current copy's blocks, imported into `graph`: uploaded by a
    /// transfer, or written by the host.
    pub fn import(&self, graph: &mut FrameGraph<'_>) -> Vec<BufferHandle> {
        let initial = if self.copies.len() > 1 { Access::HostWrite } else { Access::TransferDst };
        self.copies[self.current].iter().map(|(b, _)| graph.import_buffer(b, Some(initial), None)).collect()
    }

    /// Give the objects of `transforms` their new transforms, written into
    /// the next copy, which frames are drawn from from now on. The caller
    /// has waited for the frame before the last one drawn (no frame in
    /// flight reads that copy). An error for a still scene's blocks.
    pub fn set_transforms(&mut self, transforms: &[(usize, Mat4)]) -> Result<(), Error> {
        if self.copies.len() == 1 {
            return Err(Error::Options("the scene has no animation: its instance blocks are not writable".into()));
        }
        for &(object, m) in transforms {
            let slot = self.object_slots[object];
            if self.slots[slot].0 != m {
                self.slots[slot].0 = m;
                for copy in &mut self.stale {
                    copy[slot / INSTANCES_PER_BLOCK] = true;
                }
            }
        }
        let next = (self.current + 1) % self.copies.len();
        for (block, (buffer, _)) in self.copies[next].iter_mut().enumerate() {
            if std::mem::take(&mut self.stale[next][block]) {
                let chunk = self.slots.chunks(INSTANCES_PER_BLOCK).nth(block).expect("a block per chunk");
                buffer.write(&of_f32(&block_records(chunk)))?;
            }
        }
        self.current = next;
        Ok(())
    }
}
