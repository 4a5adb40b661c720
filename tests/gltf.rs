//! glTF 2.0 (issue: scenes): the project's own textured scene loads as its
//! generator wrote it, draws a mesh used by three nodes from one upload in
//! one instanced draw, and matches its golden image (rendered by the CPU
//! reference, textures sampled in f64) under FLIP; a corpus of malformed
//! glTF and GLB files is refused, each by name, without a panic.

mod common;

use std::path::PathBuf;
use std::sync::Arc;
use umbra::scene::gltf;
use umbra::settings::Settings;

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets")
}

fn textured() -> (umbra::scene::Scene, Settings) {
    common::asset("textured.toml")
}

#[test]
fn the_committed_textured_scene_is_what_its_generator_writes() {
    // `cargo test` builds the examples beside the test binaries.
    let exe = std::env::current_exe().unwrap();
    let generator = exe.parent().unwrap().parent().unwrap().join("examples").join("make_textured_scene");
    let dir = common::fresh_dir("textured-scene");
    let status = std::process::Command::new(&generator).arg(&dir).status().expect("run the generator");
    assert!(status.success());
    for name in ["scene.gltf", "scene.bin", "checker.png", "planks.png", "bumps.png", "fence.png"] {
        let made = std::fs::read(dir.join(name)).unwrap();
        let committed = std::fs::read(assets().join("textured").join(name)).unwrap();
        assert!(made == committed, "assets/textured/{name} differs: run `cargo run --example make_textured_scene`");
    }
}

#[test]
fn the_loader_builds_the_hierarchy_materials_samplers_camera_and_light() {
    let loaded = gltf::load(&assets().join("textured/scene.gltf"), &gltf::LoadOptions::default()).unwrap();
    let names: Vec<&str> = loaded.objects.iter().map(|o| o.name.split(" / ").next().unwrap()).collect();
    assert_eq!(names, ["ground", "crate a", "crate b", "crate c", "glass", "fence"]);
    let crates = &loaded.objects[1..4];
    assert!(crates.iter().all(|o| Arc::ptr_eq(&o.mesh, &crates[0].mesh)), "one mesh, three nodes");
    // crate a: the parent's 20° turn about y, then its own translation.
    let a = crates[0].transform.transform_point3(glam::Vec3::ZERO);
    let turned = glam::Quat::from_rotation_y(20f32.to_radians()) * glam::Vec3::new(-0.7, 0.25, 0.0);
    assert!(a.distance(turned) < 1e-5, "{a} vs {turned}");
    // The normal map had no tangents: MikkTSpace made unit ones, orthogonal to the normals.
    let mesh = &crates[0].mesh;
    assert_eq!(mesh.tangents.len(), mesh.positions.len());
    for (t, n) in mesh.tangents.iter().zip(&mesh.normals) {
        assert!((t.truncate().length() - 1.0).abs() < 1e-4 && t.truncate().dot(*n).abs() < 1e-4);
    }
    use umbra::scene::material::{Filter, Wrap};
    assert_eq!(loaded.textures.len(), 4);
    let g = loaded.textures[0].sampler;
    assert_eq!((g.mag, g.mipmap, g.wrap_u, g.wrap_v), (Filter::Linear, None, Wrap::Repeat, Wrap::MirroredRepeat));
    let s = loaded.textures[1].sampler;
    assert_eq!((s.mag, s.mipmap, s.wrap_v), (Filter::Linear, Some(Filter::Linear), Wrap::ClampToEdge));
    assert_eq!(loaded.objects[4].material.alpha_mode, umbra::scene::AlphaMode::Blend);
    let fence = &loaded.objects[5].material;
    assert_eq!((fence.alpha_mode, fence.double_sided), (umbra::scene::AlphaMode::Mask { cutoff: 0.5 }, true));
    let tree: Vec<(&str, usize, std::ops::Range<usize>)> =
        loaded.nodes.iter().map(|n| (n.name.as_str(), n.subtree_end, n.objects.clone())).collect();
    #[rustfmt::skip]
    assert_eq!(tree, [
        ("ground", 1, 0..1),
        ("crates", 5, 1..4), ("crate a", 3, 1..2), ("crate b", 4, 2..3), ("crate c", 5, 3..4),
        ("glass", 6, 4..5), ("camera", 7, 5..5), ("lamp", 8, 5..5), ("fence", 9, 5..6),
    ], "the node tree, depth first, with each subtree's objects");
    assert_eq!(loaded.lights.len(), 1);
    let camera = loaded.camera.unwrap();
    assert!(camera.position.distance(glam::Vec3::new(0.0, 1.6, 4.0)) < 1e-6);
    assert!(camera.direction.dot(glam::Vec3::new(0.0, -20f32.to_radians().sin(), -20f32.to_radians().cos())) > 0.99999);
}

