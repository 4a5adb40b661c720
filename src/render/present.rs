//! The present pass: blit the display image into the acquired swapchain
//! image (any size or channel order), which the graph then leaves in
//! PRESENT_SRC_KHR.

use crate::graph::{Access, FrameGraph, ImageHandle};
use ash::vk;

pub fn declare(graph: &mut FrameGraph<'_>, display: ImageHandle, swapchain: ImageHandle) {
    graph.add_pass("present blit", |p| {
        p.read(display, Access::TransferSrc);
        p.write(swapchain, Access::TransferDst);
        p.transfer(move |cmd, res| {
            let corner = |e: vk::Extent2D| vk::Offset3D { x: e.width as i32, y: e.height as i32, z: 1 };
            let layers = vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1);
            let region = vk::ImageBlit::default()
                .src_subresource(layers)
                .src_offsets([vk::Offset3D::default(), corner(res.extent(display))])
                .dst_subresource(layers)
                .dst_offsets([vk::Offset3D::default(), corner(res.extent(swapchain))]);
            unsafe {
                res.device().cmd_blit_image(
                    cmd,
                    res.image(display),
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    res.image(swapchain),
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[region],
                    vk::Filter::NEAREST,
                )
            };
        });
    });
}
