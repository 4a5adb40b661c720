//! Node animation (scene/animation.rs, scene/gltf_animation.rs,
//! render/draw/instance_blocks.rs): the project's animated cube is what its
//! generator writes; its channels, loaded from the file, pose the cube where
//! the generator's keys and the glTF specification's interpolations put it,
//! composed with a scene file's placement; a pose given to the renderer
//! draws the same frame as a scene built in that pose; the environment's
//! diffuse method switched on a renderer draws the frame of one built with
//! it. (The viewer's playing and pausing: tests/view.rs; the malformed
//! animations: the glTF corpus in tests/gltf.rs.)

mod common;

use glam::{Mat4, Quat, Vec3};
use std::path::PathBuf;
use umbra::scene::animation::SceneAnimation;
use umbra::scene::Scene;

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets")
}

fn cube() -> (Scene, umbra::settings::Settings) {
    common::asset("animated_cube.toml")
}

#[test]
fn the_committed_animated_cube_is_what_its_generator_writes() {
    // `cargo test` builds the examples beside the test binaries.
    let exe = std::env::current_exe().unwrap();
    let generator = exe.parent().unwrap().parent().unwrap().join("examples").join("make_animated_cube");
    let out = common::fresh_dir("animated-cube").join("animated_cube.gltf");
    let status = std::process::Command::new(&generator).arg(&out).status().expect("run the generator");
    assert!(status.success());
    let (made, committed) = (std::fs::read(&out).unwrap(), std::fs::read(assets().join("animated_cube.gltf")).unwrap());
    assert!(made == committed, "assets/animated_cube.gltf differs: run `cargo run --example make_animated_cube`");
}

/// The cube's world transform at `t`, from the generator's keys and the
/// specification's formulas written out by hand: the hop's Hermite from
/// the floor (0.25, out-tangent 2.25/s) to the top (1, tangent 0) over one
/// second, a quarter turn a second, and the step scale's 1.2 in every
/// second half-second.
fn expected(t: f32) -> Mat4 {
    let hop = t % 2.0;
    let (s, rising) = if hop < 1.0 { (hop, true) } else { (hop - 1.0, false) };
    let (h00, h10, h01, h11) = (
        2.0 * s * s * s - 3.0 * s * s + 1.0,
        s * s * s - 2.0 * s * s + s,
        -2.0 * s * s * s + 3.0 * s * s,
        s * s * s - s * s,
    );
    let y = if rising { h00 * 0.25 + h10 * 2.25 + h01 * 1.0 } else { h00 * 1.0 + h01 * 0.25 + h11 * -2.25 };
    let scale = if (t / 0.5).floor() as i32 % 2 == 1 { 1.2 } else { 1.0 };
    Mat4::from_translation(Vec3::new(0.0, y, 0.0))
        * Mat4::from_quat(Quat::from_rotation_y(t * std::f32::consts::FRAC_PI_2))
        * Mat4::from_scale(Vec3::splat(scale))
}

fn cube_object(scene: &Scene) -> usize {
    scene.objects.iter().position(|o| o.name.starts_with("spin")).expect("the cube")
}

#[test]
fn the_cube_bounces_turns_and_pulses_as_the_specification_interpolates_its_keys() {
    let (scene, _) = cube();
    let animation = scene.animation.as_ref().expect("the file's animation");
    assert_eq!(animation.channels.len(), 3);
    assert_eq!(animation.duration(), 4.0);
    let cube = cube_object(&scene);
    for t in [0.0, 0.3, 0.5, 0.75, 1.0, 1.6, 2.25, 3.9] {
        let pose = animation.pose(t);
        assert_eq!(pose.len(), 1, "only the cube moves (the ground is still)");
        assert_eq!(pose[0].0, cube);
        assert!(pose[0].1.abs_diff_eq(expected(t), 2e-5), "t = {t}:\n{}\nexpected\n{}", pose[0].1, expected(t));
    }
    // After the last key: held there (a whole turn, on the floor, scale 1.2).
    assert!(animation.pose(7.0)[0].1.abs_diff_eq(animation.pose(4.0)[0].1, 1e-6));
    // The rest pose is the file's node transforms: on the floor.
    assert!(scene.objects[cube].transform.abs_diff_eq(Mat4::from_translation(Vec3::new(0.0, 0.25, 0.0)), 1e-6));
}

