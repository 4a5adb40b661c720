//! Aliasing of transient memory, a step of compiling a frame graph
//! (`compile`): transients whose lifetimes in the pass order are disjoint
//! share one block of memory.
//!
//! Oracle: the aliasing tests in `compile/tests.rs` (disjoint lifetimes
//! share, overlapping ones do not, memory types must agree).

use crate::graph::ResourceId;
use std::collections::HashMap;

/// Memory requirements of a transient, as the device reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MemoryNeeds {
    pub size: u64,
    pub alignment: u64,
    pub type_bits: u32,
}

/// A block of memory shared by transients whose lifetimes are disjoint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Slot {
    pub needs: MemoryNeeds,
    /// Buffers (linear) and optimal-tiling images never share a slot.
    pub linear: bool,
    pub members: Vec<ResourceId>,
}

/// Greedy first-fit, largest first: a transient joins the first slot of its
/// kind with compatible memory types none of whose members' lifetimes
/// overlaps its own.
pub(super) fn alias(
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
