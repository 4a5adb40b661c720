//! The readback pass: copy an image into a host-visible buffer, which the
//! graph leaves ready for the host (final access `HostRead`).

use crate::graph::{Access, FrameGraph, ImageHandle};
use crate::vk::Buffer;
use ash::vk;

pub fn declare<'a>(graph: &mut FrameGraph<'a>, name: &str, image: ImageHandle, buffer: &'a Buffer) {
    let target = graph.import_buffer(buffer, None, Some(Access::HostRead));
    graph.add_pass(name, |p| {
        p.read(image, Access::TransferSrc);
        p.write(target, Access::TransferDst);
        p.transfer(move |cmd, res| {
            let extent = res.extent(image);
            let region = vk::BufferImageCopy::default()
                .image_subresource(
                    vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1),
                )
                .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
            unsafe {
                res.device().cmd_copy_image_to_buffer(
                    cmd,
                    res.image(image),
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    res.buffer(target),
                    &[region],
                )
            };
        });
    });
}
