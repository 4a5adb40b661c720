//! Shadow volumes and shadow maps on lavapipe: per-pass GPU times against
//! the number of point lights (1, 2, 4, 8) and the caster's triangle count
//! (three densities), for two casters: a closed sphere (silhouette volumes)
//! and the open Utah teapot (one elementary volume per face). Each frame
//! time is also given as a ratio to the same scene without shadows,
//! measured in the same run (these machines are shared and noisy).
//!
//! Run: `cargo bench --bench shadows` (a table on stdout; several minutes
//! on two cores).

use glam::Vec3;
use umbra::render::Renderer;
use umbra::scene::{primitives, teapot, Light, LightKind, Material, Object, Scene};
use umbra::settings::{OpenCasters, Settings, Shadows};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 3;
const SIZE: (u32, u32) = (320, 240);

/// The bench scene with `lights` point lights around `caster`, and the
/// settings that shadow it by `shadows`.
fn scene(caster: Object, lights: usize, shadows: Shadows) -> (Scene, Settings) {
    let mut s = Scene::builtin("cornell").unwrap();
    s.name = format!("bench {}", caster.name);
    let floor = Object::new(
        "floor",
        primitives::cuboid(Vec3::new(1.0, 0.01, 1.0)).transformed(glam::Mat4::from_translation(Vec3::NEG_Y * 0.01)),
        Material::lambert(Vec3::splat(0.6), Vec3::ZERO),
    );
    s.objects = vec![floor, caster];
    s.nodes.clear();
    s.lights = (0..lights)
        .map(|i| {
            let a = i as f32 / lights as f32 * std::f32::consts::TAU;
            Light {
                position: Vec3::new(0.5 * a.cos(), 0.8, 0.5 * a.sin()),
                intensity: Vec3::splat(0.6 / lights as f32),
                kind: LightKind::Point { lobe_axis: None },
                casts_shadows: true,
                attenuation: umbra::scene::INVERSE_SQUARE,
                glow: false,
            }
        })
        .collect();
    s.camera.position = Vec3::new(0.0, 0.55, 1.25);
    s.camera.direction = (Vec3::new(0.0, 0.14, 0.0) - s.camera.position).normalize();
    s.camera.near = 0.01;
    s.camera.far = 100.0;
    s.ambient = Vec3::splat(0.03);
    let mut settings = Settings::default();
    settings.size.code(SIZE);
    settings.shadows.code(shadows);
    settings.open_casters.code(OpenCasters::Faces);
    (s, settings)
}

/// Median per-frame GPU milliseconds of: volume extrusion, volume
/// counting, lit passes, the shadow-map pass, the whole frame.
fn measure(ctx: &std::sync::Arc<Context>, (scene, settings): (Scene, Settings)) -> [f64; 5] {
    let plan = settings.plan(&scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene, &plan.technique, None).expect("renderer");
    renderer.render(&plan.frame).expect("warm-up frame");
    let mut samples: Vec<[f64; 5]> = (0..FRAMES)
        .map(|_| {
            let t = renderer.render(&plan.frame).expect("frame").timings;
            let sum = |f: &dyn Fn(&str) -> bool| t.passes.iter().filter(|p| f(&p.name)).map(|p| p.gpu_ms).sum();
            [
                sum(&|n| n.contains("extrude")),
                sum(&|n| n.contains("count shadow volume")),
                sum(&|n| n.ends_with(": lit")),
                sum(&|n| n == "shadow maps"),
                sum(&|_| true),
            ]
        })
        .collect();
    samples.sort_by(|a, b| a[4].total_cmp(&b[4]));
    samples[FRAMES / 2]
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    println!("shadows on {}, {}x{}, median of {FRAMES} frames, GPU ms", ctx.info.name, SIZE.0, SIZE.1);
    println!(
        "{:<28} {:>9} {:>6} | {:>8} {:>8} {:>8} {:>8} {:>6} | {:>8} {:>8} {:>6} | {:>8}",
        "caster", "triangles", "lights", "extrude", "count", "lit", "frame", "ratio", "maps", "frame", "ratio", "none"
    );
    let white = Material::lambert(Vec3::new(0.75, 0.35, 0.2), Vec3::ZERO);
    let casters: Vec<(String, Object)> = [24, 48, 96]
        .iter()
        .map(|&n| {
            let sphere = primitives::sphere(0.12, n).transformed(glam::Mat4::from_translation(Vec3::Y * 0.12));
            (format!("sphere, silhouettes ({n})"), Object::new("sphere", sphere, white))
        })
        .chain([4, 8, 12].iter().map(|&d| {
            let pot = teapot::teapot(d, 1.0).transformed(glam::Mat4::from_scale(Vec3::splat(0.1)));
            (format!("teapot, faces (density {d})"), Object::new("teapot", pot, white))
        }))
        .collect();
    for (label, caster) in casters {
        let triangles = caster.mesh.positions.len() / 3;
        for lights in [1, 2, 4, 8] {
            let [extrude, count, lit, _, volumes] = measure(&ctx, scene(caster.clone(), lights, Shadows::Volumes));
            let [_, _, _, map_pass, maps] = measure(&ctx, scene(caster.clone(), lights, Shadows::Maps));
            let none = measure(&ctx, scene(caster.clone(), lights, Shadows::None))[4];
            println!(
                "{label:<28} {triangles:>9} {lights:>6} | {extrude:>8.2} {count:>8.2} {lit:>8.2} {volumes:>8.2} {:>6.2} | \
                 {map_pass:>8.2} {maps:>8.2} {:>6.2} | {none:>8.2}",
                volumes / none,
                maps / none
            );
        }
    }
}
