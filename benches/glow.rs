//! Glow's cost (lecture section 53, `render/post/glow.rs`) on lavapipe at
//! 512×512, by σ: the Cornell box (its light quad glowing) and
//! assets/glow.toml (a glowing point light and an emissive lamp). Per σ,
//! each glow pass's median GPU time over FRAMES frames (after a warm-up),
//! the glow passes' sum, and that sum and the whole frame each as a ratio
//! to the frame without glow, measured in the same run (these machines are
//! shared and noisy). The blur's taps grow as 2⌈3σ⌉ + 1 per axis, and the
//! sources' image as (512 + 2⌈3σ⌉)².
//!
//! Run: `cargo bench --bench glow` (about a minute on two cores).

use umbra::render::Renderer;
use umbra::scene::Scene;
use umbra::settings::{GlowSettings, Settings};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;
const SIDE: u32 = 512;

/// The median over FRAMES frames of each pass's GPU milliseconds, by name,
/// in the frame's order.
fn pass_medians(ctx: &std::sync::Arc<Context>, scene: &Scene, settings: &Settings) -> Vec<(String, f64)> {
    let plan = settings.plan(scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene.clone(), &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let runs: Vec<_> = (0..FRAMES).map(|_| renderer.render(&plan.frame).expect("frame").timings.passes).collect();
    (runs[0].iter().enumerate())
        .filter(|(_, p)| !p.name.starts_with("readback"))
        .map(|(i, p)| {
            let mut ms: Vec<f64> = runs.iter().map(|r| r[i].gpu_ms).collect();
            ms.sort_by(f64::total_cmp);
            (p.name.clone(), ms[FRAMES / 2])
        })
        .collect()
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    println!("glow on {}, {SIDE}x{SIDE}, median of {FRAMES} frames, GPU ms", ctx.info.name);
    let (lamps, lamps_settings) = umbra::settings::file::load(std::path::Path::new("assets/glow.toml")).expect("asset");
    let scenes = [
        ("Cornell box", Scene::builtin("cornell").unwrap(), Settings::default()),
        ("glow.toml", lamps, lamps_settings),
    ];
    for (label, scene, settings) in &scenes {
        let mut base = settings.clone();
        base.size.code((SIDE, SIDE));
        base.glow.code(GlowSettings { on: false, ..settings.glow.value });
        let without: f64 = pass_medians(&ctx, scene, &base).iter().map(|p| p.1).sum();
        println!("\n{label}: the frame without glow {without:.2} ms");
        println!("{:<6} {:<28} {:>9} {:>16}", "σ", "pass", "GPU ms", "ratio to frame");
        for sigma in [1.0, 2.0, 4.0, 8.0, 16.0] {
            let mut s = base.clone();
            s.glow.code(GlowSettings { on: true, sigma, ..settings.glow.value });
            let passes = pass_medians(&ctx, scene, &s);
            let glow: Vec<_> = passes.iter().filter(|p| p.0.contains("glow")).collect();
            for (pass, ms) in &glow {
                println!("{sigma:<6} {pass:<28} {ms:>9.2} {:>16.3}", ms / without);
            }
            let cost: f64 = glow.iter().map(|p| p.1).sum();
            let frame: f64 = passes.iter().map(|p| p.1).sum();
            println!("{sigma:<6} {:<28} {cost:>9.2} {:>16.3}", "glow, all passes", cost / without);
            println!("{sigma:<6} {:<28} {frame:>9.2} {:>16.3}", "frame with glow", frame / without);
        }
    }
}