#[test]
fn a_scene_file_places_two_animated_copies_under_their_transforms() {
    let dir = common::fresh_dir("animation-placed");
    let file = assets().join("animated_cube.gltf");
    let toml = format!(
        "[[gltf]]\npath = {file:?}\n\n[[gltf]]\npath = {file:?}\ntranslate = [2.0, 0.0, 0.0]\nscale = [0.5, 0.5, 0.5]\n"
    );
    std::fs::write(dir.join("two.toml"), toml).unwrap();
    let (scene, _) = umbra::settings::file::load(&dir.join("two.toml")).unwrap_or_else(|e| panic!("{e}"));
    let animation: &SceneAnimation = scene.animation.as_ref().expect("both files' animations");
    assert_eq!(animation.channels.len(), 6);
    let cubes: Vec<usize> = (0..scene.objects.len()).filter(|&i| scene.objects[i].name.starts_with("spin")).collect();
    assert_eq!(cubes.len(), 2);
    let place = Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)) * Mat4::from_scale(Vec3::splat(0.5));
    let pose = animation.pose(1.3);
    let at = |o: usize| pose.iter().find(|p| p.0 == o).expect("the cube moves").1;
    assert!(at(cubes[0]).abs_diff_eq(expected(1.3), 2e-5));
    assert!(at(cubes[1]).abs_diff_eq(place * expected(1.3), 2e-5));
}

#[test]
fn a_pose_given_to_the_renderer_draws_the_frame_of_the_scene_built_in_that_pose() {
    let (scene, settings) = cube();
    let settings = common::with(settings, |s| s.size.code((96, 72)));
    let pose = scene.animation.as_ref().unwrap().pose(1.3);
    let mut posed = scene.clone();
    for &(o, m) in &pose {
        posed.objects[o].transform = m;
    }
    posed.animation = None;
    let (moved, built, rest) = common::with_gpu(|ctx| {
        let (mut renderer, plan) = common::renderer(ctx, scene, &settings);
        let rest = renderer.render(&plan.frame).unwrap();
        // Twice: each call writes the other copy of the blocks.
        renderer.set_object_transforms(&animation_pose(&renderer.scene, 0.6)).unwrap();
        renderer.set_object_transforms(&pose).unwrap();
        let moved = renderer.render(&plan.frame).unwrap();
        let (mut still, plan) = common::renderer(ctx, posed, &settings);
        assert!(still.set_object_transforms(&pose).is_err(), "a still scene's blocks are not writable");
        (moved, still.render(&plan.frame).unwrap(), rest)
    });
    assert!(moved.ldr == built.ldr, "the posed renderer and the renderer of the posed scene differ");
    assert!(moved.ldr != rest.ldr, "the pose did not move the cube");
    assert_eq!(moved.counts, built.counts, "culling saw the same bounds");
}

fn animation_pose(scene: &Scene, t: f32) -> Vec<(usize, Mat4)> {
    scene.animation.as_ref().unwrap().pose(t)
}

#[test]
fn switching_the_environments_diffuse_method_draws_the_frame_of_a_renderer_built_with_it() {
    use umbra::scene::environment::{DiffuseMethod, Environment, Radiance};
    let (mut scene, settings) = cube();
    let settings = common::with(settings, |s| s.size.code((64, 48)));
    let with = |scene: &Scene, diffuse| {
        let mut s = scene.clone();
        s.environment = Some(Environment { radiance: Radiance::Sky, diffuse, ..Environment::default() });
        s
    };
    scene.animation = None;
    let (quadrature, switched, polynomial) = common::with_gpu(|ctx| {
        let (mut renderer, plan) = common::renderer(ctx, with(&scene, DiffuseMethod::Quadrature), &settings);
        let options = umbra::render::RenderOptions { read_hdr: true, ..plan.frame };
        let quadrature = renderer.render(&options).unwrap().hdr.unwrap();
        renderer.set_environment_diffuse(DiffuseMethod::Polynomial).unwrap();
        assert_eq!(renderer.scene.environment.as_ref().unwrap().diffuse, DiffuseMethod::Polynomial);
        let switched = renderer.render(&options).unwrap().hdr.unwrap();
        let (built, _) = common::renderer(ctx, with(&scene, DiffuseMethod::Polynomial), &settings);
        (quadrature, switched, built.render(&options).unwrap().hdr.unwrap())
    });
    assert!(switched == polynomial, "the switched renderer and the one built with the polynomial differ");
    assert!(quadrature != polynomial, "the two methods drew the same frame: the switch is not seen");
}
