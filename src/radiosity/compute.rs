//! One compute dispatch inside a frame-graph pass, the way every radiosity
//! kernel that binds only storage buffers is recorded: a descriptor set
//! from the frame's arena with the buffers in bindings 0.., the push
//! constants, `groups` workgroups along x.

use super::bytes::of_u32;
use crate::graph::{BufferHandle, Resources};
use crate::vk::pipeline::{Descriptor, Pipeline};
use ash::vk;

pub fn dispatch(
    cmd: vk::CommandBuffer,
    res: &Resources,
    (name, pipeline): (&str, &Pipeline),
    bound: &[BufferHandle],
    push: &[u32],
    groups: u32,
) {
    // Failures are bugs: the bindings come from the shader's reflection.
    let set = res.descriptor_set(name, &pipeline.layout, 0).expect("a descriptor set");
    for (binding, b) in bound.iter().enumerate() {
        set.write(binding as u32, Descriptor::Buffer(res.buffer(*b))).expect("a buffer binding");
    }
    pipeline.bind(cmd);
    pipeline.bind_set(cmd, 0, &set);
    pipeline.layout.push(cmd, &of_u32(push));
    unsafe { res.device().cmd_dispatch(cmd, groups, 1, 1) };
}
