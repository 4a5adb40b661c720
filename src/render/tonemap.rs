//! Tonemapping (lecture section 65): exposure, Reinhard's x / (1 + x) per
//! channel, and the exact sRGB transfer function, from the HDR radiance to
//! the display image. Shader: `shaders/post/tonemap.frag`; oracle:
//! `reference/color.rs`.

use super::{Error, RenderOptions, LDR_FORMAT};
use crate::graph::{Access, FrameGraph, ImageHandle, Load};
use crate::vk::pipeline::{DepthState, Descriptor, DescriptorSet, GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Context, ImageDesc};
use ash::vk;
use std::sync::Arc;

pub struct Tonemap {
    pipeline: Pipeline,
    set: DescriptorSet,
    sampler: Sampler,
}

impl Tonemap {
    pub fn new(ctx: &Arc<Context>) -> Result<Tonemap, Error> {
        let pipeline = Pipeline::graphics(
            ctx,
            "tonemap",
            &GraphicsDesc {
                vertex: &shaders::POST_FULLSCREEN_VERT,
                fragment: Some(&shaders::POST_TONEMAP_FRAG),
                color_formats: &[LDR_FORMAT],
                depth_format: None,
                depth: DepthState::NONE,
                cull: vk::CullModeFlags::NONE,
            },
        )?;
        let set = DescriptorSet::new(ctx, "tonemap input", &pipeline.layout, 0)?;
        let sampler = Sampler::nearest(ctx, "tonemap sampler")?;
        Ok(Tonemap { pipeline, set, sampler })
    }

    /// Declare the tonemap pass reading `hdr`; returns the display image.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, hdr: ImageHandle, options: &RenderOptions) -> ImageHandle {
        let exposure = options.exposure;
        graph.add_pass("tonemap", |p| {
            let ldr = p.create_image("display", ImageDesc::new(options.width, options.height, LDR_FORMAT));
            p.read(hdr, Access::SampledFragment);
            p.color(ldr, Load::DontCare);
            p.raster(move |cmd, res| {
                let layout = Access::SampledFragment.info().layout;
                // The image exists only now; the writes cannot fail for
                // bindings the reflection declares.
                self.set.write(0, Descriptor::Image(res.view(hdr), layout)).expect("tonemap binding 0");
                self.set.write(1, Descriptor::Sampler(self.sampler.raw)).expect("tonemap binding 1");
                self.pipeline.bind(cmd);
                self.pipeline.bind_set(cmd, 0, &self.set);
                self.pipeline.layout.push(cmd, &exposure.to_le_bytes());
                unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
            });
            ldr
        })
    }
}
