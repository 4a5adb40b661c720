//! Environment light in both ray tracers (issue 18, item 5), against
//! oracles that share none of their code:
//! - the white furnace: a uniform environment L around a convex diffuse
//!   sphere of albedo ρ: every path escapes at its first bounce, so every
//!   pixel on the sphere converges to ρL and every other pixel is L, in
//!   both tracers;
//! - the path tracer (`raytrace/pathtrace`, next-event estimation of the
//!   environment by importance, MIS with the bounces) against
//!   `reference::pathtrace` (which meets the environment by escaping
//!   bounces only), under the sky with its sun and under the studio image,
//!   and the error of MIS against escapes alone at equal samples;
//! - the Whitted tracer (`raytrace/whitted`, the environment as the raster
//!   paths' IBL reads it) against `reference::whitted` (the exact
//!   environment integral) by a golden image and FLIP.
//!
//! Validation on and silent, as in every GPU test.

mod common;

use common::{flip_mean, golden, output_dir, read_png, with, with_gpu, write_png};
use glam::DVec3;
use std::sync::Arc;
use umbra::reference::pathtrace::{luminance, PathTracer, Sampling, Traced};
use umbra::scene::Scene;
use umbra::settings::{RenderPath, Settings};
use umbra::vk::Context;

/// A ball on a ground slab, lit by the environment `source` (turned by
/// 30° about y and at intensity 0.8, so that both are honoured), with the
/// ball's material `ball`.
fn ball_on_ground(source: &str, ball: &str) -> (Scene, Settings) {
    let text = format!(
        "[camera]\nposition = [0.0, 0.7, 2.2]\nlook_at = [0.0, 0.3, 0.0]\n\
         [environment]\nsource = \"{source}\"\nrotate_deg = 30\nintensity = 0.8\n\
         [[object]]\nname = \"ground\"\nshape = \"box\"\nsize = [2.0, 0.02, 2.0]\ntranslate = [0.0, -0.01, 0.0]\n\
         albedo = [0.6, 0.6, 0.55]\n\
         [[object]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.3\nsegments = 24\ntranslate = [0.0, 0.3, 0.0]\n\
         {ball}\n"
    );
    let path = format!("{}/assets/environment-test.toml", env!("CARGO_MANIFEST_DIR"));
    umbra::settings::file::parse(&path, &text).unwrap_or_else(|e| panic!("{e}"))
}

fn settings_for(path: RenderPath, size: u32, spp: u32) -> Settings {
    with(common::sized(size, size), |s| {
        s.path.code(path);
        s.spp.code(spp);
        s.read_hdr = true;
    })
}

/// The path tracer's linear radiance of `scene` after `frames` frames of
/// `spp` samples a pixel from `seed`, with or without next-event
/// estimation of the environment.
fn path_traced(
    ctx: &Arc<Context>,
    scene: &Scene,
    size: u32,
    (spp, frames, seed): (u32, u32, u32),
    nee: bool,
) -> Vec<DVec3> {
    let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings_for(RenderPath::Pathtrace, size, spp));
    let tracer = renderer.path_tracer().expect("the path tracer's path");
    tracer.sample_environment(nee);
    tracer.restart(seed);
    let mut frame = None;
    for _ in 0..frames {
        frame = Some(renderer.render(&plan.frame).unwrap());
    }
    let hdr = frame.unwrap().hdr.unwrap();
    hdr.chunks_exact(4).map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect()
}

fn mean_luminance(image: &[DVec3]) -> f64 {
    image.iter().map(|&l| luminance(l)).sum::<f64>() / image.len() as f64
}

/// Uniform L = 1.5 × (1, 0.8, 0.6) around a diffuse ball of albedo ρ =
/// (0.7, 0.5, 0.3) and nothing else.
fn furnace() -> (Scene, DVec3, DVec3) {
    let (mut scene, _) = ball_on_ground("uniform:1,0.8,0.6", "albedo = [0.7, 0.5, 0.3]");
    scene.objects.retain(|o| o.name == "ball");
    let env = scene.environment.as_mut().unwrap();
    env.intensity = 1.5;
    (scene, DVec3::new(1.5, 1.2, 0.9), DVec3::new(0.7, 0.5, 0.3))
}

