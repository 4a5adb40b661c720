//! Image-based lighting on lavapipe (src/render/environment/): the
//! precompute's stages (cube conversion and mips, the golden-angle
//! irradiance, the 9-polynomial fit, the prefilter, the two tables) for
//! each environment, and the per-frame cost of shading with it, as a ratio
//! to the same frame without an environment, on both paths, measured in
//! the same run (these machines are shared and noisy).
//!
//! Run: `cargo bench --bench environment` (a table on stdout; about a
//! minute on two cores).

use umbra::render::Renderer;
use umbra::scene::environment::{Environment, Radiance};
use umbra::scene::Scene;
use umbra::settings::{RenderPath, Settings};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;

/// Median GPU milliseconds of a frame of `scene`.
fn frame_ms(ctx: &std::sync::Arc<Context>, scene: Scene, settings: &Settings) -> f64 {
    let plan = settings.plan(&scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene, &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let mut samples: Vec<f64> = (0..FRAMES)
        .map(|_| renderer.render(&plan.frame).expect("frame").timings.passes.iter().map(|p| p.gpu_ms).sum())
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[FRAMES / 2]
}

/// The precompute's GPU milliseconds by stage.
fn precompute_ms(ctx: &std::sync::Arc<Context>, scene: Scene, settings: &Settings) -> [f64; 6] {
    let plan = settings.plan(&scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene, &plan.technique, None).expect("renderer");
    let t = &renderer.environment().timings;
    let sum = |f: &dyn Fn(&str) -> bool| t.passes.iter().filter(|p| f(&p.name)).map(|p| p.gpu_ms).sum();
    [
        sum(&|n| n.starts_with("radiance") || n == "copy radiance"),
        sum(&|n| n.contains("irradiance")),
        sum(&|n| n == "polynomial fit"),
        sum(&|n| n.contains("prefilter")),
        sum(&|n| n.contains("table")),
        sum(&|_| true),
    ]
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/materials.toml");
    let (scene, settings) = umbra::settings::file::load(&path).expect("assets/materials.toml");
    let size = settings.size.value;
    println!("environment lighting on {}, assets/materials.toml at {}x{}, GPU ms", ctx.info.name, size.0, size.1);
    let environments = [("uniform", Radiance::Uniform(glam::Vec3::ONE)), ("sky", Radiance::Sky)];
    println!(
        "{:<10} | {:>9} {:>10} {:>10} {:>9} {:>7} {:>9} | {:>9} {:>9} {:>6} | {:>9} {:>9} {:>6}",
        "source",
        "cube",
        "irradiance",
        "polynomial",
        "prefilter",
        "tables",
        "total",
        "forward",
        "without",
        "ratio",
        "deferred",
        "without",
        "ratio"
    );
    for (name, radiance) in environments {
        let mut lit = scene.clone();
        lit.environment = Some(Environment { radiance, ..Environment::default() });
        let [cube, irradiance, polynomial, prefilter, tables, total] = precompute_ms(&ctx, lit.clone(), &settings);
        let mut row = format!(
            "{name:<10} | {cube:>9.2} {irradiance:>10.2} {polynomial:>10.2} {prefilter:>9.2} {tables:>7.2} {total:>9.2} |"
        );
        for path in [RenderPath::Forward, RenderPath::Deferred] {
            let mut s = settings.clone();
            s.path.code(path);
            let with = frame_ms(&ctx, lit.clone(), &s);
            let without = frame_ms(&ctx, scene.clone(), &s);
            row += &format!(" {with:>9.2} {without:>9.2} {:>6.2} |", with / without);
        }
        println!("{}", row.trim_end_matches(" |"));
    }
}
