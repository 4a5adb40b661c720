//! The Whitted ray tracer (`--path raytrace`, src/raytrace/whitted)
//! against its oracles: the CPU f64 tracer `reference::whitted` (the same
//! ray tree, its own intersection and optics code), whose images are the
//! goldens `tests/golden/raytrace-*.png` (with `UMBRA_BLESS=1` written from
//! the reference only); and the transmittance of the Fresnel amplitude
//! coefficients, against which the shader's own Fresnel reflectance is
//! checked through a probe shader. Validation on, silent. The CSG scene
//! (assets/csg.toml) likewise, the reference meeting its solid by point
//! membership (`reference::solids`); the teapot traced as its Bézier
//! patches against the reference's fine tessellation of them.

mod common;

use common::{asset, flip_mean, golden, output_dir, plan, read_png, with, with_gpu, write_png};
use umbra::reference::whitted::Whitted;
use umbra::settings::{RenderPath, Settings};

/// Mean FLIP allowed between the GPU's and the reference's trace: the
/// golden threshold of the raster paths (`common::FLIP_THRESHOLD`). Both
/// cast the same rays through the pixel centres; they part only where a
/// ray in f32 and in f64 falls on either side of an edge, seen directly or
/// through the sphere, and by an 8-bit level where they round apart:
/// measured below 1e-5 on lavapipe (the test prints it), against 0.03
/// (mirror) and 0.1 (glass) for the same scenes traced one level deep.
const TRACE_FLIP: f32 = common::FLIP_THRESHOLD;

fn settings(file: &Settings) -> Settings {
    with(file.clone(), |s| {
        s.size.code((96, 72));
        s.path.code(RenderPath::Raytrace);
    })
}

/// The reference's display image of an asset at the test's size; with
/// `UMBRA_BLESS=1` also its golden. Fails unless the golden is that image.
fn reference_golden(name: &str, settings: &Settings) -> (String, Vec<u8>, Vec<glam::DVec3>) {
    let (scene, _) = asset(&format!("{name}.toml"));
    let plan = plan(&scene, settings);
    let image = Whitted::new(&scene, &plan.technique).render(plan.frame.width, plan.frame.height);
    let display = image.display(plan.frame.exposure as f64);
    let file = format!("raytrace-{name}.png");
    let path = golden(&file);
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        write_png(&path, plan.frame.width, plan.frame.height, &display);
    }
    let (_, _, stored) = read_png(&path);
    let max = stored.iter().zip(&display).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(max <= 1, "tests/golden/{file} is not the reference's image (max difference {max} levels): rebless it");
    (file, stored, image.radiance)
}

/// The share of pixels whose linear radiance in `hdr` (RGBA) is more than
/// 0.1% off the reference's (edges met on the other side in f32).
fn share_off(radiance: &[glam::DVec3], hdr: &[f32]) -> f64 {
    (radiance.iter().enumerate())
        .filter(|(i, l)| (0..3).any(|c| (hdr[4 * i + c] as f64 - l[c]).abs() > 1e-3 * l[c].max(1e-2)))
        .count() as f64
        / radiance.len() as f64
}

