//! Image-based lighting on lavapipe (lecture sections 48–50,
//! src/render/environment/): the white furnace on both paths and with both
//! diffuse methods.

mod common;

use common::{plan, sized, with, with_gpu};
use glam::DVec3;
use std::sync::Arc;
use umbra::reference::ibl::{self, basis};
use umbra::scene::environment::{DiffuseMethod, Environment, EquirectImage, Radiance};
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

/// `scene` in the white furnace, rendered at 64×64: the linear radiance,
/// and which pixels the CPU reference sees a surface in.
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

/// The environment's images read back from a renderer of a sphere scene
/// lit by `environment`.
fn precomputed(environment: Environment) -> umbra::render::environment::ReadBack {
    let mut scene = sphere_scene("albedo = [1.0, 1.0, 1.0]");
    scene.environment = Some(environment);
    with_gpu(|ctx| {
        let (renderer, _) = common::renderer(ctx, scene, &sized(16, 16));
        renderer.environment().read_back(ctx).unwrap()
    })
}

/// The world direction through the centre of texel (x, y) of cube face
/// `face` (Vulkan's face order and orientation), `side` texels wide.
fn cube_direction(face: usize, x: usize, y: usize, side: usize) -> DVec3 {
    let s = (x as f64 + 0.5) / side as f64 * 2.0 - 1.0;
    let t = (y as f64 + 0.5) / side as f64 * 2.0 - 1.0;
    let d = match face {
        0 => DVec3::new(1.0, -t, -s),
        1 => DVec3::new(-1.0, -t, s),
        2 => DVec3::new(s, 1.0, t),
        3 => DVec3::new(s, -1.0, -t),
        4 => DVec3::new(s, -t, 1.0),
        _ => DVec3::new(-s, -t, -1.0),
    };
    d.normalize()
}

fn rgb(t: [f32; 4]) -> DVec3 {
    DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64)
}

/// The GPU's 9-polynomial irradiance at the unit normal n.
fn polynomial_at(r: &umbra::render::environment::ReadBack, n: DVec3) -> DVec3 {
    r.polynomial.iter().zip(basis(n)).map(|(a, p)| DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64) * p).sum()
}

/// A radiance that is a polynomial of degree 2 in the direction: its
/// irradiance is exactly the cosine lobe's factor per degree times each
/// part (π, 2π/3, π/4: Funk–Hecke), so the 9-polynomial fit is exact and
/// both diffuse methods have a closed form to meet.
fn quadratic_radiance(d: DVec3) -> DVec3 {
    DVec3::new(1.0 + 0.5 * d.y + 0.3 * d.x * d.z, 1.0 - 0.4 * d.x, 0.8 + 0.2 * (d.z * d.z - d.x * d.x))
}

fn quadratic_irradiance(n: DVec3) -> DVec3 {
    let pi = std::f64::consts::PI;
    // Degree 0: π; 1: 2π/3; 2: π/4 on the harmonic part. z² − x² is
    // harmonic; 0.3 xz too.
    DVec3::new(
        pi + 2.0 * pi / 3.0 * 0.5 * n.y + pi / 4.0 * 0.3 * n.x * n.z,
        pi - 2.0 * pi / 3.0 * 0.4 * n.x,
        0.8 * pi + pi / 4.0 * 0.2 * (n.z * n.z - n.x * n.x),
    )
}

#[test]
fn both_diffuse_methods_meet_the_closed_form_irradiance_of_a_quadratic_environment() {
    let image = EquirectImage::from_fn("quadratic", (256, 128), 4, quadratic_radiance);
    let r = precomputed(Environment { radiance: Radiance::Image(Arc::new(image)), ..Environment::default() });
    let side = ((r.irradiance.len() / 6) as f64).sqrt() as usize;
    let (mut cube, mut poly) = (0.0f64, 0.0f64);
    for face in 0..6 {
        for y in 0..side {
            for x in 0..side {
                let n = cube_direction(face, x, y, side);
                let exact = quadratic_irradiance(n);
                let gpu_cube = rgb(r.irradiance[(face * side + y) * side + x]);
                let gpu_poly = polynomial_at(&r, n);
                cube = cube.max(((gpu_cube - exact).abs() / exact).max_element());
                poly = poly.max(((gpu_poly - exact).abs() / exact).max_element());
            }
        }
    }
    println!("quadratic environment: worst relative irradiance error, quadrature cube {cube:.5}, polynomial {poly:.5}");
    assert!(cube < 0.005 && poly < 0.005, "cube {cube}, polynomial {poly}");
}

