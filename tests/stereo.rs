//! Stereo (issue: deferred shading, projections): the Cornell box seen by a
//! stereo pair from the default physical rig (a 518 × 324 mm screen at
//! 600 mm, 65 mm between the eyes), written as a red-cyan anaglyph. The
//! golden image is the CPU reference's two views (its rays from each eye's
//! off-axis window), composed the same way; the GPU's must match it under
//! FLIP. The viewer's anaglyph, composed on the GPU in the same frame
//! graph as both views (`Renderer::declare_anaglyph`), is the CPU
//! composition's byte for byte. The frusta themselves are checked against
//! the lecture's construction in src/scene/stereo.rs.

mod common;

use umbra::graph::FrameGraph;
use umbra::render::stereo::{compose, render};
use umbra::render::{read_frame, Readbacks};
use umbra::scene::stereo::{Stereo, StereoOutput, StereoRig};
use umbra::scene::Scene;
use umbra::settings::{FramePlan, Settings};

fn anaglyph() -> (Scene, Settings, Stereo) {
    let scene = Scene::builtin("cornell").unwrap();
    // 16:10, as the rig's screen: square pixels.
    let stereo = Stereo { rig: StereoRig::default(), output: StereoOutput::Anaglyph };
    let settings = common::with(common::sized(256, 160), |s| s.stereo.code(Some(stereo)));
    (scene, settings, stereo)
}

#[test]
fn the_anaglyph_golden_image_is_the_cpu_reference() {
    let (scene, settings, stereo) = anaglyph();
    let options = common::plan(&scene, &settings).frame;
    let [left, right] = stereo.rig.cameras(&scene.camera).map(|camera| {
        let eye = Scene { camera, ..scene.clone() };
        common::reference(&eye, &settings).display(options.exposure as f64)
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
    let (scene, settings, stereo) = anaglyph();
    let frame = common::with_gpu(|ctx| {
        let (mut renderer, plan) = common::renderer(ctx, scene.clone(), &settings);
        assert_eq!(plan.stereo, Some(stereo));
        let frame = render(&mut renderer, &plan.frame, &stereo).unwrap();
        assert_eq!(renderer.scene.camera, scene.camera, "the scene's camera is restored");
        frame
    });
    assert_eq!((frame.width, frame.height), (256, 160));
    common::assert_matches_golden("stereo-anaglyph.png", &frame);
}

#[test]
fn the_viewers_gpu_anaglyph_is_the_cpu_composition_byte_for_byte() {
    let (scene, settings, stereo) = anaglyph();
    let (gpu, cpu) = common::with_gpu(|ctx| {
        let (mut renderer, plan): (_, FramePlan) = common::renderer(ctx, scene.clone(), &settings);
        let cpu = render(&mut renderer, &plan.frame, &stereo).unwrap();
        let (mut ldr, _) = renderer.readbacks(&plan.frame).unwrap();
        let timings = {
            let mut graph = FrameGraph::new();
            let images = renderer.declare_anaglyph(&mut graph, &plan.frame, &stereo);
            umbra::render::declare_readbacks(&mut graph, &images, &Readbacks { ldr: &ldr, hdr: None });
            graph.execute(ctx).unwrap()
        };
        let gpu = read_frame(&plan.frame, &mut ldr, None, timings, Default::default()).unwrap();
        (gpu, cpu)
    });
    assert_eq!((gpu.width, gpu.height), (cpu.width, cpu.height));
    let differing = gpu.ldr.iter().zip(&cpu.ldr).filter(|(a, b)| a != b).count();
    assert_eq!(differing, 0, "{differing} bytes differ between the GPU and CPU compositions");
}