#[test]
fn the_mirror_and_glass_scenes_match_the_cpu_reference() {
    with_gpu(|ctx| {
        for name in ["mirror", "glass"] {
            let (scene, file_settings) = asset(&format!("{name}.toml"));
            let s = with(settings(&file_settings), |s| s.read_hdr = true);
            let (file, golden, radiance) = reference_golden(name, &s);
            let (renderer, plan) = common::renderer(ctx, scene.clone(), &s);
            let frame = renderer.render(&plan.frame).unwrap();
            let (w, h) = (plan.frame.width, plan.frame.height);
            let mean = flip_mean(&golden, &frame.ldr, w, h, None);
            // Linear radiance, pixel by pixel: the share of pixels off by
            // more than 0.1% (edges met on the other side in f32).
            let off = share_off(&radiance, frame.hdr.as_ref().unwrap());
            eprintln!("{name}: {:.3}% of pixels' radiance more than 0.1% from the reference's", 100.0 * off);
            assert!(off < 0.01, "{name}: {off}");
            // The same scene traced one level deep (no reflections or
            // refractions): what the comparison must tell apart.
            let shallow = with(s.clone(), |s| s.ray_depth.code(1));
            let (renderer, plan) = common::renderer(ctx, scene, &shallow);
            let flat = renderer.render(&plan.frame).unwrap();
            let wrong = flip_mean(&golden, &flat.ldr, w, h, None);
            let levels = golden.iter().zip(&frame.ldr).filter(|(a, b)| a != b).count();
            eprintln!(
                "{name}: mean FLIP GPU vs reference {mean:.2e} (bound {TRACE_FLIP}), {levels} display channels differ; \
                 depth 1 instead: {wrong:.4}"
            );
            if mean >= TRACE_FLIP {
                let out = output_dir();
                write_png(&out.join(format!("{file}.actual.png")), w, h, &frame.ldr);
                flip_mean(&golden, &frame.ldr, w, h, Some(&out.join(format!("{file}.flip.png"))));
            }
            assert!(mean < TRACE_FLIP, "{name}: mean FLIP {mean}: see target/test-output/{file}.*.png");
            assert!(wrong > 10.0 * TRACE_FLIP, "{name}: the depth-1 trace is not told apart ({wrong})");
        }
    });
}

/// T from the amplitude coefficients, apart from any Fresnel reflectance
/// (`reference::whitted::transmittance`), at angle `theta` from `from`
/// into `into`.
fn transmittance(from: f64, into: f64, theta: f64) -> f64 {
    umbra::reference::whitted::transmittance(from, into, theta.cos())
}

/// The shader's Fresnel reflectance R plus the amplitude coefficients' T
/// is 1 to 1e-6 at every angle, into and out of glass; past the critical
/// angle reflection is total and nothing refracts; the refracted ray obeys
/// Snell's law. Then a slab: the light a ray leaves above and below it,
/// summed over its internal bounces with the shader's reflectances at both
/// faces and the amplitude coefficients' transmittances (not 1 − R), is
/// all it brought.
#[test]
fn the_shaders_fresnel_conserves_energy_and_reflects_totally_past_the_critical_angle() {
    let degrees = [0.0f32, 10.0, 25.0, 40.0, 41.0, 42.0, 50.0, 65.0, 80.0, 89.0];
    let mut cases = Vec::new();
    for (from, into) in [(1.0f32, 1.5f32), (1.5, 1.0), (1.0, 2.4), (1.33, 1.0)] {
        cases.extend(degrees.iter().map(|d| (from, into, d.to_radians())));
    }
    let splits = with_gpu(|ctx| umbra::raytrace::whitted::probe::dielectric_on_gpu(ctx, &cases).unwrap());
    let mut worst = 0.0f64;
    for (&(from, into, theta), s) in cases.iter().zip(&splits) {
        let (from, into, theta) = (from as f64, into as f64, theta as f64);
        let critical = if from > into { (into / from).asin() } else { f64::INFINITY };
        let t = transmittance(from, into, theta);
        let sum = s.reflected as f64 + t;
        eprintln!(
            "{from} -> {into} at {:4.1}°: shader R {:.7}, T(t_s, t_p) {t:.7}, R + T - 1 = {:+.1e}{}",
            theta.to_degrees(),
            s.reflected,
            sum - 1.0,
            if theta > critical { " (total internal reflection)" } else { "" }
        );
        worst = worst.max((sum - 1.0).abs());
        assert_eq!(s.refracts, theta < critical, "{from} -> {into} at {theta}");
        if theta > critical {
            assert_eq!((s.reflected, s.transmitted), (1.0, 0.0));
        } else {
            assert!((from * theta.sin() - into * s.sine as f64).abs() < 1e-6, "Snell at {theta}");
            assert_eq!(s.reflected + s.transmitted, 1.0);
        }
    }
    eprintln!("worst |R + T - 1|: {worst:.1e}");
    assert!(worst < 1e-6);
    // The slab: the shader's reflectance at θ outside and at the refracted
    // angle (Snell's, in f64) inside, each face's transmittance from t_s,
    // t_p; the geometric series of its bounces.
    let inner: Vec<(f32, f32, f32)> =
        degrees.iter().map(|d| (1.5f32, 1.0f32, ((d.to_radians() as f64).sin() / 1.5).asin() as f32)).collect();
    let inside = with_gpu(|ctx| umbra::raytrace::whitted::probe::dielectric_on_gpu(ctx, &inner).unwrap());
    for (((deg, enter), exit), &(_, _, inner_angle)) in degrees.iter().zip(&splits).zip(&inside).zip(&inner) {
        let theta = (*deg as f64).to_radians();
        let (r1, t1) = (enter.reflected as f64, transmittance(1.0, 1.5, theta));
        let (r2, t2) = (exit.reflected as f64, transmittance(1.5, 1.0, inner_angle as f64));
        let (mut up, mut down, mut w) = (r1, 0.0, t1);
        for _ in 0..64 {
            down += w * t2;
            w *= r2;
            up += w * t2;
            w *= r2;
        }
        eprintln!("slab at {deg}°: reflected {up:.7} + transmitted {down:.7} - 1 = {:+.1e}", up + down - 1.0);
        // At 89° the inner ray lies 0.01° inside the critical angle, where
        // R's slope (about 10³ a radian) turns the f32 angle's rounding
        // into 1e-5: there the bound is the conditioning's.
        let bound = if *deg < 85.0 { 1e-6 } else { 1e-4 };
        assert!((up + down - 1.0).abs() < bound, "slab at {deg}°");
        // Reciprocity (Stokes): the inner face reflects as the outer one;
        // measured 1.7e-5 apart at 89°, where the probe's f32 cosine of
        // the grazing ray (0.017) carries the error, below 1e-7 elsewhere.
        eprintln!("  outer face R {r1:.7}, inner face R {r2:.7}");
        assert!((r1 - r2).abs() < 1e-4, "slab at {deg}°: {r1} outside, {r2} inside");
    }
}