#[test]
fn the_split_sum_tables_are_their_f64_integrals() {
    let r = precomputed(Environment { radiance: Radiance::Uniform(glam::Vec3::ONE), ..Environment::default() });
    let (w, h) = (32, 32);
    let mut worst_ggx = (0.0f64, String::new());
    for j in 0..h {
        for i in 0..w {
            let (cv, roughness) = ((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64);
            let (a, b) = ibl::ggx_scale_bias(cv, roughness);
            let t = r.ggx_table[j * w + i];
            let e = (t[0] as f64 - a).abs().max((t[1] as f64 - b).abs());
            if e > worst_ggx.0 {
                worst_ggx = (
                    e,
                    format!(
                        "cos θ_v {cv:.3}, roughness {roughness:.3}: GPU ({}, {}), f64 ({a:.4}, {b:.4})",
                        t[0], t[1]
                    ),
                );
            }
        }
    }
    let mut worst_moments = (0.0f64, String::new());
    let m = r.moments_table.len();
    // The first texel, θ_v = 89.6°, apart: there G's kink (2⟨n,h⟩⟨n,v⟩/⟨v,h⟩
    // against 1) falls within a few of the GPU's 256 × 128 cells.
    let first = {
        let (m0, m1) = ibl::m0_m1(0.5 / m as f64);
        let t = r.moments_table[0];
        ((t[0] as f64 - m0).abs() / m0).max((t[1] as f64 - m1).abs() / m1)
    };
    for (i, t) in r.moments_table.iter().enumerate().skip(1) {
        let cv = (i as f64 + 0.5) / m as f64;
        let (m0, m1) = ibl::m0_m1(cv);
        let e = ((t[0] as f64 - m0).abs() / m0.max(1e-3)).max((t[1] as f64 - m1).abs() / m1);
        if e > worst_moments.0 {
            worst_moments = (e, format!("cos θ_v {cv:.3}: GPU ({}, {}), f64 ({m0:.4}, {m1:.4})", t[0], t[1]));
        }
    }
    println!("glTF's table: largest absolute difference {:.5} at {}", worst_ggx.0, worst_ggx.1);
    println!("the M0/M1 table: largest relative difference {:.5} at {}", worst_moments.0, worst_moments.1);
    println!("the M0/M1 table at θ_v = 89.6°: relative difference {first:.5}");
    assert!(worst_ggx.0 < 0.002, "{}", worst_ggx.1);
    assert!(worst_moments.0 < 0.002, "{}", worst_moments.1);
    assert!(first < 0.02, "the first texel differs by {first}");
}

/// The GPU's linear radiance `hdr` against the CPU reference, away from
/// silhouettes: per object, each pixel's |GPU − CPU| (largest channel)
/// and the sum of the CPU's radiance (largest channel), so errors can be
/// taken relative to an object's mean radiance (dark reflections count by
/// what they add to the image); and the background's largest relative
/// error.
fn compare_by_object(
    hdr: &[f32],
    reference: &umbra::reference::raycast::ReferenceImage,
    objects: usize,
) -> (Vec<(Vec<f64>, f64)>, f64) {
    let (w, h) = (reference.width as usize, reference.height as usize);
    let mut cells: Vec<(Vec<f64>, f64)> = vec![(Vec::new(), 0.0); objects];
    let mut background = 0.0f64;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            let gpu = DVec3::new(hdr[4 * i] as f64, hdr[4 * i + 1] as f64, hdr[4 * i + 2] as f64);
            let cpu = reference.radiance[i];
            let same = [i - 1, i + 1, i - w, i + w].iter().all(|&j| reference.object[j] == reference.object[i]);
            match reference.object[i] {
                Some(o) if same => {
                    cells[o].0.push((gpu - cpu).abs().max_element());
                    cells[o].1 += cpu.max_element();
                }
                None if same => background = background.max(((gpu - cpu).abs() / cpu).max_element()),
                _ => {}
            }
        }
    }
    (cells, background)
}

/// The mean FLIP the split sum may leave against the exact integral of
/// an environment: measured 0.032 on the sphere grid under the studio,
/// whose panels are 900 times its floor (the golden threshold of the exact
/// techniques is 0.001).
const SPLIT_SUM_FLIP: f32 = 0.05;

