//! User clip planes (issue: deferred shading, lecture section 21): every
//! geometry pass writes gl_ClipDistance for up to 8 world-space planes; the
//! CPU reference drops the hits the planes cut. On the teapot scene cut
//! level with its belly (and without its floor, so that coverage is the
//! objects'), the pixels the GPU covers (from its depth buffer) match the
//! reference's coverage to within the pixels on the reference's coverage
//! edges; with the floor, the image matches under FLIP; both for the
//! forward path and the deferred one (its G-buffer pass clips).

mod common;

use common::with;
use umbra::scene::Scene;
use umbra::settings::{OpenCasters, RenderPath, Settings, Shadows};

/// The GPU paths (the software path's clipping is checked against the
/// forward path's in tests/software.rs, the cut teapot included).
const GPU_PATHS: [RenderPath; 2] = [RenderPath::Forward, RenderPath::Deferred];

/// The teapot scene with the plane y = 0.15 keeping what lies below it.
fn cut_teapot() -> (Scene, Settings) {
    let (scene, settings) = common::asset("teapot.toml");
    let settings = with(settings, |s| {
        s.clip_planes.code(vec![glam::Vec4::new(0.0, -1.0, 0.0, 0.15)]);
        s.size.code((256, 192));
    });
    (scene, settings)
}

/// Without its floor, so that coverage is the objects' alone.
fn floorless(mut scene: Scene) -> Scene {
    scene.objects.retain(|o| o.name != "floor");
    scene.nodes.clear();
    scene
}

#[test]
fn the_pixels_covered_are_the_cpu_predictions_within_the_edge_pixels() {
    for path in GPU_PATHS {
        let (scene, settings) = cut_teapot();
        covered_as_predicted(floorless(scene), &with(settings, |s| s.path.code(path)));
    }
}

/// The depth buffer's coverage (the depth pre-pass's, or the G-buffer's)
/// against the CPU reference's.
fn covered_as_predicted(scene: Scene, settings: &Settings) {
    let reference = common::reference(&scene, settings);
    let (_, depth) = common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), settings);
        renderer.render_with_depth(&plan.frame).unwrap()
    });
    let w = common::plan(&scene, settings).frame.width as usize;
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
        settings.path.value.name()
    );
    assert!(gpu.abs_diff(cpu) <= edges, "GPU {gpu} vs CPU {cpu} with {edges} edge pixels");
    assert_eq!(off_edges, 0, "a pixel off the coverage edges differs");
    // The cut shows: the unclipped teapot covers more.
    let whole = floorless(common::asset("teapot.toml").0);
    let uncut = common::reference(&whole, &with(settings.clone(), |s| s.clip_planes.code(Vec::new())));
    assert!(uncut.object.iter().filter(|o| o.is_some()).count() > cpu + 1000, "the plane cut nothing");
}

#[test]
fn the_cut_teapot_matches_the_cpu_reference_under_flip() {
    for path in GPU_PATHS {
        let (scene, settings) = cut_teapot();
        let settings = with(settings, |s| s.path.code(path));
        common::assert_matches_reference(&scene, &settings, &format!("teapot cut at y = 0.15, {}", path.name()));
    }
}

#[test]
fn shadow_volumes_refuse_clip_planes_and_too_many_planes_are_refused() {
    let (scene, settings) = cut_teapot();
    let volumes = with(settings.clone(), |s| {
        s.shadows.code(Shadows::Volumes);
        s.open_casters.code(OpenCasters::Faces);
    });
    let err = volumes.plan(&scene).expect_err("refused").to_string();
    assert!(err.contains("shadow volumes do not take clip planes") && err.contains("maps"), "{err}");
    let nine = with(settings, |s| s.clip_planes.code(vec![glam::Vec4::new(0.0, 1.0, 0.0, 1.0); 9]));
    let err = nine.plan(&scene).unwrap_err().to_string();
    assert!(err.contains("9 planes; at most 8"), "{err}");
}