#[test]
fn a_mesh_used_by_three_nodes_is_uploaded_once_and_drawn_in_one_instanced_call() {
    let (scene, options) = textured();
    let (uploaded, frame) = common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &options);
        (renderer.uploaded(), renderer.render(&plan.frame).unwrap())
    });
    let vertices: u64 = [0, 1, 4, 5].iter().map(|&i| scene.objects[i].mesh.positions.len() as u64).sum();
    assert_eq!((uploaded.0, uploaded.1), (4, 12 * vertices), "ground, crate, pane and fence, each once");
    assert_eq!(uploaded.2, 2 + 4, "the two defaults and the file's four textures");
    assert_eq!((frame.counts.drawn, frame.counts.draw_calls), (6, 4), "the crates are one draw");
}

#[test]
fn a_subtree_behind_the_camera_is_culled_by_one_test_of_its_root() {
    let (mut scene, options) = textured();
    // The placed file is node 0; its "crates" node is node 2.
    assert_eq!((scene.nodes[0].name.as_str(), scene.nodes[2].name.as_str()), ("gltf `textured/scene.gltf`", "crates"));
    // Stand between the crates and the glass, looking at the glass.
    scene.camera.position = glam::Vec3::new(0.2, 0.4, 0.6);
    scene.camera.direction = glam::Vec3::Z;
    let frame = common::render(scene, &options);
    let c = frame.counts;
    assert_eq!((c.drawn, c.culled), (2, 4), "the glass and the ground in view; the crates and the fence not");
    assert_eq!(c.culled_subtrees, 2, "the crates as one subtree, and the fence");
    // The file's node, the ground and the glass straddle the view volume;
    // the crates and the fence are each culled by one test; then the
    // ground's and the glass's objects: 7 tests, where testing every node
    // with objects and every object would be 7 + 6.
    assert_eq!(c.bound_tests, 7);
}

#[test]
fn the_textured_golden_image_is_the_cpu_reference() {
    let (scene, options) = textured();
    common::golden_is_reference("textured.png", &scene, &options);
}

#[test]
fn the_textured_scene_matches_its_golden_image_under_flip() {
    let (scene, options) = textured();
    // The file's samplers as given: the reference samples level 0
    // (reference/texture.rs); tests/msaa.rs tests the filtering setting.
    let options = common::with(options, |s| s.anisotropy.code(false));
    let frame = common::render(scene, &options);
    common::assert_matches_golden("textured.png", &frame);
}

fn corpus() -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/gltf");
    let manifest = std::fs::read_to_string(dir.join("expect.txt")).unwrap();
    manifest
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let (name, expect) = l.split_once('\t').expect("name<TAB>expected");
            (dir.join(name), expect.to_string())
        })
        .collect()
}

#[test]
fn every_malformed_gltf_is_refused_by_name_without_a_panic() {
    common::assert_refused_by_name(&corpus(), |p| gltf::load(p, &gltf::LoadOptions::default()));
}