/// Per sphere of assets/ibl.toml (roughness × metallic under the shipped
/// studio environment), the GPU's linear radiance against the CPU
/// reference's f64 integral of the same environment and BRDF, over the
/// pixels away from silhouettes: mean and 95th-percentile relative error,
/// printed as a table and bounded. What remains is the split sum's own
/// approximation (the lobe's shape taken at n = v = r, the product of two
/// integrals for the integral of a product), largest on rough spheres
/// toward grazing view, and glTF's diffuse weighting: the GPU gives the
/// diffuse part what the specular lobe does not reflect, the exact
/// integral weighs it by the BRDF's 1 − F(⟨v,h⟩), which reflects more at
/// grazing angles (reference/brdf.rs). Measured: dielectrics 0.8–2.7% of
/// their mean radiance, metals 5–10.5% (largest at roughness 0.25–0.5,
/// where the studio's small bright panels also fall between two roughness
/// levels of the prefiltered cube, whose mix is not the lobe between); the
/// background 2.5% (the 128-texel cube against the image sampled
/// bilinearly).
#[test]
fn the_sphere_grid_under_the_studio_matches_the_f64_integration_of_the_environment() {
    let (scene, settings) = common::asset("ibl.toml");
    let settings = with(settings, |s| {
        s.size.code((160, 64));
        s.read_hdr = true;
    });
    let options = plan(&scene, &settings).frame;
    let reference = common::reference(&scene, &settings);
    let frame = common::render(scene.clone(), &settings);
    let hdr = frame.hdr.unwrap();
    let (mut cells, background) = compare_by_object(&hdr, &reference, scene.objects.len());
    println!("{:<18} {:>7} {:>9} {:>9} {:>9}", "sphere", "pixels", "radiance", "mean", "95th");
    for (o, (e, sum)) in cells.iter_mut().enumerate() {
        e.sort_by(f64::total_cmp);
        let radiance = *sum / e.len() as f64;
        let mean = e.iter().sum::<f64>() / e.len() as f64 / radiance;
        let p95 = e[e.len() * 95 / 100] / radiance;
        println!("{:<18} {:>7} {:>9.4} {:>9.4} {:>9.4}", scene.objects[o].name, e.len(), radiance, mean, p95);
    }
    println!("background: largest relative error {background:.4}");
    let flip =
        common::flip_mean(&reference.display(options.exposure as f64), &frame.ldr, options.width, options.height, None);
    println!("mean FLIP, GPU against the CPU reference: {flip:.5}");
    let (dielectric, metal) = cells.iter().enumerate().fold((0.0f64, 0.0f64), |(d, m), (o, (e, sum))| {
        let mean = e.iter().sum::<f64>() / sum;
        if scene.objects[o].material.metallic > 0.5 {
            (d, m.max(mean))
        } else {
            (d.max(mean), m)
        }
    });
    assert!(dielectric < 0.05, "a dielectric sphere is {dielectric} from the f64 integral");
    assert!(metal < 0.15, "a metal sphere is {metal} from the f64 integral");
    assert!(background < 0.03, "the background is {background} from the environment");
    assert!(flip < SPLIT_SUM_FLIP, "mean FLIP {flip}");
}

/// Golden images from the CPU reference: the sphere grid and the textured
/// glTF scene under the shipped studio environment; the GPU within the
/// split sum's FLIP of each.
#[test]
fn the_environment_golden_images_are_the_cpu_reference_and_the_gpu_meets_them() {
    let (grid, grid_settings) = common::asset("ibl.toml");
    let grid_settings = with(grid_settings, |s| s.size.code((160, 64)));
    let (mut textured, textured_settings) = common::asset("textured.toml");
    textured.environment = grid.environment.clone();
    // The file's samplers as given: the reference samples level 0
    // (reference/texture.rs); tests/msaa.rs tests the filtering setting.
    let textured_settings = with(textured_settings, |s| {
        s.size.code((128, 96));
        s.anisotropy.code(false);
    });
    for (name, scene, settings) in
        [("ibl-grid.png", &grid, &grid_settings), ("textured-studio.png", &textured, &textured_settings)]
    {
        common::golden_is_reference(name, scene, settings);
        let frame = common::render(scene.clone(), settings);
        let (w, h, golden) = common::read_png(&common::golden(name));
        let flip = common::flip_mean(&golden, &frame.ldr, w, h, None);
        println!("{name}: mean FLIP, GPU against the golden image {flip:.5} (threshold {SPLIT_SUM_FLIP})");
        assert!(flip < SPLIT_SUM_FLIP, "{name}: mean FLIP {flip}");
    }
}

