//! A fullscreen pass: one triangle (shaders/post/fullscreen.vert), a
//! fragment shader that reads one input image (`texture2D` at binding 0, its
//! `sampler` at binding 1), optionally a storage buffer (binding 2), and
//! push constants, written to a new LDR image; bound in declared order
//! (`graph/bindings.rs`).
//! The tonemap, the depth view and the G-buffer views are this pass with
//! their own shaders; `declare_pass` is the pass itself, which the deferred
//! lighting and SSAO's passes declare too.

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
        let mut declared = vec![Bind::read(input), Bind::sampler(self.sampler.raw)];
        declared.extend(buffer.map(Bind::read));
        let out = ("display", ImageDesc::new(options.width, options.height, LDR_FORMAT));
        declare_pass(graph, self.name, out, &self.pipeline, &declared, push)
    }
}

/// Declare pass `name`: one triangle over a new image (`image`: its name
/// and description) drawn by `pipeline`, its resources bound in the order
/// `declared`, with the push constants `push` (none when empty); returns
/// the image.
pub fn declare_pass<'a>(
    graph: &mut FrameGraph<'a>,
    name: &str,
    (image, desc): (&str, ImageDesc),
    pipeline: &'a Pipeline,
    declared: &[Bind],
    push: Vec<u8>,
) -> ImageHandle {
    graph.add_pass(name, |p| {
        let out = p.create_image(image, desc);
        let bindings = p.bind(pipeline, declared);
        p.color(out, Load::DontCare);
        p.raster(move |cmd, res| {
            bindings.bind(cmd, res);
            if !push.is_empty() {
                pipeline.layout.push(cmd, &push);
            }
            unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
        });
        out
    })
}
