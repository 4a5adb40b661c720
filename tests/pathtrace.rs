//! The progressive path tracer (`--path pathtrace`, src/raytrace/pathtrace)
//! against its oracle, the CPU f64 path tracer `reference::pathtrace` (the
//! same estimator, its own code and random numbers): on the Cornell box,
//! the image's mean luminance at equal samples a pixel, and the per-pixel
//! error against a long accumulation falling as 1/√spp. Every frame
//! accumulates into the last, validation on and silent throughout.

mod common;

use common::with_gpu;
use umbra::reference::pathtrace::{luminance, PathTracer, Sampling};
use umbra::scene::cornell::cornell_box;
use umbra::settings::{RenderPath, Settings};

/// The image side of the fast tests (the 128 is the ignored
/// test's: four times the reference's time, about 40 s here).
const SIZE: u32 = 64;

fn sized_settings(size: u32, spp: u32) -> Settings {
    common::with(common::sized(size, size), |s| {
        s.path.code(RenderPath::Pathtrace);
        s.spp.code(spp);
        s.read_hdr = true;
    })
}

/// The GPU's linear radiance of the Cornell box after `frames`
/// accumulated frames of `spp` samples a pixel, from `seed`.
fn traced(ctx: &std::sync::Arc<umbra::vk::Context>, spp: u32, frames: u32, seed: u32) -> Vec<[f64; 3]> {
    traced_at(ctx, &cornell_box(), SIZE, (spp, frames, seed))
}

/// The same for `scene` at `size` × `size`.
fn traced_at(
    ctx: &std::sync::Arc<umbra::vk::Context>,
    scene: &umbra::scene::Scene,
    size: u32,
    (spp, frames, seed): (u32, u32, u32),
) -> Vec<[f64; 3]> {
    let (renderer, plan) = common::renderer(ctx, scene.clone(), &sized_settings(size, spp));
    let options = plan.frame;
    renderer.path_tracer().expect("the path tracer's path").restart(seed);
    let mut frame = None;
    for _ in 0..frames {
        frame = Some(renderer.render(&options).unwrap());
    }
    assert_eq!(renderer.path_tracer().unwrap().frames(), frames);
    let hdr = frame.unwrap().hdr.unwrap();
    hdr.chunks_exact(4).map(|p| [p[0] as f64, p[1] as f64, p[2] as f64]).collect()
}

fn mean_luminance(image: &[[f64; 3]]) -> f64 {
    image.iter().map(|p| luminance(glam::DVec3::from_array(*p))).sum::<f64>() / image.len() as f64
}

/// 64 samples a pixel, as 16 accumulated frames of 4 on the GPU: the
/// image means agree to 1%, several standard errors of the reference's
/// own mean (which it reports) away from chance.
#[test]
fn the_cornell_boxs_mean_is_the_cpu_references_at_equal_samples() {
    means_agree(cornell_box(), SIZE);
}

/// The size: `cargo test --test pathtrace -- --ignored`.
#[test]
#[ignore = "about 40 s: the f64 reference at 128x128"]
fn the_cornell_boxs_mean_is_the_cpu_references_at_128() {
    means_agree(cornell_box(), 128);
}

/// The Cornell box with glossy blocks: Cook–Torrance (GGX, roughness 0.3)
/// on the tall one, Blinn–Phong (exponent 20) on the short one.
fn glossy_cornell_box() -> umbra::scene::Scene {
    use umbra::scene::lighting::{Distribution, Model};
    let mut scene = cornell_box();
    scene.name = "glossy Cornell box".into();
    for o in &mut scene.objects {
        let l = &mut o.material.lighting;
        if o.name == "tall block" {
            (l.model, l.distribution, l.specular) = (Model::CookTorrance, Distribution::TrowbridgeReitz, 0.5);
            o.material.roughness = 0.3;
        } else if o.name == "short block" {
            (l.model, l.exponent, l.specular) = (Model::BlinnPhong, 20.0, 0.4);
        }
    }
    scene
}

/// The same for glossy materials (the BRDF library on both sides), at
/// 48 × 48.
#[test]
fn the_glossy_cornell_boxs_mean_is_the_cpu_references_at_equal_samples() {
    let scene = glossy_cornell_box();
    let glossy = scene.objects.iter().filter(|o| o.material.lighting.model != umbra::scene::lighting::Model::Lambert);
    assert_eq!(glossy.count(), 2, "the blocks are named as cornell.rs names them");
    means_agree(scene, 48);
}

/// A CSG solid (assets/csg.toml: the drilled ball on a floor under a
/// point light), met on the GPU by interval lists and in the reference by
/// point membership, shaded and shadowing as any surface, at 24 × 24.
#[test]
fn a_csg_solids_mean_is_the_cpu_references_at_equal_samples() {
    let (scene, _) = common::asset("csg.toml");
    assert_eq!(scene.csg.len(), 1);
    means_agree(scene, 24);
}

/// Base-colour textures and vertex colours: the textured Cornell box
/// (tests/common/textured.rs) at 24 × 24, read on the GPU as
/// `reference::pathtrace` reads them (`raycast::base_color`); the GPU's
/// mean with no textures or vertex colours is what the 1% must tell apart.
#[test]
fn the_textured_cornell_boxs_mean_is_the_cpu_references_at_equal_samples() {
    let scene = common::textured::textured_cornell_box();
    let size = 24;
    let cpu = means_agree(scene.clone(), size);
    let mut bare = scene;
    for o in &mut bare.objects {
        o.material.base_color_texture = None;
        std::sync::Arc::make_mut(&mut o.mesh).colors.clear();
    }
    let untextured = with_gpu(|ctx| mean_luminance(&traced_at(ctx, &bare, size, (4, 16, 1))));
    let apart = (untextured - cpu) / cpu;
    eprintln!(
        "without textures or vertex colours: GPU mean luminance {untextured:.5}, {:+.2}% from the reference",
        100.0 * apart
    );
    assert!(apart.abs() > 0.03, "{apart}");
}

