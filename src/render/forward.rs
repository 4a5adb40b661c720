//! Forward shading (lecture sections 41–46, the lighting models of
//! shaders/common/brdf.glsl; section 55's Phong, Gouraud and flat
//! shading): after the depth pre-pass, one pass draws the opaque and
//! masked objects with every light (weighed by their shadow maps when the
//! frame has them), then the blended ones back to front. Back faces are
//! culled except for double-sided materials. The other paths reuse its
//! shading pass: shadow volumes add one light at a time, the deferred path
//! draws its blended objects with it.
//!
//! Every vertex shader computes gl_Position by the same `clip_position()`
//! of shaders/common/draw.glsl; `invariant` would be the formal guarantee,
//! but glslang puts it on a block member, which the validation layer's
//! SPIR-V checker warns about. Shaders: `shaders/forward/`.
//! Oracle: the CPU ray caster (`reference/raycast.rs`) through the golden
//! images and radiance tests of tests/render.rs, tests/scene_files.rs and
//! tests/shading_methods.rs.

use super::draw::variants::Stage;
use super::frame::Geometry;
use super::instances::Run;
use super::shadow_maps::{FrameMaps, SHADOW_SET};
use super::HDR_FORMAT;
use crate::graph::{FrameGraph, ImageHandle, Load};
use crate::vk::ImageDesc;

/// Where a shading pass draws: the radiance (how it loads) and the depth
/// it tests without writing.
#[derive(Debug, Clone, Copy)]
pub struct Target {
    pub radiance: ImageHandle,
    pub load: Load,
    pub depth: ImageHandle,
}

/// Declare the forward shading of a frame over the pre-pass's `depth`:
/// every light in one pass (with `maps`, when the frame has shadow maps);
/// returns the radiance.
pub fn declare<'a>(
    graph: &mut FrameGraph<'a>,
    geometry: &Geometry<'a>,
    depth: ImageHandle,
    maps: Option<FrameMaps<'a>>,
) -> ImageHandle {
    let (w, h) = geometry.extent;
    let radiance = graph.create_image("radiance", ImageDesc::new(w, h, HDR_FORMAT).with_samples(geometry.samples));
    let mut runs = geometry.runs.opaque.clone();
    runs.extend(geometry.runs.blended.iter().copied());
    let background = geometry.draws.pipelines.background();
    let load = super::environment::background::declare(graph, geometry, background, (radiance, depth));
    let target = Target { radiance, load, depth };
    shading_pass(graph, "forward lambert", geometry, target, (runs, Stage::Shade), geometry.every_light(), maps);
    radiance
}

/// Declare the blended objects drawn forward with every light over
/// `target` (they take no shadows), if the frame has any.
pub fn declare_blended<'a>(graph: &mut FrameGraph<'a>, geometry: &Geometry<'a>, target: Target) {
    if geometry.runs.blended.is_empty() {
        return;
    }
    let runs = (geometry.runs.blended.clone(), Stage::Shade);
    shading_pass(graph, "forward blended", geometry, target, runs, geometry.every_light(), None);
}

/// A pass drawing `runs` with `stage`'s pipelines into `target`, reading
/// the frame's shadow maps where it has them.
pub fn shading_pass<'a>(
    graph: &mut FrameGraph<'a>,
    name: &str,
    geometry: &Geometry<'a>,
    target: Target,
    (runs, stage): (Vec<Run>, Stage),
    push: Vec<u8>,
    maps: Option<FrameMaps<'a>>,
) {
    let draws = geometry.draws;
    let inputs = geometry.inputs.clone();
    graph.add_pass(name, |p| {
        p.color(target.radiance, target.load);
        p.depth_read(target.depth);
        inputs.declare(p, true, true);
        if let Some(m) = maps {
            m.declare_reads(p);
        }
        p.raster(move |cmd, res| {
            // None when no pipeline of the frame reads the maps (every
            // material blended: they take no shadows).
            let layout = draws.pipelines.shading_layout_with(SHADOW_SET);
            let set = maps.zip(layout).map(|(m, layout)| m.descriptor_set(res, layout));
            draws.bind_streams(cmd, res, &inputs);
            draws.draw_runs(cmd, res, &push, (&runs, stage), set.as_ref());
        });
    });
}
