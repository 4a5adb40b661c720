//! The post chain (lecture sections 53–54 and 65 will plug in here: SSAO,
//! glow, the anti-aliasing resolve): after the geometry passes, each stage
//! of the chain declares its passes over the frame's images and may
//! replace its radiance; the display stage then makes what the screen
//! shows: the tonemapped radiance (`tonemap.rs`), the depth view
//! (`depth_view.rs`) or a G-buffer attachment (`gbuffer_view.rs`), as the
//! plan's `Show` says. A new post pass is a `PostStage` added to
//! `Post::new`'s list for the plans that ask for it; the frame assembly
//! does not change.
//! Oracle: the tonemap's `reference/color.rs` through every golden image;
//! the views through tests/view.rs (each shown with zero validation
//! messages) and tests/render.rs (the depth view's culling).

pub mod anaglyph;
pub mod depth_view;
pub mod fullscreen;
pub mod gbuffer_view;
pub mod glow;
pub mod glow_blur;
pub mod glow_sources;
pub mod ssao;
pub mod tonemap;

use super::deferred::GBuffer;
use super::{Error, RenderOptions};
use crate::graph::{FrameGraph, ImageHandle};
use crate::scene::{Camera, Scene};
use crate::settings::{Show, Technique};
use crate::vk::Context;
use std::sync::Arc;

/// What the post stages see of a frame.
pub struct PostFrame<'f> {
    /// Linear radiance (HDR_FORMAT): a stage that changes it replaces it.
    pub radiance: ImageHandle,
    /// The geometry passes' depth.
    pub depth: ImageHandle,
    pub gbuffer: Option<&'f GBuffer>,
    pub scene: &'f Scene,
    pub camera: &'f Camera,
    pub technique: &'f Technique,
    pub options: &'f RenderOptions,
}

/// A stage of the post chain: declares its passes over `frame`, reading
/// what it needs and replacing `frame.radiance` if it changes it.
pub trait PostStage {
    fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, frame: &mut PostFrame<'_>);
}

/// The chain's stages and the display stages.
pub struct Post {
    /// HDR stages in order: glow (`glow.rs`, when the plan has it on).
    pub(super) stages: Vec<Box<dyn PostStage>>,
    tonemap: tonemap::Tonemap,
    depth_view: depth_view::DepthView,
    gbuffer_view: gbuffer_view::GBufferView,
    /// A stereo plan's two display images made one.
    pub anaglyph: anaglyph::Anaglyph,
}

impl Post {
    pub fn new(ctx: &Arc<Context>) -> Result<Post, Error> {
        Ok(Post {
            stages: vec![Box::new(glow::Glow::new(ctx)?)],
            tonemap: tonemap::Tonemap::new(ctx)?,
            depth_view: depth_view::DepthView::new(ctx)?,
            gbuffer_view: gbuffer_view::GBufferView::new(ctx)?,
            anaglyph: anaglyph::Anaglyph::new(ctx)?,
        })
    }

    /// Add a stage at the chain's end.
    pub fn push(&mut self, stage: Box<dyn PostStage>) {
        self.stages.push(stage);
    }

    /// Declare the chain over `frame`, then the display stage; returns the
    /// display image (LDR_FORMAT). `frame.radiance` is then the chain's.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, frame: &mut PostFrame<'_>) -> ImageHandle {
        for stage in &self.stages {
            stage.declare(graph, frame);
        }
        match frame.options.show {
            Show::Final => self.tonemap.declare(graph, frame.radiance, frame.options, frame.technique.gamut),
            Show::Depth => {
                self.depth_view.declare(graph, frame.depth, (frame.scene, frame.camera), frame.technique, frame.options)
            }
            attachment => {
                let g = frame.gbuffer.expect("the plan shows attachments only on the deferred path");
                self.gbuffer_view.declare(graph, g, attachment, frame.options)
            }
        }
    }
}
