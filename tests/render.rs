//! The default render against its oracle, the CPU ray caster of
//! `umbra::reference::raycast` (no shared code path: rays from the pinhole
//! film, shading and colour in f64).
//!
//! - `tests/golden/cornell.png` is the reference's image of the default
//!   scene at the default size and exposure; `UMBRA_BLESS=1 cargo test`
//!   rewrites the goldens from the reference (never from the GPU).
//! - The GPU's default render must match it under FLIP below
//!   `common::FLIP_THRESHOLD`; a render at a 10% different exposure must
//!   not (the test can fail).
//! - The linear radiance must match the reference's pixel by pixel away
//!   from silhouettes.

mod common;

use umbra::scene::Scene;
use umbra::settings::{Settings, DEFAULT_EXPOSURE};

fn cornell() -> Scene {
    Scene::builtin("cornell").unwrap()
}

#[test]
fn the_golden_image_is_the_cpu_reference() {
    common::golden_is_reference("cornell.png", &cornell(), &Settings::default());
}

#[test]
fn the_default_render_matches_the_golden_image_under_flip() {
    let frame = common::render(cornell(), &Settings::default());
    common::assert_matches_golden("cornell.png", &frame);
    for name in ["depth pre-pass", "forward lambert", "tonemap", "readback display"] {
        assert!(frame.timings.passes.iter().any(|p| p.name == name), "no timing for pass {name}");
    }
}

#[test]
fn a_ten_percent_exposure_error_fails_the_flip_threshold() {
    let settings = common::with(Settings::default(), |s| s.exposure.code(DEFAULT_EXPOSURE * 1.1));
    let frame = common::render(cornell(), &settings);
    let (w, h, golden) = common::read_png(&common::golden("cornell.png"));
    let mean = common::flip_mean(&golden, &frame.ldr, w, h, None);
    println!("mean FLIP, exposure x1.1 vs golden: {mean:.5}");
    assert!(mean > common::FLIP_THRESHOLD, "a wrong exposure passed: {mean}");
}

#[test]
fn hdr_radiance_matches_the_reference_away_from_silhouettes() {
    let (worst, compared) = common::hdr_error(&cornell(), &common::sized(128, 96));
    println!("radiance: {compared} interior pixels, worst relative error {worst:.2e}");
    assert!(compared > 128 * 96 / 2, "too few pixels compared: {compared}");
    // f32 shading of 16 lights against f64: measured 5.5e-6 on lavapipe.
    assert!(worst < 1e-4, "worst relative error {worst}");
}
