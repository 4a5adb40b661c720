//! The stereo pair composed on the GPU (lecture section 9): both eyes'
//! display images into one red-cyan anaglyph (shaders/post/anaglyph.frag),
//! as the viewer shows a stereo plan. Oracle: tests/stereo.rs, equal byte
//! for byte to `render/stereo.rs`'s CPU composition of the same two views.

use crate::graph::{Access, FrameGraph, ImageHandle, Load};
use crate::render::{Error, RenderOptions, LDR_FORMAT};
use crate::vk::pipeline::{Descriptor, GraphicsDesc, Pipeline, Sampler};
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
            p.read(left, Access::SampledFragment);
            p.read(right, Access::SampledFragment);
            p.color(out, Load::DontCare);
            p.raster(move |cmd, res| {
                // Failures here are bugs: the bindings come from reflection.
                let set = res.descriptor_set("anaglyph", &self.pipeline.layout, 0).expect("descriptor set");
                let layout = Access::SampledFragment.info().layout;
                set.write(0, Descriptor::Image(res.sampled_view(left), layout)).expect("binding 0: the left view");
                set.write(1, Descriptor::Image(res.sampled_view(right), layout)).expect("binding 1: the right view");
                set.write(2, Descriptor::Sampler(self.sampler.raw)).expect("binding 2: the sampler");
                self.pipeline.bind(cmd);
                self.pipeline.bind_set(cmd, 0, &set);
                unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
            });
            out
        })
    }
}
