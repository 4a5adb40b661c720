//! The two-level BVH (lecture sections 62 and 63; `raytrace::bvh`,
//! shaders/raytrace/bvh.glsl) on every asset: every scene file of assets/
//! and every glTF file there loaded directly, plus the built-in Cornell
//! box. For each, seeded random rays (from anywhere in the scene's box,
//! toward a random triangle or a random point, with t_max unbounded or
//! not) go through the GPU query harness (raytrace/query.comp, validation
//! on) and the CPU f32 traversal, and both are judged against the
//! brute-force f64 Möller–Trumbore loop over the scene's world triangles
//! (`reference::raycast::world_triangles`, both faces):
//! - the same hit or miss, t within 1e-4 relative (plus f32's rounding
//!   amplified by a grazing angle: 1e-6 of the distances over the cosine
//!   with the triangle's plane), the hit point from the
//!   reported weights on the ray, and the same front face;
//! - ties: a different triangle is accepted when brute force hits it too
//!   at a t within 1e-4 relative of the nearest (shared edges, coincident
//!   faces);
//! - rays within f32 rounding of an edge (a barycentric weight below 1e-4
//!   on the brute force's or the BVH's hit) or of t_max may go either way
//!   and are counted, not judged; they must stay under 2% of the rays;
//! - any hit (the GPU's bvh_any_hit, the CPU's `any_hit`) is brute force's
//!   hit-or-miss.
//!
//! The GPU's traversal counters (raytrace/query_stats.comp: bvh.glsl with
//! BVH_STATS) summed over a scene's rays are the CPU twin's within 0.1%
//! (the same algorithm in f32, so a box test could round the other way;
//! measured on lavapipe: identical on every asset).
//!
//! It prints, per scene, the triangles, instances, BLASes, build time (*
//! of the test's unoptimised build; benches/raytrace.rs times the
//! optimised one) and the CPU traversal's statistics per random ray (nodes
//! visited, boxes tested, triangles tested, instances entered).

mod common;

use glam::{DVec3, Mat4, Vec3};
use rayon::prelude::*;
use std::path::Path;
use std::time::Instant;
use umbra::raytrace::query::{Answer, Queries, Query, Ray};
use umbra::raytrace::scene_bvh;
use umbra::raytrace::traverse::{Hit, Stats};
use umbra::reference::raycast::intersect;
use umbra::scene::Scene;
use umbra::test_random::Lcg;

const RAYS: usize = 600;
/// Relative agreement of t, and the weight below which a hit is within
/// rounding of an edge.
const T_TOLERANCE: f64 = 1e-4;
const EDGE: f64 = 1e-4;

/// The nearest brute-force hit: (t, triangle, front, smallest weight).
type Brute = Option<(f64, u32, bool, f64)>;

fn brute(tris: &[[DVec3; 3]], o: DVec3, d: DVec3, t_max: f64) -> Brute {
    let mut best: Brute = None;
    for (i, &[a, b, c]) in tris.iter().enumerate() {
        let front = intersect(o, d, a, b, c).map(|h| (h, true));
        let hit = front.or_else(|| intersect(o, d, a, c, b).map(|(t, v, u)| ((t, u, v), false)));
        if let Some(((t, u, v), front)) = hit {
            if t < t_max && best.is_none_or(|b| t < b.0) {
                best = Some((t, i as u32, front, u.min(v).min(1.0 - u - v)));
            }
        }
    }
    best
}

