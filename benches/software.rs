//! The software path's frame time against lavapipe's forward path, same
//! scenes, same sizes, same run (these machines are shared and noisy): the
//! wall time of a whole frame, median of FRAMES after a warm-up one (the
//! GPU's includes its readback of the display image, the software path's
//! its tonemap), each visibility algorithm as a ratio to lavapipe's frame.
//!
//! Run: `cargo bench --bench software`.

mod common;

use umbra::render::Renderer;
use umbra::scene::Scene;
use umbra::settings::{RenderPath, Settings, Visibility};
use umbra::software::Software;
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;
const SIZE: (u32, u32) = (256, 192);

/// The median of FRAMES timed runs of `frame`, ms, after a warm-up one.
fn median_ms(frame: impl FnMut()) -> f64 {
    common::median_ms(FRAMES, frame)
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    println!(
        "software path against {} forward, {}x{}, median of {FRAMES} frames, wall ms",
        ctx.info.name, SIZE.0, SIZE.1
    );
    let asset =
        |name: &str| umbra::settings::file::load(&std::path::Path::new("assets").join(name)).expect("the asset");
    let scenes = [
        ("Cornell box".to_string(), Scene::builtin("cornell").unwrap(), Settings::default()),
        ("teapot.toml".to_string(), asset("teapot.toml").0, asset("teapot.toml").1),
        ("materials.toml".to_string(), asset("materials.toml").0, asset("materials.toml").1),
    ];
    println!(
        "| scene | lavapipe forward ms | {} |",
        Visibility::ALL.iter().map(|v| format!("{} ms (ratio)", v.name())).collect::<Vec<_>>().join(" | ")
    );
    println!("| --- | --- |{}", " --- |".repeat(Visibility::ALL.len()));
    for (label, scene, settings) in &scenes {
        let mut s = settings.clone();
        s.size.code(SIZE);
        s.path.code(RenderPath::Forward);
        let plan = s.plan(scene).expect("a valid plan");
        let renderer = Renderer::new(&ctx, scene.clone(), &plan.technique, None).expect("renderer");
        let gpu = median_ms(|| {
            renderer.render(&plan.frame).expect("frame");
        });
        let software = Software::new(scene, &plan.technique);
        let cells: Vec<String> = Visibility::ALL
            .iter()
            .map(|&v| {
                let ms = median_ms(|| {
                    software.render(&plan.frame, v);
                });
                format!("{ms:.1} ({:.2})", ms / gpu)
            })
            .collect();
        println!("| {label} | {gpu:.1} | {} |", cells.join(" | "));
    }
}
