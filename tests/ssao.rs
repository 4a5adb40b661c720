//! SSAO (lecture section 54; `render/post/ssao.rs`, `shaders/common/
//! ssao.glsl`) against its oracles:
//! - the unoccluded fraction before the blur against the CPU ray caster's
//!   (`reference/bvh.rs`): from each point rebuilt from the read-back
//!   depth, 256 stratified cosine-weighted rays of length r; the mean and
//!   95th-percentile differences over the Cornell box, printed and bounded;
//! - the limits: a flat floor alone is unoccluded, and on the floor of an
//!   inside corner, at distance d from the wall, the cosine-weighted
//!   unoccluded fraction is analytic. Cosine-weighted directions project
//!   to points uniform in the unit disc (Malley), and a direction meets the
//!   wall within r exactly when its component toward the wall exceeds
//!   a = d / r: the occluded fraction is the disc's segment beyond the
//!   chord at a, over the disc's area, (acos a − a √(1 − a²)) / π; 1/2 on
//!   the edge itself;
//! - the bilateral blur against the same filter computed in f64 from the
//!   read-back unoccluded fraction, depth and normals;
//! - the lighting: with only ambient light, the radiance with SSAO is the
//!   radiance without it times the factor, pixel by pixel;
//! - the bounced light: none where nothing is occluded, never negative;
//! - SSAO only darkens, in every lighting variant (position from depth or
//!   stored, with or without shadow maps);
//! - a scene file's `[render.ssao]` and the `--ssao*` flags, read and
//!   refused by key and by name;
//! - a golden image of the Cornell box with SSAO (a GPU regression image,
//!   written with UMBRA_BLESS=1; the oracles above check what it shows).
//!
//! Every frame runs on a validated context (zero messages, SSAO on; off is
//! every other deferred test).

mod common;

use glam::{DVec3, Vec3};
use rayon::prelude::*;
use umbra::reference::bvh::Bvh;
use umbra::reference::raycast::pinhole_ray;
use umbra::render::aov::reconstruct;
use umbra::render::post::ssao::OcclusionReadback;
use umbra::scene::{Material, Mesh, Object, Scene};
use umbra::settings::{RenderPath, Settings, SsaoSettings};

const RADIUS: f32 = 0.15;

fn ssao_settings(size: u32, params: SsaoSettings) -> Settings {
    common::with(common::sized(size, size), |s| {
        s.path.code(RenderPath::Deferred);
        s.ssao.code(true);
        s.ssao_params.code(params);
        s.read_hdr = true;
    })
}

fn params() -> SsaoSettings {
    SsaoSettings { radius: RADIUS, ..SsaoSettings::default() }
}

fn occlusion(scene: &Scene, settings: &Settings) -> (umbra::render::Frame, OcclusionReadback) {
    common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), settings);
        renderer.render_with_occlusion(&plan.frame).unwrap()
    })
}

/// The world points seen (None: the background), rebuilt from depth.
fn points(scene: &Scene, size: u32, depth: &[f32]) -> Vec<Option<DVec3>> {
    let clip_to_world = scene.camera.view_proj_f64(size, size).inverse();
    (depth.iter().enumerate())
        .map(|(i, &d)| {
            let (x, y) = ((i as u32 % size) as f64, (i as u32 / size) as f64);
            (d < 1.0).then(|| reconstruct(clip_to_world, (size, size), (x, y), d as f64))
        })
        .collect()
}

