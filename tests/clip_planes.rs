//! User clip planes (issue: deferred shading, lecture section 21): every
//! geometry pass writes gl_ClipDistance for up to 8 world-space planes; the
//! CPU reference drops the hits the planes cut. On the teapot scene cut
//! level with its belly (and without its floor, so that coverage is the
//! objects'), the pixels the GPU covers (from its depth buffer) match the
//! reference's coverage to within the pixels on the reference's coverage
//! edges; with the floor, the image matches under FLIP; both for the
//! forward path and the deferred one (its G-buffer pass clips).

mod common;

use umbra::render::{RenderOptions, Renderer};
use umbra::scene::{RenderPath, Scene};

/// The teapot scene with the plane y = 0.15 keeping what lies below it.
fn cut_teapot() -> (Scene, RenderOptions) {
    let (mut scene, options) = common::asset("teapot.toml");
    scene.clip_planes = vec![glam::Vec4::new(0.0, -1.0, 0.0, 0.15)];
    (scene, RenderOptions { width: 256, height: 192, ..options })
}

/// Without its floor, so that coverage is the objects' alone.
fn floorless(mut scene: Scene) -> Scene {
    scene.objects.retain(|o| o.name != "floor");
    scene.nodes.clear();
    scene
}

#[test]
fn the_pixels_covered_are_the_cpu_predictions_within_the_edge_pixels() {
    for path in RenderPath::ALL {
        let (scene, options) = cut_teapot();
        covered_as_predicted(Scene { path, ..floorless(scene) }, &options);
    }
}

/// The depth buffer's coverage (the depth pre-pass's, or the G-buffer's)
/// against the CPU reference's.
fn covered_as_predicted(scene: Scene, options: &RenderOptions) {
    let reference = umbra::reference::raycast::render(&scene, options.width, options.height);
    let (_, depth) =
        common::with_gpu(|ctx| Renderer::new(ctx, scene.clone()).unwrap().render_with_depth(options).unwrap());
    let w = options.width as usize;
    let covered_cpu: Vec<bool> = reference.object.iter().map(Option::is_some).collect();
    let covered_gpu: Vec<bool> = depth.iter().map(|&d| d < 1.0).collect();
    let edge = |i: usize| {
        let (x, y) = (i % w, i / w);
        let near = [
            (x > 0).then(|| i - 1),
            (x + 1 < w).then(|| i + 1),
            (y > 0).then(|| i - w),
            (i + w < covered_cpu.len()).then(|| i + w),
        ];
        near.iter().flatten().any(|&j| covered_cpu[j] != covered_cpu[i])
    };
    let edges = (0..covered_cpu.len()).filter(|&i| edge(i)).count();
    let (gpu, cpu) = (covered_gpu.iter().filter(|&&c| c).count(), covered_cpu.iter().filter(|&&c| c).count());
    let differing = (0..covered_cpu.len()).filter(|&i| covered_cpu[i] != covered_gpu[i]).count();
    let off_edges = (0..covered_cpu.len()).filter(|&i| covered_cpu[i] != covered_gpu[i] && !edge(i)).count();
    println!(
        "{} path, covered: GPU {gpu}, CPU {cpu}; {differing} pixels differ, {off_edges} of them off the {edges} edge pixels",
        scene.path.name()
    );
    assert!(gpu.abs_diff(cpu) <= edges, "GPU {gpu} vs CPU {cpu} with {edges} edge pixels");
    assert_eq!(off_edges, 0, "a pixel off the coverage edges differs");
    // The cut shows: the unclipped teapot covers more.
    let whole = floorless(common::asset("teapot.toml").0);
    let uncut = umbra::reference::raycast::render(&whole, options.width, options.height);
    assert!(uncut.object.iter().filter(|o| o.is_some()).count() > cpu + 1000, "the plane cut nothing");
}

#[test]
fn the_cut_teapot_matches_the_cpu_reference_under_flip() {
    for path in RenderPath::ALL {
        let (scene, options) = cut_teapot();
        common::assert_matches_reference(
            &Scene { path, ..scene },
            &options,
            &format!("teapot cut at y = 0.15, {}", path.name()),
        );
    }
}

#[test]
fn shadow_volumes_refuse_clip_planes_and_too_many_planes_are_refused() {
    let (mut scene, _) = cut_teapot();
    scene.shadows = umbra::scene::Shadows::Volumes;
    scene.open_casters = umbra::scene::OpenCasters::Faces;
    let err = common::with_gpu(|ctx| Renderer::new(ctx, scene).err().expect("refused").to_string());
    assert!(err.contains("shadow volumes do not take clip planes") && err.contains("maps"), "{err}");
    let nine = [[0.0, 1.0, 0.0, 1.0]; 9];
    let err = umbra::scene::clip_planes(&nine).unwrap_err();
    assert!(err.contains("9 planes; at most 8"), "{err}");
}
