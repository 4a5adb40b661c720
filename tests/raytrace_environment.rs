//! Environment light in both ray tracers (issue 18, item 5), against
//! oracles that share none of their code:
//! - the white furnace: a uniform environment L around a convex diffuse
//!   sphere of albedo ρ: every path escapes at its first bounce, so every
//!   pixel on the sphere converges to ρL and every other pixel is L, in
//!   both tracers;
//! - the path tracer (`raytrace/pathtrace`, next-event estimation of the
//!   environment by importance over the image's texels, MIS with the
//!   bounces) against `reference::pathtrace` (f64, the analytic sky
//!   itself, its own importance sampler over (θ, φ) cells, its own random
//!   numbers and tracing), under the sky with its sun and under the studio
//!   image, and the error of MIS against escapes alone at equal samples;
//! - the Whitted tracer (`raytrace/whitted`, the environment as the raster
//!   paths' IBL reads it) against `reference::whitted` (the exact
//!   environment integral) by a golden image and FLIP.
//!
//! Validation on and silent, as in every GPU test.

mod common;

use common::{flip_mean, with, with_gpu};
use glam::DVec3;
use std::sync::Arc;
use umbra::reference::pathtrace::{luminance, PathTracer, Sampling};
use umbra::render::Renderer;
use umbra::scene::Scene;
use umbra::settings::{FramePlan, RenderPath, Settings};
use umbra::vk::Context;

/// Mean FLIP allowed between the Whitted tracer's and the reference's
/// image under an environment: the GPU reads the IBL's precomputed cubes
/// (the radiance cube, a quarter of the image's width a face, for
/// escapes; the irradiance cube for the reflected light) where the
/// reference reads the image itself and integrates it exactly: measured
/// 6.4e-3 on lavapipe under the studio image (the test prints it),
/// against 0.10 for the trace one level deep. Under the sky it is 0.03,
/// its ±1° horizon sharper than the cube's texels: the test takes the
/// image.
const WHITTED_FLIP: f32 = 0.01;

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

/// A path tracer of `scene` at `size` × `size`, `spp` samples a pixel a
/// frame.
fn path_tracer(ctx: &Arc<Context>, scene: &Scene, size: u32, spp: u32) -> (Renderer, FramePlan) {
    common::renderer(ctx, scene.clone(), &settings_for(RenderPath::Pathtrace, size, spp))
}

/// Its linear radiance after `frames` frames from `seed`, with or
/// without next-event estimation of the environment.
fn accumulated((renderer, plan): &(Renderer, FramePlan), (frames, seed): (u32, u32), nee: bool) -> Vec<DVec3> {
    let tracer = renderer.path_tracer().expect("the path tracer's path");
    tracer.sample_environment(nee);
    tracer.restart(seed);
    let mut frame = None;
    for _ in 0..frames {
        frame = Some(renderer.render(&plan.frame).unwrap());
    }
    linear(&frame.unwrap())
}

/// A frame's linear radiance.
fn linear(frame: &umbra::render::Frame) -> Vec<DVec3> {
    let hdr = frame.hdr.as_ref().expect("read_hdr is on");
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
        let traced = accumulated(&path_tracer(ctx, &scene, size, 8), (16, 3), true);
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings_for(RenderPath::Raytrace, size, 1));
        (traced, linear(&renderer.render(&plan.frame).unwrap()))
    });
    let expect = rho * l;
    let pixels: Vec<DVec3> = traced.iter().zip(&on_ball).filter(|(_, &b)| b).map(|(p, _)| *p).collect();
    let n = pixels.len() as f64;
    let mean = pixels.iter().sum::<DVec3>() / n;
    let spread = pixels.iter().map(|p| (*p - mean) * (*p - mean)).sum::<DVec3>() / (n - 1.0);
    let sigma = (spread / n).map(f64::sqrt);
    eprintln!("path tracer furnace, 128 spp, {ball} ball pixels: mean {mean:.5}, expected ρL {expect:.5}, σ of the mean {sigma:.5}");
    for c in 0..3 {
        assert!((mean[c] - expect[c]).abs() < 4.0 * sigma[c] + 1e-5, "channel {c}: {} vs {}", mean[c], expect[c]);
        assert!(sigma[c] < 0.0025 * expect[c], "channel {c}: σ {} leaves the bound no meaning", sigma[c]);
    }
    let worst_background = |image: &[DVec3]| {
        (image.iter().zip(&on_ball)).filter(|(_, &b)| !b).map(|(p, _)| (*p - l).abs().max_element()).fold(0.0, f64::max)
    };
    eprintln!(
        "background off L by at most: path tracer {:.2e}, Whitted {:.2e}",
        worst_background(&traced),
        worst_background(&whitted)
    );
    assert!(worst_background(&traced) < 1e-6 && worst_background(&whitted) < 2e-6);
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
    assert!(inner.len() > ball / 2 && worst < 5e-4, "{worst}");
}

