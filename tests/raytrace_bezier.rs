//! Ray–Bézier patches (lecture section 60, `raytrace::bezier`) on the
//! teapot's 32 patches: every hit lies on its patch (Horner's evaluation,
//! another code path than the traversal's de Casteljau) and agrees with a
//! fine tessellation's brute-force hit to within that tessellation's
//! measured error; rays onto the collapsed edges hit the point they
//! collapse to. The GLSL twin is checked in tests/raytrace_prims.rs.

mod prims;

use glam::DVec3;
use prims::{collapsed_edge_rays, teapot, teapot_rays};
use umbra::geom::bezier::{horner, patch_point};
use umbra::raytrace::bezier::{Patch, Patches};
use umbra::reference::raycast::intersect;

/// The patches' (u, v) grid of n × n cells as triangles, and the
/// tessellation's error: the largest distance of a cell's centre on the
/// patch from its corners' bilinear mean (Horner's evaluation).
fn tessellation(patches: &Patches, n: usize) -> (Vec<Vec<[DVec3; 3]>>, f64) {
    let mut error = 0.0f64;
    let tris = (patches.patches.iter())
        .map(|p| {
            let at = |i: usize, j: usize| patch_point(&p.net, i as f64 / n as f64, j as f64 / n as f64, horner);
            let mut out = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let [a, b, c, d] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                    let centre = patch_point(&p.net, (i as f64 + 0.5) / n as f64, (j as f64 + 0.5) / n as f64, horner);
                    error = error.max((centre - (a + b + c + d) / 4.0).length());
                    out.extend([[a, b, c], [a, c, d]]);
                }
            }
            out
        })
        .collect();
    (tris, error)
}

/// The nearest hit on the tessellation, brute force over the triangles of
/// the patches whose box the ray meets (both sides): t.
/// The nearest hit on the tessellation: t and |cos θ| against its
/// triangle's normal.
fn tessellated_hit(patches: &Patches, tris: &[Vec<[DVec3; 3]>], o: DVec3, d: DVec3) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    for (p, list) in patches.patches.iter().zip(tris) {
        if !umbra::raytrace::slabs::box_hit(p.lo - 1e-3, p.hi + 1e-3, o, d, 0.0, f64::INFINITY) {
            continue;
        }
        for [a, b, c] in list {
            let t = intersect(o, d, *a, *b, *c).or_else(|| intersect(o, d, *a, *c, *b)).map(|h| h.0);
            if let Some(t) = t.filter(|&t| best.is_none_or(|b| t < b.0)) {
                best = Some((t, (*b - *a).cross(*c - *a).normalize().dot(d).abs()));
            }
        }
    }
    best
}

#[test]
fn teapot_hits_lie_on_the_true_patch_and_agree_with_a_fine_tessellation() {
    let patches = teapot();
    let rays = teapot_rays(300);
    const CELLS: usize = 48;
    let (tris, error) = tessellation(&patches, CELLS);
    let size = patches.patches.iter().map(Patch::size).fold(0.0, f64::max);
    let (mut on_patch, mut worst_tess, mut compared, mut grazing, mut hits, mut one_sided) =
        (0.0f64, 0.0f64, 0, 0, 0, 0);
    let mut work = umbra::raytrace::bezier::Work::default();
    for &(o, d) in &rays {
        let (hit, w) = patches.closest_hit(o, d, 0.0, f64::INFINITY);
        (work.popped, work.newton) = (work.popped + w.popped, work.newton + w.newton);
        let tess = tessellated_hit(&patches, &tris, o, d);
        // |cos θ| of whichever surface was hit (the patch's, where both).
        let cos = hit.map(|h| h.normal.dot(d).abs()).or(tess.map(|t| t.1)).unwrap_or(0.0);
        match (hit, tess) {
            (Some(h), Some(t)) => {
                hits += 1;
                let p = &patches.patches[h.patch as usize];
                let on = patch_point(&p.net, h.u, h.v, horner);
                on_patch = on_patch.max((on - (o + d * h.t)).length() / p.size());
                if cos > 0.2 {
                    compared += 1;
                    worst_tess = worst_tess.max((t.0 - h.t).abs() * cos);
                } else {
                    grazing += 1;
                }
            }
            (None, None) => {}
            (h, t) => {
                // A silhouette ray: within the tessellation's error of grazing.
                eprintln!("hit on the patch {h:?}, on the tessellation {t:?}: ray {o:?} {d:?}");
                assert!(cos < 0.2, "only a grazing ray may hit one and miss the other");
                one_sided += 1;
            }
        }
    }
    eprintln!(
        "teapot: {hits} of {} rays hit; worst |p(u,v) − hit| / size {on_patch:.2e} (size {size:.3}); \
         tessellation {CELLS}² cells per patch, its error {error:.2e}; worst |Δt|·cos θ against it {worst_tess:.2e} \
         over {compared} rays ({grazing} grazing left out, {one_sided} hitting one surface alone); {:.1} sub-patches and {:.1} Newton runs per ray",
        rays.len(),
        work.popped as f64 / rays.len() as f64,
        work.newton as f64 / rays.len() as f64
    );
    assert!(hits > rays.len() / 3 && compared > hits * 3 / 4, "the rays exercise too little");
    // A patch test that lost part of the surface would show as rays that
    // hit only the tessellation: at most 1% of the rays may hit one alone.
    assert!(one_sided * 100 <= rays.len(), "{one_sided} of {} rays hit one surface alone", rays.len());
    assert!(on_patch < 1e-5, "a hit off its patch by {on_patch:.2e} of its size");
    assert!(
        worst_tess <= 2.0 * error,
        "the tessellation disagrees by {worst_tess:.2e}, beyond twice its error {error:.2e}"
    );
}

#[test]
fn rays_onto_collapsed_patch_edges_hit_the_point_they_collapse_to() {
    let patches = teapot();
    for (o, d, t) in collapsed_edge_rays() {
        let (hit, work) = patches.closest_hit(o, d, 0.0, f64::INFINITY);
        let h = hit.unwrap_or_else(|| panic!("ray {o:?} {d:?} missed"));
        let p = &patches.patches[h.patch as usize];
        let off = (patch_point(&p.net, h.u, h.v, horner) - (o + d * h.t)).length() / p.size();
        eprintln!("ray {o:?}: t {:.9} (expected about {t:.9}), patch {} at ({:.6}, {:.6}), off the patch {off:.1e}, {} sub-patches, {} Newton runs", h.t, h.patch, h.u, h.v, work.popped, work.newton);
        assert!((h.t - t).abs() < 1e-3 && off < 1e-5);
    }
}
