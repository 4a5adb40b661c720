//! The transient cache: the images, buffers and memory that a frame graph's
//! transients live in, and the frames' descriptor arenas, kept across
//! frames and found again by what they are, so that a steady frame creates
//! no Vulkan object and makes no allocation.
//!
//! The unit kept is a memory slot as the compiler's aliasing made it (a
//! [`Block`]): one allocation with the objects bound into it, since an
//! object cannot be bound again. Its key is its members' descriptions in
//! slot order: name, image description or buffer size, and usage flags.
//! The memory needs follow from those, so blocks of equal keys are
//! interchangeable and aliasing stays what the compiler decided.
//!
//! Frames in flight: a recording leases the blocks and the arena it uses,
//! and nothing leased is handed to another frame. The lease returns to the
//! cache when the [`Recording`](super::Recording) that holds it drops,
//! which by the recording's contract is after the GPU has finished the
//! frame; so two frames in flight hold two sets of blocks and arenas, and
//! the third frame re-uses the first's. Whatever waits on the shelf for
//! more than [`KEEP_FRAMES`] frames (after a resize or a change of
//! settings) is destroyed.
//!
//! Oracles: the unit tests below (keys and the shelf, no GPU) and
//! `tests/graph_gpu.rs` (repeated frames, two in flight, create nothing and
//! give the image an uncached render gives).

use super::compile::{Slot, Usage};
use super::{ResourceDecl, ResourceKind};
use crate::vk::descriptors::DescriptorArena;
use crate::vk::{Buffer, Context, Error, Image, ImageDesc, Memory};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::collections::HashMap;
use std::hash::Hash;
use std::sync::{Arc, Mutex, MutexGuard};

/// Frames a block or arena may wait unused before it is destroyed; more
/// than the frames a caller keeps in flight (the viewer keeps two).
pub const KEEP_FRAMES: u64 = 4;

/// What one transient is, as far as its Vulkan object is concerned.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) enum TransientDesc {
    Image { name: String, desc: ImageDesc, usage: vk::ImageUsageFlags },
    Buffer { name: String, size: u64, usage: vk::BufferUsageFlags },
}

impl TransientDesc {
    pub(crate) fn of(decl: &ResourceDecl, usage: &Usage) -> TransientDesc {
        let name = decl.name.clone();
        match &decl.kind {
            ResourceKind::Image(desc) => TransientDesc::Image { name, desc: desc.clone(), usage: usage.image },
            &ResourceKind::Buffer { size } => TransientDesc::Buffer { name, size, usage: usage.buffer },
        }
    }
}

/// A memory slot's members, in slot order: what a [`Block`] is kept by.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) struct SlotKey(Vec<TransientDesc>);

impl SlotKey {
    pub(crate) fn of(slot: &Slot, resources: &[ResourceDecl], usage: &[Usage]) -> SlotKey {
        SlotKey(slot.members.iter().map(|r| TransientDesc::of(&resources[r.0], &usage[r.0])).collect())
    }
}

pub(crate) enum Transient {
    Image(Image),
    Buffer(Buffer),
}

/// A slot's memory with its members' objects bound into it; the objects
/// come first, so they are destroyed before their memory.
pub(crate) struct Block {
    /// In the order of the key's members.
    pub(crate) objects: Vec<Transient>,
    _memory: Memory,
}

impl Block {
    /// Create the members of `key` and the memory of `slot` (the `index`th
    /// of its frame, for the memory's name), and bind them.
    fn new(ctx: &Arc<Context>, index: usize, slot: &Slot, key: &SlotKey) -> Result<Block, Error> {
        let mut objects = Vec::with_capacity(key.0.len());
        for member in &key.0 {
            objects.push(match member {
                TransientDesc::Image { name, desc, usage } => {
                    Transient::Image(Image::unbound(ctx, name, desc, *usage)?)
                }
                TransientDesc::Buffer { name, size, usage } => {
                    Transient::Buffer(Buffer::unbound(ctx, name, *size, *usage)?)
                }
            });
        }
        let names: Vec<&str> = key
            .0
            .iter()
            .map(|m| match m {
                TransientDesc::Image { name, .. } | TransientDesc::Buffer { name, .. } => name.as_str(),
            })
            .collect();
        let requirements = vk::MemoryRequirements {
            size: slot.needs.size,
            alignment: slot.needs.alignment,
            memory_type_bits: slot.needs.type_bits,
        };
        let name = format!("transient slot {index}: {}", names.join(" + "));
        let memory = Memory::new(ctx, &name, requirements, MemoryLocation::GpuOnly, slot.linear)?;
        for object in &mut objects {
            match object {
                Transient::Image(image) => image.bind(&memory)?,
                Transient::Buffer(buffer) => buffer.bind(&memory)?,
            }
        }
        Ok(Block { objects, _memory: memory })
    }
}

