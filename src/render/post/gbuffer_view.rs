//! The G-buffer views (lecture section 52's attachments, as the viewer and
//! `--show` display them): albedo, normal, material and emissive through
//! shaders/post/gbuffer_view.frag, the object ids in false colour through
//! shaders/post/id_view.frag. Oracle: tests/view.rs shows each with zero
//! validation messages; the decodings are aov.rs's, whose values
//! tests/deferred.rs checks against the f64 reference.

use super::fullscreen::Fullscreen;
use crate::graph::{FrameGraph, ImageHandle};
use crate::render::deferred::GBuffer;
use crate::render::{Error, RenderOptions};
use crate::settings::Show;
use crate::vk::bytes::of_f32;
use crate::vk::reflect::shaders;
use crate::vk::Context;
use std::sync::Arc;

pub struct GBufferView {
    colours: Fullscreen,
    ids: Fullscreen,
}

impl GBufferView {
    pub fn new(ctx: &Arc<Context>) -> Result<GBufferView, Error> {
        Ok(GBufferView {
            colours: Fullscreen::new(ctx, "g-buffer view", &shaders::POST_GBUFFER_VIEW_FRAG)?,
            ids: Fullscreen::new(ctx, "id view", &shaders::POST_ID_VIEW_FRAG)?,
        })
    }

    /// Declare the view of `show`'s attachment of `g`; returns the display image.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        g: &GBuffer,
        show: Show,
        options: &RenderOptions,
    ) -> ImageHandle {
        // The one-hot weights of gbuffer_view.frag.
        let weights = match show {
            Show::Albedo => [1.0, 0.0, 0.0, 0.0],
            Show::Normal => [0.0, 1.0, 0.0, 0.0],
            Show::Material => [0.0, 0.0, 1.0, 0.0],
            Show::Emissive => [0.0, 0.0, 0.0, 1.0],
            Show::Id => return self.ids.declare(graph, (g.attachment("id"), None), options, Vec::new()),
            Show::Final | Show::Depth => unreachable!("post/mod.rs shows these itself"),
        };
        let mut push = of_f32(&weights);
        push.extend(of_f32(&[options.exposure, 0.0, 0.0, 0.0]));
        self.colours.declare(graph, (g.attachment(show.name()), None), options, push)
    }
}
