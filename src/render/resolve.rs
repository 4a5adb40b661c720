//! The MSAA resolve of the GPU paths, forward and deferred (issue 16 item 4; the lecture's
//! supersampling with a box filter, section 52's remedy for aliasing): the
//! geometry passes draw into multisampled radiance and depth(-stencil), and
//! this pass, drawing nothing, resolves them when it ends: radiance by the
//! average of each pixel's samples (a box filter over linear HDR radiance,
//! before the post chain's tonemap), depth by sample 0 (what the depth
//! view, the readbacks and the post chain read). The resolve is an access
//! of the frame graph (`Access::ColorResolve`, `Access::DepthResolve`),
//! so its barriers are derived like any other.
//! Oracle: tests/msaa.rs (the resolved image against the CPU reference
//! supersampled 4×4 with the same box filter, `reference/raycast.rs`).

use crate::graph::{FrameGraph, ImageHandle, Load, ResourceKind};
use crate::vk::ImageDesc;

/// Declare the resolve of multisampled `radiance` and `depth` into new
/// single-sample images; returns them (radiance, depth).
pub fn declare(graph: &mut FrameGraph<'_>, radiance: ImageHandle, depth: ImageHandle) -> (ImageHandle, ImageHandle) {
    let single = |graph: &FrameGraph<'_>, h: ImageHandle| match &graph.resources[h.0 .0].kind {
        ResourceKind::Image(d) => ImageDesc::new(d.width, d.height, d.format),
        ResourceKind::Buffer { .. } => unreachable!("attachments are images"),
    };
    let (radiance_desc, depth_desc) = (single(graph, radiance), single(graph, depth));
    graph.add_pass("msaa resolve", |p| {
        let resolved = p.create_image("radiance (resolved)", radiance_desc);
        let resolved_depth = p.create_image("depth (resolved)", depth_desc);
        p.color(radiance, Load::Keep);
        p.depth_read(depth);
        p.resolve(radiance, resolved);
        p.resolve(depth, resolved_depth);
        p.raster(|_, _| {});
        (resolved, resolved_depth)
    })
}
