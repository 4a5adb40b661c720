//! Tonemapping (lecture section 65): exposure, Reinhard's x / (1 + x) per
//! channel, and the exact sRGB transfer function, from the HDR radiance to
//! the display image; colours outside the sRGB gamut (a negative channel)
//! are clipped, or first brought in by the lecture's whole-image
//! desaturation (a compute pass finds the one factor, `shaders/post/
//! gamut.comp`). Shaders: `shaders/post/tonemap*.frag`; oracle:
//! `reference/color.rs`.

use super::fullscreen::Fullscreen;
use crate::graph::{BufferHandle, FrameGraph, ImageHandle};
use crate::render::{Error, RenderOptions};
use crate::scene::color::Gamut;
use crate::vk::pipeline::{Pipeline, Sampler};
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
    ) -> BufferHandle {
        let factor = graph.create_buffer("desaturation factor", 4);
        graph.fill_buffer("gamut: reset factor", factor, ONE_BITS);
        (graph.compute_pass("gamut: desaturation factor", &self.factor))
            .read(hdr)
            .sampler(&self.sampler)
            .read_write(factor)
            .dispatch([options.width, options.height, 1]);
        factor
    }
}
