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

const FRAMES: usize = 9;

/// Median GPU milliseconds of a frame of `with` and of `without`, the two
/// renderers drawing in turn (so both see the same load on a shared
/// machine).
fn frame_ms(ctx: &std::sync::Arc<Context>, (with, without): (Scene, Scene), settings: &Settings) -> (f64, f64) {
    let renderer = |scene: Scene| {
        let plan = settings.plan(&scene).expect("a valid plan");
        let renderer = Renderer::new(ctx, scene, &plan.technique, None).expect("renderer");
        renderer.render(&plan.frame).expect("warm-up frame");
        (renderer, plan.frame)
    };
    let (a, b) = (renderer(with), renderer(without));
    let time = |(r, options): &(Renderer, umbra::settings::RenderOptions)| -> f64 {
        r.render(options).expect("frame").timings.passes.iter().map(|p| p.gpu_ms).sum()
    };
    let (mut ta, mut tb): (Vec<f64>, Vec<f64>) = (0..FRAMES).map(|_| (time(&a), time(&b))).unzip();
    ta.sort_by(f64::total_cmp);
    tb.sort_by(f64::total_cmp);
    (ta[FRAMES / 2], tb[FRAMES / 2])
}

/// The precompute's GPU milliseconds by stage.
fn precompute_ms(ctx: &std::sync::Arc<Context>, scene: Scene, settings: &Settings) -> [f64; 6] {
    let plan = settings.plan(&scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene, &plan.technique, None).expect("renderer");
    let t = &renderer.environment().precomputed.timings;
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
    let studio = umbra::scene::environment::EquirectImage::load(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/environments/studio.hdr"),
    )
    .expect("assets/environments/studio.hdr");
    let environments = [
        ("uniform", Radiance::Uniform(glam::Vec3::ONE)),
        ("sky", Radiance::Sky),
        ("studio", Radiance::Image(std::sync::Arc::new(studio))),
    ];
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
            let (with, without) = frame_ms(&ctx, (lit.clone(), scene.clone()), &s);
            row += &format!(" {with:>9.2} {without:>9.2} {:>6.2} |", with / without);
        }
        println!("{}", row.trim_end_matches(" |"));
    }
}