/// The studio's precomputed cubes against f64 on the CPU, texel by texel
/// (every 4th of each face): the irradiance cube against section 48's
/// quadrature of the environment's own radiance (bilinear in the image,
/// not the cube), the prefiltered cube against the mean over glTF's lobe
/// at n = v = r integrated finely; and how far the two diffuse methods lie
/// apart (the 9-polynomial's truncation of a 900:1 studio), reported.
#[test]
fn the_studios_cubes_are_their_f64_integrals_and_the_diffuse_methods_are_compared() {
    let (scene, _) = common::asset("ibl.toml");
    let environment = scene.environment.clone().unwrap();
    let radiance = |d: DVec3| environment.radiance_f64(d);
    let r = precomputed(environment.clone());
    let side = ((r.irradiance.len() / 6) as f64).sqrt() as usize;
    let brightest = r.irradiance.iter().map(|&t| rgb(t).max_element()).fold(0.0, f64::max);
    let (mut cube, mut apart, mut apart_sum, mut count) = (0.0f64, 0.0f64, 0.0f64, 0);
    for face in 0..6 {
        for y in (0..side).step_by(2) {
            for x in (0..side).step_by(2) {
                let n = cube_direction(face, x, y, side);
                let exact = ibl::irradiance_quadrature(radiance, n, 50_000);
                let gpu = rgb(r.irradiance[(face * side + y) * side + x]);
                let poly = polynomial_at(&r, n);
                cube = cube.max(((gpu - exact).abs() / exact).max_element());
                let d = (poly - gpu).abs().max_element() / brightest;
                apart = apart.max(d);
                apart_sum += d;
                count += 1;
            }
        }
    }
    println!("studio irradiance: the quadrature cube is within {cube:.4} of the f64 quadrature (N = 50000)");
    println!(
        "studio irradiance: the 9-polynomial lies {:.4} on average, {apart:.4} at most, from the quadrature cube \
         (of the brightest irradiance, {brightest:.3})",
        apart_sum / count as f64
    );
    // The largest differences face down, where the bright panels stand
    // low in the hemisphere, few samples see them and each reads a wide
    // mip footprint.
    assert!(cube < 0.06, "the irradiance cube is {cube} from the f64 quadrature");
    // The prefiltered cube: level k holds roughness k / 5.
    let mut offset = 0;
    let mut worst = 0.0f64;
    for level in 0..6usize {
        let side = 64usize >> level;
        let roughness = level as f64 / 5.0;
        let a2 = (roughness * roughness).powi(2).max(1e-12);
        for (face, x, y) in [(0, side / 2, side / 3), (2, side / 4, side / 2), (5, side / 2, side / 2)] {
            let dir = cube_direction(face, x, y, side);
            let gpu = rgb(r.prefiltered[offset + (face * side + y) * side + x]);
            // The mean of L over the lobe D(h) V ⟨n,l⟩ about dir over the
            // whole hemisphere, by a midpoint rule in (u, φ) with
            // θ = (π/2)u², rows crowded toward the lobe (a mirror: the
            // radiance itself).
            let exact = if level == 0 {
                radiance(dir)
            } else {
                let (mut sum, mut weights) = (DVec3::ZERO, 0.0);
                let (nu, nphi) = (800, 360);
                for i in 0..nu {
                    let u = (i as f64 + 0.5) / nu as f64;
                    let theta = std::f64::consts::FRAC_PI_2 * u * u;
                    let z = theta.cos();
                    let sin_h = (theta / 2.0).sin();
                    let q = sin_h * sin_h + a2 * (1.0 - sin_h * sin_h);
                    let w = a2 / (q * q) * 0.5 / (z + (z * z * (1.0 - a2) + a2).sqrt()) * z * theta.sin() * u;
                    for j in 0..nphi {
                        let phi = (j as f64 + 0.5) / nphi as f64 * std::f64::consts::TAU;
                        let l = ibl::householder(dir, DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), z));
                        sum += radiance(l) * w;
                        weights += w;
                    }
                }
                sum / weights
            };
            let e = ((gpu - exact).abs() / exact.max(DVec3::splat(1e-3))).max_element();
            println!(
                "prefiltered level {level} (roughness {roughness:.1}) at {dir:.2?}: GPU {gpu:.4?}, f64 {exact:.4?}"
            );
            worst = worst.max(e);
        }
        offset += 6 * side * side;
    }
    println!("the prefiltered cube: largest relative difference {worst:.4}");
    assert!(worst < 0.03, "the prefiltered cube is {worst} from its f64 integral");
}

