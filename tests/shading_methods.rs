//! Shading methods (issue: deferred shading; lecture section 55) in the
//! forward path: Phong (normals interpolated, lit per pixel: the default,
//! checked by tests/scene_files.rs), Gouraud (lit at the vertices, the
//! irradiance interpolated: the teapot's floor misses the spot light's pool
//! between its corners) and flat (each face's own normal: the facets show).
//! Each has a golden image from the CPU reference, which lights the same
//! way in f64, and the GPU must match it under FLIP.

mod common;

use umbra::render::RenderOptions;
use umbra::scene::{Scene, Shading};

fn teapot(shading: Shading) -> (Scene, RenderOptions) {
    let (scene, options) = common::asset("teapot.toml");
    (Scene { shading, ..scene }, RenderOptions { width: 256, height: 192, ..options })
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
    let (mut scene, _) = teapot(Shading::Gouraud);
    scene.shadows = umbra::scene::Shadows::Maps;
    let err = common::with_gpu(|ctx| umbra::render::Renderer::new(ctx, scene).err().expect("refused").to_string());
    assert!(err.contains("Gouraud shading lights the vertices"), "{err}");
}
