//! Image-based lighting on lavapipe (lecture sections 48–50,
//! src/render/environment/): the white furnace on both paths and with both
//! diffuse methods.

mod common;

use common::{plan, sized, with, with_gpu};
use umbra::scene::environment::{DiffuseMethod, Environment, Radiance};
use umbra::scene::Scene;
use umbra::settings::RenderPath;

/// One sphere of `material` (scene-file keys) filling most of the view.
fn sphere_scene(material: &str) -> Scene {
    let text = format!(
        "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\n\
         [[object]]\nname = \"sphere\"\nshape = \"sphere\"\nradius = 1.0\nsegments = 64\n{material}\n"
    );
    umbra::settings::file::parse("furnace.toml", &text).unwrap_or_else(|e| panic!("{e}")).0
}

fn furnace(mut scene: Scene, diffuse: DiffuseMethod, path: RenderPath) -> (Vec<f32>, Vec<bool>) {
    scene.environment =
        Some(Environment { radiance: Radiance::Uniform(glam::Vec3::ONE), diffuse, ..Environment::default() });
    let settings = with(sized(64, 64), |s| {
        s.read_hdr = true;
        s.path.code(path);
    });
    let reference = umbra::reference::raycast::render(&scene, &plan(&scene, &settings).technique, 64, 64);
    let covered = reference.object.iter().map(Option::is_some).collect();
    let frame = with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene, &settings);
        renderer.render(&plan.frame).unwrap()
    });
    (frame.hdr.unwrap(), covered)
}

/// The largest |L − 1| over covered pixels and over the background.
fn deviation(hdr: &[f32], covered: &[bool]) -> (f32, f32) {
    let mut worst = (0.0f32, 0.0f32);
    for (i, &c) in covered.iter().enumerate() {
        let e = (0..3).map(|k| (hdr[4 * i + k] - 1.0).abs()).fold(0.0, f32::max);
        if c {
            worst.0 = worst.0.max(e);
        } else {
            worst.1 = worst.1.max(e);
        }
    }
    worst
}

#[test]
fn a_white_lambert_sphere_in_a_white_furnace_reflects_one() {
    for path in [RenderPath::Forward, RenderPath::Deferred] {
        for diffuse in [DiffuseMethod::Quadrature, DiffuseMethod::Polynomial] {
            let (hdr, covered) = furnace(sphere_scene("albedo = [1.0, 1.0, 1.0]"), diffuse, path);
            let (surface, background) = deviation(&hdr, &covered);
            println!("{path:?}, {diffuse:?}: largest |L - 1| {surface:.5} on the sphere, {background:.5} around it");
            assert!(surface <= 0.005, "{path:?}, {diffuse:?}: the sphere is {surface} from 1");
            assert!(background <= 1e-5, "{path:?}, {diffuse:?}: the background is {background} from 1");
        }
    }
}

#[test]
fn a_smooth_white_metal_in_a_white_furnace_reflects_one() {
    let metal =
        "albedo = [1.0, 1.0, 1.0]\nmetallic = 1.0\nroughness = 0.0\nlighting = { model = \"metallic-roughness\" }";
    for path in [RenderPath::Forward, RenderPath::Deferred] {
        let (hdr, covered) = furnace(sphere_scene(metal), DiffuseMethod::Quadrature, path);
        let (surface, _) = deviation(&hdr, &covered);
        println!("{path:?}: smooth white metal, largest |L - 1| {surface:.5}");
        assert!(surface <= 0.01, "{path:?}: the metal sphere is {surface} from 1");
    }
}
