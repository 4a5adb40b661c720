//! Compiling a frame graph, without a GPU: dependencies and order, culling,
//! the hazard check, lifetimes, aliasing of transient memory, and the
//! barriers of each pass boundary.
//!
//! Versions: a read sees the last write of the resource declared before it,
//! or, when none was declared before, the first declared after (so a
//! consumer may be declared before its producer). A write must follow every
//! earlier write (write-after-write) and every read of an earlier version
//! (write-after-read). Passes are ordered by those edges, ties broken by
//! declaration order. Roots are passes that write an imported resource;
//! passes nothing alive depends on are culled.
//!
//! Barriers are derived by simulating each resource's state through the
//! order: a write, or any layout change, waits for the previous write and
//! all reads since it; a read waits for the previous write unless that
//! write was already made visible to its stage and access. A transient's
//! first use waits for the previous occupant of its aliased memory, from
//! layout UNDEFINED.

use super::{Access, PassDecl, ResourceDecl, ResourceId, ResourceKind};
use ash::vk;
use std::collections::{BTreeSet, HashMap};

/// Memory requirements of a transient, as the device reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryNeeds {
    pub size: u64,
    pub alignment: u64,
    pub type_bits: u32,
}

/// One barrier, for one resource, at one pass boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Barrier {
    pub resource: ResourceId,
    pub src_stage: vk::PipelineStageFlags2,
    pub src_access: vk::AccessFlags2,
    pub dst_stage: vk::PipelineStageFlags2,
    pub dst_access: vk::AccessFlags2,
    /// Image layouts (UNDEFINED for buffers).
    pub old_layout: vk::ImageLayout,
    pub new_layout: vk::ImageLayout,
    /// The first use of a transient whose memory another used before.
    pub aliased: bool,
}

/// A block of memory shared by transients whose lifetimes are disjoint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Slot {
    pub needs: MemoryNeeds,
    /// Buffers (linear) and optimal-tiling images never share a slot.
    pub linear: bool,
    pub members: Vec<ResourceId>,
}

#[derive(Debug, Clone, Default)]
pub struct Usage {
    pub image: vk::ImageUsageFlags,
    pub buffer: vk::BufferUsageFlags,
}

