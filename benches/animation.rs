//! The per-frame CPU cost of node animation (scene/animation.rs,
//! render/draw/instance_blocks.rs): `SceneAnimation::pose` and
//! `Renderer::set_object_transforms` (the instance blocks of the next copy
//! rewritten, the bounds of the moved objects and the node bounds
//! recomputed) for the animated cube's file placed N times, with
//! the GPU time of one frame of it beside them for scale.
//!
//! Run: `cargo bench --bench animation` (a table on stdout; seconds).

mod common;

use common::median;
use glam::{Mat4, Vec3};
use std::time::Instant;
use umbra::render::Renderer;
use umbra::scene::{Object, Scene};
use umbra::vk::{Context, ContextOptions};

const CALLS: usize = 50;

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let file = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/animated_cube.toml");
    let (base, settings) = umbra::settings::file::load(&file).expect("the animated cube loads");
    let one = base.animation.clone().expect("animated");
    println!("{:>7} {:>8} {:>10} {:>16} {:>12}", "cubes", "objects", "pose µs", "set_object µs", "frame GPU ms");
    for copies in [1, 100, 1000] {
        // The file's objects and animation placed `copies` times on a grid.
        let mut scene = Scene { objects: Vec::new(), nodes: Vec::new(), animation: None, ..base.clone() };
        for k in 0..copies {
            let at = Vec3::new((k % 32) as f32 - 16.0, 0.0, (k / 32) as f32 * -2.0);
            let place = Mat4::from_translation(at) * Mat4::from_scale(Vec3::splat(0.5));
            let offset = scene.objects.len();
            scene.objects.extend(base.objects.iter().map(|o| Object { transform: place * o.transform, ..o.clone() }));
            scene.add_animation(Some((*one).clone().placed(place, offset)));
        }
        let objects = scene.objects.len();
        let plan = settings.plan(&scene).expect("a valid plan");
        let mut renderer = Renderer::new(&ctx, scene, &plan.technique, None).expect("renderer");
        let animation = renderer.scene.animation.clone().expect("animated");
        let (mut pose_us, mut set_us) = (Vec::new(), Vec::new());
        for k in 0..CALLS {
            let t = k as f32 / 30.0;
            let start = Instant::now();
            let pose = animation.pose(t);
            pose_us.push(start.elapsed().as_secs_f64() * 1e6);
            let start = Instant::now();
            renderer.set_object_transforms(&pose).expect("set the pose");
            set_us.push(start.elapsed().as_secs_f64() * 1e6);
        }
        let frame = renderer.render(&plan.frame).expect("a frame");
        let gpu_ms: f64 = frame.timings.passes.iter().map(|p| p.gpu_ms).sum();
        println!("{copies:>7} {objects:>8} {:>10.1} {:>16.1} {gpu_ms:>12.2}", median(pose_us), median(set_us));
    }
}
