//! Shading methods (issue: deferred shading; lecture section 55) in the
//! forward path: Phong (normals interpolated, lit per pixel: the default,
//! checked by tests/scene_files.rs), Gouraud (lit at the vertices, the
//! irradiance interpolated: the teapot's floor misses the spot light's pool
//! between its corners) and flat (each face's own normal: the facets show).
//! Each has a golden image from the CPU reference, which lights the same
//! way in f64, and the GPU must match it under FLIP.

mod common;

use common::with;
use umbra::scene::Scene;
use umbra::settings::{Settings, Shading, Shadows};

fn teapot(shading: Shading) -> (Scene, Settings) {
    let (scene, settings) = common::asset("teapot.toml");
    let settings = with(settings, |s| {
        s.shading.code(shading);
        s.size.code((256, 192));
    });
    (scene, settings)
}

#[test]
fn the_gouraud_and_flat_golden_images_are_the_cpu_reference() {
    for shading in [Shading::Gouraud, Shading::Flat] {
        let (scene, options) = teapot(shading);
        common::golden_is_reference(&format!("teapot-{}.png", shading.name()), &scene, &options);
    }
}

#[test]
fn gouraud_and_flat_shading_match_their_golden_images_under_flip() {
    for shading in [Shading::Gouraud, Shading::Flat] {
        let (scene, options) = teapot(shading);
        common::assert_matches_golden(&format!("teapot-{}.png", shading.name()), &common::render(scene, &options));
    }
}

#[test]
fn the_three_methods_differ_and_gouraud_refuses_shadows() {
    let [phong, gouraud, flat] = [Shading::Phong, Shading::Gouraud, Shading::Flat].map(|s| {
        let (scene, options) = teapot(s);
        common::render(scene, &options).ldr
    });
    let differ = |a: &[u8], b: &[u8]| a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
    let (pg, pf) = (differ(&phong, &gouraud), differ(&phong, &flat));
    println!("pixels differing from Phong: Gouraud {pg}, flat {pf}");
    assert!(pg > 1000 && pf > 1000, "Gouraud {pg}, flat {pf}");
    let (scene, settings) = teapot(Shading::Gouraud);
    let err = with(settings, |s| s.shadows.code(Shadows::Maps)).plan(&scene).expect_err("refused").to_string();
    assert!(err.contains("Gouraud shading lights the vertices"), "{err}");
}

/// A double-sided quad seen from behind, lit from behind: each method
/// lights the side it shows (Gouraud from the vertices' flipped normals).
#[test]
fn every_method_lights_the_back_of_a_double_sided_face_from_its_own_side() {
    use glam::Vec3;
    use umbra::scene::{Light, LightKind, Material, Mesh, Object};
    let mut quad = Mesh::default();
    let corners =
        [Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)];
    quad.push_quad(corners, Vec3::new(0.0, 0.0, 1.0));
    let material = Material { double_sided: true, ..Material::lambert(Vec3::splat(0.8), Vec3::ZERO) };
    let mut scene = Scene::builtin("cornell").unwrap();
    scene.objects = vec![Object::new("two-sided quad", quad, material)];
    scene.nodes.clear();
    scene.lights = vec![Light {
        position: Vec3::new(0.3, 0.2, -1.5),
        intensity: Vec3::ONE,
        kind: LightKind::Point { lobe_axis: None },
        casts_shadows: true,
        attenuation: umbra::scene::INVERSE_SQUARE,
        glow: false,
    }];
    scene.ambient = Vec3::ZERO;
    scene.camera.position = Vec3::new(0.0, 0.0, -3.0);
    scene.camera.direction = Vec3::Z;
    scene.camera.far = 10.0;
    for &shading in Shading::ALL {
        let settings = with(common::sized(64, 64), |s| s.shading.code(shading));
        common::assert_matches_reference(&scene, &settings, shading.name());
        let centre = 4 * (32 * 64 + 32);
        let frame = common::render(scene.clone(), &settings);
        assert!(frame.ldr[centre] > 50, "{}: the back is dark ({})", shading.name(), frame.ldr[centre]);
    }
}