/// The oracle's unoccluded fraction at p (normal n): 16 × 16 stratified
/// cosine-weighted rays of length r (Malley: the cell centres of the unit
/// square to polar coordinates in the disc, lifted to the hemisphere).
fn ray_cast_unoccluded(bvh: &Bvh, p: DVec3, n: DVec3, r: f64) -> f64 {
    const SIDE: usize = 16;
    let (t, b) = n.any_orthonormal_pair();
    let origin = p + n * 1e-5;
    let mut free = 0;
    for i in 0..SIDE {
        for j in 0..SIDE {
            let (u, v) = ((i as f64 + 0.5) / SIDE as f64, (j as f64 + 0.5) / SIDE as f64);
            let (rho, phi) = (u.sqrt(), std::f64::consts::TAU * v);
            let l = t * rho * phi.cos() + b * rho * phi.sin() + n * (1.0 - u).sqrt();
            free += usize::from(bvh.trace(origin, l, &|h| h.t > 0.0).is_none_or(|h| h.t > r));
        }
    }
    free as f64 / (SIDE * SIDE) as f64
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

#[test]
fn the_unoccluded_fraction_matches_rays_cast_from_the_same_points() {
    const MARGIN: u32 = 10;
    let size = 64;
    let scene = Scene::builtin("cornell").unwrap();
    let (_, ao) = occlusion(&scene, &ssao_settings(size, params()));
    let points = points(&scene, size, &ao.depth);
    let bvh = Bvh::new(&scene);
    // The normal at each point: the oracle's own, from the pixel's
    // primary ray; pixels whose ray meets another surface than the depth
    // (silhouettes) are left out and counted.
    let compared: Vec<Option<(f64, bool)>> = (0..points.len())
        .into_par_iter()
        .map(|i| {
            let p = points[i]?;
            let (o, d) = pinhole_ray(&scene.camera, size, size, i as u32 % size, i as u32 / size);
            let hit = bvh.trace(o, d, &|_| true)?;
            if (o + d * hit.t - p).length() > 1e-3 {
                return None;
            }
            let oracle = ray_cast_unoccluded(&bvh, p, hit.normal(), RADIUS as f64);
            let (x, y) = (i as u32 % size, i as u32 / size);
            let interior = [x, y, size - 1 - x, size - 1 - y].into_iter().min().unwrap() >= MARGIN;
            Some(((ao.unoccluded[i] as f64 - oracle).abs(), interior))
        })
        .collect();
    let diffs: Vec<f64> = compared.iter().flatten().map(|c| c.0).collect();
    let inner: Vec<f64> = compared.iter().flatten().filter(|c| c.1).map(|c| c.0).collect();
    let inner_mean = inner.iter().sum::<f64>() / inner.len() as f64;
    let inner_p95 = percentile(inner.clone(), 0.95);
    let seen = points.iter().flatten().count();
    let mean = diffs.iter().sum::<f64>() / diffs.len() as f64;
    let p95 = percentile(diffs.clone(), 0.95);
    let occluded = ao.unoccluded.iter().filter(|&&u| u < 0.99).count();
    eprintln!(
        "SSAO vs ray-cast AO (r {RADIUS}, {} directions, {size}x{size}): {} of {seen} pixels compared, {occluded} \
         occluded; |difference| mean {mean:.4}, 95th percentile {p95:.4}, max {:.4}",
        params().directions,
        diffs.len(),
        percentile(diffs.clone(), 1.0)
    );
    eprintln!(
        "  away from the image's sides ({MARGIN} pixels, about r on screen, where the probe leaves the screen): {} \
         pixels, mean {inner_mean:.4}, 95th percentile {inner_p95:.4}",
        inner.len()
    );
    assert!(diffs.len() * 10 >= seen * 9, "most pixels are compared");
    assert!(occluded * 20 >= seen, "the box's corners and blocks occlude: {occluded} pixels");
    // Measured 0.027 and 0.098 (0.028 and 0.094 away from the sides): what
    // screen space cannot see (occluders hidden behind the blocks, the
    // thickness guess) and 128 against 256 directions.
    for (label, mean, p95) in [("whole image", mean, p95), ("away from the sides", inner_mean, inner_p95)] {
        assert!(mean < 0.035 && p95 < 0.12, "{label}: mean {mean}, 95th percentile {p95}");
    }
}

fn quad(mesh: &mut Mesh, corners: [[f32; 3]; 4], toward: Vec3) {
    mesh.push_quad(corners.map(Vec3::from_array), toward);
}

/// A floor y = 0 over z in [−0.6, 1], and with `wall` a wall z = −0.6
/// facing +z, seen from above and in front; ambient light only.
fn corner(wall: bool) -> Scene {
    let mut floor = Mesh::default();
    quad(&mut floor, [[-1.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 0.0, -0.6], [-1.0, 0.0, -0.6]], Vec3::Y);
    let grey = Material::lambert(Vec3::splat(0.5), Vec3::ZERO);
    let mut objects = vec![Object::new("floor", floor, grey)];
    if wall {
        let mut w = Mesh::default();
        quad(
            &mut w,
            [[-1.0, 0.0, -0.6], [1.0, 0.0, -0.6], [1.0, 1.0, -0.6], [-1.0, 1.0, -0.6]],
            Vec3::new(0.0, 0.5, 1.0),
        );
        objects.push(Object::new("wall", w, grey));
    }
    let mut camera = Scene::builtin("cornell").unwrap().camera;
    camera.position = Vec3::new(0.0, 0.6, 0.8);
    camera.direction = Vec3::new(0.0, -0.45, -1.0).normalize();
    camera.far = 5.0;
    Scene { objects, ambient: Vec3::splat(0.1), ..Scene::empty("corner", camera) }
}

#[test]
fn a_flat_floor_alone_is_unoccluded() {
    let size = 64;
    let scene = corner(false);
    let (_, ao) = occlusion(&scene, &ssao_settings(size, params()));
    let floor: Vec<f32> = ao.depth.iter().zip(&ao.unoccluded).filter(|(d, _)| **d < 1.0).map(|(_, u)| *u).collect();
    let least = floor.iter().copied().fold(1.0, f32::min);
    let least_factor = ao.factor.iter().copied().fold(1.0, f32::min);
    eprintln!("flat floor: {} pixels, least unoccluded fraction {least}, least factor {least_factor}", floor.len());
    assert!(floor.len() > (size * size / 2) as usize, "the floor fills the view");
    assert_eq!((least, least_factor), (1.0, 1.0));
}

/// The analytic cosine-weighted unoccluded fraction at distance d from
/// the wall of an inside corner (the module doc derives it).
fn corner_unoccluded(d: f64, r: f64) -> f64 {
    let a = (d / r).clamp(0.0, 1.0);
    1.0 - (a.acos() - a * (1.0 - a * a).sqrt()) / std::f64::consts::PI
}

#[test]
fn an_inside_corner_gives_the_analytic_value() {
    let size = 96;
    let scene = corner(true);
    let (_, ao) = occlusion(&scene, &ssao_settings(size, params()));
    let points = points(&scene, size, &ao.depth);
    let bvh = Bvh::new(&scene);
    let r = RADIUS as f64;
    let mut near = Vec::new();
    let (mut gpu_worst, mut oracle_worst, mut edge) = (0.0f64, 0.0f64, (f64::MAX, 0.0, 0.0));
    for (i, p) in points.iter().enumerate() {
        let Some(p) = *p else { continue };
        // The wall, and the quarters of the image at its sides: there
        // the probe's hemisphere (about 14 pixels across) leaves the
        // screen, where screen space sees nothing.
        let column = i as u32 % size;
        if p.y.abs() > 1e-4 || column < size / 4 || column >= size * 3 / 4 {
            continue;
        }
        let d = p.z + 0.6;
        let analytic = corner_unoccluded(d, r);
        let gpu = ao.unoccluded[i] as f64;
        if d < r {
            let oracle = ray_cast_unoccluded(&bvh, p, DVec3::Y, r);
            oracle_worst = oracle_worst.max((oracle - analytic).abs());
            near.push((gpu - analytic).abs());
        }
        gpu_worst = gpu_worst.max((gpu - analytic).abs());
        if d < edge.0 {
            edge = (d, gpu, analytic);
        }
    }
    let mean = near.iter().sum::<f64>() / near.len() as f64;
    eprintln!(
        "inside corner (r {r:.2}): {} floor pixels within r of the wall; GPU vs analytic |difference| mean {mean:.4}, \
         max {gpu_worst:.4} (over the floor's middle half); ray-cast oracle vs analytic max {oracle_worst:.4}; nearest the \
         edge (d {:.4}): GPU {:.4}, analytic {:.4}",
        near.len(),
        edge.0,
        edge.1,
        edge.2
    );
    assert!(near.len() >= 100, "the band within r of the wall is seen");
    assert!(oracle_worst < 0.02, "the ray-cast oracle is the analytic value: {oracle_worst}");
    assert_eq!(corner_unoccluded(0.0, r), 0.5, "on the edge the wall hides half the cosine-weighted hemisphere");
    assert!(mean < 0.01 && gpu_worst < 0.02, "GPU vs analytic: mean {mean}, max {gpu_worst}");
}

/// The bilateral blur of shaders/ssao/blur.frag in f64.
fn blurred_factor(ao: &OcclusionReadback, points: &[Option<DVec3>], size: usize, params: SsaoSettings) -> Vec<f64> {
    let r = params.radius as f64;
    (0..size * size)
        .map(|i| {
            let Some(p) = points[i] else { return 1.0 };
            let n = ao.normals[i].as_dvec3();
            let (x, y) = ((i % size) as i64, (i / size) as i64);
            let (mut sum, mut weights) = (0.0, 0.0);
            for dy in -2i64..=2 {
                for dx in -2i64..=2 {
                    let (jx, jy) = (x + dx, y + dy);
                    if jx < 0 || jy < 0 || jx >= size as i64 || jy >= size as i64 {
                        continue;
                    }
                    let j = jy as usize * size + jx as usize;
                    let Some(q) = points[j] else { continue };
                    let plane = n.dot(q - p) / (0.1 * r);
                    let w = (-((dx * dx + dy * dy) as f64) / (2.0 * 1.5 * 1.5)).exp()
                        * n.dot(ao.normals[j].as_dvec3()).max(0.0).powi(8)
                        * (-plane * plane).exp();
                    sum += w * ao.unoccluded[j] as f64;
                    weights += w;
                }
            }
            1.0 - params.strength as f64 * (1.0 - sum / weights)
        })
        .collect()
}

#[test]
fn the_blur_and_the_lighting_apply_the_factor() {
    let size = 64;
    let mut scene = Scene::builtin("cornell").unwrap();
    // Ambient light only (no lights, no emitter), so that the whole
    // radiance is the ambient term the factor scales.
    scene.lights.clear();
    scene.objects.retain(|o| o.name != "light");
    let params = SsaoSettings { strength: 0.7, ..params() };
    let settings = ssao_settings(size, params);
    let (frame, ao) = occlusion(&scene, &settings);
    let off = common::render(scene.clone(), &common::with(settings, |s| s.ssao.code(false)));
    let points = points(&scene, size, &ao.depth);
    let expected = blurred_factor(&ao, &points, size as usize, params);
    let blur_worst = expected.iter().zip(&ao.factor).map(|(e, g)| (e - *g as f64).abs()).fold(0.0, f64::max);
    let (on, off) = (frame.hdr.unwrap(), off.hdr.unwrap());
    let mut lighting_worst = 0.0f64;
    for i in 0..(size * size) as usize {
        if points[i].is_none() {
            continue;
        }
        for c in 0..3 {
            let (a, b) = (on[4 * i + c] as f64, off[4 * i + c] as f64);
            lighting_worst = lighting_worst.max((a - b * ao.factor[i] as f64).abs() / b.max(1e-6));
        }
    }
    let least = ao.factor.iter().copied().fold(1.0, f32::min);
    eprintln!(
        "blur: GPU factor vs f64 filter max |difference| {blur_worst:.5}; lighting: radiance with SSAO vs without \
         times the factor, worst relative difference {lighting_worst:.5}; least factor {least:.3}"
    );
    assert!(least < 0.9, "the box's corners are darkened");
    assert!(blur_worst < 2e-3, "the blur is the bilateral filter: {blur_worst}");
    assert!(lighting_worst < 2e-3, "the ambient term is scaled by the factor: {lighting_worst}");
}

#[test]
fn bounced_light_is_added_only_where_directions_are_occluded() {
    let size = 64;
    let scene = Scene::builtin("cornell").unwrap();
    let settings = ssao_settings(size, SsaoSettings { bounce: 1.0, ..params() });
    let (bounced, ao) = occlusion(&scene, &settings);
    let (plain, _) = occlusion(&scene, &ssao_settings(size, params()));
    let (with, without) = (bounced.hdr.unwrap(), plain.hdr.unwrap());
    let (mut free_worst, mut least_gain, mut total_gain) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..(size * size) as usize {
        let gain: f64 = (0..3).map(|c| with[4 * i + c] as f64 - without[4 * i + c] as f64).sum();
        if ao.unoccluded[i] >= 1.0 {
            free_worst = free_worst.max(gain.abs());
        }
        least_gain = least_gain.min(gain);
        total_gain += gain;
    }
    eprintln!(
        "bounce 1: gain where unoccluded at most {free_worst:.2e}; least gain {least_gain:.2e}; total gain \
         {total_gain:.3}"
    );
    assert!(free_worst < 1e-6 && least_gain > -1e-6, "light is only added, and only where AO found occluders");
    assert!(total_gain > 0.1, "the lit walls bounce light into the corners");
}

#[test]
fn the_cornell_box_with_ssao_matches_its_golden_image() {
    let settings = ssao_settings(128, params());
    let frame = common::render(Scene::builtin("cornell").unwrap(), &settings);
    let path = common::golden("ssao_cornell.png");
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        common::write_png(&path, frame.width, frame.height, &frame.ldr);
    }
    common::assert_matches_golden("ssao_cornell.png", &frame);
}

