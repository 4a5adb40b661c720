//! The readback pass: copy an image (one aspect of it) into a host-visible
//! buffer, which the graph leaves ready for the host (final access
//! `HostRead`).

use crate::graph::{Access, FrameGraph, ImageHandle};
use crate::vk::commands::copy_image_to_buffer;
use crate::vk::Buffer;
use ash::vk;

pub fn declare<'a>(
    graph: &mut FrameGraph<'a>,
    name: &str,
    image: ImageHandle,
    aspect: vk::ImageAspectFlags,
    buffer: &'a Buffer,
) {
    let target = graph.import_buffer(buffer, None, Some(Access::HostRead));
    graph.add_pass(name, |p| {
        p.read(image, Access::TransferSrc);
        p.write(target, Access::TransferDst);
        p.transfer(move |cmd, res| {
            copy_image_to_buffer(res.device(), cmd, res.image(image), aspect, res.extent(image), res.buffer(target))
        });
    });
}
