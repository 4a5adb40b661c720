//! Bump mapping's frame cost on lavapipe (lecture section 56): the
//! bump-mapped teapot of assets/bump.toml at 1024×1024, with and without the
//! Newton-step correction, on the forward and the deferred path, each as a
//! ratio to the frame of the same teapot without its bump map (its plain
//! material: no texture reads), measured in the same run (these machines
//! are shared and noisy). GPU ms are the median frame of FRAMES after a
//! warm-up one.
//!
//! Run: `cargo bench --bench bump` (about a minute on two cores).

use umbra::render::Renderer;
use umbra::scene::Scene;
use umbra::settings::{RenderPath, Settings};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 7;
const SIZE: u32 = 1024;

/// The median frame's GPU milliseconds (readbacks left out).
fn frame_ms(ctx: &std::sync::Arc<Context>, scene: &Scene, settings: &Settings) -> f64 {
    let plan = settings.plan(scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene.clone(), &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let mut totals: Vec<f64> = (0..FRAMES)
        .map(|_| {
            let t = renderer.render(&plan.frame).expect("frame").timings;
            t.passes.iter().filter(|p| !p.name.starts_with("readback")).map(|p| p.gpu_ms).sum()
        })
        .collect();
    totals.sort_by(f64::total_cmp);
    totals[FRAMES / 2]
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let (bumped, settings) = umbra::settings::file::load(std::path::Path::new("assets/bump.toml")).expect("the asset");
    let mut plain = bumped.clone();
    plain.objects.iter_mut().for_each(|o| o.material.bump = None);
    println!("bump mapping on {}, {SIZE}x{SIZE}, median of {FRAMES} frames, GPU ms", ctx.info.name);
    println!("{:<10} {:<28} {:>9} {:>9}", "path", "teapot", "GPU ms", "ratio");
    for path in [RenderPath::Forward, RenderPath::Deferred] {
        let at = |correction: bool| {
            let mut s = settings.clone();
            s.size.code((SIZE, SIZE));
            s.path.code(path);
            s.bump_correction.code(correction);
            s
        };
        let base = frame_ms(&ctx, &plain, &at(true));
        let cases = [
            ("no bump map", &plain, true),
            ("bump, uncorrected", &bumped, false),
            ("bump, Newton-corrected", &bumped, true),
        ];
        for (label, scene, correction) in cases {
            let ms = if std::ptr::eq(scene, &plain) { base } else { frame_ms(&ctx, scene, &at(correction)) };
            println!("{:<10} {label:<28} {ms:>9.2} {:>9.2}", path.name(), ms / base);
        }
    }
}