/// Whether the GPU's image mean of `scene` at `size` × `size` is the
/// reference's to 1% at 64 samples a pixel; returns the reference's.
fn means_agree(scene: umbra::scene::Scene, size: u32) -> f64 {
    let spp = 64;
    let reference = PathTracer::new(&scene).render(size, size, spp, 7, Sampling::Independent);
    let (cpu, cpu_error) = reference.mean_luminance();
    let gpu = with_gpu(|ctx| mean_luminance(&traced_at(ctx, &scene, size, (4, spp / 4, 1))));
    let off = (gpu - cpu) / cpu;
    eprintln!(
        "{} {size}x{size}, {spp} spp (16 frames of 4 on the GPU): GPU mean luminance {gpu:.5}, CPU \
         {cpu:.5} ± {cpu_error:.5} (standard error): {:+.3}% apart",
        scene.name,
        100.0 * off
    );
    assert!(off.abs() < 0.01, "{:.3}%", 100.0 * off);
    assert!(cpu_error / cpu < 0.003, "the reference's own error {cpu_error} leaves 1% no meaning");
    cpu
}

/// The RMS per-pixel luminance error of n samples a pixel against an
/// independent long accumulation of N: E[e²] = σ²(1/n + 1/N), so with the
/// long one's share taken out, quadrupling n halves the error.
#[test]
fn the_error_falls_as_one_over_the_root_of_the_samples() {
    let long = 256;
    with_gpu(|ctx| {
        let truth = traced(ctx, 16, long / 16, 99);
        let rms2 = |image: &[[f64; 3]]| {
            let sum: f64 = (image.iter().zip(&truth))
                .map(|(a, b)| (luminance(glam::DVec3::from_array(*a)) - luminance(glam::DVec3::from_array(*b))).powi(2))
                .sum();
            sum / image.len() as f64
        };
        let counts = [4u32, 16, 64];
        // n samples as n/4 frames of 4 (accumulated) from their own seed.
        let errors: Vec<f64> =
            counts.iter().enumerate().map(|(k, &n)| rms2(&traced(ctx, 4, n / 4, 1 + k as u32))).collect();
        // σ² from the least n: e² = σ² (1/n + 1/N).
        let sigma2 = errors[0] / (1.0 / counts[0] as f64 + 1.0 / long as f64);
        let own = |e2: f64| (e2 - sigma2 / long as f64).max(0.0).sqrt();
        eprintln!("| spp | RMS luminance error vs {long} spp | without the {long}-spp image's share |");
        eprintln!("| --- | --- | --- |");
        for (n, &e2) in counts.iter().zip(&errors) {
            eprintln!("| {n} | {:.5} | {:.5} |", e2.sqrt(), own(e2));
        }
        for k in 0..counts.len() - 1 {
            let ratio = own(errors[k]) / own(errors[k + 1]);
            eprintln!("error at {} spp / error at {} spp: {ratio:.3} (1/√spp: 2)", counts[k], counts[k + 1]);
            assert!((1.7..2.3).contains(&ratio), "{ratio}");
        }
    });
}

/// 256 frames of 1 sample a pixel accumulated (validation on through all
/// of them) against one frame of 256 (8 dispatches of 32) from another
/// seed, at 16 × 16: the same image mean, to the two estimates' noise
/// (one dispatch of 256 measured 26% dark on lavapipe, before frames were
/// split: `SAMPLES_PER_DISPATCH`); and a camera move starts the
/// accumulation again.
#[test]
fn a_long_accumulation_is_silent_and_sums_as_one_frame_of_its_samples() {
    let size = 16;
    with_gpu(|ctx| {
        let scene = cornell_box();
        let long = mean_luminance(&traced_at(ctx, &scene, size, (1, 256, 5)));
        let once = mean_luminance(&traced_at(ctx, &scene, size, (256, 1, 6)));
        let off = (long - once) / once;
        eprintln!(
            "{size}x{size}: 256 frames of 1 spp, mean {long:.5}; 1 frame of 256, {once:.5}: {:+.3}%",
            100.0 * off
        );
        assert!(off.abs() < 0.02, "{off}");
        let (renderer, plan) = common::renderer(ctx, scene, &sized_settings(size, 1));
        for _ in 0..3 {
            renderer.render(&plan.frame).unwrap();
        }
        assert_eq!(renderer.path_tracer().unwrap().frames(), 3);
        // A frame seen from elsewhere starts again, and so does the next
        // one from the first view.
        let mut moved = renderer.scene.camera;
        moved.position.x += 0.01;
        let (ldr, _) = renderer.readbacks(&plan.frame).unwrap();
        {
            let mut graph = umbra::graph::FrameGraph::new();
            let images = renderer.declare_view(&mut graph, &plan.frame, &moved);
            umbra::render::declare_readbacks(&mut graph, &images, &umbra::render::Readbacks { ldr: &ldr, hdr: None });
            graph.execute(ctx).unwrap();
        }
        assert_eq!(renderer.path_tracer().unwrap().frames(), 1, "a new view starts again");
        renderer.render(&plan.frame).unwrap();
        renderer.render(&plan.frame).unwrap();
        assert_eq!(renderer.path_tracer().unwrap().frames(), 2);
    });
}
