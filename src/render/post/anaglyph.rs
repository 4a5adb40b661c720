//! The stereo pair composed on the GPU (lecture section 9): both eyes'
//! display images into one red-cyan anaglyph (shaders/post/anaglyph.frag),
//! as the viewer shows a stereo plan; bound in declared order
//! (`graph/bindings.rs`). Oracle: tests/stereo.rs, equal byte
//! for byte to `render/stereo.rs`'s CPU composition of the same two views.

use crate::graph::{Bind, FrameGraph, ImageHandle, Load};
use crate::render::{Error, RenderOptions, LDR_FORMAT};
use crate::vk::pipeline::{GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Context, ImageDesc};
use std::sync::Arc;

pub struct Anaglyph {
    pipeline: Pipeline,
    sampler: Sampler,
}

impl Anaglyph {
    pub fn new(ctx: &Arc<Context>) -> Result<Anaglyph, Error> {
        let desc =
            GraphicsDesc::fullscreen(&shaders::POST_FULLSCREEN_VERT, &shaders::POST_ANAGLYPH_FRAG, &[LDR_FORMAT]);
        Ok(Anaglyph {
            pipeline: Pipeline::graphics(ctx, "anaglyph", &desc)?,
            sampler: Sampler::nearest(ctx, "anaglyph sampler")?,
        })
    }

    /// Declare the composition of the `left` and `right` display images;
    /// returns the anaglyph (LDR_FORMAT).
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        (left, right): (ImageHandle, ImageHandle),
        options: &RenderOptions,
    ) -> ImageHandle {
        graph.add_pass("anaglyph", |p| {
            let out = p.create_image("anaglyph", ImageDesc::new(options.width, options.height, LDR_FORMAT));
            let declared = [Bind::read(left), Bind::read(right), Bind::sampler(self.sampler.raw)];
            let bindings = p.bind(&self.pipeline, &declared);
            p.color(out, Load::DontCare);
            p.raster(move |cmd, res| {
                bindings.bind(cmd, res);
                unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
            });
            out
        })
    }
}
