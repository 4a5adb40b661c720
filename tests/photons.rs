//! Photon mapping (src/raytrace/photons, lecture section 57) against the
//! CPU f64 reference `reference::photons` (its own sampling, random
//! numbers, tracing and estimator): on assets/caustic.toml (a glass
//! ball) and assets/lens.toml (a glass CSG lens, met by the tracers'
//! interval lists on the GPU and the reference's point-membership caster
//! on the CPU), the caustic irradiance the GPU's grid gives at a grid of floor points against the
//! reference's kernel estimate there (the caustic's centroid, peak and
//! power), and the reference's own estimate against its density over
//! many more photons; energy (the stored power against the light's, none
//! stored without a specular surface, every stored photon in the grid
//! once); and the Whitted image with photons differing from the one
//! without by c/π·E where the reference's caustic lands and nowhere else;
//! point, cosine-lobed and directional lights storing the reference's
//! power.
//! Validation on, silent.

mod common;

use common::{asset, plan, with, with_gpu};
use glam::{DVec2, DVec3, Vec3};
use umbra::raytrace::photons::probe::photons_on_gpu;
use umbra::raytrace::photons::PhotonSettings;
use umbra::reference::photons::{density_on_plane, shoot, Estimator};
use umbra::scene::Optics;

/// Photons shot by each side, and the search radius (m).
const PHOTONS: u32 = 1 << 16;
const RADIUS: f32 = 0.02;
/// The floor's grid of query points: CELLS² over [-HALF, HALF]² at y = 0.
const CELLS: usize = 40;
const HALF: f64 = 0.3;

fn floor_points() -> Vec<DVec3> {
    let step = 2.0 * HALF / CELLS as f64;
    (0..CELLS * CELLS)
        .map(|k| DVec3::new(-HALF + step * ((k % CELLS) as f64 + 0.5), 0.0, -HALF + step * ((k / CELLS) as f64 + 0.5)))
        .collect()
}

/// (centroid in x, z; peak; power over the grid) of an irradiance field
/// on the floor points, by the mean of its channels.
fn caustic(points: &[DVec3], e: &[f64]) -> (DVec2, f64, f64) {
    let total: f64 = e.iter().sum();
    let centroid = points.iter().zip(e).map(|(p, e)| DVec2::new(p.x, p.z) * *e).sum::<DVec2>() / total;
    let cell = (2.0 * HALF / CELLS as f64).powi(2);
    (centroid, e.iter().cloned().fold(0.0, f64::max), total * cell)
}

fn mean(v: DVec3) -> f64 {
    v.element_sum() / 3.0
}

#[test]
fn the_caustic_lands_where_the_reference_photons_land() {
    caustic_against_the_reference("caustic.toml", true);
}

/// The lens of assets/lens.toml is a CSG solid (the intersection of two
/// balls): photons meet it by the tracers' interval lists on the GPU and by
/// the reference's point-membership caster on the CPU.
#[test]
fn a_glass_csg_lens_casts_the_reference_caustic() {
    caustic_against_the_reference("lens.toml", false);
}

