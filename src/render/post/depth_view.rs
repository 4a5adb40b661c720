//! The depth view: the depth pre-pass's buffer shown as eye-space distance
//! (shaders/post/depth_view.frag), on either path. Selected by `Show::Depth`; the graph then culls the
//! shading pass, whose output nothing reads.

use super::fullscreen::Fullscreen;
use crate::graph::{FrameGraph, ImageHandle};
use crate::render::{Error, RenderOptions};
use crate::scene::{Camera, Scene};
use crate::settings::Technique;
use crate::vk::bytes::of_f32;
use crate::vk::reflect::shaders;
use crate::vk::Context;
use std::sync::Arc;

pub struct DepthView(Fullscreen);

/// Eye-space depth range of the scene's vertices from `camera`.
fn depth_range(scene: &Scene, camera: &Camera) -> (f32, f32) {
    let view = camera.view().as_mat4();
    let depths = scene.objects.iter().flat_map(|o| o.world_positions()).map(|p| -view.transform_point3(p).z);
    let (lo, hi) = depths.fold((f32::MAX, f32::MIN), |(lo, hi), z| (lo.min(z), hi.max(z)));
    let near = camera.near as f32;
    (lo.max(near), hi.max(lo.max(near) + 1e-3))
}

impl DepthView {
    pub fn new(ctx: &Arc<Context>) -> Result<DepthView, Error> {
        Ok(DepthView(Fullscreen::new(ctx, "depth view", &shaders::POST_DEPTH_VIEW_FRAG)?))
    }

    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        depth: ImageHandle,
        (scene, camera): (&Scene, &Camera),
        technique: &Technique,
        options: &RenderOptions,
    ) -> ImageHandle {
        let (nearest, farthest) = depth_range(scene, camera);
        // Shadow volumes put the far plane at infinity; a far plane this far
        // gives the same eye depths to f32 precision.
        let far = if technique.volumes().is_some() { 1e30 } else { camera.far as f32 };
        // Parallel projections store depth linearly (1: weigh that inverse in).
        let parallel = if camera.orthographic.is_some() { 1.0 } else { 0.0 };
        let params = [camera.near as f32, far, nearest, farthest, parallel];
        self.0.declare(graph, (depth, None), options, of_f32(&params))
    }
}
