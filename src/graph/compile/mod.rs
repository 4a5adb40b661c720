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
//! The steps have their own modules: `aliasing` (transients sharing
//! memory) and `barriers` (each resource's state simulated through the
//! order). Oracle: `compile/tests.rs`, and synchronization validation in
//! every GPU test.

mod aliasing;
mod barriers;

pub use aliasing::{MemoryNeeds, Slot};
pub use barriers::Barrier;

use super::{Access, PassDecl, ResourceDecl, ResourceId, ResourceKind};
use ash::vk;
use std::collections::{BTreeSet, HashMap};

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
    let (slots, slot_map) = aliasing::alias(&transients, &lifetimes);
    let slot_of: Vec<Option<usize>> = (0..resources.len()).map(|i| slot_map.get(&ResourceId(i)).copied()).collect();

    let (barriers, final_barriers) = barriers::derive(resources, passes, &order, &lifetimes, &slot_of, slots.len());
    Ok(Compiled { order, culled, barriers, final_barriers, lifetimes, usage, slots, slot_of })
}

#[cfg(test)]
mod tests;