/// The caustic of asset `name` (a glass object over the floor y = 0) on
/// the GPU against the reference's: centroid, peak and power on the
/// floor's grid, and energy; with `density`, the reference's kernel
/// estimate against its density over 8 times the photons too (the
/// reference checked on itself: once, on the ball, is enough).
fn caustic_against_the_reference(name: &str, density: bool) {
    let (scene, file) = asset(name);
    let plan = plan(&scene, &file);
    let points = floor_points();
    let queries: Vec<(Vec3, Vec3)> = points.iter().map(|p| (p.as_vec3(), Vec3::Y)).collect();
    let settings = PhotonSettings { count: PHOTONS, radius: RADIUS };
    let gpu = with_gpu(|ctx| photons_on_gpu(ctx, &scene, settings, &queries).unwrap());
    let shot = shoot(&scene, &plan.technique, PHOTONS as usize, 1);
    let estimator = Estimator::new(&shot.photons, RADIUS as f64);
    let cpu_e: Vec<f64> = points.iter().map(|&p| mean(estimator.irradiance(p, DVec3::Y))).collect();
    let gpu_e: Vec<f64> = gpu.irradiance.iter().map(|e| mean(e.as_dvec3())).collect();
    let (gc, gp, gt) = caustic(&points, &gpu_e);
    let (cc, cp, ct) = caustic(&points, &cpu_e);
    // The estimators' noise: photons within r of the peak.
    let in_peak = cp * std::f64::consts::PI * (RADIUS as f64).powi(2) / mean(shot.photons[0].power);
    eprintln!(
        "{name}: caustic, GPU: centroid ({:+.5}, {:+.5}) m, peak {gp:.3} W/m², power {gt:.4} W ({} photons stored)",
        gc.x,
        gc.y,
        gpu.stored.len()
    );
    eprintln!(
        "{name}: caustic, CPU: centroid ({:+.5}, {:+.5}) m, peak {cp:.3} W/m², power {ct:.4} W ({} stored; ~{in_peak:.0} photons \
         in the peak's kernel: 1/sqrt = {:.2}%)",
        cc.x,
        cc.y,
        shot.photons.len(),
        100.0 / in_peak.sqrt()
    );
    let (moved, peak, power) = (gc.distance(cc), (gp / cp - 1.0).abs(), (gt / ct - 1.0).abs());
    eprintln!(
        "{name}: GPU vs CPU: centroids {:.2} mm apart, peak {:.2}%, power {:.2}%",
        1e3 * moved,
        100.0 * peak,
        100.0 * power
    );
    // Bounds from the estimators' noise, from the reference's photons in
    // the grid's square: the centroid's standard error, the peak's kernel
    // count, the power's photon count; GPU and CPU each carry it (√2),
    // allowed 4 standard deviations.
    let inside: Vec<_> = (shot.photons.iter()).filter(|p| p.p.x.abs() < HALF && p.p.z.abs() < HALF).collect();
    let w: f64 = inside.iter().map(|p| mean(p.power)).sum();
    let spread: f64 =
        inside.iter().map(|p| mean(p.power).powi(2) * DVec2::new(p.p.x, p.p.z).distance_squared(cc)).sum();
    let sigmas = 4.0 * std::f64::consts::SQRT_2;
    let (centroid_bound, peak_bound) = (sigmas * spread.sqrt() / w, sigmas / in_peak.sqrt());
    let power_bound = sigmas / (inside.len() as f64).sqrt();
    eprintln!(
        "bounds: centroids {:.2} mm, peak {:.2}%, power {:.2}%",
        1e3 * centroid_bound,
        100.0 * peak_bound,
        100.0 * power_bound
    );
    assert!(moved < centroid_bound, "the GPU's caustic is {moved} m from the reference's");
    assert!(peak < peak_bound, "the GPU's caustic peak {gp} against the reference's {cp}");
    assert!(power < power_bound, "the GPU's caustic power {gt} against the reference's {ct}");
    if density {
        // The reference's density over 8 times the photons, no kernel.
        let many = shoot(&scene, &plan.technique, 8 * PHOTONS as usize, 2);
        let density = density_on_plane(&many.photons, 0.0, (DVec2::splat(-HALF), DVec2::splat(HALF)), CELLS, 1e-3);
        let density: Vec<f64> = density.into_iter().map(mean).collect();
        let (dc, _, dt) = caustic(&points, &density);
        eprintln!(
            "{name}: caustic, CPU density of {} photons: centroid ({:+.5}, {:+.5}) m, power {dt:.4} W; CPU kernel vs \
             density: power {:.2}%",
            8 * PHOTONS,
            dc.x,
            dc.y,
            100.0 * (ct / dt - 1.0).abs()
        );
        assert!(
            dc.distance(cc) < centroid_bound && (ct / dt - 1.0).abs() < power_bound,
            "the reference's kernel vs density"
        );
    }
    // Energy: every stored photon gridded once; the stored power within
    // the light's; as much as the reference stores.
    assert_eq!(gpu.gridded as usize, gpu.stored.len());
    let stored: DVec3 = gpu.stored.iter().map(|p| p.power.as_dvec3()).sum();
    let cpu_stored: DVec3 = shot.photons.iter().map(|p| p.power).sum();
    eprintln!("stored power: GPU {stored:.4}, CPU {cpu_stored:.4}, the light's {:.4} W", shot.emitted);
    assert!((0..3).all(|c| stored[c] <= shot.emitted[c]), "{stored} > {}", shot.emitted);
    assert!((mean(stored) / mean(cpu_stored) - 1.0).abs() < power_bound);
    // The grid's power is that of the stored photons within its square.
    let inside: DVec3 = (gpu.stored.iter())
        .filter(|p| p.position.x.abs() < HALF as f32 && p.position.z.abs() < HALF as f32)
        .map(|p| p.power.as_dvec3())
        .sum();
    eprintln!("GPU photons within the grid's square: {:.4} W; the grid's estimate {gt:.4} W", mean(inside));
    assert!((gt / mean(inside) - 1.0).abs() < 0.03, "{gt} W on the grid of {} W stored there", mean(inside));
    assert!(
        gpu.stored.iter().all(|p| p.position.y.abs() < 1e-3 && p.normal.y > 0.99),
        "a caustic photon off the floor"
    );
}