/// Where nothing mirrors or refracts, the tracer is the ray caster with
/// shadow rays: the Cornell box (16 point lights, each a shadow ray)
/// against `reference::raycast`'s render with shadows, the oracle of the
/// raster paths (whose shading `reference::whitted` reuses: this checks
/// the GPU tracer, not the reference).
#[test]
fn the_cornell_box_traced_is_the_ray_casters_with_shadows() {
    let scene = umbra::scene::cornell::cornell_box();
    let traced = with(common::sized(96, 96), |s| s.path.code(RenderPath::Raytrace));
    let cast = with(common::sized(96, 96), |s| s.shadows.code(umbra::settings::Shadows::Maps));
    let options = plan(&scene, &cast).frame;
    let reference = common::reference(&scene, &cast).display(options.exposure as f64);
    let frame = common::render(scene, &traced);
    let mean = flip_mean(&reference, &frame.ldr, 96, 96, None);
    eprintln!("Cornell box traced vs the ray caster with shadow rays: mean FLIP {mean:.2e} (bound {TRACE_FLIP})");
    assert!(mean < TRACE_FLIP, "{mean}");
}

/// Base-colour textures and vertex colours (`raytrace/trace_scene.rs`):
/// the textured Cornell box (tests/common/textured.rs: a linear checker
/// wrapping two ways through TEXCOORD_1 and a texture transform, a
/// nearest clamped one, vertex colours) traced on the GPU against
/// `reference::whitted`'s golden (`tests/golden/raytrace-textured.png`),
/// which samples by `reference::texture::sample`. The same tracer with
/// the floor's texture transform dropped, with its UV set swapped, and
/// with no textures or vertex colours at all, are what the comparison
/// must tell apart.
#[test]
fn the_textured_and_vertex_coloured_box_matches_the_cpu_reference() {
    use common::textured::{textured_cornell_box, FLOOR_MAP};
    use umbra::scene::{Slot, UvMap};
    let scene = textured_cornell_box();
    let s = with(common::sized(64, 64), |s| s.path.code(RenderPath::Raytrace));
    let p = plan(&scene, &s);
    let (w, h) = (p.frame.width, p.frame.height);
    let display = Whitted::new(&scene, &p.technique).render(w, h).display(p.frame.exposure as f64);
    let file = "raytrace-textured.png";
    let golden = common::golden_is(file, (w, h), &display);
    let floor_map = |map: UvMap| {
        let mut changed = scene.clone();
        let floor = changed.objects.iter_mut().find(|o| o.name == "floor").unwrap();
        floor.material.uv_maps[Slot::BaseColor as usize] = map;
        changed
    };
    let mut bare = scene.clone();
    for o in &mut bare.objects {
        o.material.base_color_texture = None;
        std::sync::Arc::make_mut(&mut o.mesh).colors.clear();
    }
    let variants = [
        ("the floor's texture transform ignored", floor_map(UvMap { set: 1, ..UvMap::IDENTITY })),
        ("the floor's UV set ignored", floor_map(UvMap { set: 0, ..FLOOR_MAP })),
        ("no textures or vertex colours", bare),
    ];
    with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &s);
        let frame = renderer.render(&plan.frame).unwrap();
        let mean = flip_mean(&golden, &frame.ldr, w, h, None);
        eprintln!("textured Cornell box: mean FLIP GPU vs reference {mean:.2e} (bound {TRACE_FLIP})");
        if mean >= TRACE_FLIP {
            let out = output_dir();
            write_png(&out.join(format!("{file}.actual.png")), w, h, &frame.ldr);
            flip_mean(&golden, &frame.ldr, w, h, Some(&out.join(format!("{file}.flip.png"))));
        }
        assert!(mean < TRACE_FLIP, "mean FLIP {mean}: see target/test-output/{file}.*.png");
        for (what, variant) in variants {
            let (renderer, plan) = common::renderer(ctx, variant, &s);
            let wrong = flip_mean(&golden, &renderer.render(&plan.frame).unwrap().ldr, w, h, None);
            eprintln!("  {what}: mean FLIP {wrong:.4} (bound from below {})", 10.0 * TRACE_FLIP);
            assert!(wrong > 10.0 * TRACE_FLIP, "{what}: not told apart ({wrong})");
        }
    });
}

