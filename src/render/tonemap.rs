//! Tonemapping (lecture section 65): exposure, Reinhard's x / (1 + x) per
//! channel, and the exact sRGB transfer function, from the HDR radiance to
//! the display image. Shader: `shaders/post/tonemap.frag`; oracle:
//! `reference/color.rs`.

use super::fullscreen::Fullscreen;
use super::{Error, RenderOptions};
use crate::graph::{FrameGraph, ImageHandle};
use crate::vk::reflect::shaders;
use crate::vk::Context;
use std::sync::Arc;

pub struct Tonemap(Fullscreen);

impl Tonemap {
    pub fn new(ctx: &Arc<Context>) -> Result<Tonemap, Error> {
        Ok(Tonemap(Fullscreen::new(ctx, "tonemap", &shaders::POST_TONEMAP_FRAG)?))
    }

    /// Declare the tonemap pass reading `hdr`; returns the display image.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, hdr: ImageHandle, options: &RenderOptions) -> ImageHandle {
        self.0.declare(graph, hdr, options, options.exposure.to_le_bytes().to_vec())
    }
}
