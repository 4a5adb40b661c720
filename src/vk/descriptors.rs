//! Descriptor sets, allocated and written against a pipeline layout's
//! reflected bindings (`pipeline.rs`), each write checked against the
//! binding it lands on: sets of their own pool (written once, like a
//! scene's lights), and an arena of per-frame sets that a steady frame
//! reuses instead of allocating (`graph/execute.rs`).
//! Oracle: the validation layer in every GPU test, and tests/graph_gpu.rs
//! (a steady frame allocates nothing).

use super::pipeline::{LayoutBinding, PipelineLayout};
use super::reflect::DescriptorKind;
use super::{Context, Error};
use ash::vk;
use std::collections::HashMap;
use std::sync::Arc;

/// A descriptor set, with the reflected bindings its writes are checked
/// against. Made with [`DescriptorSet::new`] it owns a pool of its own (a
/// set written once, like a scene's lights); made by a [`DescriptorArena`]
/// it is valid until the arena is recycled (per-frame sets).
pub struct DescriptorSet {
    ctx: Arc<Context>,
    own_pool: Option<vk::DescriptorPool>,
    pub raw: vk::DescriptorSet,
    bindings: Vec<LayoutBinding>,
    name: String,
}

/// A resource to write into a descriptor binding.
pub enum Descriptor {
    Buffer(vk::Buffer),
    Image(vk::ImageView, vk::ImageLayout),
    Sampler(vk::Sampler),
}

fn set_layout(layout: &PipelineLayout, set: u32) -> Result<(vk::DescriptorSetLayout, Vec<LayoutBinding>), Error> {
    let bindings: Vec<LayoutBinding> = layout.bindings.values().filter(|b| b.binding.set == set).copied().collect();
    let raw = *layout
        .set_layouts
        .get(set as usize)
        .ok_or_else(|| Error::Mismatch(format!("{} has no descriptor set {set}", layout.name)))?;
    Ok((raw, bindings))
}

fn allocate_from(
    ctx: &Context,
    pool: vk::DescriptorPool,
    layout: vk::DescriptorSetLayout,
) -> Result<vk::DescriptorSet, vk::Result> {
    let layouts = [layout];
    let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
    unsafe { ctx.device.allocate_descriptor_sets(&alloc) }.map(|s| s[0])
}

impl DescriptorSet {
    pub fn new(ctx: &Arc<Context>, name: &str, layout: &PipelineLayout, set: u32) -> Result<DescriptorSet, Error> {
        let (set_layout, bindings) = set_layout(layout, set)?;
        let sizes: Vec<_> = bindings
            .iter()
            .map(|b| vk::DescriptorPoolSize::default().ty(b.binding.kind.vk()).descriptor_count(b.binding.count))
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
        let pool =
            unsafe { ctx.device.create_descriptor_pool(&info, None) }.map_err(Error::vk("vkCreateDescriptorPool"))?;
        ctx.created(pool, name);
        let raw = match allocate_from(ctx, pool, set_layout) {
            Ok(s) => s,
            Err(e) => {
                unsafe { ctx.device.destroy_descriptor_pool(pool, None) };
                return Err(Error::vk("vkAllocateDescriptorSets")(e));
            }
        };
        ctx.created(raw, name);
        Ok(DescriptorSet { ctx: ctx.clone(), own_pool: Some(pool), raw, bindings, name: name.into() })
    }

    /// Write one binding, checking it against the reflection.
    pub fn write(&self, binding: u32, what: Descriptor) -> Result<(), Error> {
        let b = self
            .bindings
            .iter()
            .find(|b| b.binding.binding == binding)
            .ok_or_else(|| Error::Mismatch(format!("{}: the shaders declare no binding {binding}", self.name)))?;
        let kind = b.binding.kind;
        let ok = matches!(
            (&what, kind),
            (Descriptor::Buffer(_), DescriptorKind::UniformBuffer | DescriptorKind::StorageBuffer)
                | (Descriptor::Image(..), DescriptorKind::SampledImage | DescriptorKind::StorageImage)
                | (Descriptor::Sampler(_), DescriptorKind::Sampler)
        );
        if !ok {
            return Err(Error::Mismatch(format!(
                "{}: binding {binding} ({}) is a {kind:?}",
                self.name, b.binding.name
            )));
        }
        let buffers;
        let images;
        let mut write =
            vk::WriteDescriptorSet::default().dst_set(self.raw).dst_binding(binding).descriptor_type(kind.vk());
        match what {
            Descriptor::Buffer(buffer) => {
                buffers = [vk::DescriptorBufferInfo::default().buffer(buffer).range(vk::WHOLE_SIZE)];
                write = write.buffer_info(&buffers);
            }
            Descriptor::Image(view, layout) => {
                images = [vk::DescriptorImageInfo::default().image_view(view).image_layout(layout)];
                write = write.image_info(&images);
            }
            Descriptor::Sampler(sampler) => {
                images = [vk::DescriptorImageInfo::default().sampler(sampler)];
                write = write.image_info(&images);
            }
        }
        unsafe { self.ctx.device.update_descriptor_sets(&[write], &[]) };
        Ok(())
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        if let Some(pool) = self.own_pool {
            unsafe { self.ctx.device.destroy_descriptor_pool(pool, None) };
        }
    }
}