/// The CSG scene: the drilled ball (every operation and leaf kind) on a
/// floor, its shadow on the floor and the floor's light on it, traced on
/// the GPU by interval lists against the reference's point-membership
/// caster (its golden, `tests/golden/raytrace-csg.png`); the same image
/// without the solid is what the comparison must tell apart.
#[test]
fn the_csg_scene_matches_the_cpu_reference() {
    let (scene, file_settings) = asset("csg.toml");
    let s = with(settings(&file_settings), |s| s.read_hdr = true);
    let (file, golden, radiance) = reference_golden("csg", &s);
    let (w, h) = (plan(&scene, &s).frame.width, plan(&scene, &s).frame.height);
    let frame = common::render(scene.clone(), &s);
    let mean = flip_mean(&golden, &frame.ldr, w, h, None);
    let off = share_off(&radiance, frame.hdr.as_ref().unwrap());
    let mut bare = scene.clone();
    bare.csg.clear();
    let without = common::render(bare, &s);
    let wrong = flip_mean(&golden, &without.ldr, w, h, None);
    eprintln!(
        "csg: mean FLIP GPU vs reference {mean:.2e} (bound {TRACE_FLIP}); {:.3}% of pixels' radiance more than \
         0.1% off; without the solid: {wrong:.4}",
        100.0 * off
    );
    if mean >= TRACE_FLIP {
        let out = output_dir();
        write_png(&out.join(format!("{file}.actual.png")), w, h, &frame.ldr);
        flip_mean(&golden, &frame.ldr, w, h, Some(&out.join(format!("{file}.flip.png"))));
    }
    assert!(mean < TRACE_FLIP, "csg: mean FLIP {mean}: see target/test-output/{file}.*.png");
    assert!(off < 0.01, "csg: {off}");
    assert!(wrong > 10.0 * TRACE_FLIP, "csg: the scene without its solid is not told apart ({wrong})");
}

