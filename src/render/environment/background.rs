//! The forward path's background: where the depth pre-pass left the far
//! plane, the environment's radiance along the view ray (or the scene's
//! background colour), drawn before the shading passes so blended objects
//! composite over it. A fullscreen triangle on the far plane with the
//! depth test `equal`. The deferred lighting pass does the same for
//! pixels without a surface. Shaders: shaders/environment/background.*.
//! Oracle: tests/ibl.rs (the furnace's background is 1; the
//! background against the environment sampled on the CPU).

use crate::graph::{FrameGraph, ImageHandle, Load};
use crate::render::frame::Geometry;
use crate::render::{Error, HDR_FORMAT};
use crate::vk::bytes::of_f32;
use crate::vk::pipeline::{Blend, DepthState, GraphicsDesc, Pipeline};
use crate::vk::reflect::shaders;
use crate::vk::Context;
use ash::vk;
use std::sync::Arc;

/// The background's pipeline, for a depth buffer of `depth_format` with
/// `samples` a pixel.
pub fn pipeline(ctx: &Arc<Context>, depth_format: vk::Format, samples: u32) -> Result<Pipeline, Error> {
    let desc = GraphicsDesc {
        depth_format: Some(depth_format),
        samples,
        depth: DepthState { test: true, write: false, compare: vk::CompareOp::EQUAL },
        blend: Blend::Off,
        ..GraphicsDesc::fullscreen(
            &shaders::ENVIRONMENT_BACKGROUND_VERT,
            &shaders::ENVIRONMENT_BACKGROUND_FRAG,
            &[HDR_FORMAT],
        )
    };
    Ok(Pipeline::graphics(ctx, "environment background", &desc)?)
}

/// Declare the background into `radiance` (cleared here) over the
/// pre-pass's `depth`, when the scene has an environment; returns how the
/// next pass loads `radiance` (cleared to black without one).
pub fn declare<'a>(
    graph: &mut FrameGraph<'a>,
    geometry: &Geometry<'a>,
    pipeline: &'a Pipeline,
    (radiance, depth): (ImageHandle, ImageHandle),
) -> Load {
    let black = Load::Clear([0.0, 0.0, 0.0, 1.0]);
    if geometry.scene.environment.is_none() {
        return black;
    }
    let environment = &geometry.draws.scene.environment.set;
    let inputs = geometry.inputs.environment;
    let (w, h) = geometry.extent;
    // The finite projection: shadow volumes draw with the far plane at
    // infinity, where the far point of a ray has w = 0.
    let mut push = of_f32(&geometry.camera.view_proj(w, h).inverse().to_cols_array());
    push.extend(of_f32(&[w as f32, h as f32, 0.0, 0.0]));
    graph.add_pass("environment background", |p| {
        p.color(radiance, black);
        p.depth_read(depth);
        inputs.declare_reads(p);
        p.raster(move |cmd, res| {
            pipeline.bind(cmd);
            pipeline.bind_set(cmd, super::ENVIRONMENT_SET, environment);
            pipeline.layout.push(cmd, &push);
            unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
        });
    });
    Load::Keep
}