/// Items waiting to be re-used, each under its key with the frame that
/// last had it.
struct Shelf<K, T> {
    items: HashMap<K, Vec<(T, u64)>>,
}

impl<K: Hash + Eq, T> Shelf<K, T> {
    fn new() -> Self {
        Shelf { items: HashMap::new() }
    }

    fn take(&mut self, key: &K) -> Option<T> {
        self.items.get_mut(key)?.pop().map(|(item, _)| item)
    }

    fn put(&mut self, key: K, item: T, used_at: u64) {
        self.items.entry(key).or_default().push((item, used_at));
    }

    /// Drop what no frame has had for more than [`KEEP_FRAMES`] frames.
    fn evict(&mut self, now: u64) {
        for items in self.items.values_mut() {
            items.retain(|(_, used_at)| used_at + KEEP_FRAMES >= now);
        }
        self.items.retain(|_, items| !items.is_empty());
    }

    fn len(&self) -> usize {
        self.items.values().map(Vec::len).sum()
    }
}

struct Shared {
    /// Leases handed out so far: the frame number.
    frame: u64,
    blocks: Shelf<SlotKey, Block>,
    arenas: Shelf<(), DescriptorArena>,
}

/// Transients and descriptor arenas kept across frames; see the module
/// docs. Pass the same cache to every frame's
/// [`FrameGraph::record`](super::FrameGraph::record) or
/// [`FrameGraph::execute_in`](super::FrameGraph::execute_in), and drop it
/// with the other GPU objects, before the context.
pub struct TransientCache {
    ctx: Arc<Context>,
    shared: Arc<Mutex<Shared>>,
}

fn lock(shared: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    shared.lock().unwrap_or_else(|p| p.into_inner())
}

impl TransientCache {
    pub fn new(ctx: &Arc<Context>) -> TransientCache {
        let shared = Shared { frame: 0, blocks: Shelf::new(), arenas: Shelf::new() };
        TransientCache { ctx: ctx.clone(), shared: Arc::new(Mutex::new(shared)) }
    }

    /// Memory blocks and descriptor arenas waiting on the shelf (those
    /// leased to recordings not yet dropped are not counted).
    pub fn idle(&self) -> (usize, usize) {
        let shared = lock(&self.shared);
        (shared.blocks.len(), shared.arenas.len())
    }

    /// Start a frame: evict what waited too long and lease an arena.
    pub(crate) fn lease(&self) -> Lease {
        let mut shared = lock(&self.shared);
        shared.frame += 1;
        let frame = shared.frame;
        shared.blocks.evict(frame);
        shared.arenas.evict(frame);
        let arena = shared.arenas.take(&()).unwrap_or_else(|| DescriptorArena::new(&self.ctx));
        Lease { ctx: self.ctx.clone(), shared: self.shared.clone(), frame, blocks: Vec::new(), arena: Some(arena) }
    }
}

/// What one frame holds from the cache; given back when dropped.
pub(crate) struct Lease {
    ctx: Arc<Context>,
    shared: Arc<Mutex<Shared>>,
    frame: u64,
    /// Per slot of the frame, in slot order.
    pub(crate) blocks: Vec<(SlotKey, Block)>,
    /// Taken out while the frame's passes record.
    pub(crate) arena: Option<DescriptorArena>,
}

impl Lease {
    /// Lease a block for the frame's `index`th slot (which must be the
    /// next one), from the shelf or new.
    pub(crate) fn add_block(&mut self, index: usize, slot: &Slot, key: SlotKey) -> Result<(), Error> {
        let kept = lock(&self.shared).blocks.take(&key);
        let block = match kept {
            Some(b) => b,
            None => Block::new(&self.ctx, index, slot, &key)?,
        };
        self.blocks.push((key, block));
        Ok(())
    }
}

