//! MSAA (issue 16 item 4): the forward path's multisampled frame, resolved
//! by the average of its samples before the tonemap, against the CPU
//! reference supersampled 4×4 with the same box filter
//! (`reference::raycast::render_supersampled`), on the Cornell box and the
//! teapot scene: the mean FLIP over edge pixels must fall by at least half
//! from 1× to 4×. Edge pixels are defined from the reference: those whose
//! 16 sub-samples do not all see the same object (`ReferenceImage::mixed`;
//! a silhouette or a crease between two objects crosses them). The
//! whole-image FLIP is printed beside. The deferred path (lit per sample)
//! is held to the same bound. Every shadow technique of both paths renders
//! with MSAA with zero validation messages (shadow volumes count per
//! sample), its resolved depth sample 0's, and the device's counts bound
//! the setting.

mod common;

use umbra::reference::raycast::{render_supersampled, ReferenceImage};
use umbra::scene::Scene;
use umbra::settings::{Origin, RenderPath, Settings, Shadows};

/// The mean FLIP over all pixels and over the reference's edge pixels.
fn flip_means(reference: &ReferenceImage, ldr: &[u8], exposure: f64) -> (f32, f32, usize) {
    let (w, h) = (reference.width, reference.height);
    let map = common::flip_map(&reference.display(exposure), ldr, w, h);
    let edges: Vec<f32> = map.iter().zip(&reference.mixed).filter(|(_, m)| **m).map(|(f, _)| *f).collect();
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len().max(1) as f32;
    (mean(&map), mean(&edges), edges.len())
}

/// Render `scene` at 1× and 4× and compare both with its 4×4-supersampled
/// reference; returns the edge means (1×, 4×).
fn edge_flip(ctx: &std::sync::Arc<umbra::vk::Context>, label: &str, scene: &Scene, settings: &Settings) -> (f32, f32) {
    let plan = common::plan(scene, settings);
    let (w, h) = (plan.frame.width, plan.frame.height);
    let reference = render_supersampled(scene, &plan.technique, (w, h), None, 4);
    let exposure = plan.frame.exposure as f64;
    let mut edges = [0.0; 2];
    for (k, samples) in [1, 4].into_iter().enumerate() {
        let s = common::with(settings.clone(), |s| s.msaa.code(samples));
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &s);
        let frame = renderer.render(&plan.frame).unwrap();
        let (whole, edge, n) = flip_means(&reference, &frame.ldr, exposure);
        eprintln!("{label}, MSAA {samples}x vs 4x4-supersampled reference: mean FLIP {whole:.5} whole image, {edge:.5} over {n} edge pixels");
        edges[k] = edge;
    }
    eprintln!("{label}: edge FLIP 4x / 1x = {:.3} (at most 0.5)", edges[1] / edges[0]);
    (edges[0], edges[1])
}

#[test]
fn msaa_4x_halves_the_edge_flip_against_the_supersampled_reference() {
    common::with_gpu(|ctx| {
        let cornell = umbra::scene::cornell::cornell_box();
        let (teapot, teapot_settings) = common::asset("teapot.toml");
        let cases = [
            ("Cornell box", cornell.clone(), common::sized(96, 96)),
            (
                "Cornell box, shadow volumes",
                cornell.clone(),
                common::with(common::sized(96, 96), |s| s.shadows.code(Shadows::Volumes)),
            ),
            (
                "Cornell box, deferred",
                cornell,
                common::with(common::sized(96, 96), |s| s.path.code(RenderPath::Deferred)),
            ),
            ("teapot", teapot, common::with(teapot_settings, |s| s.size.code((96, 72)))),
        ];
        for (label, scene, settings) in cases {
            let (one, four) = edge_flip(ctx, label, &scene, &settings);
            assert!(four <= 0.5 * one, "{label}: edge FLIP {four} at 4x against {one} at 1x");
        }
    });
}

#[test]
fn msaa_renders_every_shadow_technique_of_both_paths_with_zero_validation_messages() {
    common::with_gpu(|ctx| {
        let (forward, deferred) = (RenderPath::Forward, RenderPath::Deferred);
        let cases = [
            (forward, Shadows::None),
            (forward, Shadows::Maps),
            (forward, Shadows::Volumes),
            (forward, Shadows::VolumesDepthPass),
            (deferred, Shadows::None),
            (deferred, Shadows::Maps),
        ];
        for (path, shadows) in cases {
            let depth = |samples: u32| {
                let s = common::with(common::sized(32, 32), |s| {
                    s.path.code(path);
                    s.shadows.code(shadows);
                    s.msaa.code(samples);
                });
                let (renderer, plan) = common::renderer(ctx, umbra::scene::cornell::cornell_box(), &s);
                renderer.render_with_depth(&plan.frame).unwrap().1
            };
            // The resolved depth is sample 0's, off the pixel's centre: on
            // the box's planes it differs from the 1x depth by its slope
            // over a fraction of a pixel.
            let (one, four) = (depth(1), depth(4));
            let close = one.iter().zip(&four).filter(|(a, b)| (*a - *b).abs() < 1e-3).count();
            let share = close as f64 / one.len() as f64;
            eprintln!(
                "{path:?}, {shadows:?}: resolved 4x depth within 1e-3 of the 1x depth at {:.1}% of pixels",
                100.0 * share
            );
            assert!(share > 0.9, "{path:?}, {shadows:?}: {share}");
        }
    });
}

