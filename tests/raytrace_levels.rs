//! The tracers on the two-level BVH (lecture sections 62 and 63;
//! `raytrace::trace_scene`, `scene_bvh::of_scene`): a scene whose teapot
//! mesh is placed four times (one BLAS): once as the teapot's Bézier
//! patches (left out of the BVH with `true_surfaces`), once turned, once
//! mirrored (negative determinant) and once scaled non-uniformly, after an
//! analytic sphere (left out with `analytic`), so that the BVH's triangle
//! numbering must skip what the tracers meet otherwise.
//!
//! - What the tracers' shader meets (meet_probe.comp: `bvh_closest_hit`,
//!   `triangle_meeting`, `solids_meet` over TraceScene's buffers) on rays
//!   at the instances, in both upload modes (the Whitted tracer's: spheres
//!   and patches met as such; the path tracer's: everything tessellated),
//!   against the f64 brute force over world triangles, both faces
//!   (`reference::raycast`'s Möller–Trumbore), for t, and, for the normals, side and
//!   material, against each object's own object-space mesh carried into
//!   the world by its transform in f64 here: the vertex normals (each made
//!   unit, then interpolated at the hit's object-space weights) and the
//!   face normal by the inverse transpose (so a mirrored instance's
//!   outside stays its outside, and a squashed one's normals tilt), the
//!   material the object's. Rays within 1e-4 (in barycentric weight) of an
//!   edge are counted, not judged.
//! - The Whitted tracer's image against `reference::whitted`'s (the CPU
//!   f64 ray tree, its own BVH over world triangles) by FLIP, below the
//!   golden threshold; the same scene with the mirrored instance unmirrored
//!   is told apart from the reference. Validation on, silent.

mod common;

use common::{asset, flip_mean, output_dir, plan, with, with_gpu, write_png};
use glam::{DMat3, DVec3, Mat4, Vec3};
use rayon::prelude::*;
use umbra::raytrace::meet_probe::meet_on_gpu;
use umbra::raytrace::trace_scene::TraceScene;
use umbra::reference::raycast::{intersect, world_triangles, WorldTriangle};
use umbra::reference::whitted::Whitted;
use umbra::scene::{Material, Scene};
use umbra::settings::RenderPath;
use umbra::test_random::Lcg;

const EDGE: f64 = 1e-4;

/// assets/teapot.toml with its teapot's mesh placed three more times, the
/// instances after the analytic ball; `mirrored` mirrors the second.
fn instanced(mirrored: bool) -> (Scene, umbra::settings::Settings) {
    let (mut scene, settings) = asset("teapot.toml");
    let teapot = scene.objects.iter().find(|o| o.patches.is_some()).unwrap().clone();
    let mirror = if mirrored { Vec3::new(-1.0, 1.0, 1.0) } else { Vec3::ONE };
    let placed = [
        (Vec3::new(-0.4, 0.0, -0.25), 0.8f32, Vec3::splat(0.09), [0.3, 0.7, 0.3]),
        (Vec3::new(0.42, 0.0, -0.3), -0.6, mirror * 0.1, [0.8, 0.75, 0.2]),
        (Vec3::new(0.0, 0.0, -0.6), 0.3, Vec3::new(0.16, 0.06, 0.09), [0.6, 0.3, 0.7]),
    ];
    for (k, (at, turn, scale, albedo)) in placed.into_iter().enumerate() {
        let mut o = teapot.clone();
        o.name = format!("teapot instance {k}");
        o.patches = None;
        o.transform = Mat4::from_translation(at) * Mat4::from_rotation_y(turn) * Mat4::from_scale(scale);
        o.material = Material { albedo: Vec3::from(albedo), ..o.material };
        scene.objects.push(o);
    }
    let shared = scene.objects.iter().filter(|o| std::sync::Arc::ptr_eq(&o.mesh, &teapot.mesh)).count();
    assert_eq!(shared, 4, "the instances share the teapot's mesh");
    (scene, settings)
}

