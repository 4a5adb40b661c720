//! A compute pass as one chain, in the manner of kajiya's
//! `SimpleRenderPass::new_compute`: the pass names its pipeline, then the
//! resources its shader binds in binding order (`bindings.rs`: the order
//! is the binding order and gives each its access kind), its push
//! constants, and the invocations to run, whose workgroups come from the
//! shader's reflected local size (`Pipeline::groups`):
//!
//! ```text
//! graph
//!     .compute_pass("gamut: desaturation factor", &self.factor)
//!     .read(hdr)
//!     .sampler(&self.sampler)
//!     .read_write(factor)
//!     .dispatch([w, h, 1]);
//! ```
//!
//! A kernel that runs a workgroup per item (a row, an element) gives its
//! workgroup count instead ([`ComputePass::dispatch_groups`]). One
//! dispatch per pass: a pass that ran one per light or per page is a pass
//! per light or page.
//!
//! Oracle: the binding checks' unit tests in `bindings.rs`; every compute
//! pass's GPU test (tests/radiosity.rs, shadows.rs, color.rs).

use super::bindings::{Bind, BindingError};
use super::{Bound, FrameGraph};
use crate::vk::pipeline::{Pipeline, Sampler};
use ash::vk;

/// A compute pass being declared; [`ComputePass::dispatch`] adds it.
#[must_use = "a compute pass is added to the graph by dispatch"]
pub struct ComputePass<'g, 'a> {
    graph: &'g mut FrameGraph<'a>,
    name: String,
    pipeline: &'a Pipeline,
    declared: Vec<Bind>,
    constants: Vec<u8>,
}

impl<'a> FrameGraph<'a> {
    /// Begin a compute pass running `pipeline`.
    pub fn compute_pass<'g>(&'g mut self, name: &str, pipeline: &'a Pipeline) -> ComputePass<'g, 'a> {
        ComputePass { graph: self, name: name.into(), pipeline, declared: Vec::new(), constants: Vec::new() }
    }
}

impl<'a> ComputePass<'_, 'a> {
    fn next(mut self, bind: Bind) -> Self {
        self.declared.push(bind);
        self
    }

    /// The next binding: read (a sampled image, a storage or uniform
    /// buffer, a storage image).
    pub fn read(self, h: impl Into<Bound>) -> Self {
        self.next(Bind::read(h))
    }

    /// The next binding: written, not read (a storage buffer or image).
    pub fn write(self, h: impl Into<Bound>) -> Self {
        self.next(Bind::write(h))
    }

    /// The next binding: read and written.
    pub fn read_write(self, h: impl Into<Bound>) -> Self {
        self.next(Bind::read_write(h))
    }

    /// The next bindings, each as declared (a set another module declares,
    /// as `render::environment::EnvironmentInputs::binds`).
    pub fn binds(self, binds: impl IntoIterator<Item = Bind>) -> Self {
        binds.into_iter().fold(self, Self::next)
    }

    /// The next binding: a sampler.
    pub fn sampler(self, s: &Sampler) -> Self {
        self.next(Bind::sampler(s.raw))
    }

    /// The push constants, exactly the size the shader reflects.
    pub fn constants(mut self, bytes: &[u8]) -> Self {
        self.constants = bytes.to_vec();
        self
    }

    /// Add the pass, running `invocations` invocations (per axis) in as
    /// many workgroups of the shader's local size as cover them.
    pub fn dispatch(self, invocations: [u32; 3]) {
        let groups = self.pipeline.groups(invocations);
        self.dispatch_groups(groups);
    }

    /// Add the pass, running `groups` workgroups (per axis).
    pub fn dispatch_groups(self, groups: [u32; 3]) {
        let ComputePass { graph, name, pipeline, declared, constants } = self;
        graph.add_pass(&name, |p| {
            let bindings = p.bind(pipeline, &declared);
            let expected = pipeline.layout.push_size;
            if constants.len() != expected as usize {
                let pipeline = pipeline.layout.name.clone();
                p.fail(BindingError::Constants { pass: name.clone(), pipeline, given: constants.len(), expected });
            }
            p.compute(move |cmd: vk::CommandBuffer, res| {
                bindings.bind(cmd, res);
                if !constants.is_empty() {
                    pipeline.layout.push(cmd, &constants);
                }
                let [x, y, z] = groups;
                unsafe { res.device().cmd_dispatch(cmd, x, y, z) };
            });
        });
    }
}
