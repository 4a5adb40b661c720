//! One compute dispatch inside a frame-graph pass, the way every radiosity
//! kernel is recorded: a descriptor set from the frame's arena with the
//! resources in bindings 0.. of set 0, the push constants, `groups`
//! workgroups along x.

use crate::graph::{Access, BufferHandle, ImageHandle, Resources};
use crate::vk::bytes::of_u32;
use crate::vk::pipeline::{Descriptor, Pipeline};
use ash::vk;

/// A resource in the next binding.
#[derive(Clone, Copy)]
pub enum Bound {
    Buffer(BufferHandle),
    /// An image read through a sampler (`Access::SampledCompute`).
    Sampled(ImageHandle),
    Sampler(vk::Sampler),
}

/// A dispatch whose bindings are all storage buffers.
pub fn dispatch(
    cmd: vk::CommandBuffer,
    res: &Resources,
    kernel: (&str, &Pipeline),
    buffers: &[BufferHandle],
    push: &[u32],
    groups: u32,
) {
    let bound: Vec<Bound> = buffers.iter().map(|&b| Bound::Buffer(b)).collect();
    dispatch_with(cmd, res, kernel, &bound, push, groups);
}

/// A dispatch with `bound` in bindings 0.., in order.
pub fn dispatch_with(
    cmd: vk::CommandBuffer,
    res: &Resources,
    (name, pipeline): (&str, &Pipeline),
    bound: &[Bound],
    push: &[u32],
    groups: u32,
) {
    // Failures are bugs: the bindings come from the shader's reflection.
    let set = res.descriptor_set(name, &pipeline.layout, 0).expect("a descriptor set");
    let layout = Access::SampledCompute.info().layout;
    for (binding, b) in bound.iter().enumerate() {
        let what = match *b {
            Bound::Buffer(h) => Descriptor::Buffer(res.buffer(h)),
            Bound::Sampled(h) => Descriptor::Image(res.sampled_view(h), layout),
            Bound::Sampler(s) => Descriptor::Sampler(s),
        };
        set.write(binding as u32, what).expect("a binding the shader declares");
    }
    pipeline.bind(cmd);
    pipeline.bind_set(cmd, 0, &set);
    pipeline.layout.push(cmd, &of_u32(push));
    unsafe { res.device().cmd_dispatch(cmd, groups, 1, 1) };
}
