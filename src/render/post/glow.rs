//! Glow (lecture section 53, slides 334–340): a halo around lamps and
//! emitters, as a stage of the post chain when the plan has glow on.
//!
//! - **Sources on billboards** (`glow_sources.rs`): emissive objects and
//!   lights with `glow = true`, drawn by a compute pass
//!   (`shaders/post/glow_sources.comp`) into an image larger than the
//!   frame by the blur's reach d = ⌈3σ⌉ on every side: a source just off
//!   screen is still drawn there and glows into the frame, the lecture's
//!   "keeps the glow at the frame edge".
//! - **Pixel counts set the multiplier** (the glow follows the source's
//!   image size): the same pass counts each source's pixels, all of them
//!   and the visible ones (not behind the scene's depth by more than a
//!   tolerance; off the frame nothing hides them); `glow_weigh.comp` then
//!   scales each source pixel by intensity × visible / all, so a source's
//!   glow energy is intensity × its radiance × its visible pixels, spread
//!   over its whole billboard: it grows with the source's image size and
//!   fades (rather than being cut) as the source goes behind something.
//! - **The separable blur** with pixel-integrated Gaussian weights,
//!   zero-extended (`glow_blur.rs`).
//! - **The propagated source depth**: the sources' depth travels in alpha
//!   through the blur as its minimum over the taps; the composite
//!   (`glow_composite.frag`) adds the glow where the scene lies no nearer
//!   than it, so a halo does not paint over what stands in front of it.
//!
//! Oracles (tests/glow.rs): the weights' sum (unit test in
//! `glow_blur.rs`); the GPU blur of an impulse and of a disc against the f64
//! convolution of `reference/glow.rs`; a source at the frame's edge keeps
//! its glow, its frame pixels against that convolution of its known
//! pixels; the glowing Cornell box and a glowing point light as goldens;
//! zero validation messages with glow on and off, forward and deferred.

use super::glow_blur::{upload, GlowBlur};
use super::{PostFrame, PostStage};
use crate::graph::{Bind, FrameGraph, Load};
use crate::render::{Error, HDR_FORMAT};
use crate::vk::pipeline::{GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Context, ImageDesc};
use std::sync::Arc;

pub struct Glow {
    sources: Pipeline,
    weigh: Pipeline,
    blur: GlowBlur,
    composite: Pipeline,
    sampler: Sampler,
}

impl Glow {
    pub fn new(ctx: &Arc<Context>) -> Result<Glow, Error> {
        let composite =
            GraphicsDesc::fullscreen(&shaders::POST_FULLSCREEN_VERT, &shaders::POST_GLOW_COMPOSITE_FRAG, &[HDR_FORMAT]);
        Ok(Glow {
            sources: Pipeline::compute(ctx, "glow: sources", &shaders::POST_GLOW_SOURCES_COMP)?,
            weigh: Pipeline::compute(ctx, "glow: multiplier", &shaders::POST_GLOW_WEIGH_COMP)?,
            blur: GlowBlur::new(ctx)?,
            composite: Pipeline::graphics(ctx, "glow: composite", &composite)?,
            sampler: Sampler::nearest(ctx, "glow sampler")?,
        })
    }
}

impl PostStage for Glow {
    fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, frame: &mut PostFrame<'_>) {
        let Some(glow) = frame.technique.glow else { return };
        let (width, height) = (frame.options.width, frame.options.height);
        let billboards = super::glow_sources::billboards(frame.scene, frame.camera, &glow, (width, height));
        if billboards.count == 0 {
            return;
        }
        let d = glow.radius();
        let extended = [width + 2 * d, height + 2 * d];
        let pixels = extended[0] as u64 * extended[1] as u64;
        let sources = upload(graph, "glow sources", billboards.sources);
        let vertices = upload(graph, "glow billboards", billboards.vertices);
        let emission = graph.create_buffer("glow emission", pixels * 16);
        let ids = graph.create_buffer("glow source ids", pixels * 4);
        let counts = graph.create_buffer("glow pixel counts", billboards.count as u64 * 8);
        graph.fill_buffer("glow: reset pixel counts", counts, 0);
        (graph.compute_pass("glow: sources", &self.sources))
            .read(sources)
            .read(vertices)
            .read(frame.depth)
            .sampler(&self.sampler)
            .write(emission)
            .write(ids)
            .read_write(counts)
            .dispatch([extended[0], extended[1], 1]);
        (graph.compute_pass("glow: multiplier", &self.weigh))
            .read(sources)
            .read(ids)
            .read(counts)
            .read_write(emission)
            .dispatch([pixels as u32, 1, 1]);
        let halo = self.blur.declare(graph, emission, (width, height), glow.sigma);
        let (radiance, depth) = (frame.radiance, frame.depth);
        frame.radiance = graph.add_pass("glow: composite", |p| {
            let out = p.create_image("radiance with glow", ImageDesc::new(width, height, HDR_FORMAT));
            let declared = [Bind::read(radiance), Bind::read(depth), Bind::sampler(self.sampler.raw), Bind::read(halo)];
            let bindings = p.bind(&self.composite, &declared);
            p.color(out, Load::DontCare);
            p.raster(move |cmd, res| {
                bindings.bind(cmd, res);
                unsafe { res.device().cmd_draw(cmd, 3, 1, 0, 0) };
            });
            out
        });
    }
}
