//! A picture made on the CPU as the frame's display image: the software
//! path's (`software/`, the lecture's pipeline of sections 17 and 39) in
//! the viewer. The host writes display RGBA8 into a buffer, a transfer
//! pass copies it into the image the present pass blits. Oracle:
//! `tests/view.rs` (the software path live, zero validation messages).

use crate::graph::{Access, FrameGraph, ImageHandle};
use crate::render::LDR_FORMAT;
use crate::vk::memory::Buffer;
use crate::vk::ImageDesc;
use ash::vk;

/// Declare the display image of `extent` filled from `pixels`, a
/// host-written buffer of its RGBA8 rows, top to bottom.
pub fn declare_upload<'a>(graph: &mut FrameGraph<'a>, pixels: &'a Buffer, extent: (u32, u32)) -> ImageHandle {
    let source = graph.import_buffer(pixels, Some(Access::HostWrite), None);
    graph.add_pass("upload CPU image", |p| {
        let display = p.create_image("display", ImageDesc::new(extent.0, extent.1, LDR_FORMAT));
        p.read(source, Access::TransferSrc);
        p.write(display, Access::TransferDst);
        p.transfer(move |cmd, res| {
            let layers = vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1);
            let region = vk::BufferImageCopy::default().image_subresource(layers).image_extent(vk::Extent3D {
                width: extent.0,
                height: extent.1,
                depth: 1,
            });
            unsafe {
                res.device().cmd_copy_buffer_to_image(
                    cmd,
                    res.buffer(source),
                    res.image(display),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                )
            };
        });
        display
    })
}
