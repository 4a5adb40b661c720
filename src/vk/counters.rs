//! Counts of the Vulkan objects a context has created and of the memory
//! allocations made through its allocator, read as a snapshot that a caller
//! diffs around a frame ([`Counts::since`]).
//!
//! Every creation site in `vk/` names its new object through
//! [`Context::created`](super::Context::created), which also counts it:
//! buffers, images, image views, samplers, descriptor-set layouts,
//! descriptor pools and sets, pipeline layouts, pipelines, the pipeline
//! cache, shader modules, command pools and buffers, semaphores, query
//! pools, swapchains. Every allocation goes through
//! [`Memory::new`](super::Memory::new). Oracle: the steady-frame test in
//! `tests/graph_gpu.rs` (a repeated frame creates nothing, and the frame
//! before the cache warmed up does).

use std::sync::atomic::{AtomicU64, Ordering};

/// The running totals, kept by the context.
#[derive(Debug, Default)]
pub(crate) struct Counters {
    objects: AtomicU64,
    allocations: AtomicU64,
}

impl Counters {
    pub(crate) fn object(&self) {
        self.objects.fetch_add(1, Ordering::Relaxed);
    }

    pub(crate) fn allocation(&self) {
        self.allocations.fetch_add(1, Ordering::Relaxed);
    }

    pub(crate) fn snapshot(&self) -> Counts {
        Counts {
            objects_created: self.objects.load(Ordering::Relaxed),
            allocations: self.allocations.load(Ordering::Relaxed),
        }
    }
}

/// Objects created and allocations made: totals since the context was
/// made, or (from [`Counts::since`]) during some span of work.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Counts {
    pub objects_created: u64,
    pub allocations: u64,
}

impl Counts {
    /// What happened between `earlier` and this snapshot.
    pub fn since(self, earlier: Counts) -> Counts {
        Counts {
            objects_created: self.objects_created - earlier.objects_created,
            allocations: self.allocations - earlier.allocations,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_span_counts_what_happened_inside_it() {
        let c = Counters::default();
        c.object();
        let before = c.snapshot();
        c.object();
        c.object();
        c.allocation();
        assert_eq!(c.snapshot().since(before), Counts { objects_created: 2, allocations: 1 });
        assert_eq!(c.snapshot(), Counts { objects_created: 3, allocations: 1 });
    }
}