#[test]
fn a_scene_files_ssao_table_is_read_and_checked_by_key() {
    use umbra::settings::file;
    let scene = "[[object]]\nname = \"box\"\nshape = \"box\"\nsize = [1, 1, 1]\nalbedo = [0.5, 0.5, 0.5]\n";
    let table = "[render.ssao]\nradius = 0.3\ndirections = 64\nstrength = 0.5\nbounce = 1.5\n";
    let (_, settings) = file::parse("ao.toml", &format!("{scene}{table}")).unwrap();
    let expected = SsaoSettings { radius: 0.3, directions: 64, strength: 0.5, bounce: 1.5 };
    assert_eq!((settings.ssao.value, settings.ssao_params.value), (true, expected));
    let (_, off) = file::parse("ao.toml", &format!("{scene}[render.ssao]\non = false\n")).unwrap();
    assert!(!off.ssao.value);
    let e = file::parse("ao.toml", &format!("{scene}[render.ssao]\ndirections = 1000\n")).unwrap_err().to_string();
    eprintln!("{e}");
    assert!(e.contains("ao.toml:6: render.ssao.directions: 1000 is out of range 1..=512"), "{e}");
    let e = file::parse("ao.toml", &format!("{scene}[render.ssao]\nradios = 1\n")).unwrap_err().to_string();
    assert!(e.contains("radios"), "{e}");
    let e = file::parse("ao.toml", &format!("{scene}[render]\npath = \"forward\"\n[render.ssao]\n"))
        .map(|(scene, s)| s.plan(&scene))
        .unwrap()
        .unwrap_err()
        .to_string();
    assert!(e.contains("render.ssao: SSAO probes") && e.contains("render.path chooses the forward path"), "{e}");
}

