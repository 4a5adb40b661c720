//! Glow's separable blur (lecture section 53): q̃(ξ, η) = Σ_{i=-d..d}
//! p(ξ − i, η) N_i, then q = Σ_j q̃(ξ, η − j) N_j, with the
//! **pixel-integrated** Gaussian weights N_i = ½[erf((i + ½)/(σ√2)) −
//! erf((i − ½)/(σ√2))] (`weights`, computed here in f64 and uploaded as
//! the f32 array the shader reads), d = ⌈3σ⌉, the image zero-extended
//! outside its rectangle. Two compute passes of `shaders/post/
//! glow_blur.comp`: the horizontal one over every row of the sources'
//! image (the frame and its margin of d pixels each side) for the frame's
//! columns, the vertical one to the frame; alpha carries the source depth,
//! its minimum over the taps. Oracles: the weights' sum is
//! erf((d + ½)/(σ√2)) (the unit test below); the GPU blur of an impulse
//! and of a disc against the f64 two-dimensional convolution of
//! `reference/glow.rs` (tests/glow.rs).

use crate::graph::{Access, BufferHandle, FrameGraph};
use crate::render::Error;
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::Context;
use std::sync::Arc;

/// N_i for i = −d..=d, σ in pixels.
pub fn weights(sigma: f64, d: u32) -> Vec<f32> {
    let s = sigma * std::f64::consts::SQRT_2;
    let d = d as i64;
    (-d..=d).map(|i| (0.5 * (libm::erf((i as f64 + 0.5) / s) - libm::erf((i as f64 - 0.5) / s))) as f32).collect()
}

/// A transient buffer holding `bytes` (a multiple of 4), written by a
/// transfer pass (`vkCmdUpdateBuffer`, 64 KiB at a time).
pub(super) fn upload<'a>(graph: &mut FrameGraph<'a>, name: &str, bytes: Vec<u8>) -> BufferHandle {
    let buffer = graph.create_buffer(name, bytes.len() as u64);
    graph.add_pass(&format!("upload {name}"), |p| {
        p.write(buffer, Access::TransferDst);
        p.transfer(move |cmd, res| {
            for (k, chunk) in bytes.chunks(65536).enumerate() {
                let offset = k as u64 * 65536;
                unsafe { res.device().cmd_update_buffer(cmd, res.buffer(buffer), offset, chunk) };
            }
        });
    });
    buffer
}

pub struct GlowBlur {
    pipeline: Pipeline,
}

impl GlowBlur {
    pub fn new(ctx: &Arc<Context>) -> Result<GlowBlur, Error> {
        Ok(GlowBlur { pipeline: Pipeline::compute(ctx, "glow: blur", &shaders::POST_GLOW_BLUR_COMP)? })
    }

    /// Declare both axes over `sources`: (width + 2d) × (height + 2d)
    /// RGBA f32 (rgb the weighed emission, a the source depth, 1 for none),
    /// rows top to bottom, d = ⌈3σ⌉; returns width × height RGBA f32 (rgb
    /// the glow, a the propagated source depth).
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        sources: BufferHandle,
        (width, height): (u32, u32),
        sigma: f32,
    ) -> BufferHandle {
        let d = (3.0 * sigma).ceil() as u32;
        let n = weights(sigma as f64, d);
        let rows = height + 2 * d;
        let horizontal =
            self.axis(graph, "glow: blur x", sources, [[width + 2 * d, rows], [width, rows], [1, 0], [d, 0]], &n);
        self.axis(graph, "glow: blur y", horizontal, [[width, rows], [width, height], [0, 1], [0, d]], &n)
    }

    /// One axis: [input size, output size, axis, offset of the output in
    /// the input] as `glow_blur.comp` reads them.
    fn axis<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        name: &str,
        input: BufferHandle,
        shape: [[u32; 2]; 4],
        weights: &[f32],
    ) -> BufferHandle {
        let d = (weights.len() as u32 - 1) / 2;
        let mut params = of_u32(&shape.concat());
        params.extend(of_u32(&[d, 0, 0, 0]));
        params.extend(of_f32(weights));
        let params = upload(graph, &format!("{name} weights"), params);
        let [_, [w, h], _, _] = shape;
        let output = graph.create_buffer(&format!("{name} output"), w as u64 * h as u64 * 16);
        (graph.compute_pass(name, &self.pipeline)).read(params).read(input).write(output).dispatch([w, h, 1]);
        output
    }
}

#[cfg(test)]
mod tests {
    use super::weights;

    /// The lecture's check: Σ_{i=−d..d} N_i telescopes to erf((d + ½)/(σ√2)).
    #[test]
    fn the_weights_sum_to_the_erf_of_their_reach() {
        for sigma in [0.5f64, 1.0, 2.5, 4.0, 16.0] {
            for d in [0, 1, 3, (3.0 * sigma).ceil() as u32, 60] {
                let n = weights(sigma, d);
                assert_eq!(n.len(), 2 * d as usize + 1);
                let sum: f64 = n.iter().map(|&w| w as f64).sum();
                let expected = libm::erf((d as f64 + 0.5) / (sigma * std::f64::consts::SQRT_2));
                let error = (sum - expected).abs();
                eprintln!("σ {sigma:5.2} d {d:3}: Σ N_i = {sum:.9}, erf = {expected:.9}, |Δ| = {error:.2e}");
                // Each weight rounded to f32 (relative 2^-24): the sum within 1e-7 of it.
                assert!(error < 1e-6, "σ {sigma} d {d}: {sum} against {expected}");
                // Symmetric, and largest at the centre.
                assert!(n.iter().zip(n.iter().rev()).all(|(a, b)| a == b));
                assert!(n.iter().all(|&w| w <= n[d as usize]));
            }
        }
    }

    /// At d = ⌈3σ⌉ the weights keep at least 99.7% of the Gaussian (the
    /// lecture's "negligible beyond 3σ"); a narrow one is mostly its centre.
    #[test]
    fn three_sigma_keeps_the_gaussian() {
        for sigma in [0.5f64, 1.0, 4.0, 16.0] {
            let d = (3.0 * sigma).ceil() as u32;
            let sum: f64 = weights(sigma, d).iter().map(|&w| w as f64).sum();
            eprintln!("σ {sigma}: d {d}, Σ N_i = {sum:.6}");
            assert!(sum > 0.997 && sum <= 1.0 + 1e-6);
        }
        let n = weights(0.5, 2);
        // N_0 = erf(1/√2) = 0.682689...
        assert!((n[2] as f64 - 0.682_689_492).abs() < 1e-6, "{}", n[2]);
    }
}
