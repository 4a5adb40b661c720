//! Forward against deferred shading on lavapipe at 1280×720: per-pass GPU
//! times (median of FRAMES frames after a warm-up one) of the Cornell box
//! (16 point lights) and of assets/materials.toml (three lights, seven
//! lighting models), through the forward path, the deferred path with the
//! position reconstructed from depth, and with it stored; each frame also as
//! a ratio to the forward frame measured in the same run (these machines
//! are shared and noisy). Then the deferred lighting pass with every
//! material in one model, as a ratio to Lambert's.
//!
//! Run: `cargo bench --bench deferred` (a few minutes on two cores).

use umbra::render::Renderer;
use umbra::scene::lighting::Model;
use umbra::scene::Scene;
use umbra::settings::{PositionSource, RenderPath, Settings};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;

/// Per pass, the median GPU milliseconds over FRAMES frames (the frames
/// sorted by their total), and that frame's total.
fn measure(ctx: &std::sync::Arc<Context>, scene: &Scene, settings: &Settings) -> (Vec<(String, f64)>, f64) {
    let plan = settings.plan(scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene.clone(), &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let mut frames: Vec<Vec<(String, f64)>> = (0..FRAMES)
        .map(|_| {
            let t = renderer.render(&plan.frame).expect("frame").timings;
            t.passes.iter().filter(|p| !p.name.starts_with("readback")).map(|p| (p.name.clone(), p.gpu_ms)).collect()
        })
        .collect();
    let total = |f: &Vec<(String, f64)>| f.iter().map(|p| p.1).sum::<f64>();
    frames.sort_by(|a, b| total(a).total_cmp(&total(b)));
    let median = frames.swap_remove(FRAMES / 2);
    let sum = total(&median);
    (median, sum)
}

/// `settings` at 1280×720 through `path`, with positions from `position`.
fn with(settings: &Settings, path: RenderPath, position: PositionSource) -> Settings {
    let mut s = settings.clone();
    s.size.code((1280, 720));
    s.path.code(path);
    s.position.code(position);
    s
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    println!("forward and deferred on {}, {}x{}, median of {FRAMES} frames, GPU ms", ctx.info.name, 1280, 720);
    let (materials, materials_settings) =
        umbra::settings::file::load(std::path::Path::new("assets/materials.toml")).expect("the asset");
    let scenes = [
        ("Cornell box, 16 lights", Scene::builtin("cornell").unwrap(), Settings::default()),
        ("materials.toml, 3 lights", materials.clone(), materials_settings.clone()),
    ];
    for (label, scene, settings) in &scenes {
        println!("\n{label}");
        println!("{:<36} {:<24} {:>9} {:>9}", "path", "pass", "GPU ms", "ratio");
        let (_, forward) = measure(&ctx, scene, &with(settings, RenderPath::Forward, PositionSource::Depth));
        for (name, path, position) in [
            ("forward", RenderPath::Forward, PositionSource::Depth),
            ("deferred, position from depth", RenderPath::Deferred, PositionSource::Depth),
            ("deferred, position stored", RenderPath::Deferred, PositionSource::Stored),
        ] {
            let (passes, total) = measure(&ctx, scene, &with(settings, path, position));
            for (pass, ms) in &passes {
                println!("{name:<36} {pass:<24} {ms:>9.2}");
            }
            println!("{name:<36} {:<24} {total:>9.2} {:>9.2}", "frame", total / forward);
        }
    }
    println!("\nthe deferred lighting pass of materials.toml with every material in one model");
    println!("{:<26} {:>9} {:>9}", "model", "GPU ms", "ratio");
    let lighting = |model: Model| {
        let mut s = with(&materials_settings, RenderPath::Deferred, PositionSource::Depth);
        s.lighting.code(Some(model));
        let (passes, _) = measure(&ctx, &materials, &s);
        passes.iter().find(|p| p.0 == "deferred lighting").expect("a lighting pass").1
    };
    let lambert = lighting(Model::Lambert);
    for model in Model::ALL {
        let ms = if model == Model::Lambert { lambert } else { lighting(model) };
        println!("{:<26} {ms:>9.2} {:>9.2}", model.name(), ms / lambert);
    }
}