/// At 32 × 32: the path tracer's mean over the pixels that see a surface
/// (MIS, 128 samples a pixel as 16 frames of 8) within 1% of `reference::pathtrace`'s at equal
/// samples, whose own standard error (it reports it) is small enough for
/// 1% to mean something; the background pixels the reference's
/// `background_f64` to `background_bound` (relative); then, on the same
/// tracer, the RMS per-pixel luminance error against that image of MIS
/// with next-event estimation of the environment and of escapes alone,
/// at 8 samples a pixel each (the 128-sample image's share of it,
/// σ²/128, is small beside either). Returns the two errors.
fn means_agree_and_mis_beats_escapes(name: &str, scene: &Scene, background_bound: f64) -> (f64, f64) {
    let (size, spp) = (32, 128);
    let cpu = PathTracer::new(scene).render(size, size, spp, 11, Sampling::Independent);
    // Over the pixels that see a surface: the background's are lookups,
    // checked pixel by pixel below, and would dilute a bias in the
    // sampled light.
    let surface = |i: usize| cpu.seen[i].is_some();
    let (mean, error) = cpu.mean_luminance_where(surface);
    let (truth, mis, escapes) = with_gpu(|ctx| {
        let tracer = path_tracer(ctx, scene, size, 8);
        let truth = accumulated(&tracer, (spp / 8, 1), true);
        (truth, accumulated(&tracer, (1, 2), true), accumulated(&tracer, (1, 3), false))
    });
    let on_surfaces: Vec<DVec3> = (0..truth.len()).filter(|&i| surface(i)).map(|i| truth[i]).collect();
    let gpu = mean_luminance(&on_surfaces);
    let off = (gpu - mean) / mean;
    eprintln!(
        "{name} {size}x{size}: GPU (MIS, {spp} spp) mean luminance {gpu:.5}, CPU reference (its own NEE, {spp} \
         spp) {mean:.5} ± {error:.5}: {:+.3}% apart",
        100.0 * off
    );
    assert!(off.abs() < 0.01, "{name}: {:.3}%", 100.0 * off);
    assert!(error / mean < 0.003, "{name}: the reference's own error {error} leaves 1% no meaning");
    // Where the camera sees the environment itself, the GPU's lookup
    // (rotation, intensity, the image's orientation) against the
    // reference's `background_f64`, pixel by pixel.
    let sky_pixels = (truth.iter().zip(&cpu.radiance).zip(&cpu.seen)).filter(|(_, seen)| seen.is_none());
    let (count, worst) = sky_pixels.fold((0, 0.0f64), |(n, worst), ((gpu, cpu), _)| {
        (n + 1, worst.max(((*gpu - *cpu) / cpu.max(DVec3::splat(1e-3))).abs().max_element()))
    });
    eprintln!("{name}: {count} background pixels, worst relative difference from the reference's {worst:.2e}");
    assert!(count > 100 && worst < background_bound, "{name}: {count} pixels, {worst}");
    let rms = |image: &[DVec3]| {
        let sum: f64 = image.iter().zip(&truth).map(|(a, b)| (luminance(*a) - luminance(*b)).powi(2)).sum();
        (sum / image.len() as f64).sqrt()
    };
    let (e_mis, e_escapes) = (rms(&mis), rms(&escapes));
    eprintln!(
        "{name}: 8 spp, RMS luminance error against the {spp}-spp image: MIS with environment NEE {e_mis:.5}, \
         escapes alone {e_escapes:.5} (ratio {:.2})",
        e_escapes / e_mis
    );
    (e_mis, e_escapes)
}