/// Descriptor sets for one frame at a time. The frame that holds the arena
/// is handed sets; once the GPU has finished with that frame,
/// [`DescriptorArena::recycle`] makes them available again, so a frame
/// that asks for the same sets as the one before (same pipeline layouts,
/// same set numbers, in the same order) is handed the very same sets and
/// allocates nothing: it only rewrites them. A frame that leaves some sets
/// unused resets the pools instead (sets of a layout since destroyed go
/// with them) and the next frame allocates from the same pools again.
/// Grows by whole pools; pools are destroyed only with the arena.
pub struct DescriptorArena {
    ctx: Arc<Context>,
    pools: Vec<vk::DescriptorPool>,
    /// The sets allocated since the last reset, by (layout id, set
    /// number), in the order they were first handed out, with their names.
    sets: HashMap<(u64, u32), Vec<(vk::DescriptorSet, String)>>,
    /// Per key: how many of its sets the current frame has been handed.
    handed: HashMap<(u64, u32), usize>,
}

/// Sets and descriptors of each kind per pool.
const ARENA_POOL_SETS: u32 = 64;

impl DescriptorArena {
    pub fn new(ctx: &Arc<Context>) -> DescriptorArena {
        DescriptorArena { ctx: ctx.clone(), pools: Vec::new(), sets: HashMap::new(), handed: HashMap::new() }
    }

    fn grow(&mut self) -> Result<vk::DescriptorPool, Error> {
        let kinds = [
            DescriptorKind::UniformBuffer,
            DescriptorKind::StorageBuffer,
            DescriptorKind::SampledImage,
            DescriptorKind::StorageImage,
            DescriptorKind::Sampler,
        ];
        let sizes: Vec<_> = kinds
            .iter()
            .map(|k| vk::DescriptorPoolSize::default().ty(k.vk()).descriptor_count(4 * ARENA_POOL_SETS))
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(ARENA_POOL_SETS).pool_sizes(&sizes);
        let pool = unsafe { self.ctx.device.create_descriptor_pool(&info, None) }
            .map_err(Error::vk("vkCreateDescriptorPool"))?;
        self.ctx.created(pool, "frame descriptor arena");
        self.pools.push(pool);
        Ok(pool)
    }

    /// A fresh set from the pools (trying each, then a new one).
    fn allocate_new(&mut self, layout: vk::DescriptorSetLayout) -> Result<vk::DescriptorSet, Error> {
        for &pool in &self.pools {
            match allocate_from(&self.ctx, pool, layout) {
                Ok(s) => return Ok(s),
                Err(vk::Result::ERROR_OUT_OF_POOL_MEMORY | vk::Result::ERROR_FRAGMENTED_POOL) => {}
                Err(e) => return Err(Error::vk("vkAllocateDescriptorSets")(e)),
            }
        }
        let pool = self.grow()?;
        allocate_from(&self.ctx, pool, layout).map_err(Error::vk("vkAllocateDescriptorSets"))
    }

    /// A set of `layout`'s set number `set`, valid until the arena is
    /// recycled: a set an earlier frame was handed at this point, or a new
    /// one.
    pub fn allocate(&mut self, name: &str, layout: &PipelineLayout, set: u32) -> Result<DescriptorSet, Error> {
        let (set_layout, bindings) = set_layout(layout, set)?;
        let key = (layout.id, set);
        let n = *self.handed.get(&key).unwrap_or(&0);
        let kept = self.sets.get(&key).map_or(0, Vec::len);
        let raw = if n < kept {
            let (raw, kept_name) = &mut self.sets.get_mut(&key).expect("counted above")[n];
            if kept_name != name {
                self.ctx.name(*raw, name);
                *kept_name = name.into();
            }
            *raw
        } else {
            let raw = self.allocate_new(set_layout)?;
            self.ctx.created(raw, name);
            self.sets.entry(key).or_default().push((raw, name.into()));
            raw
        };
        self.handed.insert(key, n + 1);
        Ok(DescriptorSet { ctx: self.ctx.clone(), own_pool: None, raw, bindings, name: name.into() })
    }

    /// Make the sets available to the next frame. The GPU must have
    /// finished with every command buffer that used them.
    pub fn recycle(&mut self) -> Result<(), Error> {
        let all_used = self.sets.iter().all(|(key, sets)| self.handed.get(key) == Some(&sets.len()));
        if !all_used {
            for &p in &self.pools {
                unsafe { self.ctx.device.reset_descriptor_pool(p, vk::DescriptorPoolResetFlags::empty()) }
                    .map_err(Error::vk("vkResetDescriptorPool"))?;
            }
            self.sets.clear();
        }
        self.handed.clear();
        Ok(())
    }
}

impl Drop for DescriptorArena {
    fn drop(&mut self) {
        for &p in &self.pools {
            unsafe { self.ctx.device.destroy_descriptor_pool(p, None) };
        }
    }
}