/// The nearest of `world`'s triangles on o + t d, either face (as the
/// tracers' BVH meets them): (t, its index in `world`, the smallest
/// barycentric weight).
fn brute(world: &[WorldTriangle], o: DVec3, d: DVec3) -> Option<(f64, usize, f64)> {
    let mut best: Option<(f64, usize, f64)> = None;
    for (i, tri) in world.iter().enumerate() {
        let [a, b, c] = tri.v;
        let Some((t, u, v)) = intersect(o, d, a, b, c).or_else(|| intersect(o, d, a, c, b)) else { continue };
        if best.is_none_or(|b| t < b.0) {
            best = Some((t, i, u.min(v).min(1.0 - u - v)));
        }
    }
    best
}

/// What a hit at `t` on `tri` should show, from its object's own mesh in
/// object space: the unit shading normal and face normal (carried by the
/// inverse transpose, both toward the ray) and whether the ray comes from
/// the outside.
fn expected(scene: &Scene, tri: &WorldTriangle, t: f64, o: DVec3, d: DVec3) -> (DVec3, DVec3, bool) {
    let object = &scene.objects[tri.object];
    let m = object.transform.as_dmat4();
    let normal_matrix = DMat3::from_mat4(m).inverse().transpose();
    let i = 3 * tri.index;
    let p: [DVec3; 3] = std::array::from_fn(|k| object.mesh.positions[i + k].as_dvec3());
    let n: [DVec3; 3] = std::array::from_fn(|k| object.mesh.normals[i + k].as_dvec3());
    // The hit in object space, and its weights in the object's triangle.
    let q = m.inverse().transform_point3(o + d * t);
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let f = e1.cross(e2);
    let area = f.length_squared();
    let w1 = (q - p[0]).cross(e2).dot(f) / area;
    let w2 = e1.cross(q - p[0]).dot(f) / area;
    // Each vertex normal carried and made unit, then interpolated (as the
    // raster paths' vertex shaders carry them before the rasteriser
    // interpolates).
    let n = n.map(|n| (normal_matrix * n).normalize());
    let shading = (n[0] * (1.0 - w1 - w2) + n[1] * w1 + n[2] * w2).normalize();
    let face = (normal_matrix * f).normalize();
    let outside = face.dot(d) < 0.0;
    let toward = |v: DVec3| if v.dot(d) < 0.0 { v } else { -v };
    (toward(shading), toward(face), outside)
}

/// Rays at the instances (objects past the ball): from the camera and
/// from above around each, toward points of its world box.
fn rays_at_instances(scene: &Scene, first: usize) -> Vec<(DVec3, DVec3)> {
    let mut random = Lcg(63);
    let mut rays = Vec::new();
    for o in &scene.objects[first..] {
        let p: Vec<DVec3> = o.world_positions().map(|p| p.as_dvec3()).collect();
        let (lo, hi) = p.iter().fold((DVec3::MAX, DVec3::MIN), |(l, h), &v| (l.min(v), h.max(v)));
        let (centre, size) = ((lo + hi) / 2.0, (hi - lo).length());
        for k in 0..150 {
            let from = if k % 2 == 0 {
                scene.camera.position.as_dvec3()
            } else {
                let a = random.unit() * std::f64::consts::TAU;
                centre + DVec3::new(a.cos(), 0.3 + random.unit(), a.sin()) * size
            };
            let target = lo + (hi - lo) * DVec3::new(random.unit(), random.unit(), random.unit());
            rays.push((from, (target - from).normalize()));
        }
    }
    rays
}

