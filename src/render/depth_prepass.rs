//! The depth pre-pass of the forward path (lecture sections 41–46): the
//! opaque and alpha-masked objects drawn depth-only (masked ones through
//! the same alpha test as shading), so the shading passes test
//! LESS_OR_EQUAL against it without writing and shade each pixel once.
//! With shadow volumes its buffer also holds their stencil counts.
//! Oracle: the golden images of tests/render.rs (a pre-pass that disagreed
//! with shading would leave holes).

use super::draw::variants::Stage;
use super::frame::Geometry;
use crate::graph::{FrameGraph, ImageHandle, Load};
use crate::vk::ImageDesc;
use ash::vk;

/// Declare the pass into a new depth image of `format`; returns it.
pub fn declare<'a>(graph: &mut FrameGraph<'a>, geometry: &Geometry<'a>, format: vk::Format) -> ImageHandle {
    let (w, h) = geometry.extent;
    let draws = geometry.draws;
    let inputs = geometry.inputs.clone();
    let runs = geometry.runs.opaque.clone();
    let masked = draws.masked(&runs);
    let push = geometry.every_light();
    graph.add_pass("depth pre-pass", |p| {
        let depth = p.create_image("depth", ImageDesc::new(w, h, format).with_samples(geometry.samples));
        p.depth(depth, Load::ClearDepth(1.0));
        inputs.declare(p, false, masked);
        p.raster(move |cmd, res| {
            draws.bind_streams(cmd, res, &inputs);
            draws.draw_runs(cmd, res, &push, (&runs, Stage::Depth), None);
        });
        depth
    })
}