/// Every asset scene: (name, scene).
fn scenes() -> Vec<(String, Scene)> {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let mut files: Vec<_> = (std::fs::read_dir(&assets).unwrap().flatten().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    for dir in std::fs::read_dir(&assets).unwrap().flatten().map(|e| e.path()) {
        files.extend([dir.join("scene.gltf")].into_iter().filter(|p| p.exists()));
    }
    files.extend([assets.join("animated_cube.gltf")]);
    files.sort();
    let mut out = vec![("cornell (built-in)".to_string(), Scene::builtin("cornell").unwrap())];
    for f in files {
        let (scene, _) = umbra::settings::file::open(&f, |_| {}).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        out.push((f.strip_prefix(&assets).unwrap().display().to_string(), scene));
    }
    out
}

/// f32's rounding of t on a ray meeting `tri` at a grazing angle: a few
/// ulps of the distances involved over the cosine with the plane.
fn grazing(tri: &[DVec3; 3], o: DVec3, d: DVec3) -> f64 {
    let n = (tri[1] - tri[0]).cross(tri[2] - tri[0]).normalize();
    let scale = (o - tri[0]).length() + (tri[1] - tri[0]).length() + (tri[2] - tri[0]).length();
    1e-6 * scale / n.dot(d).abs().max(1e-6)
}

/// Judges one traversal's answer against brute force: None when judged
/// right, Some(()) when within rounding of an edge; panics otherwise.
fn judge(what: &str, world: &[[DVec3; 3]], ray: &Ray, expected: Brute, closest: Option<Hit>, any: bool) -> Option<()> {
    let (o, d, t_max) = (ray.o.as_dvec3(), ray.d.as_dvec3(), ray.t_max as f64);
    let near_edge = |h: Option<Hit>| h.is_some_and(|h| (h.u.min(h.v).min(1.0 - h.u - h.v) as f64) < EDGE);
    let near_end = |t: f64| (t_max - t).abs() < T_TOLERANCE * t_max;
    if expected.is_some_and(|e| e.3 < EDGE || near_end(e.0)) || near_edge(closest) {
        return Some(());
    }
    assert_eq!(any, expected.is_some(), "{what}: any hit, brute force {expected:?}");
    match (expected, closest) {
        (None, None) => {}
        (Some((t, i, front, _)), Some(h)) => {
            let close = |a: f64| (a - t).abs() <= T_TOLERANCE * t.max(1e-3) + grazing(&world[i as usize], o, d);
            assert!(close(h.t as f64), "{what}: t {} vs {t} (triangles {} and {i})", h.t, h.triangle);
            if h.triangle == i {
                assert_eq!(h.front, front, "{what}: front face of triangle {i}");
            } else {
                let other = brute(&world[h.triangle as usize..][..1], o, d, t_max);
                assert!(
                    other.is_some_and(|x| close(x.0)),
                    "{what}: triangle {} at {other:?} for {i} at {t}",
                    h.triangle
                );
            }
            let [a, b, c] = world[h.triangle as usize];
            let at = a * (1.0 - h.u - h.v) as f64 + b * h.u as f64 + c * h.v as f64;
            let miss = (at - (o + d * h.t as f64)).length();
            assert!(miss < 1e-4 * (1.0 + h.t as f64), "{what}: the weights' point is {miss} off the ray");
        }
        (e, c) => panic!("{what}: brute force {e:?}, BVH {c:?}"),
    }
    None
}

#[test]
fn gpu_and_cpu_closest_and_any_hits_are_brute_force_on_every_asset() {
    let scenes = scenes();
    assert!(scenes.len() >= 18, "{} scenes", scenes.len());
    let mut random = Lcg(18);
    let mut worst_count = 0.0f64;
    common::with_gpu(|ctx| {
        eprintln!(
            "{:<26} {:>6} {:>5} {:>5} {:>8} {:>6} {:>6} {:>6} {:>6} {:>5} {:>5}",
            "scene", "tris", "inst", "blas", "build ms*", "nodes", "boxes", "tris", "insts", "hits", "edges"
        );
        for (name, scene) in &scenes {
            let world: Vec<[DVec3; 3]> =
                umbra::reference::raycast::world_triangles(scene).iter().map(|t| t.v).collect();
            let start = Instant::now();
            let bvh = scene_bvh::of_scene(scene, |_| true);
            let build_ms = start.elapsed().as_secs_f64() * 1e3;
            let (tlas_depth, blas_depth) = bvh.depths();
            assert!(tlas_depth < umbra::raytrace::bvh::MAX_DEPTH && blas_depth < umbra::raytrace::bvh::MAX_DEPTH);
            let (lo, hi) =
                world.iter().flatten().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), &p| (l.min(p), h.max(p)));
            // A box a tenth larger, so that some rays start outside.
            let (lo, size) = (lo - (hi - lo) * 0.05, (hi - lo) * 1.1);
            let rays: Vec<Ray> = (0..RAYS)
                .map(|r| {
                    let mut point = || lo + DVec3::new(random.unit(), random.unit(), random.unit()) * size;
                    let o = point();
                    let target = if r % 3 == 0 {
                        point()
                    } else {
                        world[(random.unit() * world.len() as f64) as usize].iter().sum::<DVec3>() / 3.0
                    };
                    let t_max = if r % 2 == 0 { f32::MAX } else { (random.unit() * size.length()) as f32 };
                    Ray { o: o.as_vec3(), d: (target - o).normalize().as_vec3(), t_max }
                })
                .collect();
            let (gpu, _) = Query::counting(ctx, &bvh).and_then(|q| q.run(&rays, Queries::Both)).unwrap();
            let (mut hits, mut edges, mut stats, mut any_stats) = (0, 0, Stats::default(), Stats::default());
            let expected: Vec<Brute> =
                rays.par_iter().map(|r| brute(&world, r.o.as_dvec3(), r.d.as_dvec3(), r.t_max as f64)).collect();
            for (r, ((ray, gpu), &expected)) in rays.iter().zip(&gpu).zip(&expected).enumerate() {
                let cpu = Answer {
                    closest: bvh.closest_hit_counted(ray.o, ray.d, ray.t_max, &mut stats),
                    any: bvh.any_hit_counted(ray.o, ray.d, ray.t_max, &mut any_stats),
                    counts: [0; 4],
                };
                let judged = [("CPU", cpu), ("GPU", *gpu)]
                    .map(|(by, a)| judge(&format!("{name}, ray {r}, {by}"), &world, ray, expected, a.closest, a.any));
                if judged.iter().any(Option::is_some) {
                    edges += 1;
                } else if expected.is_some() {
                    hits += 1;
                }
            }
            // The GPU's counters (closest and any hit) are the CPU twin's.
            let cpu_counts = [stats, any_stats].map(|s| [s.nodes, s.boxes, s.triangles, s.instances]);
            for (k, (closest, any)) in cpu_counts[0].iter().zip(cpu_counts[1]).enumerate() {
                let on_gpu: u64 = gpu.iter().map(|a| a.counts[k] as u64).sum();
                let on_cpu = closest + any;
                let off = on_gpu.abs_diff(on_cpu) as f64 / on_cpu.max(1) as f64;
                worst_count = worst_count.max(off);
                assert!(off <= 1e-3, "{name}: counter {k}: GPU {on_gpu}, CPU {on_cpu}");
            }
            let [nodes, boxes, tris, instances] = stats.per_ray();
            eprintln!(
                "{name:<26} {:>6} {:>5} {:>5} {build_ms:>8.1} {nodes:>6.1} {boxes:>6.1} {tris:>6.1} {instances:>6.2} {hits:>5} {edges:>5}",
                world.len(),
                bvh.instances.len(),
                bvh.blases
            );
            assert!(hits > RAYS / 3 && edges < RAYS / 50, "{name}: {hits} hits, {edges} within rounding of an edge");
        }
    });
    eprintln!("the GPU's traversal counters against the CPU's: worst relative difference {worst_count:.2e}");
}