#[test]
fn the_tracers_meet_instanced_mirrored_and_squashed_meshes_as_their_object_space_meshes() {
    let (scene, _) = instanced(true);
    let first_instance = scene.objects.len() - 3;
    let world = world_triangles(&scene);
    let rays = rays_at_instances(&scene, first_instance);
    let lights = umbra::scene::light_block::lights_block(&scene);
    // TraceScene's materials: the objects' distinct ones, in order.
    let mut materials: Vec<Material> = Vec::new();
    for o in &scene.objects {
        if !materials.contains(&o.material) {
            materials.push(o.material);
        }
    }
    let truth: Vec<_> = rays.par_iter().map(|&(o, d)| brute(&world, o, d)).collect();
    for (analytic, true_surfaces) in [(true, true), (false, false)] {
        let rays32: Vec<(Vec3, Vec3)> = rays.iter().map(|(o, d)| (o.as_vec3(), d.as_vec3())).collect();
        let met = with_gpu(|ctx| {
            let buffers = TraceScene::new(ctx, &scene, analytic, true_surfaces).unwrap();
            meet_on_gpu(ctx, (&buffers, &lights), &rays32, true).unwrap()
        });
        let (mut judged, mut mirrored, mut edges) = (0, 0, 0);
        let (mut worst_t, mut worst_n, mut worst_g) = (0.0f64, 0.0f64, 0.0f64);
        for (r, ((&(o, d), gpu), truth)) in rays.iter().zip(&met).zip(&truth).enumerate() {
            let what = format!("analytic {analytic}, true surfaces {true_surfaces}, ray {r}");
            let &Some((t, i, weight)) = truth else {
                assert!(gpu.is_none(), "{what}: the GPU meets {gpu:?} where brute force meets nothing");
                continue;
            };
            let object = world[i].object;
            if object < first_instance {
                continue;
            }
            if weight < EDGE {
                edges += 1;
                continue;
            }
            let gpu =
                gpu.unwrap_or_else(|| panic!("{what}: brute force meets object {object} at {t}, the GPU nothing"));
            let (n, g, outside) = expected(&scene, &world[i], t, o, d);
            let dt = (gpu.t as f64 - t).abs() / t;
            worst_t = worst_t.max(dt);
            worst_n = worst_n.max(1.0 - gpu.n.as_dvec3().dot(n));
            worst_g = worst_g.max(1.0 - gpu.g.as_dvec3().dot(g));
            assert!(dt < 1e-4, "{what}: t {} vs {t} on object {object}", gpu.t);
            assert_eq!(gpu.outside, outside, "{what}: the side of object {object}");
            let material = materials.iter().position(|m| *m == scene.objects[object].material).unwrap();
            assert_eq!(gpu.material as usize, material, "{what}: the material of object {object}");
            judged += 1;
            mirrored += usize::from(object == first_instance + 1);
        }
        eprintln!(
            "analytic {analytic}, true surfaces {true_surfaces}: {judged} of {} rays judged on the instances \
             ({mirrored} on the mirrored one), {edges} near edges; worst |dt|/t {worst_t:.1e}, 1 - cos of the \
             shading normals {worst_n:.1e}, of the face normals {worst_g:.1e}",
            rays.len()
        );
        assert!(judged > rays.len() / 3 && mirrored > 50 && edges < rays.len() / 50, "{judged} {mirrored} {edges}");
        assert!(worst_n < 1e-4 && worst_g < 1e-4, "normals: {worst_n} {worst_g}");
    }
}

#[test]
fn the_whitted_tracer_on_instances_matches_the_cpu_reference() {
    let (scene, file_settings) = instanced(true);
    let s = with(file_settings, |s| {
        s.size.code((128, 96));
        s.path.code(RenderPath::Raytrace);
    });
    let plan = plan(&scene, &s);
    let (w, h) = (plan.frame.width, plan.frame.height);
    let reference = Whitted::new(&scene, &plan.technique).render(w, h).display(plan.frame.exposure as f64);
    let frames = with_gpu(|ctx| {
        [scene.clone(), instanced(false).0].map(|scene| {
            let (renderer, plan) = common::renderer(ctx, scene, &s);
            renderer.render(&plan.frame).unwrap().ldr
        })
    });
    let mean = flip_mean(&reference, &frames[0], w, h, None);
    let unmirrored = flip_mean(&reference, &frames[1], w, h, None);
    eprintln!(
        "instanced teapots: mean FLIP GPU vs reference {mean:.2e} (bound {}); the mirrored one unmirrored: \
         {unmirrored:.4}",
        common::FLIP_THRESHOLD
    );
    if mean >= common::FLIP_THRESHOLD {
        let out = output_dir();
        write_png(&out.join("raytrace-instances.reference.png"), w, h, &reference);
        write_png(&out.join("raytrace-instances.actual.png"), w, h, &frames[0]);
    }
    assert!(mean < common::FLIP_THRESHOLD, "mean FLIP {mean}: see target/test-output/raytrace-instances.*.png");
    assert!(unmirrored > 10.0 * common::FLIP_THRESHOLD, "the unmirrored instance is not told apart ({unmirrored})");
}