#[derive(Debug, Clone)]
pub struct Compiled {
    /// Pass indices in execution order.
    pub order: Vec<usize>,
    /// Passes that reach no output, in declaration order.
    pub culled: Vec<usize>,
    /// Per position in `order`: the barriers recorded before that pass.
    pub barriers: Vec<Vec<Barrier>>,
    /// Barriers after the last pass, bringing imported resources to their
    /// final access.
    pub final_barriers: Vec<Barrier>,
    /// Per resource: first and last position in `order` that uses it.
    pub lifetimes: Vec<Option<(usize, usize)>>,
    /// Per resource: the usage flags its accesses need.
    pub usage: Vec<Usage>,
    pub slots: Vec<Slot>,
    /// Per resource: its slot (transients that are used).
    pub slot_of: Vec<Option<usize>>,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CompileError {
    #[error("pass `{pass}` reads `{resource}`, which no pass writes and which was not imported with contents")]
    Hazard { pass: String, resource: String },
    #[error(
        "pass `{pass}` declares `{resource}` more than once; declare one access (a read-write kind if it does both)"
    )]
    DoubleAccess { pass: String, resource: String },
    #[error("pass `{pass}` uses {access:?} on `{resource}`, which is not {expected}")]
    WrongKind { pass: String, resource: String, access: Access, expected: &'static str },
    #[error("passes depend on each other in a cycle: {0}")]
    Cycle(String),
    #[error(transparent)]
    Binding(#[from] super::BindingError),
}

fn is_image_only(a: Access) -> bool {
    matches!(
        a,
        Access::Present
            | Access::ColorAttachment
            | Access::DepthStencilWrite
            | Access::DepthStencilRead
            | Access::SampledFragment
            | Access::SampledCompute
    )
}

fn is_buffer_only(a: Access) -> bool {
    matches!(
        a,
        Access::UniformRead
            | Access::VertexRead
            | Access::IndexRead
            | Access::IndirectRead
            | Access::HostRead
            | Access::HostWrite
    )
}

/// Kinds that are only an imported resource's initial or final state.
fn is_boundary_only(a: Access) -> bool {
    matches!(a, Access::HostRead | Access::HostWrite | Access::Present)
}

/// Dependencies: `deps[p]` holds the passes `p` must follow; `producers[p]`
/// the subset whose writes `p` reads (used for culling).
struct Edges {
    deps: Vec<BTreeSet<usize>>,
    producers: Vec<BTreeSet<usize>>,
}

fn check_accesses(resources: &[ResourceDecl], passes: &[PassDecl]) -> Result<(), CompileError> {
    if let Some(e) = passes.iter().find_map(|p| p.binding_error.clone()) {
        return Err(e.into());
    }
    for p in passes {
        let mut seen = BTreeSet::new();
        for &(r, a) in &p.accesses {
            let decl = &resources[r.0];
            if !seen.insert(r) {
                return Err(CompileError::DoubleAccess { pass: p.name.clone(), resource: decl.name.clone() });
            }
            let wrong = if decl.is_image() {
                is_buffer_only(a).then_some("a buffer")
            } else {
                is_image_only(a).then_some("an image")
            };
            if let Some(expected) = wrong {
                return Err(CompileError::WrongKind {
                    pass: p.name.clone(),
                    resource: decl.name.clone(),
                    access: a,
                    expected,
                });
            }
            if is_boundary_only(a) {
                return Err(CompileError::WrongKind {
                    pass: p.name.clone(),
                    resource: decl.name.clone(),
                    access: a,
                    expected: "a pass access (host and present accesses are only initial or final states)",
                });
            }
        }
    }
    Ok(())
}

fn edges(resources: &[ResourceDecl], passes: &[PassDecl]) -> Result<Edges, CompileError> {
    let n = passes.len();
    let mut e = Edges { deps: vec![BTreeSet::new(); n], producers: vec![BTreeSet::new(); n] };
    for (ri, decl) in resources.iter().enumerate() {
        let r = ResourceId(ri);
        let writers: Vec<usize> = (0..n).filter(|&p| passes[p].writes(r)).collect();
        // Which writer each reader sees (None: the imported contents).
        let mut sees: HashMap<usize, Option<usize>> = HashMap::new();
        for p in (0..n).filter(|&p| passes[p].reads(r)) {
            let before = writers.iter().rev().find(|&&w| w < p).copied();
            // A read-modify-write pass sees only what came before it.
            let after = || if passes[p].writes(r) { None } else { writers.iter().find(|&&w| w > p).copied() };
            let producer = before.or_else(after);
            let defined = decl.imported.as_ref().is_some_and(|i| i.initial.is_some());
            match producer {
                Some(w) => {
                    e.deps[p].insert(w);
                    e.producers[p].insert(w);
                }
                None if defined => {}
                None => return Err(CompileError::Hazard { pass: passes[p].name.clone(), resource: decl.name.clone() }),
            }
            sees.insert(p, producer);
        }
        for (i, &w) in writers.iter().enumerate() {
            if i > 0 {
                e.deps[w].insert(writers[i - 1]);
            }
            for (&reader, &version) in &sees {
                let earlier_version = match version {
                    None => true,
                    Some(v) => v < w,
                };
                if reader != w && reader < w && earlier_version {
                    e.deps[w].insert(reader);
                }
            }
        }
    }
    Ok(e)
}

/// Passes reachable backwards from the roots over producer edges.
fn alive(resources: &[ResourceDecl], passes: &[PassDecl], e: &Edges) -> Vec<bool> {
    let mut alive = vec![false; passes.len()];
    let mut stack: Vec<usize> = (0..passes.len())
        .filter(|&p| passes[p].accesses.iter().any(|&(r, a)| a.info().writes && resources[r.0].imported.is_some()))
        .collect();
    while let Some(p) = stack.pop() {
        if std::mem::replace(&mut alive[p], true) {
            continue;
        }
        stack.extend(e.producers[p].iter().copied());
    }
    alive
}

fn order(passes: &[PassDecl], e: &Edges, alive: &[bool]) -> Result<Vec<usize>, CompileError> {
    let n = passes.len();
    let mut remaining: Vec<usize> = (0..n).map(|p| e.deps[p].iter().filter(|&&d| alive[d]).count()).collect();
    let mut ready: BTreeSet<usize> = (0..n).filter(|&p| alive[p] && remaining[p] == 0).collect();
    let mut out = Vec::new();
    while let Some(p) = ready.pop_first() {
        out.push(p);
        for q in (0..n).filter(|&q| alive[q] && e.deps[q].contains(&p)) {
            remaining[q] -= 1;
            if remaining[q] == 0 {
                ready.insert(q);
            }
        }
    }
    let expected = alive.iter().filter(|&&a| a).count();
    if out.len() != expected {
        let stuck: Vec<_> =
            (0..n).filter(|&p| alive[p] && !out.contains(&p)).map(|p| passes[p].name.as_str()).collect();
        return Err(CompileError::Cycle(stuck.join(", ")));
    }
    Ok(out)
}

/// Greedy first-fit, largest first: a transient joins the first slot of its
/// kind with compatible memory types none of whose members' lifetimes
/// overlaps its own.
fn alias(
    transients: &[(ResourceId, MemoryNeeds, bool)],
    lifetimes: &[Option<(usize, usize)>],
) -> (Vec<Slot>, HashMap<ResourceId, usize>) {
    let mut sorted = transients.to_vec();
    sorted.sort_by_key(|(r, needs, _)| (std::cmp::Reverse(needs.size), r.0));
    let mut slots: Vec<Slot> = Vec::new();
    let mut slot_of = HashMap::new();
    let overlaps = |a: (usize, usize), b: (usize, usize)| a.0 <= b.1 && b.0 <= a.1;
    for (r, needs, linear) in sorted {
        let life = lifetimes[r.0].expect("transients considered are used");
        let fit = slots.iter().position(|s| {
            s.linear == linear
                && s.needs.type_bits & needs.type_bits != 0
                && s.members.iter().all(|m| !overlaps(lifetimes[m.0].unwrap(), life))
        });
        let index = match fit {
            Some(i) => {
                let s = &mut slots[i];
                s.needs.size = s.needs.size.max(needs.size);
                s.needs.alignment = s.needs.alignment.max(needs.alignment);
                s.needs.type_bits &= needs.type_bits;
                s.members.push(r);
                i
            }
            None => {
                slots.push(Slot { needs, linear, members: vec![r] });
                slots.len() - 1
            }
        };
        slot_of.insert(r, index);
    }
    (slots, slot_of)
}

/// The state of one resource while the barriers are derived.
#[derive(Clone, Copy)]
struct State {
    layout: vk::ImageLayout,
    /// The last write (stage, access), if it happened in this graph.
    write: Option<(vk::PipelineStageFlags2, vk::AccessFlags2)>,
    /// Stages and accesses the last write has been made visible to.
    visible_stage: vk::PipelineStageFlags2,
    visible_access: vk::AccessFlags2,
    /// Stages that read since the last write.
    read_stages: vk::PipelineStageFlags2,
}

impl State {
    fn fresh(layout: vk::ImageLayout) -> Self {
        State {
            layout,
            write: None,
            visible_stage: vk::PipelineStageFlags2::NONE,
            visible_access: vk::AccessFlags2::NONE,
            read_stages: vk::PipelineStageFlags2::NONE,
        }
    }

    /// Everything a later aliasing or writing use must wait for.
    fn all_stages(&self) -> vk::PipelineStageFlags2 {
        self.write.map_or(vk::PipelineStageFlags2::NONE, |w| w.0) | self.read_stages
    }

    /// Apply `access`; return the barrier it needs, if any.
    fn apply(&mut self, r: ResourceId, is_image: bool, access: Access) -> Option<Barrier> {
        let info = access.info();
        let layout = if is_image { info.layout } else { vk::ImageLayout::UNDEFINED };
        let transition = is_image && self.layout != layout;
        let (write_stage, write_access) = self.write.unwrap_or((vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE));
        let barrier = |src_stage, src_access| Barrier {
            resource: r,
            src_stage,
            src_access,
            dst_stage: info.stage,
            dst_access: info.access,
            old_layout: self.layout,
            new_layout: layout,
            aliased: false,
        };
        if info.writes || transition {
            let b = barrier(write_stage | self.read_stages, write_access);
            let needed = transition || self.write.is_some() || !self.read_stages.is_empty();
            *self = if info.writes {
                State { write: Some((info.stage, info.access)), ..State::fresh(layout) }
            } else {
                // A read that changed the layout: the previous write is now
                // visible to this stage and access.
                State {
                    layout,
                    write: self.write,
                    visible_stage: info.stage,
                    visible_access: info.access,
                    read_stages: info.stage,
                }
            };
            return needed.then_some(b);
        }
        let covered = self.visible_stage.contains(info.stage) && self.visible_access.contains(info.access);
        // Waiting on the earlier readers' stages too chains this barrier
        // after a layout transition an earlier read made.
        let b = (self.write.is_some() && !covered).then(|| barrier(write_stage | self.read_stages, write_access));
        if b.is_some() {
            self.visible_stage |= info.stage;
            self.visible_access |= info.access;
        }
        self.read_stages |= info.stage;
        b
    }
}

/// Compile. `needs` reports the memory requirements of a transient given
/// the usage its accesses need (on the GPU: from an unbound object).
pub fn compile(
    resources: &[ResourceDecl],
    passes: &[PassDecl],
    needs: &mut dyn FnMut(ResourceId, &ResourceDecl, &Usage) -> MemoryNeeds,
) -> Result<Compiled, CompileError> {
    check_accesses(resources, passes)?;
    let e = edges(resources, passes)?;
    let alive = alive(resources, passes, &e);
    let order = order(passes, &e, &alive)?;
    let culled: Vec<usize> = (0..passes.len()).filter(|&p| !alive[p]).collect();

    let mut lifetimes: Vec<Option<(usize, usize)>> = vec![None; resources.len()];
    let mut usage = vec![Usage::default(); resources.len()];
    for (pos, &p) in order.iter().enumerate() {
        for &(r, a) in &passes[p].accesses {
            let l = lifetimes[r.0].get_or_insert((pos, pos));
            l.1 = pos;
            usage[r.0].image |= a.info().image_usage;
            usage[r.0].buffer |= a.info().buffer_usage;
        }
    }

    let transients: Vec<(ResourceId, MemoryNeeds, bool)> = resources
        .iter()
        .enumerate()
        .filter(|(i, d)| d.imported.is_none() && lifetimes[*i].is_some())
        .map(|(i, d)| {
            let r = ResourceId(i);
            (r, needs(r, d, &usage[i]), matches!(d.kind, ResourceKind::Buffer { .. }))
        })
        .collect();
    let (slots, slot_map) = alias(&transients, &lifetimes);
    let slot_of: Vec<Option<usize>> = (0..resources.len()).map(|i| slot_map.get(&ResourceId(i)).copied()).collect();

    // Simulate states through the order.
    let mut states: Vec<State> = resources
        .iter()
        .map(|d| {
            let layout = match (&d.imported, d.is_image()) {
                (Some(imp), true) => imp.initial.map_or(vk::ImageLayout::UNDEFINED, |a| a.info().layout),
                _ => vk::ImageLayout::UNDEFINED,
            };
            // An imported resource's first barrier waits for `wait_stage`,
            // so that its layout transition chains after the semaphore wait.
            let wait = d.imported.as_ref().map_or(vk::PipelineStageFlags2::NONE, |i| i.wait_stage);
            State { read_stages: wait, ..State::fresh(layout) }
        })
        .collect();
    // Per slot: everything its finished occupants did, all of them: a
    // barrier covers only its own resource's range, and a later occupant
    // may reach past the range of the one before it.
    let mut slot_last: Vec<Option<(vk::PipelineStageFlags2, vk::AccessFlags2)>> = vec![None; slots.len()];
    let mut barriers = Vec::with_capacity(order.len());
    for (pos, &p) in order.iter().enumerate() {
        let mut batch = Vec::new();
        for &(r, a) in &passes[p].accesses {
            let is_image = resources[r.0].is_image();
            let first_use = lifetimes[r.0].is_some_and(|l| l.0 == pos);
            let previous_occupant = if first_use { slot_of[r.0].and_then(|s| slot_last[s]) } else { None };
            let mut b = states[r.0].apply(r, is_image, a);
            if let Some((stage, access)) = previous_occupant {
                let info = a.info();
                let mut ab = b.unwrap_or(Barrier {
                    resource: r,
                    src_stage: vk::PipelineStageFlags2::NONE,
                    src_access: vk::AccessFlags2::NONE,
                    dst_stage: info.stage,
                    dst_access: info.access,
                    old_layout: vk::ImageLayout::UNDEFINED,
                    new_layout: if is_image { info.layout } else { vk::ImageLayout::UNDEFINED },
                    aliased: true,
                });
                ab.src_stage |= stage;
                ab.src_access |= access;
                ab.aliased = true;
                b = Some(ab);
            }
            batch.extend(b);
        }
        // Record what each transient ending here leaves for the next occupant.
        for &(r, _) in &passes[p].accesses {
            if let (Some(s), Some(l)) = (slot_of[r.0], lifetimes[r.0]) {
                if l.1 == pos {
                    let st = states[r.0];
                    let done = (st.all_stages(), st.write.map_or(vk::AccessFlags2::NONE, |w| w.1));
                    slot_last[s] = Some(slot_last[s].map_or(done, |(stage, access)| (stage | done.0, access | done.1)));
                }
            }
        }
        barriers.push(batch);
    }
    let final_barriers = resources
        .iter()
        .enumerate()
        .filter_map(|(i, d)| {
            let fin = d.imported.as_ref()?.final_access?;
            states[i].apply(ResourceId(i), d.is_image(), fin)
        })
        .collect();
    Ok(Compiled { order, culled, barriers, final_barriers, lifetimes, usage, slots, slot_of })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{Attachment, Imported, Load, PassKind, RawResource};
    use crate::vk::ImageDesc;
    use vk::ImageLayout as L;
    use vk::PipelineStageFlags2 as S;

    struct G {
        resources: Vec<ResourceDecl>,
        passes: Vec<PassDecl>,
    }

    impl G {
        fn new() -> Self {
            G { resources: Vec::new(), passes: Vec::new() }
        }
        fn image(&mut self, name: &str) -> ResourceId {
            self.resources.push(ResourceDecl {
                name: name.into(),
                kind: ResourceKind::Image(ImageDesc::new(64, 64, vk::Format::R8G8B8A8_UNORM)),
                imported: None,
            });
            ResourceId(self.resources.len() - 1)
        }
        fn buffer(&mut self, name: &str, size: u64) -> ResourceId {
            self.resources.push(ResourceDecl {
                name: name.into(),
                kind: ResourceKind::Buffer { size },
                imported: None,
            });
            ResourceId(self.resources.len() - 1)
        }
        fn output_buffer(&mut self, name: &str) -> ResourceId {
            let r = self.buffer(name, 256);
            self.resources[r.0].imported = Some(Imported {
                initial: None,
                final_access: Some(Access::HostRead),
                wait_stage: S::NONE,
                raw: RawResource::Buffer(vk::Buffer::null()),
            });
            r
        }
        fn output_image(&mut self, name: &str, initial: Option<Access>) -> ResourceId {
            let r = self.image(name);
            self.resources[r.0].imported = Some(Imported {
                initial,
                final_access: None,
                wait_stage: S::ALL_COMMANDS,
                raw: RawResource::Image { image: vk::Image::null(), view: vk::ImageView::null() },
            });
            r
        }
        fn pass(&mut self, name: &str, accesses: &[(ResourceId, Access)]) -> usize {
            self.passes.push(PassDecl {
                name: name.into(),
                kind: PassKind::Transfer,
                accesses: accesses.to_vec(),
                attachments: Vec::new(),
                resolves: Vec::new(),
                binding_error: None,
            });
            self.passes.len() - 1
        }
        fn compile(&self) -> Result<Compiled, CompileError> {
            compile(&self.resources, &self.passes, &mut |_, d, _| MemoryNeeds {
                size: match &d.kind {
                    ResourceKind::Image(desc) => desc.width as u64 * desc.height as u64 * 4,
                    ResourceKind::Buffer { size } => *size,
                },
                alignment: 256,
                type_bits: 0b11,
            })
        }
    }

    fn only(b: &[Barrier]) -> Barrier {
        assert_eq!(b.len(), 1, "{b:#?}");
        b[0]
    }

    #[test]
    fn a_pass_whose_bindings_did_not_match_fails_the_compile_with_its_error() {
        let mut g = G::new();
        let out = g.output_buffer("out");
        let p = g.pass("kernel", &[(out, Access::StorageWriteCompute)]);
        let e = super::super::BindingError::Missing { pass: "kernel".into(), set: 0, binding: 1, name: "rows" };
        g.passes[p].binding_error = Some(e.clone());
        assert_eq!(g.compile().unwrap_err(), CompileError::Binding(e));
    }

    #[test]
    fn read_after_write_on_an_image_transitions_and_waits_for_the_write() {
        let mut g = G::new();
        let img = g.image("hdr");
        let out = g.output_image("ldr", None);
        g.pass("draw", &[(img, Access::ColorAttachment)]);
        g.pass("post", &[(img, Access::SampledFragment), (out, Access::ColorAttachment)]);
        let c = g.compile().unwrap();
        assert_eq!(c.order, vec![0, 1]);
        // First use of a transient: UNDEFINED -> attachment, waiting on nothing.
        let first = c.barriers[0].iter().find(|b| b.resource == img).unwrap();
        assert_eq!((first.old_layout, first.new_layout), (L::UNDEFINED, L::COLOR_ATTACHMENT_OPTIMAL));
        assert_eq!(first.src_stage, S::NONE);
        let raw = c.barriers[1].iter().find(|b| b.resource == img).unwrap();
        assert_eq!(raw.src_stage, S::COLOR_ATTACHMENT_OUTPUT);
        assert!(raw.src_access.contains(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE));
        assert_eq!(raw.dst_stage, S::FRAGMENT_SHADER);
        assert_eq!(raw.dst_access, vk::AccessFlags2::SHADER_SAMPLED_READ);
        assert_eq!((raw.old_layout, raw.new_layout), (L::COLOR_ATTACHMENT_OPTIMAL, L::SHADER_READ_ONLY_OPTIMAL));
    }

    #[test]
    fn read_after_write_on_a_buffer_is_a_memory_dependency_once_per_stage() {
        let mut g = G::new();
        let buf = g.buffer("counts", 1024);
        let out = g.output_buffer("readback");
        let out2 = g.output_buffer("readback2");
        g.pass("produce", &[(buf, Access::StorageWriteCompute)]);
        g.pass("consume", &[(buf, Access::StorageReadCompute), (out, Access::StorageWriteCompute)]);
        g.pass("consume again", &[(buf, Access::StorageReadCompute), (out2, Access::StorageWriteCompute)]);
        let c = g.compile().unwrap();
        assert!(c.barriers[0].iter().all(|b| b.resource != buf), "a buffer's first write needs no barrier");
        let b = c.barriers[1].iter().find(|b| b.resource == buf).unwrap();
        assert_eq!((b.src_stage, b.src_access), (S::COMPUTE_SHADER, vk::AccessFlags2::SHADER_STORAGE_WRITE));
        assert_eq!((b.dst_stage, b.dst_access), (S::COMPUTE_SHADER, vk::AccessFlags2::SHADER_STORAGE_READ));
        assert!(c.barriers[2].iter().all(|b| b.resource != buf), "the write is already visible to that stage");
    }

    #[test]
    fn write_after_read_waits_for_the_readers_execution() {
        let mut g = G::new();
        let buf = g.buffer("data", 64);
        let out = g.output_buffer("out");
        g.pass("init", &[(buf, Access::TransferDst)]);
        g.pass("copy out", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
        g.pass("overwrite", &[(buf, Access::StorageWriteCompute)]);
        g.pass("copy again", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.order, vec![0, 1, 2, 3]);
        let war = c.barriers[2].iter().find(|b| b.resource == buf).unwrap();
        assert!(war.src_stage.contains(S::ALL_TRANSFER), "waits for the copy that read");
        assert_eq!(war.dst_access, vk::AccessFlags2::SHADER_STORAGE_WRITE);
    }

    #[test]
    fn write_after_write_orders_and_makes_the_first_write_available() {
        let mut g = G::new();
        let buf = g.buffer("data", 64);
        let out = g.output_buffer("out");
        g.pass("clear", &[(buf, Access::TransferDst)]);
        g.pass("accumulate", &[(buf, Access::StorageReadWriteCompute)]);
        g.pass("copy", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.order, vec![0, 1, 2]);
        let waw = only(&c.barriers[1]);
        assert_eq!((waw.src_stage, waw.src_access), (S::ALL_TRANSFER, vk::AccessFlags2::TRANSFER_WRITE));
        assert!(waw.dst_access.contains(vk::AccessFlags2::SHADER_STORAGE_WRITE));
        // And the output buffer ends ready for the host.
        let fin = only(&c.final_barriers);
        assert_eq!((fin.resource, fin.dst_stage, fin.dst_access), (out, S::HOST, vk::AccessFlags2::HOST_READ));
    }

    #[test]
    fn image_layout_transitions_follow_each_access_kind() {
        let mut g = G::new();
        let img = g.image("target");
        let out = g.output_buffer("readback");
        g.pass("clear", &[(img, Access::TransferDst)]);
        let draw = g.pass("draw", &[(img, Access::ColorAttachment)]);
        g.passes[draw].attachments.push(Attachment { resource: img, load: Load::Keep });
        g.pass("sample", &[(img, Access::SampledCompute), (out, Access::StorageWriteCompute)]);
        g.pass("copy", &[(img, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        let layouts: Vec<_> = c
            .barriers
            .iter()
            .map(|batch| batch.iter().find(|b| b.resource == img).map(|b| (b.old_layout, b.new_layout)))
            .collect();
        assert_eq!(
            layouts,
            vec![
                Some((L::UNDEFINED, L::TRANSFER_DST_OPTIMAL)),
                Some((L::TRANSFER_DST_OPTIMAL, L::COLOR_ATTACHMENT_OPTIMAL)),
                Some((L::COLOR_ATTACHMENT_OPTIMAL, L::SHADER_READ_ONLY_OPTIMAL)),
                Some((L::SHADER_READ_ONLY_OPTIMAL, L::TRANSFER_SRC_OPTIMAL)),
            ]
        );
        // A read-to-read transition still waits for the earlier read.
        let last = c.barriers[3].iter().find(|b| b.resource == img).unwrap();
        assert!(last.src_stage.contains(S::COMPUTE_SHADER));
    }

    #[test]
    fn a_read_after_another_reads_layout_transition_waits_for_that_read() {
        let mut g = G::new();
        let img = g.image("hdr");
        let out = g.output_buffer("out");
        let out2 = g.output_buffer("out2");
        g.pass("draw", &[(img, Access::ColorAttachment)]);
        g.pass("compute reads", &[(img, Access::SampledCompute), (out, Access::StorageWriteCompute)]);
        g.pass("fragment reads", &[(img, Access::SampledFragment), (out2, Access::StorageWriteCompute)]);
        let c = g.compile().unwrap();
        let b = c.barriers[2].iter().find(|b| b.resource == img).unwrap();
        assert_eq!(b.old_layout, b.new_layout, "same layout: no transition");
        assert!(b.src_stage.contains(S::COMPUTE_SHADER), "chains after the transition to the compute read");
        assert!(b.src_stage.contains(S::COLOR_ATTACHMENT_OUTPUT));
    }

    #[test]
    fn imported_images_start_in_their_initial_layout() {
        let mut g = G::new();
        let lightmap = g.output_image("lightmap", Some(Access::SampledFragment));
        let out = g.output_buffer("readback");
        g.pass("copy", &[(lightmap, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        let b = c.barriers[0].iter().find(|b| b.resource == lightmap).unwrap();
        assert_eq!((b.old_layout, b.new_layout), (L::SHADER_READ_ONLY_OPTIMAL, L::TRANSFER_SRC_OPTIMAL));
        assert_eq!(b.src_stage, S::ALL_COMMANDS, "the transition chains after the timeline semaphore's wait");
    }

    #[test]
    fn a_swapchain_image_waits_for_its_acquire_stage_and_ends_ready_to_present() {
        let mut g = G::new();
        let ldr = g.image("display");
        let swap = g.output_image("swapchain", None);
        {
            let imp = g.resources[swap.0].imported.as_mut().unwrap();
            imp.final_access = Some(Access::Present);
            imp.wait_stage = S::ALL_TRANSFER;
        }
        g.pass("draw", &[(ldr, Access::TransferDst)]);
        g.pass("blit", &[(ldr, Access::TransferSrc), (swap, Access::TransferDst)]);
        let c = g.compile().unwrap();
        let first = c.barriers[1].iter().find(|b| b.resource == swap).unwrap();
        assert!(first.src_stage.contains(S::ALL_TRANSFER), "chains after the acquire semaphore's wait");
        assert_eq!((first.old_layout, first.new_layout), (L::UNDEFINED, L::TRANSFER_DST_OPTIMAL));
        let fin = only(&c.final_barriers);
        assert_eq!((fin.old_layout, fin.new_layout), (L::TRANSFER_DST_OPTIMAL, L::PRESENT_SRC_KHR));
        assert_eq!(fin.src_access, vk::AccessFlags2::TRANSFER_WRITE);
    }

    #[test]
    fn passes_that_reach_no_output_are_culled() {
        let mut g = G::new();
        let a = g.image("a");
        let unused = g.image("debug view");
        let out = g.output_buffer("out");
        g.pass("make a", &[(a, Access::ColorAttachment)]);
        g.pass("debug", &[(a, Access::SampledFragment), (unused, Access::ColorAttachment)]);
        g.pass("copy", &[(a, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.order, vec![0, 2]);
        assert_eq!(c.culled, vec![1]);
        assert_eq!(c.lifetimes[unused.0], None, "a culled pass's transient is never created");
    }

    #[test]
    fn a_write_that_is_overwritten_unread_is_culled() {
        let mut g = G::new();
        let buf = g.buffer("data", 64);
        let out = g.output_buffer("out");
        g.pass("clear", &[(buf, Access::TransferDst)]);
        g.pass("fill", &[(buf, Access::StorageWriteCompute)]);
        g.pass("copy", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!((c.order.clone(), c.culled.clone()), (vec![1, 2], vec![0]));
    }

    #[test]
    fn a_consumer_declared_before_its_producer_is_ordered_after_it() {
        let mut g = G::new();
        let shadow = g.image("shadow map");
        let out = g.output_buffer("out");
        g.pass("lighting", &[(shadow, Access::TransferSrc), (out, Access::TransferDst)]);
        g.pass("shadow", &[(shadow, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.order, vec![1, 0]);
    }

    #[test]
    fn reading_what_nothing_wrote_is_a_hazard_naming_pass_and_resource() {
        let mut g = G::new();
        let never = g.image("gbuffer albedo");
        let out = g.output_buffer("out");
        g.pass("lighting", &[(never, Access::TransferSrc), (out, Access::TransferDst)]);
        let e = g.compile().unwrap_err();
        assert_eq!(e, CompileError::Hazard { pass: "lighting".into(), resource: "gbuffer albedo".into() });
        assert!(e.to_string().contains("`lighting`") && e.to_string().contains("`gbuffer albedo`"));
    }

    #[test]
    fn imported_contents_are_not_a_hazard() {
        let mut g = G::new();
        let lm = g.output_image("lightmap", Some(Access::SampledFragment));
        let out = g.output_buffer("out");
        g.pass("copy", &[(lm, Access::TransferSrc), (out, Access::TransferDst)]);
        assert!(g.compile().is_ok());
        // Undefined contents are.
        let mut g = G::new();
        let lm = g.output_image("fresh", None);
        let out = g.output_buffer("out");
        g.pass("copy", &[(lm, Access::TransferSrc), (out, Access::TransferDst)]);
        assert!(matches!(g.compile(), Err(CompileError::Hazard { .. })));
    }

    #[test]
    fn declaring_one_resource_twice_in_a_pass_is_an_error() {
        let mut g = G::new();
        let b = g.buffer("b", 16);
        let out = g.output_buffer("out");
        g.pass("p", &[(b, Access::StorageReadCompute), (b, Access::StorageWriteCompute), (out, Access::TransferDst)]);
        assert!(matches!(g.compile(), Err(CompileError::DoubleAccess { .. })));
    }

    #[test]
    fn an_image_access_on_a_buffer_is_an_error() {
        let mut g = G::new();
        let b = g.buffer("b", 16);
        g.pass("p", &[(b, Access::ColorAttachment)]);
        assert!(matches!(g.compile(), Err(CompileError::WrongKind { .. })));
    }

    #[test]
    fn transients_with_disjoint_lifetimes_share_memory_and_overlapping_ones_do_not() {
        let mut g = G::new();
        let a = g.image("a");
        let b = g.image("b");
        let c_ = g.image("c");
        let buf = g.buffer("buf", 64 * 64 * 4);
        let out = g.output_buffer("out");
        g.pass("make a", &[(a, Access::ColorAttachment)]);
        g.pass("a to b", &[(a, Access::SampledFragment), (b, Access::ColorAttachment)]);
        g.pass("b to c", &[(b, Access::SampledFragment), (c_, Access::ColorAttachment)]);
        g.pass("c to buf", &[(c_, Access::TransferSrc), (buf, Access::TransferDst)]);
        g.pass("buf out", &[(buf, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        // a: [0,1], b: [1,2], c: [2,3]: a and c may share; b overlaps both.
        assert_eq!(c.slot_of[a.0], c.slot_of[c_.0]);
        assert_ne!(c.slot_of[a.0], c.slot_of[b.0]);
        // The buffer never shares with images, even with a disjoint lifetime.
        assert_ne!(c.slot_of[buf.0], c.slot_of[a.0]);
        assert_eq!(c.slots.len(), 3);
        // c's first use waits for a's last use, from UNDEFINED.
        let ab = c.barriers[2].iter().find(|x| x.resource == c_).unwrap();
        assert!(ab.aliased);
        assert!(ab.src_stage.contains(S::FRAGMENT_SHADER), "a was last sampled in a fragment shader");
        assert_eq!(ab.old_layout, L::UNDEFINED);
        assert!(c.barriers[0].iter().all(|x| !x.aliased), "the first occupant waits for nothing");
    }

    #[test]
    fn an_aliased_resource_waits_for_every_earlier_occupant_of_its_memory() {
        let mut g = G::new();
        let big = g.buffer("big", 4096);
        let small = g.buffer("small", 64);
        let last = g.buffer("last", 1024);
        let out = g.output_buffer("out");
        g.pass("make big", &[(big, Access::TransferDst)]);
        g.pass("draw big", &[(big, Access::VertexRead), (out, Access::TransferDst)]);
        g.pass("make small", &[(small, Access::TransferDst)]);
        g.pass("read small", &[(small, Access::StorageReadCompute), (out, Access::TransferDst)]);
        g.pass("make last", &[(last, Access::TransferDst)]);
        g.pass("last out", &[(last, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.slot_of[big.0], c.slot_of[small.0]);
        assert_eq!(c.slot_of[big.0], c.slot_of[last.0]);
        // `small`'s barrier covered only its 64 bytes of what `big` was
        // drawn from: `last` waits for that vertex read itself.
        let b = c.barriers[4].iter().find(|x| x.resource == last).unwrap();
        assert!(b.aliased && b.src_stage.contains(S::VERTEX_ATTRIBUTE_INPUT | S::COMPUTE_SHADER), "{:?}", b.src_stage);
    }

    #[test]
    fn aliasing_needs_compatible_memory_types() {
        let mut g = G::new();
        let a = g.buffer("a", 100);
        let b = g.buffer("b", 100);
        let out = g.output_buffer("out");
        g.pass("a", &[(a, Access::TransferDst)]);
        g.pass("a out", &[(a, Access::TransferSrc), (out, Access::TransferDst)]);
        g.pass("b", &[(b, Access::TransferDst)]);
        g.pass("b out", &[(b, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = compile(&g.resources, &g.passes, &mut |r, _, _| MemoryNeeds {
            size: 100,
            alignment: 4,
            type_bits: if r == a { 0b01 } else { 0b10 },
        })
        .unwrap();
        assert_ne!(c.slot_of[a.0], c.slot_of[b.0]);
        let c = g.compile().unwrap();
        assert_eq!(c.slot_of[a.0], c.slot_of[b.0]);
        assert_eq!(c.slots[c.slot_of[a.0].unwrap()].needs.size, 100);
    }

    #[test]
    fn usage_flags_are_the_union_of_the_accesses() {
        let mut g = G::new();
        let img = g.image("hdr");
        let out = g.output_buffer("out");
        g.pass("draw", &[(img, Access::ColorAttachment)]);
        g.pass("copy", &[(img, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.usage[img.0].image, vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC);
    }

    #[test]
    fn a_kept_attachment_reads_the_previous_version() {
        let mut g = G::new();
        let img = g.image("hdr");
        let out = g.output_buffer("out");
        g.pass("opaque", &[(img, Access::ColorAttachment)]);
        let blend = g.pass("blend", &[(img, Access::ColorAttachment)]);
        g.passes[blend].attachments.push(Attachment { resource: img, load: Load::Keep });
        g.pass("copy", &[(img, Access::TransferSrc), (out, Access::TransferDst)]);
        let c = g.compile().unwrap();
        assert_eq!(c.order, vec![0, 1, 2], "the opaque pass is kept alive by the load");
        let b = only(&c.barriers[1]);
        assert_eq!(b.old_layout, b.new_layout);
        assert!(b.src_access.contains(vk::AccessFlags2::COLOR_ATTACHMENT_WRITE));
    }
}
