//! Rays per second through the two-level BVH (lecture sections 62 and 63;
//! `raytrace::bvh`, shaders/raytrace/bvh.glsl) on four scenes: the
//! Cornell box (36 triangles, 8 objects), the teapot (7,292 triangles),
//! the courtyard (5,026 triangles, 17 instances of 6 meshes) and seven
//! teapots sharing one mesh (assets/teapots.toml: one mirrored, one
//! squashed; 16,140 triangles, 8 instances of 2 meshes). Three kinds
//! of ray per scene, from the scene's camera at SIZE:
//! - primary: one a pixel through the pinhole camera (closest hit);
//! - shadow: from each primary hit toward the scene's first light (any
//!   hit, ending at a point light);
//! - bounce: from each primary hit in a cosine-distributed direction about
//!   the face's normal on the ray's side (closest hit).
//!
//! The GPU figure is the query pass's GPU time (raytrace/query.comp on
//! lavapipe, the median of RUNS after a warm-up); the baseline is the CPU
//! f32 traversal (`traverse.rs`, the same algorithm, one thread, the median
//! of RUNS) on the same rays in the same run, so the table's ratios hold
//! on a noisy shared machine. Per ray, the CPU traversal's counters: nodes visited, boxes
//! tested, triangles tested, instances entered.
//!
//! The second table is the two-level BVH against the one-level one over
//! the same world triangles (`scene_bvh::flattened`): build time, the
//! BVH's bytes on the GPU (`Bvh::gpu_buffers`: nodes, triangles,
//! instances) and rays per second on both sides.
//!
//! Run: `cargo bench --bench raytrace` (about a minute on two cores).

mod common;

use common::median;
use glam::DVec3;
use std::hint::black_box;
use std::time::Instant;
use umbra::raytrace::bvh::Bvh;
use umbra::raytrace::query::{Queries, Query, Ray};
use umbra::raytrace::scene_bvh;
use umbra::raytrace::traverse::Stats;
use umbra::reference::raycast::{pinhole_ray, world_triangles};
use umbra::scene::{LightKind, Scene};
use umbra::test_random::Lcg;
use umbra::vk::{Context, ContextOptions};

const SIZE: (u32, u32) = (256, 192);
const RUNS: usize = 5;

/// The primary, shadow and bounce rays of `scene`.
fn rays(scene: &Scene, bvh: &Bvh) -> [(&'static str, Queries, Vec<Ray>); 3] {
    let (w, h) = SIZE;
    let primary: Vec<Ray> = (0..w * h)
        .map(|k| {
            let (o, d) = pinhole_ray(&scene.camera, w, h, k % w, k / w);
            Ray { o: o.as_vec3(), d: d.as_vec3(), t_max: f32::MAX }
        })
        .collect();
    let world = world_triangles(scene);
    let (lo, hi) =
        world.iter().flat_map(|t| t.v).fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| (l.min(p), h.max(p)));
    let offset = (1e-4 * lo.distance(hi)) as f32;
    let light = scene.lights.first().expect("the bench's scenes have lights");
    let mut random = Lcg(1);
    let (mut shadow, mut bounce) = (Vec::new(), Vec::new());
    for r in &primary {
        let Some(hit) = bvh.closest_hit(r.o, r.d, r.t_max) else { continue };
        let v = world[hit.triangle as usize].v;
        let mut n = (v[1] - v[0]).cross(v[2] - v[0]).normalize().as_vec3();
        if n.dot(r.d) > 0.0 {
            n = -n;
        }
        let p = r.o + r.d * hit.t + n * offset;
        shadow.push(match light.kind {
            LightKind::Directional { direction } => Ray { o: p, d: -direction.normalize(), t_max: f32::MAX },
            _ => {
                let to = light.position - p;
                Ray { o: p, d: to.normalize(), t_max: to.length() }
            }
        });
        // Cosine-distributed about n (Malley: a disc point lifted).
        let (a, b) = (random.unit() as f32 * std::f32::consts::TAU, random.unit() as f32);
        let (t1, t2) = n.any_orthonormal_pair();
        let d = t1 * a.cos() * b.sqrt() + t2 * a.sin() * b.sqrt() + n * (1.0 - b).sqrt();
        bounce.push(Ray { o: p, d, t_max: f32::MAX });
    }
    [("primary", Queries::Closest, primary), ("shadow", Queries::Any, shadow), ("bounce", Queries::Closest, bounce)]
}