/// The teapot (assets/teapot.toml) traced as its 32 Bézier patches
/// (`true_surfaces`, section 60 in bezier.glsl) against the reference's
/// fine tessellation of the same nets (`reference::solids`,
/// FINE_DENSITY quads a patch side): silhouettes and shading agree; the
/// same GPU tracer on a coarse tessellation (3 quads a patch side, what
/// true surfaces replace) is told apart from the reference.
#[test]
fn the_teapot_traced_as_its_patches_is_its_fine_tessellation() {
    let (mut scene, file_settings) = asset("teapot.toml");
    let coarse = std::sync::Arc::new(umbra::scene::teapot::teapot(3, 1.0));
    for o in scene.objects.iter_mut().filter(|o| o.patches.is_some()) {
        o.mesh = coarse.clone();
    }
    let s = settings(&file_settings);
    let plan = plan(&scene, &s);
    let (w, h) = (plan.frame.width, plan.frame.height);
    let reference = Whitted::new(&scene, &plan.technique).render(w, h).display(plan.frame.exposure as f64);
    let patches = common::render(scene.clone(), &s).ldr;
    let tessellated = common::render(scene, &with(s, |s| s.true_surfaces.code(false))).ldr;
    let mean = flip_mean(&reference, &patches, w, h, None);
    let wrong = flip_mean(&reference, &tessellated, w, h, None);
    eprintln!(
        "teapot: mean FLIP of its patches vs the reference's fine tessellation {mean:.2e} (bound {TRACE_FLIP}); \
         its 3-a-side tessellation instead: {wrong:.4}"
    );
    if mean >= TRACE_FLIP {
        let out = output_dir();
        write_png(&out.join("raytrace-teapot.reference.png"), w, h, &reference);
        write_png(&out.join("raytrace-teapot.actual.png"), w, h, &patches);
    }
    assert!(mean < TRACE_FLIP, "teapot: mean FLIP {mean}: see target/test-output/raytrace-teapot.*.png");
    assert!(wrong > 10.0 * TRACE_FLIP, "the coarse tessellation is not told apart ({wrong})");
}

/// Rays from the camera through a `k` × `k` grid over the box [lo, hi]'s
/// middle `share` (as seen from the eye).
fn rays_at(
    eye: glam::DVec3,
    (lo, hi): (glam::DVec3, glam::DVec3),
    k: u32,
    share: f64,
) -> Vec<(glam::DVec3, glam::DVec3)> {
    let centre = (lo + hi) / 2.0;
    let forward = (centre - eye).normalize();
    let right = forward.cross(glam::DVec3::Y).normalize();
    let up = right.cross(forward);
    let half = (hi - lo).length() / 2.0 * share;
    let at = |i: u32| (2.0 * i as f64 / (k - 1) as f64 - 1.0) * half;
    let grid = (0..k).flat_map(|i| (0..k).map(move |j| (i, j)));
    grid.map(|(i, j)| (eye, (centre + right * at(i) + up * at(j) - eye).normalize())).collect()
}

