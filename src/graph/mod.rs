//! The frame graph (DESIGN.md, "The frame graph").
//!
//! A frame is declared as passes, each saying what it reads and writes as an
//! [`Access`] kind, and recording its commands in a closure. [`compile`]
//! orders the passes by their dependencies, culls those that reach no output,
//! reports a read of something nothing wrote, computes lifetimes, aliases
//! transient memory whose lifetimes do not overlap, and derives every barrier
//! and layout transition from the access table, one batch per pass boundary.
//! [`execute`] leases the transients from a [`TransientCache`] (`cache`:
//! kept across frames, so a steady frame creates nothing), records the
//! passes with dynamic rendering, a debug label and a timestamp pair each,
//! submits, and reports per-pass GPU and CPU times and the Vulkan objects
//! and allocations the frame made. [`dot`] writes the compiled graph for
//! Graphviz. A pass binds its shaders' resources in declared order
//! ([`bindings`]); a compute pass is one chain ([`compute`]).
//!
//! Oracles: the compiler's, the binding checks' and the cache's unit tests
//! (no GPU) in `compile/` (order, aliasing, barriers), `bindings.rs` and `cache.rs`, and the GPU
//! aliasing and steady-frame tests in `tests/graph_gpu.rs`.

pub mod access;
pub mod bindings;
pub mod cache;
pub mod compile;
pub mod compute;
pub mod dot;
pub mod execute;

pub use access::{Access, AccessInfo};
pub use bindings::{Bind, BindingError, Bindings, Bound, Use};
pub use cache::TransientCache;
pub use compile::{compile, Barrier, CompileError, Compiled, MemoryNeeds};
pub use compute::ComputePass;
pub use execute::{PassTiming, Recording, Resources, Timings};

use crate::vk::{Buffer, Image, ImageDesc};
use ash::vk;

/// Index of a resource in its graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ResourceId(pub usize);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageHandle(pub ResourceId);

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BufferHandle(pub ResourceId);