/// The sky, whose sun is 0.6% of the sphere and most of its light:
/// escapes find it by chance, NEE aims at it.
#[test]
fn under_the_sky_the_path_tracers_mean_is_the_references_and_mis_beats_escapes() {
    let (scene, _) = ball_on_ground("sky", "albedo = [0.7, 0.5, 0.3]");
    // The raster the GPU reads against the analytic sky: 3.5% at worst
    // (measured), at the ±1° horizon.
    let (mis, escapes) = means_agree_and_mis_beats_escapes("sky", &scene, 0.05);
    assert!(mis < 0.1 * escapes, "{mis} against {escapes}");
}

/// The studio image: bright panels, a larger share of the sphere.
#[test]
fn under_an_image_the_path_tracers_mean_is_the_references_and_mis_beats_escapes() {
    let (scene, _) = ball_on_ground("environments/studio.hdr", "albedo = [0.7, 0.5, 0.3]");
    // The same image read bilinearly on both sides: 1.1e-4 at worst
    // (measured; f32 directions).
    let (mis, escapes) = means_agree_and_mis_beats_escapes("studio.hdr", &scene, 5e-4);
    assert!(mis < 0.5 * escapes, "{mis} against {escapes}");
}

/// A mirror ball and a diffuse ball on a ground slab under the studio
/// image (turned, dimmed), no lights: the Whitted tracer's image against
/// the reference's (tests/golden/raytrace-environment.png, with
/// `UMBRA_BLESS=1` written from the reference), by FLIP; the reference's
/// own trace one level deep (the mirror showing no reflection) is that
/// many times further from it.
#[test]
fn the_whitted_tracer_under_an_image_matches_the_cpu_reference() {
    let (mut scene, _) =
        ball_on_ground("environments/studio.hdr", "albedo = [0.05, 0.05, 0.05]\nmirror = [0.9, 0.9, 0.9]");
    let (diffuse, _) = ball_on_ground("sky", "albedo = [0.7, 0.5, 0.3]");
    let mut other = diffuse.objects.into_iter().find(|o| o.name == "ball").unwrap();
    other.name = "diffuse ball".into();
    other.transform = glam::Mat4::from_translation(glam::Vec3::new(0.62, 0.0, 0.1)) * other.transform;
    scene.objects.push(other);
    let s = with(settings_for(RenderPath::Raytrace, 64, 1), |s| s.size.code((64, 48)));
    let plan = common::plan(&scene, &s);
    let (w, h) = (plan.frame.width, plan.frame.height);
    let reference = umbra::reference::whitted::Whitted::new(&scene, &plan.technique).render(w, h);
    let file = "raytrace-environment.png";
    let stored = common::golden_is(file, (w, h), &reference.display(plan.frame.exposure as f64));
    let frame = with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &s);
        renderer.render(&plan.frame).unwrap()
    });
    let shallow = common::plan(&scene, &with(s.clone(), |s| s.ray_depth.code(1)));
    let shallow = umbra::reference::whitted::Whitted::new(&scene, &shallow.technique).render(w, h);
    let wrong = flip_mean(&stored, &shallow.display(plan.frame.exposure as f64), w, h, None);
    let mean = common::assert_flip_below(file, &stored, &frame, WHITTED_FLIP);
    eprintln!("Whitted under the studio image: mean FLIP GPU vs reference {mean:.2e} (bound {WHITTED_FLIP}); the reference at depth 1 {wrong:.4}");
    assert!(wrong > 5.0 * WHITTED_FLIP, "the depth-1 trace is not told apart ({wrong})");
}
