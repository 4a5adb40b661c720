//! MSAA on lavapipe: the frame's GPU time at each of the device's sample
//! counts (`DeviceInfo::msaa_counts`), on the forward path (no shadows,
//! shadow volumes, shadow maps) and the deferred path, each as a ratio to
//! the same frame at 1× measured in the same run (these machines are
//! shared and noisy), with the resolve pass's own time beside. Also the
//! textured scene with anisotropic filtering on and off.
//!
//! Run: `cargo bench --bench msaa` (a table on stdout; about a minute on
//! two cores).

use umbra::render::Renderer;
use umbra::scene::Scene;
use umbra::settings::{RenderPath, Settings, Shadows};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;
const SIZE: (u32, u32) = (320, 240);

/// Median GPU milliseconds of the whole frame and of the resolve pass.
fn measure(ctx: &std::sync::Arc<Context>, scene: &Scene, settings: &Settings) -> (f64, f64) {
    let plan = settings.plan(scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene.clone(), &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let mut samples: Vec<(f64, f64)> = (0..FRAMES)
        .map(|_| {
            let t = renderer.render(&plan.frame).expect("frame").timings;
            // + 0.0: an empty sum is −0.0 (no resolve at 1×).
            let resolve = t.passes.iter().filter(|p| p.name == "msaa resolve").map(|p| p.gpu_ms).sum::<f64>() + 0.0;
            (t.passes.iter().map(|p| p.gpu_ms).sum(), resolve)
        })
        .collect();
    samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    samples[FRAMES / 2]
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let cornell = Scene::builtin("cornell").expect("the Cornell box");
    let (forward, deferred) = (RenderPath::Forward, RenderPath::Deferred);
    let cases = [
        ("forward", forward, Shadows::None),
        ("forward, shadow volumes", forward, Shadows::Volumes),
        ("forward, shadow maps", forward, Shadows::Maps),
        ("deferred", deferred, Shadows::None),
        ("deferred, shadow maps", deferred, Shadows::Maps),
    ];
    println!("MSAA on {}, Cornell box {}x{}, median of {FRAMES} frames", ctx.info.name, SIZE.0, SIZE.1);
    println!("{:<26} {:>7} {:>10} {:>12} {:>10}", "frame", "samples", "GPU ms", "resolve ms", "vs 1x");
    for (label, path, shadows) in cases {
        let mut base = None;
        for &samples in &ctx.info.msaa_counts {
            let mut s = Settings::default();
            s.size.code(SIZE);
            s.path.code(path);
            s.shadows.code(shadows);
            s.msaa.code(samples);
            let (ms, resolve) = measure(&ctx, &cornell, &s);
            let one = *base.get_or_insert(ms);
            println!("{label:<26} {samples:>7} {ms:>10.2} {resolve:>12.2} {:>10.2}", ms / one);
        }
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/textured.toml");
    let (textured, settings) = umbra::settings::file::load(&path).expect("assets/textured.toml");
    println!("{:<26} {:>7} {:>10} {:>12} {:>10}", "textured scene", "", "GPU ms", "", "vs off");
    let mut base = None;
    for anisotropy in [false, true] {
        let mut s = settings.clone();
        s.anisotropy.code(anisotropy);
        let (ms, _) = measure(&ctx, &textured, &s);
        let off = *base.get_or_insert(ms);
        let label = if anisotropy { "anisotropy on" } else { "anisotropy off" };
        println!("{label:<26} {:>7} {ms:>10.2} {:>12} {:>10.2}", "", "", ms / off);
    }
}