/// What the tracers' shader meets on the uploaded scene (trace_scene.rs's
/// buffers, `solids_meet`, through a probe shader): on the teapot's
/// patches (placed in the world at upload) the nearest hit of
/// `raytrace::bezier` in f64, its t to 10⁻⁵ of the teapot's size, its
/// normal face-forwarded, its side; within the tessellation's error of the
/// reference's fine tessellation; on the CSG solid, `reference::csg`'s
/// point-membership hit.
#[test]
fn the_tracers_meet_the_patches_and_the_solid_where_the_cpu_does() {
    use glam::DVec3;
    use umbra::raytrace::{meet_probe::meet_on_gpu, trace_scene::TraceScene};
    let probe = |scene: &umbra::scene::Scene, rays: &[(DVec3, DVec3)]| {
        let rays: Vec<_> = rays.iter().map(|(o, d)| (o.as_vec3(), d.as_vec3())).collect();
        let lights = umbra::scene::light_block::lights_block(scene);
        with_gpu(|ctx| {
            let buffers = TraceScene::new(ctx, scene, true, true).unwrap();
            meet_on_gpu(ctx, (&buffers, &lights), &rays, false).unwrap()
        })
    };
    // The teapot alone.
    let (mut scene, _) = asset("teapot.toml");
    scene.objects.retain(|o| o.patches.is_some());
    let teapot = &scene.objects[0];
    let patches =
        umbra::raytrace::bezier::Patches::new(teapot.patches.as_ref().unwrap(), teapot.transform.as_dmat4(), 0);
    let positions: Vec<DVec3> = teapot.world_positions().map(|p| p.as_dvec3()).collect();
    let bounds = positions.iter().fold((DVec3::MAX, DVec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let size = (bounds.1 - bounds.0).length();
    let rays = rays_at(scene.camera.position.as_dvec3(), bounds, 12, 0.45);
    let met = probe(&scene, &rays);
    let fine = umbra::reference::bvh::Bvh::new(&umbra::reference::solids::with_fine_patches(&scene));
    let (mut hits, mut worst_t, mut worst_n, mut worst_tessellation) = (0, 0.0f64, 0.0f64, 0.0f64);
    for ((o, d), gpu) in rays.iter().zip(&met) {
        let cpu = patches.closest_hit(*o, *d, 0.0, f64::INFINITY).0;
        assert_eq!(cpu.is_some(), gpu.is_some(), "ray {d}: CPU {cpu:?}, GPU {gpu:?}");
        let (Some(cpu), Some(gpu)) = (cpu, gpu) else { continue };
        hits += 1;
        let toward = if cpu.normal.dot(*d) < 0.0 { cpu.normal } else { -cpu.normal };
        worst_t = worst_t.max((gpu.t as f64 - cpu.t).abs() / size);
        worst_n = worst_n.max(1.0 - gpu.n.as_dvec3().dot(toward));
        // p_u x p_v points inwards: the ray comes from outside where it runs along it.
        assert_eq!(gpu.outside, cpu.normal.dot(*d) > 0.0, "ray {d}");
        let tessellated = fine.trace(*o, *d, &|_| true).expect("the tessellation is hit where the patches are");
        worst_tessellation = worst_tessellation.max((tessellated.t - cpu.t).abs() / size);
    }
    eprintln!(
        "teapot: {hits} of {} rays hit; GPU t vs raytrace::bezier (f64) {worst_t:.1e} of the size, 1 - cos of \
         the normals {worst_n:.1e}; the fine tessellation's t {worst_tessellation:.1e} of the size",
        rays.len()
    );
    assert!(hits > rays.len() / 3, "the rays miss the teapot");
    assert!(worst_t < 1e-5 && worst_n < 1e-4, "{worst_t} {worst_n}");
    assert!(worst_tessellation < 1e-3, "{worst_tessellation}");
    // The CSG solid.
    let (scene, _) = asset("csg.toml");
    let tree = &scene.csg[0].tree;
    let bounds = tree.bounds();
    let size = (bounds.1 - bounds.0).length();
    let rays = rays_at(scene.camera.position.as_dvec3(), bounds, 12, 0.45);
    let met = probe(&scene, &rays);
    let (mut hits, mut worst_t, mut worst_n) = (0, 0.0f64, 0.0f64);
    for ((o, d), gpu) in rays.iter().zip(&met) {
        let cpu = umbra::reference::csg::hit(tree, *o, *d, 0.0);
        assert_eq!(cpu.is_some(), gpu.is_some(), "ray {d}: CPU {cpu:?}, GPU {gpu:?}");
        let (Some(cpu), Some(gpu)) = (cpu, gpu) else { continue };
        hits += 1;
        worst_t = worst_t.max((gpu.t as f64 - cpu.t).abs() / size);
        worst_n = worst_n.max(1.0 - gpu.n.as_dvec3().dot(cpu.normal));
        assert_eq!(gpu.outside, cpu.entering, "ray {d}");
    }
    eprintln!("csg: {hits} of {} rays hit; GPU t vs reference::csg {worst_t:.1e} of the size, 1 - cos of the normals {worst_n:.1e}", rays.len());
    assert!(hits > rays.len() / 3, "the rays miss the solid");
    assert!(worst_t < 1e-5 && worst_n < 1e-4, "{worst_t} {worst_n}");
}