/// CPU rays per second (one thread, the median of RUNS) and the
/// traversal's counters.
fn cpu(bvh: &Bvh, rays: &[Ray], queries: Queries) -> (f64, Stats) {
    let mut stats = Stats::default();
    let seconds = median(
        (0..RUNS)
            .map(|_| {
                stats = Stats::default();
                let start = Instant::now();
                for r in rays {
                    match queries {
                        Queries::Any => black_box(bvh.any_hit_counted(r.o, r.d, r.t_max, &mut stats) as u32),
                        _ => {
                            black_box(bvh.closest_hit_counted(r.o, r.d, r.t_max, &mut stats).map_or(0, |h| h.triangle))
                        }
                    };
                }
                start.elapsed().as_secs_f64()
            })
            .collect(),
    );
    (rays.len() as f64 / seconds, stats)
}

/// GPU rays per second (the query pass's GPU time).
fn gpu(ctx: &std::sync::Arc<Context>, bvh: &Bvh, rays: &[Ray], queries: Queries) -> f64 {
    let query = Query::new(ctx, bvh).expect("the BVH on the GPU");
    query.run(rays, queries).expect("warm-up");
    let ms = median((0..RUNS).map(|_| query.run(rays, queries).expect("query").1).collect());
    rays.len() as f64 / (ms * 1e-3)
}

/// The build's milliseconds (median of RUNS) and the BVH.
fn timed_build(build: impl Fn() -> Bvh) -> (f64, Bvh) {
    let ms = median(
        (0..RUNS)
            .map(|_| {
                let start = Instant::now();
                black_box(build());
                start.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    );
    (ms, build())
}

fn load(name: &str) -> Scene {
    if let Some(s) = Scene::builtin(name) {
        return s;
    }
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(name);
    umbra::settings::file::load(&path).unwrap_or_else(|e| panic!("{e}")).0
}

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    let scenes = ["cornell", "teapot.toml", "courtyard.toml", "teapots.toml"].map(|n| (n, load(n)));
    println!(
        "BVH rays on {} ({}x{} primary rays), Mrays/s, GPU median of {RUNS}; CPU one thread",
        ctx.info.name, SIZE.0, SIZE.1
    );
    println!(
        "{:<15} {:<8} {:>6} {:>8} {:>9} {:>9} {:>7} {:>6} {:>6} {:>6} {:>6}",
        "scene", "rays", "count", "build ms", "CPU", "GPU", "GPU/CPU", "nodes", "boxes", "tris", "insts"
    );
    let mut two_vs_one = Vec::new();
    for (name, scene) in &scenes {
        let (build_ms, bvh) = timed_build(|| scene_bvh::of_scene(scene, |_| true));
        let (flat_ms, flat) = timed_build(|| scene_bvh::flattened(scene, |_| true));
        for (kind, queries, rays) in rays(scene, &bvh) {
            let (cpu_rate, stats) = cpu(&bvh, &rays, queries);
            let gpu_rate = gpu(&ctx, &bvh, &rays, queries);
            let [nodes, boxes, tris, insts] = stats.per_ray();
            println!(
                "{name:<15} {kind:<8} {:>6} {build_ms:>8.2} {:>9.3} {:>9.3} {:>7.2} {nodes:>6.1} {boxes:>6.1} {tris:>6.1} {insts:>6.2}",
                rays.len(),
                cpu_rate / 1e6,
                gpu_rate / 1e6,
                gpu_rate / cpu_rate
            );
            let (flat_cpu, flat_stats) = cpu(&flat, &rays, queries);
            let flat_gpu = gpu(&ctx, &flat, &rays, queries);
            two_vs_one.push((
                name,
                kind,
                [build_ms, flat_ms],
                [&bvh, &flat].map(|b| b.gpu_buffers().iter().map(|(_, bytes)| bytes.len()).sum::<usize>() / 1024),
                [cpu_rate, flat_cpu],
                [gpu_rate, flat_gpu],
                [stats, flat_stats],
            ));
        }
    }
    println!("\ntwo-level (TLAS over instances, BLAS per mesh) against one level over the world triangles, Mrays/s");
    println!(
        "{:<15} {:<8} {:>9} {:>9} {:>7} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "scene",
        "rays",
        "build 2",
        "build 1",
        "KiB 2",
        "KiB 1",
        "CPU 2",
        "CPU 1",
        "GPU 2",
        "GPU 1",
        "GPU 2/1",
        "boxes 2/1"
    );
    for (name, kind, build, kib, cpu, gpu, stats) in two_vs_one {
        let boxes = stats.map(|s| s.per_ray()[1]);
        println!(
            "{name:<15} {kind:<8} {:>9.2} {:>9.2} {:>7} {:>7} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9.2} {:>9.2}",
            build[0],
            build[1],
            kib[0],
            kib[1],
            cpu[0] / 1e6,
            cpu[1] / 1e6,
            gpu[0] / 1e6,
            gpu[1] / 1e6,
            gpu[0] / gpu[1],
            boxes[0] / boxes[1]
        );
    }
}
