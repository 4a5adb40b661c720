//! Bump mapping on the teapot's Bézier patches (lecture section 56,
//! issue 16 item 3) against its oracle: the CPU ray cast of the *truly
//! displaced* teapot (`reference::bump`), tessellated more finely than the
//! GPU's, over the teapot's interior pixels (every pixel within two of them
//! sees the teapot: the silhouette is what bump mapping never changes).
//! Measured: the mean FLIP of the forward render, and the normal error in
//! degrees of the deferred path's normal AOV against the displaced
//! surface's interpolated normals, with and without the Newton-step
//! correction (the correction must lower both), and without bump mapping
//! at all (the bump map must recover most of the normal). A constant d must
//! change nothing but the shift of the surface: its render and normals are
//! the unbumped one's (bounded), and against the offset surface's
//! reference its numbers are printed (the shift's parallax, which bump
//! mapping keeps). Validation is on for
//! every render (forward and deferred, bump on and off): any message fails.

mod common;

use common::with;
use glam::DVec3;
use umbra::reference::bump::{displaced_teapot, normals, Displacement};
use umbra::scene::bump::dimples_height;
use umbra::scene::{Scene, Slot, Texture};
use umbra::settings::{Aov, RenderPath, Settings};

const SIZE: u32 = 128;
/// Quads per patch side of the displaced teapot (the GPU draws 24).
const TRUTH_DENSITY: u32 = 64;
/// Pixels from the silhouette left out.
const MARGIN: usize = 2;

fn bump_scene() -> (Scene, Settings) {
    let (scene, settings) = common::asset("bump.toml");
    (scene, with(settings, |s| s.size.code((SIZE, SIZE))))
}

fn teapot(scene: &Scene) -> usize {
    scene.objects.iter().position(|o| o.material.bump.is_some()).expect("bump.toml has a bump-mapped teapot")
}

/// The scene with its teapot truly displaced by `d` (the bump map's
/// height and UV map), in world space, without a bump map.
fn truth(scene: &Scene, d: &(dyn Fn(glam::DVec2) -> f64 + Sync), density: u32) -> Scene {
    let mut truth = scene.clone();
    let o = &mut truth.objects[teapot(scene)];
    let bump = o.material.bump.take().unwrap();
    let disp = Displacement { height: bump.scale as f64, map: o.material.uv_map(Slot::Normal), d };
    o.mesh = std::sync::Arc::new(displaced_teapot(density, o.transform, &disp));
    o.transform = glam::Mat4::IDENTITY;
    truth
}

/// Pixels whose (2 MARGIN + 1)² neighbourhood all sees the teapot.
fn interior(seen: &[Option<DVec3>]) -> Vec<bool> {
    let n = SIZE as usize;
    (0..n * n)
        .map(|i| {
            let (x, y) = (i % n, i / n);
            let inside = x >= MARGIN && y >= MARGIN && x + MARGIN < n && y + MARGIN < n;
            inside
                && (y - MARGIN..=y + MARGIN).all(|yy| (x - MARGIN..=x + MARGIN).all(|xx| seen[yy * n + xx].is_some()))
        })
        .collect()
}

/// The mean FLIP over the masked pixels.
fn masked_flip(reference: &[u8], test: &[u8], mask: &[bool]) -> f64 {
    let rgb = |p: &[u8]| p.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2]]).collect::<Vec<_>>();
    let r = nv_flip::FlipImageRgb8::with_data(SIZE, SIZE, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(SIZE, SIZE, &rgb(test));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec();
    let kept: Vec<f64> = err.iter().zip(mask).filter(|(_, &m)| m).map(|(e, _)| *e as f64).collect();
    kept.iter().sum::<f64>() / kept.len() as f64
}

