//! Tonemapping (lecture section 65): exposure, Reinhard's x / (1 + x) per
//! channel, and the exact sRGB transfer function, from the HDR radiance to
//! the display image; colours outside the sRGB gamut (a negative channel)
//! are clipped, or first brought in by the lecture's whole-image
//! desaturation (a compute pass finds the one factor, `shaders/post/
//! gamut.comp`). Shaders: `shaders/post/tonemap*.frag`; oracle:
//! `reference/color.rs`.

use super::fullscreen::Fullscreen;
use crate::graph::{Access, FrameGraph, ImageHandle};
use crate::render::{Error, RenderOptions};
use crate::scene::color::Gamut;
use crate::vk::pipeline::{Descriptor, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::Context;
use std::sync::Arc;

pub struct Tonemap {
    clip: Fullscreen,
    desaturate: Fullscreen,
    factor: Pipeline,
    sampler: Sampler,
}

/// 1.0f32's bits: the desaturation factor before any pixel lowers it.
const ONE_BITS: u32 = 0x3f80_0000;

impl Tonemap {
    pub fn new(ctx: &Arc<Context>) -> Result<Tonemap, Error> {
        Ok(Tonemap {
            clip: Fullscreen::new(ctx, "tonemap", &shaders::POST_TONEMAP_FRAG)?,
            desaturate: Fullscreen::new(ctx, "tonemap (desaturated)", &shaders::POST_TONEMAP_DESATURATE_FRAG)?,
            factor: Pipeline::compute(ctx, "gamut: desaturation factor", &shaders::POST_GAMUT_COMP)?,
            sampler: Sampler::nearest(ctx, "gamut sampler")?,
        })
    }

    /// Declare the tonemap pass reading `hdr` (after the desaturation
    /// factor's passes, when `gamut` asks for it); returns the display image.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        hdr: ImageHandle,
        options: &RenderOptions,
        gamut: Gamut,
    ) -> ImageHandle {
        let push = options.exposure.to_le_bytes().to_vec();
        match gamut {
            Gamut::Clip => self.clip.declare(graph, (hdr, None), options, push),
            Gamut::Desaturate => {
                let factor = self.declare_factor(graph, hdr, options);
                self.desaturate.declare(graph, (hdr, Some(factor)), options, push)
            }
        }
    }

    fn declare_factor<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        hdr: ImageHandle,
        options: &RenderOptions,
    ) -> crate::graph::BufferHandle {
        let factor = graph.add_pass("gamut: reset factor", |p| {
            let factor = p.create_buffer("desaturation factor", 4);
            p.write(factor, Access::TransferDst);
            p.transfer(move |cmd, res| unsafe {
                res.device().cmd_fill_buffer(cmd, res.buffer(factor), 0, 4, ONE_BITS)
            });
            factor
        });
        let (w, h) = (options.width, options.height);
        graph.add_pass("gamut: desaturation factor", |p| {
            p.read(hdr, Access::SampledCompute);
            p.write(factor, Access::StorageReadWriteCompute);
            p.compute(move |cmd, res| {
                // Per frame: the image and buffer exist only now; failures
                // are bugs (the bindings come from the reflection).
                let set = res.descriptor_set("gamut", &self.factor.layout, 0).expect("set");
                let layout = Access::SampledCompute.info().layout;
                set.write(0, Descriptor::Image(res.sampled_view(hdr), layout)).expect("binding 0: the radiance");
                set.write(1, Descriptor::Sampler(self.sampler.raw)).expect("binding 1: its sampler");
                set.write(2, Descriptor::Buffer(res.buffer(factor))).expect("binding 2: the factor");
                self.factor.bind(cmd);
                self.factor.bind_set(cmd, 0, &set);
                unsafe { res.device().cmd_dispatch(cmd, w.div_ceil(8), h.div_ceil(8), 1) };
            });
        });
        factor
    }
}