#[test]
fn a_diffuse_only_scene_stores_no_photons() {
    let (mut scene, _) = asset("caustic.toml");
    for o in &mut scene.objects {
        o.material.optics = Optics::Opaque;
    }
    let settings = PhotonSettings { count: 4096, radius: RADIUS };
    let gpu = with_gpu(|ctx| photons_on_gpu(ctx, &scene, settings, &[(Vec3::ZERO, Vec3::Y)]).unwrap());
    eprintln!(
        "diffuse only: {} photons stored, {} gridded, E(0) = {}",
        gpu.stored.len(),
        gpu.gridded,
        gpu.irradiance[0]
    );
    assert!(gpu.stored.is_empty() && gpu.gridded == 0 && gpu.irradiance[0] == Vec3::ZERO);
}

#[test]
fn photons_change_the_whitted_image_only_where_the_caustic_lands() {
    let (scene, file) = asset("caustic.toml");
    let base = with(file, |s| {
        s.size.code((64, 48));
        s.read_hdr = true;
        s.photon_radius.code(Some(RADIUS));
    });
    let on = with(base.clone(), |s| s.photons.code(PHOTONS));
    let off = with(base, |s| s.photons.code(0));
    let (lit, plain, plan) = with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &on);
        let lit = renderer.render(&plan.frame).unwrap().hdr.unwrap();
        let (renderer, plain_plan) = common::renderer(ctx, scene.clone(), &off);
        (lit, renderer.render(&plain_plan.frame).unwrap().hdr.unwrap(), plan)
    });
    let shot = shoot(&scene, &plan.technique, PHOTONS as usize, 3);
    // "Where the caustic lands": a reference photon within NEAR r (its
    // sparse halo's photons land apart from the GPU's).
    const NEAR: f64 = 5.0;
    let near = Estimator::new(&shot.photons, NEAR * RADIUS as f64);
    let estimator = Estimator::new(&shot.photons, RADIUS as f64);
    let (w, h) = (plan.frame.width, plan.frame.height);
    let ball = scene.objects.iter().find_map(|o| o.analytic_sphere()).unwrap();
    let albedo = mean(scene.objects[0].material.albedo.as_dvec3());
    let (mut outside, mut through_ball, mut seen, mut expected) = (0, 0, 0.0, 0.0);
    // One photon's c/π·E (the largest flux a photon carries, untinted).
    let one = albedo / std::f64::consts::PI * mean(shot.emitted)
        / PHOTONS as f64
        / (std::f64::consts::PI * (RADIUS as f64).powi(2));
    let (mut stray, mut strays) = (0.0f64, 0.0);
    for y in 0..h {
        for x in 0..w {
            let i = (y * w + x) as usize;
            let diff = (0..3).map(|c| (lit[4 * i + c] - plain[4 * i + c]) as f64).sum::<f64>() / 3.0;
            let (o, d) = umbra::reference::raycast::pinhole_ray(&scene.camera, w, h, x, y);
            let oc = o - ball.0;
            let b = d.dot(oc);
            if b * b - (oc.length_squared() - ball.1 * ball.1) >= 0.0 {
                through_ball += usize::from(diff.abs() > 1e-5);
                continue;
            }
            let floor = o + d * (-o.y / d.y);
            if d.y >= 0.0 || floor.x.abs() > 1.5 || floor.z.abs() > 1.5 {
                assert!(diff.abs() < 1e-6, "pixel ({x}, {y}) sees no floor and changed by {diff}");
                continue;
            }
            if mean(near.irradiance(floor, DVec3::Y)) == 0.0 && diff.abs() > 1e-6 {
                outside += 1;
                stray = stray.max(diff.abs() / one);
                strays += diff.abs();
            }
            seen += diff;
            expected += albedo / std::f64::consts::PI * mean(estimator.irradiance(floor, DVec3::Y));
        }
    }
    eprintln!(
        "photons on vs off: the floor seen directly gains {seen:.4} (sum over pixels), the reference's c/π·E there \
         {expected:.4} ({:.2}% apart); {outside} pixels changed where no reference photon lies within {NEAR} r, by at most {stray:.2} photons' \
         c/π·E, {:.3}% of the gain in all; {through_ball} pixels through the ball changed",
        100.0 * (seen / expected - 1.0).abs(),
        100.0 * strays / seen
    );
    // Away from the reference's caustic only lone photons (the rare paths
    // that leave the ball sideways, landing apart on each side): a few
    // photons a pixel at most.
    assert!(stray <= 3.5 && strays < 0.01 * seen, "{outside} pixels changed outside the caustic");
    assert!(expected > 0.0 && (seen / expected - 1.0).abs() < 0.05);
}