#[test]
fn four_placed_teapots_one_mirrored_are_brute_force_on_the_gpu_and_the_cpu() {
    // One mesh placed four times, turned, scaled, one mirrored (its world
    // triangles list vertices 2 and 3 swapped): one BLAS, four instances.
    let (mut scene, _) = common::asset("teapot.toml");
    let teapot = scene.objects[0].clone();
    scene.objects = (0..4)
        .map(|k| {
            let mut o = teapot.clone();
            let mirror = if k == 3 { Vec3::new(-1.0, 1.0, 1.0) } else { Vec3::ONE };
            o.transform = Mat4::from_translation(Vec3::new(k as f32 * 1.5 - 2.0, 0.1 * k as f32, 0.0))
                * Mat4::from_rotation_y(k as f32)
                * Mat4::from_scale(mirror * (0.6 + 0.2 * k as f32));
            o
        })
        .collect();
    let bvh = scene_bvh::of_scene(&scene, |_| true);
    assert_eq!((bvh.instances.len(), bvh.blases), (4, 1));
    let world: Vec<[DVec3; 3]> = umbra::reference::raycast::world_triangles(&scene).iter().map(|t| t.v).collect();
    let mut random = Lcg(7);
    let rays: Vec<Ray> = (0..600)
        .map(|_| {
            let o = DVec3::new(random.unit() * 8.0 - 4.0, random.unit() * 3.0 - 1.0, random.unit() * 4.0 + 1.0);
            let target = world[(random.unit() * world.len() as f64) as usize].iter().sum::<DVec3>() / 3.0;
            Ray { o: o.as_vec3(), d: (target - o).normalize().as_vec3(), t_max: f32::MAX }
        })
        .collect();
    let gpu = common::with_gpu(|ctx| Query::new(ctx, &bvh).and_then(|q| q.run(&rays, Queries::Both)).unwrap().0);
    let (mut mirrored, mut edges, mut stats) = (0, 0, Stats::default());
    for (r, (ray, g)) in rays.iter().zip(&gpu).enumerate() {
        let expected = brute(&world, ray.o.as_dvec3(), ray.d.as_dvec3(), f64::MAX);
        let cpu = bvh.closest_hit_counted(ray.o, ray.d, ray.t_max, &mut stats);
        let gpu_edge = judge(&format!("ray {r}, GPU"), &world, ray, expected, g.closest, g.any);
        let cpu_edge =
            judge(&format!("ray {r}, CPU"), &world, ray, expected, cpu, bvh.any_hit(ray.o, ray.d, ray.t_max));
        if gpu_edge.or(cpu_edge).is_some() {
            edges += 1;
        } else if g.closest.is_some_and(|h| h.triangle as usize >= 3 * world.len() / 4) {
            mirrored += 1;
        }
    }
    let [nodes, boxes, tris, instances] = stats.per_ray();
    eprintln!(
        "4 teapots: {mirrored} of {} rays judged on the mirrored one, {edges} near edges; per ray {nodes:.1} nodes, \
         {boxes:.1} boxes, {tris:.1} triangles, {instances:.2} instances",
        rays.len()
    );
    assert!(mirrored > 60 && edges < 12 && instances >= 1.0);
}
