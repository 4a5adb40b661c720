//! The barriers of each pass boundary, a step of compiling a frame graph
//! (`compile`): each resource's state is simulated through the pass
//! order. A write, or any layout change, waits for the previous write and
//! all reads since it; a read waits for the previous write unless that
//! write was already made visible to its stage and access. A transient's
//! first use waits for the previous occupant of its aliased memory, from
//! layout UNDEFINED.
//!
//! Oracle: the barrier tests in `compile/tests.rs` (each hazard kind's
//! stages, accesses and layouts), and synchronization validation in every
//! GPU test.

use crate::graph::{Access, PassDecl, ResourceDecl, ResourceId};
use ash::vk;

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

/// The barriers before each pass of `order` and after the last, for
/// resources used over `lifetimes` (positions in `order`) and aliased
/// into `slot_count` slots by `slot_of`.
pub(super) fn derive(
    resources: &[ResourceDecl],
    passes: &[PassDecl],
    order: &[usize],
    lifetimes: &[Option<(usize, usize)>],
    slot_of: &[Option<usize>],
    slot_count: usize,
) -> (Vec<Vec<Barrier>>, Vec<Barrier>) {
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
    let mut slot_last: Vec<Option<(vk::PipelineStageFlags2, vk::AccessFlags2)>> = vec![None; slot_count];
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
    (barriers, final_barriers)
}