/// Mean and 95th percentile of the angle, degrees, between the normal
/// AOV and the reference's normals over the masked pixels.
fn normal_error(aov: &[f32], truth: &[Option<DVec3>], mask: &[bool]) -> (f64, f64) {
    let mut angles: Vec<f64> = (0..mask.len())
        .filter(|&i| mask[i])
        .map(|i| {
            let gpu = DVec3::new(aov[4 * i] as f64, aov[4 * i + 1] as f64, aov[4 * i + 2] as f64).normalize();
            gpu.angle_between(truth[i].unwrap()).to_degrees()
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    let mean = angles.iter().sum::<f64>() / angles.len() as f64;
    (mean, angles[angles.len() * 95 / 100])
}

/// The forward render's display image and the deferred path's normal AOV.
fn gpu_frames(ctx: &std::sync::Arc<umbra::vk::Context>, scene: &Scene, settings: &Settings) -> (Vec<u8>, Vec<f32>) {
    let (renderer, plan) = common::renderer(ctx, scene.clone(), settings);
    let ldr = renderer.render(&plan.frame).unwrap().ldr;
    let deferred = with(settings.clone(), |s| s.path.code(RenderPath::Deferred));
    let (renderer, plan) = common::renderer(ctx, scene.clone(), &deferred);
    let (_, aovs) = renderer.render_with_aovs(&plan.frame, &[Aov::Normal]).unwrap();
    (ldr, aovs[0].rgba.clone())
}

#[test]
fn bump_mapping_approaches_the_displaced_teapot_and_the_newton_correction_brings_it_closer() {
    let (scene, settings) = bump_scene();
    let exposure = common::plan(&scene, &settings).frame.exposure as f64;
    let truth = truth(&scene, &dimples_height, TRUTH_DENSITY);
    let truth_normals = normals(&truth, SIZE, SIZE);
    let truth_image = common::reference(&truth, &settings).display(exposure);
    let mask = interior(&truth_normals);
    let pixels = mask.iter().filter(|&&m| m).count();
    let mut unbumped = scene.clone();
    unbumped.objects[teapot(&scene)].material.bump = None;
    let [(plain_ldr, plain_n), (off_ldr, off_n), (on_ldr, on_n)] = common::with_gpu(|ctx| {
        [
            gpu_frames(ctx, &unbumped, &settings),
            gpu_frames(ctx, &scene, &with(settings.clone(), |s| s.bump_correction.code(false))),
            gpu_frames(ctx, &scene, &settings),
        ]
    });
    let out = common::fresh_dir("bump");
    common::write_png(&out.join("truth.png"), SIZE, SIZE, &truth_image);
    common::write_png(&out.join("uncorrected.png"), SIZE, SIZE, &off_ldr);
    common::write_png(&out.join("corrected.png"), SIZE, SIZE, &on_ldr);
    let measure =
        |ldr: &[u8], n: &[f32]| (masked_flip(&truth_image, ldr, &mask), normal_error(n, &truth_normals, &mask));
    let (plain, off, on) = (measure(&plain_ldr, &plain_n), measure(&off_ldr, &off_n), measure(&on_ldr, &on_n));
    eprintln!("bump mapping vs the displaced teapot over {pixels} interior pixels of {SIZE}x{SIZE}:");
    for (label, (flip, (mean, p95))) in
        [("no bump map", plain), ("bump, uncorrected", off), ("bump, Newton-corrected", on)]
    {
        eprintln!("  {label:24} mean FLIP {flip:.4}, normal error mean {mean:.2} deg, 95th percentile {p95:.2} deg");
    }
    eprintln!("  the correction's gain: FLIP x{:.3}, mean normal error x{:.3}", on.0 / off.0, on.1 .0 / off.1 .0);
    assert!(pixels > 4000, "the teapot covers {pixels} interior pixels");
    // Bump mapping recovers most of the displaced surface's normal.
    assert!(off.1 .0 < 0.5 * plain.1 .0, "uncorrected normal error {:.2} vs unbumped {:.2}", off.1 .0, plain.1 .0);
    assert!(off.0 < plain.0, "uncorrected FLIP {:.4} vs unbumped {:.4}", off.0, plain.0);
    // The correction's gain: both errors fall.
    assert!(on.1 .0 < off.1 .0, "corrected normal error {:.2} >= uncorrected {:.2}", on.1 .0, off.1 .0);
    assert!(on.0 < off.0, "corrected FLIP {:.4} >= uncorrected {:.4}", on.0, off.0);
}

/// A constant d tilts no normal: the bump-mapped render is the unbumped
/// one, which the CPU reference of the unshifted teapot confirms, and the
/// truly displaced surface is the teapot shifted along its normals
/// (`reference::bump`'s unit test: same normals at the same (u, v)), whose
/// image differs only by that shift's lighting and parallax (printed).
#[test]
fn a_constant_displacement_changes_nothing_but_the_lighting_of_the_shifted_surface() {
    let (mut scene, settings) = bump_scene();
    let exposure = common::plan(&scene, &settings).frame.exposure as f64;
    let level = 128u8;
    let t = teapot(&scene);
    let texture = scene.objects[t].material.bump.unwrap().texture;
    let flat = [level, level, level, 255].repeat(16);
    scene.textures[texture] = Texture { width: 4, height: 4, rgba: flat, ..scene.textures[texture].clone() };
    let d = level as f64 / 255.0;
    // The shift's numbers are printed only: the GPU's density will do.
    let shifted = truth(&scene, &|_| d, 24);
    let shifted_normals = normals(&shifted, SIZE, SIZE);
    let shifted_image = common::reference(&shifted, &settings).display(exposure);
    let mask = interior(&shifted_normals);
    let mut unbumped = scene.clone();
    unbumped.objects[t].material.bump = None;
    let unshifted_image = common::reference(&unbumped, &settings).display(exposure);
    let [(plain_ldr, plain_n), (bump_ldr, bump_n)] =
        common::with_gpu(|ctx| [gpu_frames(ctx, &unbumped, &settings), gpu_frames(ctx, &scene, &settings)]);
    let levels = plain_ldr.iter().zip(&bump_ldr).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    let normals_apart = plain_n.iter().zip(&bump_n).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
    let (mean, p95) = normal_error(&bump_n, &shifted_normals, &mask);
    let shifted_flip = masked_flip(&shifted_image, &bump_ldr, &mask);
    let unshifted_flip = common::flip_mean(&unshifted_image, &bump_ldr, SIZE, SIZE, None);
    eprintln!("constant d = {d:.3}: the bump-mapped render differs from the unbumped one by at most {levels} levels, its normal AOV by {normals_apart:.2e}");
    eprintln!(
        "  mean FLIP against the reference of the unshifted teapot {unshifted_flip:.5} (threshold {})",
        common::FLIP_THRESHOLD
    );
    eprintln!("  against the shifted teapot (the shift's lighting and parallax): mean FLIP {shifted_flip:.4}, normal error mean {mean:.2} deg (95th percentile {p95:.2})");
    assert!(levels <= 1, "a constant d changed the image by {levels} levels");
    assert!(normals_apart < 1e-3, "a constant d changed the normals by {normals_apart}");
    assert!(unshifted_flip < common::FLIP_THRESHOLD, "mean FLIP {unshifted_flip} against the unshifted teapot");
}

/// The bump-mapped teapot's golden image, 96×96 (a regression image of the
/// GPU render, written with `UMBRA_BLESS=1`: the reference of bump mapping
/// is the displaced teapot, which it approaches but does not equal, as the
/// first test measures); the forward and the deferred path both match it.
#[test]
fn the_bump_mapped_teapot_matches_its_golden_image_on_both_paths() {
    let (scene, settings) = common::asset("bump.toml");
    let settings = with(settings, |s| s.size.code((96, 96)));
    let deferred = with(settings.clone(), |s| s.path.code(RenderPath::Deferred));
    let frames = common::with_gpu(|ctx| {
        [&settings, &deferred].map(|s| {
            let (renderer, plan) = common::renderer(ctx, scene.clone(), s);
            renderer.render(&plan.frame).unwrap()
        })
    });
    let path = common::golden("teapot-bump.png");
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        common::write_png(&path, 96, 96, &frames[0].ldr);
    }
    for frame in &frames {
        common::assert_matches_golden("teapot-bump.png", frame);
    }
}
