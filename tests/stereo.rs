//! Stereo (issue: deferred shading, projections): the Cornell box seen by a
//! stereo pair from the default physical rig (a 518 × 324 mm screen at
//! 600 mm, 65 mm between the eyes), written as a red-cyan anaglyph. The
//! golden image is the CPU reference's two views (its rays from each eye's
//! off-axis window), composed the same way; the GPU's must match it under
//! FLIP. The frusta themselves are checked against the lecture's
//! construction in src/scene/stereo.rs.

mod common;

use umbra::render::stereo::{compose, render};
use umbra::render::{RenderOptions, Renderer};
use umbra::scene::stereo::{Stereo, StereoOutput, StereoRig};
use umbra::scene::Scene;

fn anaglyph() -> (Scene, RenderOptions, Stereo) {
    let scene = Scene::builtin("cornell").unwrap();
    // 16:10, as the rig's screen: square pixels.
    let options = RenderOptions { width: 256, height: 160, ..RenderOptions::default() };
    (scene, options, Stereo { rig: StereoRig::default(), output: StereoOutput::Anaglyph })
}

#[test]
fn the_anaglyph_golden_image_is_the_cpu_reference() {
    let (scene, options, stereo) = anaglyph();
    let [left, right] = stereo.rig.cameras(&scene.camera).map(|camera| {
        let eye = Scene { camera, ..scene.clone() };
        umbra::reference::raycast::render(&eye, options.width, options.height).display(options.exposure as f64)
    });
    let composed = compose(&left, &right, options.width, stereo.output);
    let path = common::golden("stereo-anaglyph.png");
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        common::write_png(&path, options.width, options.height, &composed);
    }
    let (w, h, stored) = common::read_png(&path);
    assert_eq!((w, h), (options.width, options.height));
    let max = stored.iter().zip(&composed).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(max <= 1, "tests/golden/stereo-anaglyph.png is not the reference's image (max difference {max})");
}

#[test]
fn the_gpu_anaglyph_matches_its_golden_image_under_flip() {
    let (scene, options, stereo) = anaglyph();
    let frame = common::with_gpu(|ctx| {
        let mut renderer = Renderer::new(ctx, scene.clone()).unwrap();
        let frame = render(&mut renderer, &options, &stereo).unwrap();
        assert_eq!(renderer.scene.camera, scene.camera, "the scene's camera is restored");
        frame
    });
    assert_eq!((frame.width, frame.height), (256, 160));
    common::assert_matches_golden("stereo-anaglyph.png", &frame);
}
