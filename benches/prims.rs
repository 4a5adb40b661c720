//! Rays per second of issue 18's analytic primitives on the CPU (f64),
//! each against a baseline measured in the same run (these machines are
//! shared and noisy): CSG by interval lists (raytrace::csg) against the
//! point-membership ray caster that is its oracle (reference::csg), on the
//! golden test's solid of five leaves seen by its 128² camera; ray–Bézier
//! hits by subdivision and Newton (raytrace::bezier) against brute-force
//! Möller–Trumbore over a 48²-cells-per-patch tessellation (only the
//! patches whose box the ray meets), on the teapot's 32 patches.
//!
//! Run: `cargo bench --bench prims` (seconds, once built).

use glam::{DMat4, DVec3, DVec4};
use std::time::Instant;
use umbra::geom::bezier::{horner, patch_point};
use umbra::raytrace::bezier::{Patches, Work};
use umbra::raytrace::csg::Solids;
use umbra::reference::csg as oracle;
use umbra::reference::raycast::intersect;

/// Rays per second of `f` over `rays` (the best of three passes), and how
/// many hit.
fn rate(rays: &[(DVec3, DVec3)], f: &dyn Fn(DVec3, DVec3) -> bool) -> (f64, usize) {
    let mut best = f64::INFINITY;
    let mut hits = 0;
    for _ in 0..3 {
        let start = Instant::now();
        hits = rays.iter().filter(|(o, d)| f(*o, *d)).count();
        best = best.min(start.elapsed().as_secs_f64());
    }
    (rays.len() as f64 / best, hits)
}

fn main() {
    println!("{:<34} {:>14} {:>8} {:>8}", "rays on the CPU (f64)", "rays/s", "hits", "ratio");
    let tree = umbra::raytrace::csg::drilled_ball();
    let solids = Solids::new(std::slice::from_ref(&tree)).expect("a valid solid");
    let view = oracle::View { eye: DVec3::new(2.2, 1.6, 2.8), target: DVec3::new(0.0, -0.2, 0.0), fov_y_deg: 40.0 };
    let rays = oracle::primary_rays(&view, 128, 128);
    let (base, base_hits) = rate(&rays, &|o, d| oracle::hit(&tree, o, d, 0.0).is_some());
    let (csg, csg_hits) = rate(&rays, &|o, d| solids.closest_hit(o, d, 0.0, f64::INFINITY).is_some());
    println!("{:<34} {base:>14.0} {base_hits:>8} {:>8.2}", "CSG, point membership (baseline)", 1.0);
    println!("{:<34} {csg:>14.0} {csg_hits:>8} {:>8.2}", "CSG, interval lists", csg / base);

    let y_up = DMat4::from_cols(DVec4::X, DVec4::NEG_Z, DVec4::Y, DVec4::W);
    let patches = Patches::new(&umbra::scene::teapot::patches(), y_up, 0);
    const CELLS: usize = 48;
    let tris: Vec<Vec<[DVec3; 3]>> = (patches.patches.iter())
        .map(|p| {
            let at = |i: usize, j: usize| patch_point(&p.net, i as f64 / CELLS as f64, j as f64 / CELLS as f64, horner);
            (0..CELLS * CELLS)
                .flat_map(|k| {
                    let (i, j) = (k / CELLS, k % CELLS);
                    let [a, b, c, d] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                    [[a, b, c], [a, c, d]]
                })
                .collect()
        })
        .collect();
    let mut state = 60u64;
    let mut unit = || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let rays: Vec<(DVec3, DVec3)> = (0..2000)
        .map(|_| {
            let dir = DVec3::new(unit() - 0.5, unit() - 0.5, unit() - 0.5).normalize();
            let o = DVec3::new(0.0, 1.5, 0.0) + dir * 8.0;
            let target = DVec3::new(unit() * 6.4 - 3.0, unit() * 3.2, unit() * 4.0 - 2.0);
            (o, (target - o).normalize())
        })
        .collect();
    let brute = |o: DVec3, d: DVec3| {
        (patches.patches.iter().zip(&tris)).any(|(p, list)| {
            umbra::raytrace::slabs::box_hit(p.lo, p.hi, o, d, 0.0, f64::INFINITY)
                && list
                    .iter()
                    .any(|[a, b, c]| intersect(o, d, *a, *b, *c).or_else(|| intersect(o, d, *a, *c, *b)).is_some())
        })
    };
    let (base, base_hits) = rate(&rays, &brute);
    let (direct, direct_hits) = rate(&rays, &|o, d| patches.closest_hit(o, d, 0.0, f64::INFINITY).0.is_some());
    let work = rays.iter().fold(Work::default(), |w, (o, d)| {
        let (_, r) = patches.closest_hit(*o, *d, 0.0, f64::INFINITY);
        Work { popped: w.popped + r.popped, newton: w.newton + r.newton }
    });
    println!("{:<34} {base:>14.0} {base_hits:>8} {:>8.2}", "teapot, 48² tessellation (baseline)", 1.0);
    println!("{:<34} {direct:>14.0} {direct_hits:>8} {:>8.2}", "teapot, Bézier patches", direct / base);
    println!(
        "Bézier: {:.1} sub-patches and {:.1} Newton runs per ray",
        work.popped as f64 / rays.len() as f64,
        work.newton as f64 / rays.len() as f64
    );
}