/// The lecture's models under the studio turned 90° about y, on both
/// paths, against the CPU reference's exact integral: the rotation's
/// sense agrees between the GPU and the CPU (the background and every
/// sphere would be off by the turn otherwise), and each model's
/// environment term stays as near the truth as its approximation allows:
/// Phong, Blinn–Phong and Cook–Torrance read the GGX prefiltered cube at
/// an equivalent roughness, Oren–Nayar the Lambertian irradiance times C1.
/// Phong's lobe at exponent 40 reads a finite reflection (the dominant
/// direction of an exponent taken as a roughness was NaN).
#[test]
fn the_lecture_models_under_a_turned_studio_match_the_f64_integral() {
    // (name, material, the largest mean error allowed, as a fraction of
    // the sphere's mean radiance; measured on lavapipe in comments).
    let models = [
        // 0.003: the irradiance cube.
        ("lambert", "lighting = { model = \"lambert\" }", 0.01),
        // 0.26, its total within 0.2%: the GGX cube's long-tailed lobe
        // spreads the studio's panels where Phong's cos^m keeps them.
        ("phong", "lighting = { model = \"phong\", specular = 0.4, exponent = 40 }", 0.35),
        // 0.26, 1.39 times bright in total: the lobe read at albedo 1,
        // where W = ⟨n,l⟩/max(⟨n,l⟩, ⟨n,v⟩) takes more off the view.
        ("blinn-phong", "lighting = { model = \"blinn-phong\", specular = 0.4, exponent = 40 }", 0.35),
        // 0.33, 1.33 times bright: the lecture's own split,
        // (∫D)(∫GF/4⟨v,n⟩), under at normal view and over toward grazing.
        (
            "cook-torrance",
            "metallic = 1.0\nroughness = 0.3\n\
             lighting = { model = \"cook-torrance\", distribution = \"ggx\", fresnel = \"schlick\", specular = 1.0 }",
            0.40,
        ),
        // 0.06: Lambert's irradiance times Oren–Nayar's C1.
        ("oren-nayar", "roughness = 0.5\nlighting = { model = \"oren-nayar\" }", 0.08),
    ];
    let mut text = String::from(
        "[camera]\nposition = [0.0, 0.0, 7.0]\nlook_at = [0.0, 0.0, 0.0]\nfocal_length_mm = 50\nfilm_height_mm = 24\n\
         [environment]\nsource = \"environments/studio.hdr\"\nrotate_deg = 90\n",
    );
    for (i, (name, lighting, _)) in models.iter().enumerate() {
        let x = -2.4 + 1.2 * i as f32;
        text += &format!(
            "[[object]]\nname = \"{name}\"\nshape = \"sphere\"\nradius = 0.5\nsegments = 48\ntranslate = [{x}, 0.0, 0.0]\n\
             albedo = [0.8, 0.5, 0.3]\n{lighting}\n"
        );
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join("models-under-the-studio.toml");
    let (scene, _) = umbra::settings::file::parse(path.to_str().unwrap(), &text).unwrap_or_else(|e| panic!("{e}"));
    for render_path in [RenderPath::Forward, RenderPath::Deferred] {
        let settings = with(sized(160, 48), |s| {
            s.read_hdr = true;
            s.path.code(render_path);
        });
        let reference = common::reference(&scene, &settings);
        let hdr = common::render(scene.clone(), &settings).hdr.unwrap();
        let (cells, background) = compare_by_object(&hdr, &reference, scene.objects.len());
        for (o, (e, sum)) in cells.iter().enumerate() {
            let error = e.iter().sum::<f64>() / sum;
            println!("{render_path:?}, {}: mean error {error:.4} of its mean radiance", scene.objects[o].name);
            assert!(error < models[o].2, "{render_path:?}, {}: {error}", scene.objects[o].name);
        }
        println!("{render_path:?}: the turned background is within {background:.4}");
        assert!(background < 0.03, "{render_path:?}: the turned background is {background} off");
    }
}
