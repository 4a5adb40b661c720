//! The default render against its oracle, the CPU ray caster of
//! `umbra::reference::raycast` (no shared code path: rays from the pinhole
//! film, shading and colour in f64).
//!
//! - `tests/golden/cornell.png` is the reference's image of the default
//!   scene at the default size and exposure; `UMBRA_BLESS=1 cargo test
//!   --test render` rewrites it from the reference (never from the GPU).
//! - The GPU's default render must match it under FLIP with a mean below
//!   [`FLIP_THRESHOLD`]; a render at a 10% different exposure must not (the
//!   test can fail).
//! - The linear EXR radiance must match the reference's radiance pixel by
//!   pixel away from silhouettes.

mod common;

use umbra::reference::raycast;
use umbra::render::{RenderOptions, Renderer, DEFAULT_EXPOSURE};
use umbra::scene::Scene;

/// Mean FLIP allowed between the GPU render and the reference. The two
/// sample the same pixel centres, so they differ only where an edge passes
/// within floating-point noise of a centre (rasterisation rules against the
/// ray test) and by one 8-bit level where f32 and f64 round differently:
/// measured 0.00001 on lavapipe (the test prints it). A 10% exposure error
/// measures 0.088. The threshold sits between, about 100x from each.
const FLIP_THRESHOLD: f32 = 0.001;

fn reference_display(width: u32, height: u32) -> Vec<u8> {
    let scene = Scene::builtin("cornell").unwrap();
    raycast::render(&scene, width, height).display(DEFAULT_EXPOSURE as f64)
}

#[test]
fn the_golden_image_is_the_cpu_reference() {
    let o = RenderOptions::default();
    let reference = reference_display(o.width, o.height);
    let path = common::golden("cornell.png");
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        common::write_png(&path, o.width, o.height, &reference);
    }
    let (w, h, golden) = common::read_png(&path);
    assert_eq!((w, h), (o.width, o.height));
    let max = golden.iter().zip(&reference).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(
        max <= 1,
        "tests/golden/cornell.png is not the reference's image (max difference {max} levels): rebless it"
    );
}

fn render(options: &RenderOptions) -> umbra::render::Frame {
    common::with_gpu(|ctx| {
        let renderer = Renderer::new(ctx, Scene::builtin("cornell").unwrap()).unwrap();
        renderer.render(options).unwrap()
    })
}

#[test]
fn the_default_render_matches_the_golden_image_under_flip() {
    let options = RenderOptions::default();
    let frame = render(&options);
    let (w, h, golden) = common::read_png(&common::golden("cornell.png"));
    assert_eq!((frame.width, frame.height), (w, h));
    let out = common::output_dir();
    let mean = common::flip_mean(&golden, &frame.ldr, w, h, None);
    println!("mean FLIP, GPU render vs golden: {mean:.5} (threshold {FLIP_THRESHOLD})");
    if mean >= FLIP_THRESHOLD {
        common::write_png(&out.join("cornell.actual.png"), w, h, &frame.ldr);
        common::flip_mean(&golden, &frame.ldr, w, h, Some(&out.join("cornell.flip.png")));
        panic!("mean FLIP {mean} >= {FLIP_THRESHOLD}: see target/test-output/cornell.*.png");
    }
    for name in ["depth pre-pass", "forward lambert", "tonemap", "readback display"] {
        assert!(frame.timings.passes.iter().any(|p| p.name == name), "no timing for pass {name}");
    }
}

#[test]
fn a_ten_percent_exposure_error_fails_the_flip_threshold() {
    let options = RenderOptions { exposure: DEFAULT_EXPOSURE * 1.1, ..RenderOptions::default() };
    let frame = render(&options);
    let (w, h, golden) = common::read_png(&common::golden("cornell.png"));
    let mean = common::flip_mean(&golden, &frame.ldr, w, h, None);
    println!("mean FLIP, exposure x1.1 vs golden: {mean:.5}");
    assert!(mean > FLIP_THRESHOLD, "a wrong exposure passed: {mean}");
}

#[test]
fn hdr_radiance_matches_the_reference_away_from_silhouettes() {
    let options = RenderOptions { width: 128, height: 96, read_hdr: true, ..RenderOptions::default() };
    let frame = render(&options);
    let hdr = frame.hdr.unwrap();
    let scene = Scene::builtin("cornell").unwrap();
    let reference = raycast::render(&scene, options.width, options.height);
    let (w, h) = (options.width as usize, options.height as usize);
    let mut compared = 0;
    let mut worst = 0.0f64;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            let same_neighbourhood =
                [i - 1, i + 1, i - w, i + w].iter().all(|&j| reference.object[j] == reference.object[i]);
            if reference.object[i].is_none() || !same_neighbourhood {
                continue;
            }
            for c in 0..3 {
                let gpu = hdr[4 * i + c] as f64;
                let cpu = reference.radiance[i][c];
                worst = worst.max((gpu - cpu).abs() / cpu.max(1e-3));
            }
            compared += 1;
        }
    }
    println!("radiance: {compared} interior pixels, worst relative error {worst:.2e}");
    assert!(compared > w * h / 2, "too few pixels compared: {compared}");
    // f32 shading of 16 lights against f64: measured 5.5e-6 on lavapipe.
    assert!(worst < 1e-4, "worst relative error {worst}");
}