#[test]
fn point_lobe_and_directional_lights_shoot_as_the_reference_does() {
    use umbra::scene::LightKind;
    let (scene, file) = asset("caustic.toml");
    let plan = plan(&scene, &file);
    let kinds = [
        ("point", LightKind::Point { lobe_axis: None }, 1.0),
        ("point with a cosine lobe", LightKind::Point { lobe_axis: Some(Vec3::NEG_Y) }, 1.0),
        ("directional", LightKind::Directional { direction: Vec3::NEG_Y }, 0.5),
    ];
    with_gpu(|ctx| {
        for (name, kind, intensity) in kinds {
            let mut lit = scene.clone();
            lit.lights[0].kind = kind;
            lit.lights[0].intensity *= intensity;
            stores_as_the_reference(ctx, name, &lit, &plan.technique, 1 << 17);
        }
    });
}

/// The teapot (assets/teapot.toml's) made glass in place of caustic.toml's
/// ball: photons meet its 32 Bézier patches by bezier.glsl's subdivision
/// and Newton on the GPU, and the reference's fine tessellation of the
/// same nets on the CPU (`reference::solids`); without the patches met,
/// the photons would pass through and none be stored.
#[test]
fn a_glass_teapot_traced_as_its_patches_stores_the_references_photons() {
    let (mut scene, file) = asset("caustic.toml");
    let (teapot_scene, _) = asset("teapot.toml");
    let mut teapot = teapot_scene.objects.into_iter().find(|o| o.patches.is_some()).unwrap();
    teapot.transform = glam::Mat4::from_translation(Vec3::new(0.0, 0.45, 0.0)) * teapot.transform;
    let glass = scene.objects.iter().find(|o| o.analytic_sphere().is_some()).unwrap().material;
    teapot.material = glass;
    scene.objects.retain(|o| o.analytic_sphere().is_none());
    scene.objects.push(teapot);
    let plan = plan(&scene, &file);
    let stored = with_gpu(|ctx| stores_as_the_reference(ctx, "glass teapot", &scene, &plan.technique, 1 << 14));
    assert!(stored > 500, "{stored} photons stored under the glass teapot");
}

/// `count` photons of `scene` on the GPU and the reference: the stored
/// power and the mean landing point (x, z) agree within 4√2 standard
/// deviations of the reference's photon count and landing points.
/// Returns how many the GPU stored.
fn stores_as_the_reference(
    ctx: &std::sync::Arc<umbra::vk::Context>,
    name: &str,
    scene: &umbra::scene::Scene,
    technique: &umbra::settings::Technique,
    count: u32,
) -> usize {
    let settings = PhotonSettings { count, radius: RADIUS };
    let gpu = photons_on_gpu(ctx, scene, settings, &[(Vec3::ZERO, Vec3::Y)]).unwrap();
    let shot = shoot(scene, technique, count as usize, 4);
    let power = |p: &mut dyn Iterator<Item = DVec3>| p.map(mean).sum::<f64>();
    let gpu_power = power(&mut gpu.stored.iter().map(|p| p.power.as_dvec3()));
    let cpu_power = power(&mut shot.photons.iter().map(|p| p.power));
    let centre = |p: &mut dyn Iterator<Item = DVec2>, n: usize| p.sum::<DVec2>() / n as f64;
    let gc =
        centre(&mut gpu.stored.iter().map(|p| DVec2::new(p.position.x as f64, p.position.z as f64)), gpu.stored.len());
    let cc = centre(&mut shot.photons.iter().map(|p| DVec2::new(p.p.x, p.p.z)), shot.photons.len());
    // 4√2 standard deviations of a count of this many photons, and of
    // the mean of their landing points.
    let (n, sigmas) = (shot.photons.len() as f64, 4.0 * std::f64::consts::SQRT_2);
    let bound = sigmas / n.sqrt();
    let spread: f64 = shot.photons.iter().map(|p| DVec2::new(p.p.x, p.p.z).distance_squared(cc)).sum();
    let centre_bound = sigmas * (spread / n).sqrt() / n.sqrt();
    eprintln!(
        "{name}: stored GPU {} photons {gpu_power:.4} W, CPU {} photons {cpu_power:.4} W ({:.2}%, bound \
         {:.2}%), the light's {:.3} W; mean landing points {:.2} mm apart (bound {:.2} mm)",
        gpu.stored.len(),
        shot.photons.len(),
        100.0 * (gpu_power / cpu_power - 1.0).abs(),
        100.0 * bound,
        mean(shot.emitted),
        1e3 * gc.distance(cc),
        1e3 * centre_bound
    );
    assert!((gpu_power / cpu_power - 1.0).abs() < bound, "{name}");
    assert!(gpu_power < mean(shot.emitted), "{name}");
    assert!(gc.distance(cc) < centre_bound, "{name}");
    gpu.stored.len()
}
