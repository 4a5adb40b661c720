//! Colour (issue: deferred shading, lecture section 65): a light given in
//! CIE XYZ, a spectral green outside the sRGB triangle, makes radiance
//! with a negative red channel. Clipped, the image keeps its hues but not
//! their balance; desaturated the lecture's way, every pixel moves toward
//! its luminance by one factor for the whole image. Both match the CPU
//! reference (its own f64 desaturation) under FLIP, and the two differ.

mod common;

use umbra::scene::color::Gamut;
use umbra::scene::Scene;
use umbra::settings::{file, Settings};

const GREEN_LIGHT: &str = r#"
ambient = [0.02, 0.02, 0.02]
[camera]
position = [0, 0.6, 1.6]
look_at = [0, 0.25, 0]
[[object]]
name = "floor"
shape = "box"
size = [2, 0.02, 2]
translate = [0, -0.01, 0]
albedo = [0.7, 0.7, 0.7]
[[object]]
name = "ball"
shape = "sphere"
radius = 0.25
translate = [0, 0.25, 0]
albedo = [0.8, 0.8, 0.8]
[[light]]
kind = "point"
position = [0.6, 1.0, 0.6]
intensity = [0.3, 0.3, 0.3]
[[light]]
kind = "point"
position = [-0.6, 0.8, 0.4]
intensity_xyz = [0.06, 0.71, 0.08]
"#;

fn scene() -> Scene {
    file::parse("green.toml", GREEN_LIGHT).unwrap().0
}

fn settings(gamut: Gamut) -> Settings {
    common::with(common::sized(128, 96), |s| s.gamut.code(gamut))
}

#[test]
fn an_xyz_light_outside_the_gamut_is_clipped_or_desaturated_as_the_reference_does() {
    let green = scene().lights[1].intensity;
    assert!(green.x < 0.0, "the spectral green has a negative red: {green}");
    let clipped = common::assert_matches_reference(&scene(), &settings(Gamut::Clip), "clip");
    let desaturated = common::assert_matches_reference(&scene(), &settings(Gamut::Desaturate), "desaturate");
    let [a, b] = [Gamut::Clip, Gamut::Desaturate].map(|g| common::render(scene(), &settings(g)).ldr);
    let differ = a.chunks(4).zip(b.chunks(4)).filter(|(p, q)| p != q).count();
    println!("FLIP against the reference: clip {clipped:.5}, desaturate {desaturated:.5}; {differ} pixels differ");
    assert!(differ > 128 * 96 / 4, "desaturation changed only {differ} pixels");
}

#[test]
fn the_desaturation_factor_is_the_largest_that_leaves_no_channel_negative() {
    use glam::DVec3;
    use umbra::reference::color::{desaturate, desaturation_factor};
    let image = [DVec3::new(-0.2, 0.8, 0.1), DVec3::new(0.5, 0.5, 0.5), DVec3::new(0.1, -0.05, 0.9)];
    let s = desaturation_factor(&image);
    let fixed: Vec<DVec3> = image.iter().map(|c| desaturate(*c, s)).collect();
    assert!(fixed.iter().all(|c| c.min_element() >= -1e-12), "{fixed:?}");
    assert!(fixed.iter().any(|c| c.min_element().abs() < 1e-12), "s is the largest: some channel reaches 0");
    assert_eq!(desaturation_factor(&[DVec3::new(0.2, 0.3, 0.4)]), 1.0, "an image in gamut is left alone");
}