/// The path tracer's furnace: the ball's pixels' mean within 4σ of ρL
/// per channel (σ from their spread over the pixel count: each pixel is
/// an independent estimate of the same ρL), the noise small enough that
/// the bound means something; the background exactly L. The Whitted
/// tracer's: ρ/π times the irradiance cube's πL, to its quadrature's 0.2%.
#[test]
fn a_diffuse_ball_in_a_white_furnace_is_its_albedo_times_the_environment() {
    let (scene, l, rho) = furnace();
    let size = 48;
    let seen = PathTracer::new(&scene).render(size, size, 1, 1, Sampling::Independent).seen;
    let on_ball: Vec<bool> = seen.iter().map(Option::is_some).collect();
    let ball = on_ball.iter().filter(|&&b| b).count();
    assert!(ball > 200 && ball < on_ball.len() - 200, "{ball} of {} pixels on the ball", on_ball.len());
    let (traced, whitted) = with_gpu(|ctx| {
        let traced = path_traced(ctx, &scene, size, (8, 4, 3), true);
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings_for(RenderPath::Raytrace, size, 1));
        let hdr = renderer.render(&plan.frame).unwrap().hdr.unwrap();
        let whitted: Vec<DVec3> =
            hdr.chunks_exact(4).map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
        (traced, whitted)
    });
    let expect = rho * l;
    let pixels: Vec<DVec3> = traced.iter().zip(&on_ball).filter(|(_, &b)| b).map(|(p, _)| *p).collect();
    let n = pixels.len() as f64;
    let mean = pixels.iter().sum::<DVec3>() / n;
    let spread = pixels.iter().map(|p| (*p - mean) * (*p - mean)).sum::<DVec3>() / (n - 1.0);
    let sigma = (spread / n).map(f64::sqrt);
    eprintln!("path tracer furnace, 32 spp, {ball} ball pixels: mean {mean:.5}, expected ρL {expect:.5}, σ of the mean {sigma:.5}");
    for c in 0..3 {
        assert!((mean[c] - expect[c]).abs() < 4.0 * sigma[c] + 1e-5, "channel {c}: {} vs {}", mean[c], expect[c]);
        assert!(sigma[c] < 0.003 * expect[c], "channel {c}: σ {} leaves the bound no meaning", sigma[c]);
    }
    let worst_background = |image: &[DVec3]| {
        (image.iter().zip(&on_ball)).filter(|(_, &b)| !b).map(|(p, _)| (*p - l).abs().max_element()).fold(0.0, f64::max)
    };
    eprintln!(
        "background off L by at most: path tracer {:.2e}, Whitted {:.2e}",
        worst_background(&traced),
        worst_background(&whitted)
    );
    assert!(worst_background(&traced) < 1e-6 && worst_background(&whitted) < 1e-5);
    // The Whitted tracer meets the analytic sphere, a pixel or so wider
    // than the reference's tessellation: its inner pixels.
    let inner: Vec<DVec3> = (0..traced.len())
        .filter(|&i| {
            let (x, y) = (i % size as usize, i / size as usize);
            [(0, 1), (2, 1), (1, 0), (1, 2)].iter().all(|&(dx, dy)| {
                let (x, y) = (x + dx, y + dy);
                x >= 1 && y >= 1 && x <= size as usize && y <= size as usize && on_ball[(y - 1) * size as usize + x - 1]
            })
        })
        .map(|i| whitted[i])
        .collect();
    let worst = inner.iter().map(|p| ((*p - expect) / expect).abs().max_element()).fold(0.0, f64::max);
    eprintln!("Whitted furnace: {} inner ball pixels, worst relative error {worst:.2e}", inner.len());
    assert!(inner.len() > ball / 2 && worst < 2e-3, "{worst}");
}

/// The CPU reference's image of `scene` at `spp` samples a pixel.
fn reference(scene: &Scene, size: u32, spp: u32) -> Traced {
    PathTracer::new(scene).render(size, size, spp, 11, Sampling::Independent)
}

/// The path tracer's image mean within 1% of the reference's, whose own
/// standard error (it reports it) is small enough for 1% to mean
/// something.
fn means_agree(name: &str, scene: &Scene, (size, gpu_spp, cpu_spp): (u32, u32, u32), bound: f64) -> Vec<DVec3> {
    let cpu = reference(scene, size, cpu_spp);
    let (mean, error) = cpu.mean_luminance();
    let traced = with_gpu(|ctx| path_traced(ctx, scene, size, (8, gpu_spp / 8, 1), true));
    let gpu = mean_luminance(&traced);
    let off = (gpu - mean) / mean;
    eprintln!(
        "{name} {size}x{size}: GPU (MIS, {gpu_spp} spp) mean luminance {gpu:.5}, CPU reference (escapes, \
         {cpu_spp} spp) {mean:.5} ± {error:.5}: {:+.3}% apart",
        100.0 * off
    );
    assert!(off.abs() < bound, "{name}: {:.3}%", 100.0 * off);
    assert!(error / mean < bound / 3.0, "{name}: the reference's own error {error} leaves the bound no meaning");
    traced
}

#[test]
fn under_the_sky_the_path_tracers_mean_is_the_references() {
    let (scene, _) = ball_on_ground("sky", "albedo = [0.7, 0.5, 0.3]");
    means_agree("sky", &scene, (32, 64, 64), 0.01);
}

#[test]
fn under_an_image_the_path_tracers_mean_is_the_references() {
    let (scene, _) = ball_on_ground("environments/studio.hdr", "albedo = [0.7, 0.5, 0.3]");
    means_agree("studio.hdr", &scene, (32, 64, 64), 0.01);
}