impl Drop for Lease {
    fn drop(&mut self) {
        let mut shared = lock(&self.shared);
        for (key, block) in self.blocks.drain(..) {
            shared.blocks.put(key, block, self.frame);
        }
        // An arena that cannot be reset is destroyed rather than kept.
        if let Some(mut arena) = self.arena.take() {
            if arena.recycle().is_ok() {
                shared.arenas.put((), arena, self.frame);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{ResourceDecl, ResourceId};
    use super::*;
    use crate::graph::compile::MemoryNeeds;

    fn image(name: &str, w: u32, format: vk::Format, usage: vk::ImageUsageFlags) -> (ResourceDecl, Usage) {
        let kind = ResourceKind::Image(ImageDesc::new(w, w, format));
        (ResourceDecl { name: name.into(), kind, imported: None }, Usage { image: usage, ..Default::default() })
    }

    fn key(members: &[(ResourceDecl, Usage)]) -> SlotKey {
        let (decls, usage): (Vec<_>, Vec<_>) = members.iter().cloned().unzip();
        let needs = MemoryNeeds { size: 1, alignment: 1, type_bits: 1 };
        let slot = Slot { needs, linear: false, members: (0..decls.len()).map(ResourceId).collect() };
        SlotKey::of(&slot, &decls, &usage)
    }

    #[test]
    fn a_slot_is_found_again_only_by_the_same_description() {
        let colour = vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::SAMPLED;
        let rgba = vk::Format::R8G8B8A8_UNORM;
        let a = image("a", 64, rgba, colour);
        let key_a = key(std::slice::from_ref(&a));
        assert_eq!(key_a, key(&[image("a", 64, rgba, colour)]));
        for other in [
            image("b", 64, rgba, colour),
            image("a", 32, rgba, colour),
            image("a", 64, vk::Format::R32G32B32A32_SFLOAT, colour),
            image("a", 64, rgba, vk::ImageUsageFlags::COLOR_ATTACHMENT),
        ] {
            assert_ne!(key_a, key(&[other]));
        }
        let mut mips = a.clone();
        if let ResourceKind::Image(d) = &mut mips.0.kind {
            *d = d.clone().with_full_mips();
        }
        assert_ne!(key_a, key(&[mips]));
        let b = image("b", 64, rgba, colour);
        assert_ne!(key(&[a.clone(), b.clone()]), key(&[b, a]), "members are bound in slot order");
    }

    #[test]
    fn a_buffer_is_kept_by_size_and_usage() {
        let buffer = |size, usage| {
            let decl = ResourceDecl { name: "b".into(), kind: ResourceKind::Buffer { size }, imported: None };
            (decl, Usage { buffer: usage, ..Default::default() })
        };
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        assert_eq!(key(&[buffer(16, storage)]), key(&[buffer(16, storage)]));
        assert_ne!(key(&[buffer(16, storage)]), key(&[buffer(32, storage)]));
        assert_ne!(key(&[buffer(16, storage)]), key(&[buffer(16, vk::BufferUsageFlags::TRANSFER_DST)]));
    }

    #[test]
    fn the_shelf_hands_each_item_out_once_and_evicts_the_unused() {
        let mut shelf: Shelf<&str, u32> = Shelf::new();
        shelf.put("k", 1, 1);
        shelf.put("k", 2, 2);
        assert_eq!(shelf.take(&"other"), None);
        let (first, second) = (shelf.take(&"k").unwrap(), shelf.take(&"k").unwrap());
        assert_ne!(first, second);
        assert_eq!(shelf.take(&"k"), None, "a leased item is not handed out again");
        shelf.put("k", 1, 1);
        shelf.put("k", 2, 2);
        shelf.evict(1 + KEEP_FRAMES);
        assert_eq!(shelf.len(), 2, "both were used within KEEP_FRAMES frames");
        shelf.evict(2 + KEEP_FRAMES);
        assert_eq!((shelf.len(), shelf.take(&"k")), (1, Some(2)));
    }
}
