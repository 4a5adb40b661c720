//! SSAO's cost on lavapipe (lecture section 54; `render/post/ssao.rs`):
//! the Cornell box through the deferred path at 640×360, without SSAO and
//! with it at 16 to 256 directions (and at 128 with the bounced light);
//! per row the GPU milliseconds of the SSAO passes (the probe, the blur,
//! the bounce) and of the whole frame, each as a ratio to the frame
//! without SSAO measured in the same run (these machines are shared and
//! noisy). Each figure is the median of FRAMES frames after a warm-up one.
//!
//! Run: `cargo bench --bench ssao` (about a minute on two cores).

mod common;

use common::median;
use umbra::render::Renderer;
use umbra::scene::Scene;
use umbra::settings::{RenderPath, Settings, SsaoSettings};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;
const SIZE: (u32, u32) = (640, 360);

/// The median GPU ms of the SSAO passes and of the frame (readbacks left out).
fn measure(ctx: &std::sync::Arc<Context>, scene: &Scene, ssao: Option<SsaoSettings>) -> (f64, f64) {
    let mut s = Settings::default();
    s.size.code(SIZE);
    s.path.code(RenderPath::Deferred);
    s.ssao.code(ssao.is_some());
    s.ssao_params.code(ssao.unwrap_or_default());
    let plan = s.plan(scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene.clone(), &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let (mut passes, mut frames) = (Vec::new(), Vec::new());
    for _ in 0..FRAMES {
        let timings = renderer.render(&plan.frame).expect("frame").timings;
        let ms = |keep: &dyn Fn(&str) -> bool| -> f64 {
            timings.passes.iter().filter(|p| keep(&p.name)).map(|p| p.gpu_ms).sum()
        };
        passes.push(ms(&|name| name.starts_with("ssao")));
        frames.push(ms(&|name| !name.starts_with("readback")));
    }
    (median(passes), median(frames))
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let scene = Scene::builtin("cornell").unwrap();
    println!(
        "SSAO on {}, Cornell box, deferred, {}x{}, median of {FRAMES} frames, GPU ms",
        ctx.info.name, SIZE.0, SIZE.1
    );
    println!("{:<28} {:>10} {:>10} {:>10} {:>10}", "SSAO", "passes ms", "frame ms", "passes/off", "frame/off");
    let (_, off) = measure(&ctx, &scene, None);
    println!("{:<28} {:>10} {off:>10.2} {:>10} {:>10.2}", "off", "-", "-", 1.0);
    let base = SsaoSettings::default();
    let rows = [16, 32, 64, 128, 256]
        .map(|directions| (format!("{directions} directions"), SsaoSettings { directions, ..base }));
    let bounce = ("128 directions, bounce 1".to_string(), SsaoSettings { bounce: 1.0, ..base });
    for (label, settings) in rows.into_iter().chain([bounce]) {
        let (passes, frame) = measure(&ctx, &scene, Some(settings));
        println!("{label:<28} {passes:>10.2} {frame:>10.2} {:>10.2} {:>10.2}", passes / off, frame / off);
    }
}