#[test]
fn a_count_the_device_lacks_is_refused_naming_the_flag_and_the_counts() {
    common::with_gpu(|ctx| {
        let counts = ctx.info.msaa_counts.clone();
        eprintln!("device MSAA counts: {counts:?}");
        assert!(counts.contains(&1) && counts.contains(&4), "lavapipe offers 1 and 4");
        let missing = (1..=6).map(|k| 1u32 << k).find(|n| !counts.contains(n)).expect("a count the device lacks");
        let mut s = common::sized(16, 16);
        s.msaa.set(missing, Origin::Flag("--msaa".into()));
        let scene = umbra::scene::cornell::cornell_box();
        let plan = common::plan(&scene, &s);
        let err = umbra::render::Renderer::new(ctx, scene, &plan.technique, None).err().expect("refused").to_string();
        let listed = counts.iter().map(u32::to_string).collect::<Vec<_>>().join(", ");
        assert!(err.starts_with(&format!("--msaa: {missing} samples")) && err.contains(&listed), "{err}");
    });
}

/// A pixel's display level (0 to 1, the mean of its three channels).
fn level(img: &[u8], i: usize) -> f64 {
    (0..3).map(|k| img[4 * i + k] as f64).sum::<f64>() / (3.0 * 255.0)
}

/// Mean of |a − b| over `pixels` of two RGBA8 images, in display levels.
fn mean_difference(a: &[u8], b: &[u8], pixels: &[usize]) -> f64 {
    pixels.iter().map(|&i| (level(a, i) - level(b, i)).abs()).sum::<f64>() / pixels.len() as f64
}

/// The mean display level over `pixels`.
fn mean_level(a: &[u8], pixels: &[usize]) -> f64 {
    pixels.iter().map(|&i| level(a, i)).sum::<f64>() / pixels.len() as f64
}

/// Texture filtering (issue 16 item 5): the textured scene's distant
/// checker floor (ground pixels, their four neighbours ground too, in the
/// far half of the ground's rows) rendered with the anisotropy setting off
/// (the file's sampler: bilinear from level 0, which aliases) and on
/// (trilinear over the mip chain, 16× anisotropic). Stability: the mean
/// change of the distant floor when the camera turns by half a pixel must
/// fall by at least half with filtering on. Its mean: the filtered floor's
/// mean display level must stay within 0.01 of the CPU reference
/// supersampled 4×4 (the box filter's average of the texture over each
/// pixel; pixel by pixel that reference still aliases at this distance).
#[test]
fn anisotropic_trilinear_filtering_steadies_the_distant_floor() {
    let (mut scene, settings) = common::asset("textured.toml");
    let settings = common::with(settings, |s| s.size.code((128, 96)));
    let plan = common::plan(&scene, &settings);
    let (w, h) = (plan.frame.width, plan.frame.height);
    let ground = scene.objects.iter().position(|o| o.name.contains("ground")).expect("the ground object");
    let reference = render_supersampled(&scene, &plan.technique, (w, h), None, 4);
    let at = |x: i64, y: i64| {
        (0..w as i64).contains(&x) && (0..h as i64).contains(&y) && {
            reference.object[(y * w as i64 + x) as usize] == Some(ground)
                && !reference.mixed[(y * w as i64 + x) as usize]
        }
    };
    let floor: Vec<(i64, i64)> = (0..(w * h) as i64)
        .map(|i| (i % w as i64, i / w as i64))
        .filter(|&(x, y)| at(x, y) && at(x - 1, y) && at(x + 1, y) && at(x, y - 1) && at(x, y + 1))
        .collect();
    let (top, bottom) = (floor.iter().map(|p| p.1).min().unwrap(), floor.iter().map(|p| p.1).max().unwrap());
    let distant: Vec<usize> =
        floor.iter().filter(|p| p.1 < (top + bottom) / 2).map(|&(x, y)| (y * w as i64 + x) as usize).collect();
    assert!(distant.len() > 200, "{} distant floor pixels", distant.len());
    let expected = reference.display(plan.frame.exposure as f64);
    let camera = scene.camera;
    // Half a pixel's angle at the image's centre (square pixels).
    let half_pixel = 0.5 * camera.film_height / camera.focal_length / h as f64;
    let turned = glam::Quat::from_axis_angle(camera.up.normalize(), half_pixel as f32) * camera.direction;
    let results = common::with_gpu(|ctx| {
        [false, true].map(|anisotropy| {
            let s = common::with(settings.clone(), |s| s.anisotropy.code(anisotropy));
            let mut frame = |direction| {
                scene.camera.direction = direction;
                let (renderer, plan) = common::renderer(ctx, scene.clone(), &s);
                renderer.render(&plan.frame).unwrap().ldr
            };
            let (still, shifted) = (frame(camera.direction), frame(turned));
            (mean_difference(&still, &shifted, &distant), mean_level(&still, &distant))
        })
    });
    let [(shimmer_off, level_off), (shimmer_on, level_on)] = results;
    let level_ref = mean_level(&expected, &distant);
    eprintln!(
        "distant floor ({} pixels): change under a half-pixel turn {shimmer_off:.4} (filtering off) -> \
         {shimmer_on:.4} (on), ratio {:.3} (at most 0.5); mean display level {level_off:.4} (off), \
         {level_on:.4} (on), {level_ref:.4} (4x4-supersampled reference)",
        distant.len(),
        shimmer_on / shimmer_off
    );
    assert!(shimmer_on <= 0.5 * shimmer_off, "filtered {shimmer_on} against unfiltered {shimmer_off}");
    // Filtering averages the texture over each pixel's footprint: the
    // floor's mean stays the supersampled reference's (measured 0.003 off).
    assert!((level_on - level_ref).abs() < 0.01, "filtered mean {level_on} against {level_ref}");
}