/// Anything a pass can declare an access to.
pub trait Handle: Copy {
    fn id(self) -> ResourceId;
}
impl Handle for ImageHandle {
    fn id(self) -> ResourceId {
        self.0
    }
}
impl Handle for BufferHandle {
    fn id(self) -> ResourceId {
        self.0
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum ResourceKind {
    Image(ImageDesc),
    Buffer { size: u64 },
}

/// The Vulkan handles of an imported resource.
#[derive(Debug, Clone, Copy)]
pub enum RawResource {
    Image { image: vk::Image, view: vk::ImageView },
    Buffer(vk::Buffer),
}

/// A persistent resource the graph does not own.
#[derive(Debug, Clone)]
pub struct Imported {
    /// The access that last touched it before this graph (its layout and
    /// that its contents are defined); `None`: undefined contents.
    pub initial: Option<Access>,
    /// The access it must be ready for after the graph, if any.
    pub final_access: Option<Access>,
    /// The stages at which this submission waits for whatever last used
    /// the resource: the first barrier on it waits for them, so that a
    /// layout transition chains after that semaphore wait (a barrier from
    /// stage NONE would not). ALL_COMMANDS (the timeline semaphore's wait)
    /// for persistent images; the acquire semaphore's stage for a swapchain
    /// image; NONE for buffers, which need no transition.
    pub wait_stage: vk::PipelineStageFlags2,
    pub raw: RawResource,
}

#[derive(Debug, Clone)]
pub struct ResourceDecl {
    pub name: String,
    pub kind: ResourceKind,
    /// `None`: transient, created (and possibly aliased) by the graph.
    pub imported: Option<Imported>,
}

impl ResourceDecl {
    pub fn is_image(&self) -> bool {
        matches!(self.kind, ResourceKind::Image(_))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PassKind {
    /// Recorded inside `vkCmdBeginRendering` over its attachments.
    Raster,
    Compute,
    Transfer,
}

/// What an attachment holds when a raster pass begins.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Load {
    Clear([f32; 4]),
    ClearDepth(f32),
    /// Keep the previous contents (a read of the previous version).
    Keep,
    DontCare,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    pub resource: ResourceId,
    pub load: Load,
}

#[derive(Debug, Clone)]
pub struct PassDecl {
    pub name: String,
    pub kind: PassKind,
    pub accesses: Vec<(ResourceId, Access)>,
    pub attachments: Vec<Attachment>,
    /// Multisampled attachments resolved at the pass's end: (attachment,
    /// its single-sample target).
    pub resolves: Vec<(ResourceId, ResourceId)>,
    /// The first of its declared bindings that did not match its
    /// pipeline's reflection; the compile reports it.
    pub binding_error: Option<BindingError>,
}

impl PassDecl {
    /// Whether the pass reads the version of `r` it sees (a read access,
    /// or an attachment loaded with [`Load::Keep`]).
    pub fn reads(&self, r: ResourceId) -> bool {
        self.accesses.iter().any(|&(id, a)| id == r && a.info().reads)
            || self.attachments.iter().any(|at| at.resource == r && at.load == Load::Keep)
    }

    pub fn writes(&self, r: ResourceId) -> bool {
        self.accesses.iter().any(|&(id, a)| id == r && a.info().writes)
    }
}

pub(crate) type Record<'a> = Box<dyn FnOnce(vk::CommandBuffer, &Resources) + 'a>;

/// A frame under construction. `'a` is the lifetime of what the passes'
/// closures borrow (pipelines, meshes, descriptor sets).
#[derive(Default)]
pub struct FrameGraph<'a> {
    pub resources: Vec<ResourceDecl>,
    pub passes: Vec<PassDecl>,
    pub(crate) records: Vec<Option<Record<'a>>>,
}

impl<'a> FrameGraph<'a> {
    pub fn new() -> Self {
        FrameGraph { resources: Vec::new(), passes: Vec::new(), records: Vec::new() }
    }

    fn add_resource(&mut self, name: &str, kind: ResourceKind, imported: Option<Imported>) -> ResourceId {
        self.resources.push(ResourceDecl { name: name.into(), kind, imported });
        ResourceId(self.resources.len() - 1)
    }

    /// A transient image; its usage flags are derived from its accesses.
    pub fn create_image(&mut self, name: &str, desc: ImageDesc) -> ImageHandle {
        ImageHandle(self.add_resource(name, ResourceKind::Image(desc), None))
    }

    pub fn create_buffer(&mut self, name: &str, size: u64) -> BufferHandle {
        BufferHandle(self.add_resource(name, ResourceKind::Buffer { size }, None))
    }

    pub fn import_image(
        &mut self,
        image: &Image,
        initial: Option<Access>,
        final_access: Option<Access>,
    ) -> ImageHandle {
        let raw = RawResource::Image { image: image.raw, view: image.view };
        let wait_stage = vk::PipelineStageFlags2::ALL_COMMANDS;
        let imported = Imported { initial, final_access, wait_stage, raw };
        ImageHandle(self.add_resource(&image.name, ResourceKind::Image(image.desc.clone()), Some(imported)))
    }

    /// A swapchain image: undefined contents, presented after the graph,
    /// first used only after the acquire semaphore (waited at `wait_stage`).
    pub fn import_swapchain_image(
        &mut self,
        name: &str,
        desc: ImageDesc,
        image: vk::Image,
        view: vk::ImageView,
        wait_stage: vk::PipelineStageFlags2,
    ) -> ImageHandle {
        let raw = RawResource::Image { image, view };
        let imported = Imported { initial: None, final_access: Some(Access::Present), wait_stage, raw };
        ImageHandle(self.add_resource(name, ResourceKind::Image(desc), Some(imported)))
    }

    pub fn import_buffer(
        &mut self,
        buffer: &Buffer,
        initial: Option<Access>,
        final_access: Option<Access>,
    ) -> BufferHandle {
        let raw = RawResource::Buffer(buffer.raw);
        let imported = Imported { initial, final_access, wait_stage: vk::PipelineStageFlags2::NONE, raw };
        BufferHandle(self.add_resource(&buffer.name, ResourceKind::Buffer { size: buffer.size }, Some(imported)))
    }

    /// A transfer pass filling all of `buffer` with the word `value`.
    pub fn fill_buffer(&mut self, name: &str, buffer: BufferHandle, value: u32) {
        self.add_pass(name, |p| {
            p.write(buffer, Access::TransferDst);
            p.transfer(move |cmd, res| unsafe {
                res.device().cmd_fill_buffer(cmd, res.buffer(buffer), 0, vk::WHOLE_SIZE, value)
            });
        });
    }

    /// A transfer pass copying the first `size` bytes of `from` to `to`.
    pub fn copy_buffer(&mut self, name: &str, from: BufferHandle, to: BufferHandle, size: u64) {
        self.add_pass(name, |p| {
            p.read(from, Access::TransferSrc);
            p.write(to, Access::TransferDst);
            p.transfer(move |cmd, res| unsafe {
                let region = vk::BufferCopy { src_offset: 0, dst_offset: 0, size };
                res.device().cmd_copy_buffer(cmd, res.buffer(from), res.buffer(to), &[region])
            });
        });
    }

    /// Declare a pass. The closure declares its accesses on the builder and
    /// sets its recording; whatever it returns (typically handles of what
    /// it created) is returned.
    pub fn add_pass<R>(&mut self, name: &str, declare: impl FnOnce(&mut PassBuilder<'_, 'a>) -> R) -> R {
        self.passes.push(PassDecl {
            name: name.into(),
            kind: PassKind::Transfer,
            accesses: Vec::new(),
            attachments: Vec::new(),
            resolves: Vec::new(),
            binding_error: None,
        });
        self.records.push(None);
        let index = self.passes.len() - 1;
        let mut builder = PassBuilder { graph: self, index };
        declare(&mut builder)
    }
}

/// Declares one pass's accesses and recording.
pub struct PassBuilder<'g, 'a> {
    graph: &'g mut FrameGraph<'a>,
    index: usize,
}

impl<'a> PassBuilder<'_, 'a> {
    fn pass(&mut self) -> &mut PassDecl {
        &mut self.graph.passes[self.index]
    }

    pub fn create_image(&mut self, name: &str, desc: ImageDesc) -> ImageHandle {
        self.graph.create_image(name, desc)
    }

    pub fn create_buffer(&mut self, name: &str, size: u64) -> BufferHandle {
        self.graph.create_buffer(name, size)
    }

    fn access(&mut self, r: ResourceId, access: Access) {
        self.pass().accesses.push((r, access));
    }

    /// Record a binding mismatch (the first one is reported).
    fn fail(&mut self, e: BindingError) {
        self.pass().binding_error.get_or_insert(e);
    }

    /// Declare a read. Panics if `access` is a writing kind: that is a bug
    /// in the pass, not bad input.
    pub fn read(&mut self, h: impl Handle, access: Access) {
        assert!(!access.info().writes, "{access:?} writes; declare it with write()");
        self.access(h.id(), access);
    }

    /// Declare a write (or read-write).
    pub fn write(&mut self, h: impl Handle, access: Access) {
        assert!(access.info().writes, "{access:?} does not write; declare it with read()");
        self.access(h.id(), access);
    }

    /// A colour attachment of this raster pass, in declaration order.
    pub fn color(&mut self, h: ImageHandle, load: Load) {
        self.write(h, Access::ColorAttachment);
        self.pass().attachments.push(Attachment { resource: h.id(), load });
    }

    /// The depth attachment, written.
    pub fn depth(&mut self, h: ImageHandle, load: Load) {
        self.write(h, Access::DepthStencilWrite);
        self.pass().attachments.push(Attachment { resource: h.id(), load });
    }

    /// The depth attachment, tested only (read-only layout).
    pub fn depth_read(&mut self, h: ImageHandle) {
        self.read(h, Access::DepthStencilRead);
        self.pass().attachments.push(Attachment { resource: h.id(), load: Load::Keep });
    }

    /// Resolve `from`, an attachment declared before in this pass, into
    /// the single-sample `into` when the pass ends: colour by the average
    /// of its samples, depth(-stencil) by sample 0.
    pub fn resolve(&mut self, from: ImageHandle, into: ImageHandle) {
        assert!(self.pass().attachments.iter().any(|a| a.resource == from.id()), "resolve an attachment of the pass");
        let depth = match &self.graph.resources[from.id().0].kind {
            ResourceKind::Image(d) => d.aspect().contains(vk::ImageAspectFlags::DEPTH),
            ResourceKind::Buffer { .. } => unreachable!("attachments are images"),
        };
        self.write(into, if depth { Access::DepthResolve } else { Access::ColorResolve });
        self.pass().resolves.push((from.id(), into.id()));
    }

    fn set(&mut self, kind: PassKind, record: impl FnOnce(vk::CommandBuffer, &Resources) + 'a) {
        self.pass().kind = kind;
        self.graph.records[self.index] = Some(Box::new(record));
    }

    /// Record inside dynamic rendering over the declared attachments, with
    /// viewport and scissor set to the attachments' extent.
    pub fn raster(&mut self, record: impl FnOnce(vk::CommandBuffer, &Resources) + 'a) {
        self.set(PassKind::Raster, record);
    }

    pub fn compute(&mut self, record: impl FnOnce(vk::CommandBuffer, &Resources) + 'a) {
        self.set(PassKind::Compute, record);
    }

    pub fn transfer(&mut self, record: impl FnOnce(vk::CommandBuffer, &Resources) + 'a) {
        self.set(PassKind::Transfer, record);
    }
}