/// Every lighting variant with SSAO (position from depth or stored, with
/// or without shadow maps) renders with zero validation messages, and
/// SSAO (no bounce) only ever darkens: never above the frame without it,
/// and below it in the occluded corners.
#[test]
fn ssao_only_darkens_in_every_lighting_variant() {
    use umbra::settings::{PositionSource, Shadows};
    let size = 32;
    let scene = Scene::builtin("cornell").unwrap();
    for position in [PositionSource::Depth, PositionSource::Stored] {
        for shadows in [Shadows::None, Shadows::Maps] {
            let on = common::with(ssao_settings(size, params()), |s| {
                s.position.code(position);
                s.shadows.code(shadows);
            });
            let off = common::with(on.clone(), |s| s.ssao.code(false));
            let (with, without) = common::with_gpu(|ctx| {
                let frame = |settings: &Settings| {
                    let (renderer, plan) = common::renderer(ctx, scene.clone(), settings);
                    renderer.render(&plan.frame).unwrap().hdr.unwrap()
                };
                (frame(&on), frame(&off))
            });
            let brighter = with.iter().zip(&without).map(|(a, b)| a - b).fold(f32::MIN, f32::max);
            let darkened = with.iter().zip(&without).filter(|(a, b)| *a < *b).count();
            eprintln!("{position:?}, {shadows:?}: most brightened by {brighter:.2e}, {darkened} channels darkened");
            assert!(brighter <= 1e-6 && darkened > 30, "{position:?}, {shadows:?}");
        }
    }
}

/// The command line refuses bad SSAO flags by name, writing nothing.
#[test]
fn bad_ssao_flags_are_refused_by_name() {
    let cases: [(&[&str], &str); 4] = [
        (&["--ssao", "--ssao-directions", "0"], "--ssao-directions: 0 is out of range 1..=512"),
        (&["--ssao", "--ssao-radius", "-1"], "--ssao-radius: -1 is out of range"),
        (&["--path", "forward", "--ssao"], "--ssao: SSAO probes the deferred path's G-buffer"),
        (&["--ssao", "maybe"], "`maybe` is not one of: on, off"),
    ];
    for (i, (flags, message)) in cases.into_iter().enumerate() {
        let dir = common::fresh_dir(&format!("ssao-flags-{i}"));
        let out = dir.join("out.png");
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(["render", "cornell", "--size", "16x16", "--out", out.to_str().unwrap()])
            .args(flags)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(matches!(o.status.code(), Some(1 | 2)) && err.contains(message), "{flags:?}: {err}");
        assert!(!out.exists(), "{flags:?} wrote an image");
    }
}
