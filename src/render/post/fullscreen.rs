//! A fullscreen pass: one triangle (shaders/post/fullscreen.vert), a
//! fragment shader that reads one input image (`texture2D` at binding 0, its
//! `sampler` at binding 1), optionally a storage buffer (binding 2), and
//! push constants, written to a new LDR image; bound in declared order
//! (`graph/bindings.rs`).
//! The tonemap, the depth view and the G-buffer views are this pass with
//! their own shaders.

use crate::graph::{Bind, BufferHandle, FrameGraph, ImageHandle, Load};
use crate::render::{Error, RenderOptions, LDR_FORMAT};
use crate::vk::pipeline::{GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::{shaders, Shader};
use crate::vk::{Context, ImageDesc};
use std::sync::Arc;

pub struct Fullscreen {
    name: &'static str,
    pipeline: Pipeline,
    sampler: Sampler,
}

impl Fullscreen {
    pub fn new(ctx: &Arc<Context>, name: &'static str, fragment: &Shader) -> Result<Fullscreen, Error> {
        let pipeline = Pipeline::graphics(
            ctx,
            name,
            &GraphicsDesc::fullscreen(&shaders::POST_FULLSCREEN_VERT, fragment, &[LDR_FORMAT]),
        )?;
        let sampler = Sampler::nearest(ctx, &format!("{name} sampler"))?;
        Ok(Fullscreen { name, pipeline, sampler })
    }

    /// Declare the pass reading `input` (and `buffer` at binding 2, for
    /// shaders that read one); returns the display image it writes.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        (input, buffer): (ImageHandle, Option<BufferHandle>),
        options: &RenderOptions,
        push: Vec<u8>,
    ) -> ImageHandle {
        graph.add_pass(self.name, |p| {
            let out = p.create_image("display", ImageDesc::new(options.width, options.height, LDR_FORMAT));
            let mut declared = vec![Bind::read(input), Bind::sampler(self.sampler.raw)];
            declared.extend(buffer.map(Bind::read));
            let bindings = p.bind(&self.pipeline, &declared);
            p.color(out, Load::DontCare);
            p.raster(move |cmd, res| {
                bindings.bind(cmd, res);
                if !push.is_empty() {
                    self.pipeline.layout.push(cmd, &push);
                }
                unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
            });
            out
        })
    }
}
