//! Chart seams of the baked lightmap on curved surfaces (issue 17 item 3;
//! lecture section 51.3's charts, 51.6's lightmap): where two charts meet
//! on one smooth surface (the teapot, whose charts change where its
//! normal's nearest axis does; the courtyard's columns), the irradiance
//! read through the lightmap on either side of the shared edge must agree,
//! so that the render shows no discontinuity there.
//!
//! The oracle is continuity itself: at points along every edge that two
//! triangles of different charts share, the bilinear lookup of each side
//! (`reference::texture::linear`, the GPU sampler's filter, not the
//! renderer's code) through its own lightmap positions. The jump is
//! measured against the field's own variation over one texel inside the
//! charts beside the seam (the lookup one texel in from the edge), which
//! is the least a lightmap of this texel can resolve.

mod common;

use glam::{DVec2, DVec3};
use umbra::radiosity::atlas::Atlas;
use umbra::radiosity::atlas::BakeTriangle;
use umbra::radiosity::bake::{bake, lightmap, BakeOptions, Lightmap};
use umbra::scene::Scene;

fn luminance(e: DVec3) -> f64 {
    0.2126 * e.x + 0.7152 * e.y + 0.0722 * e.z
}

/// The lightmap's bilinear lookup at `p` (texels).
fn lookup(map: &Lightmap, p: DVec2) -> f64 {
    let (w, h) = (map.width as i64, map.height as i64);
    luminance(umbra::reference::texture::linear(p, |x, y| {
        let t = map.texels[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize];
        DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64)
    }))
}

/// A vertex's key: its world position on a 1 µm grid.
fn key(p: DVec3) -> [i64; 3] {
    (p * 1e6).round().as_i64vec3().to_array()
}

/// Per seam sample: (the jump across it, the variation over a texel inside
/// the two charts beside it), both relative to the mean luminance there.
fn seam_samples(scene: &Scene, atlas: &Atlas, map: &Lightmap) -> Vec<(f64, f64)> {
    let tris = &atlas.triangles;
    // Every triangle's edges as (object, lower key, higher key, triangle,
    // its corner at the lower key, at the higher), sorted: an edge two
    // triangles share is two neighbours.
    let mut edges = Vec::new();
    for (t, tri) in tris.iter().enumerate() {
        for i in 0..3 {
            let j = (i + 1) % 3;
            let (a, c) = (key(tri.world[i]), key(tri.world[j]));
            edges.push(if a <= c { (tri.object, a, c, t, i, j) } else { (tri.object, c, a, t, j, i) });
        }
    }
    edges.sort_unstable();
    let shared = edges.windows(2).filter(|w| (w[0].0, w[0].1, w[0].2) == (w[1].0, w[1].1, w[1].2));
    // One texel from the edge point toward the triangle's lightmap centroid.
    let inward = |tri: &BakeTriangle, p: DVec2| {
        let centre = (tri.lightmap[0] + tri.lightmap[1] + tri.lightmap[2]) / 3.0;
        p + (centre - p).normalize_or_zero()
    };
    let mut samples = Vec::new();
    for pair in shared {
        let ((.., ta, ia, ja), (.., tb, ib, jb)) = (pair[0], pair[1]);
        let (a, c) = (&tris[ta], &tris[tb]);
        // Smooth: the two triangles' vertex normals agree at both ends.
        let normal = |t: &BakeTriangle, k: usize| scene.objects[t.object].mesh.normals[3 * t.index + k];
        let smooth = normal(a, ia).dot(normal(c, ib)) > 0.999 && normal(a, ja).dot(normal(c, jb)) > 0.999;
        if a.chart == c.chart || !smooth {
            continue;
        }
        // Points the stitch does not fit (it takes (k + ½)/count, count ≥ 3).
        for s in [0.13, 0.37, 0.71, 0.93] {
            let pa = a.lightmap[ia].lerp(a.lightmap[ja], s);
            let pb = c.lightmap[ib].lerp(c.lightmap[jb], s);
            let (ea, eb) = (lookup(map, pa), lookup(map, pb));
            let mean = (ea + eb) / 2.0;
            if mean <= 0.0 {
                continue;
            }
            let within = ((ea - lookup(map, inward(a, pa))).abs() + (eb - lookup(map, inward(c, pb))).abs()) / 2.0;
            samples.push(((ea - eb).abs() / mean, within / mean));
        }
    }
    samples
}

fn mean(v: impl Iterator<Item = f64> + Clone) -> f64 {
    v.clone().sum::<f64>() / v.count().max(1) as f64
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q) as usize]
}

/// The seams' mean jump and 95th percentile, and the mean variation over
/// a texel beside them.
fn seams(scene: &Scene, atlas: &Atlas, map: &Lightmap) -> (usize, f64, f64, f64) {
    let samples = seam_samples(scene, atlas, map);
    let jump = mean(samples.iter().map(|s| s.0));
    let p95 = percentile(samples.iter().map(|s| s.0).collect(), 0.95);
    (samples.len(), jump, p95, mean(samples.iter().map(|s| s.1)))
}

#[test]
fn the_lightmap_is_continuous_across_chart_seams_on_curved_surfaces() {
    for (name, texel) in [("teapot.toml", 0.04), ("courtyard.toml", 0.12)] {
        let (scene, _) = common::asset(name);
        let options = BakeOptions { texel, resolution: 12, ..Default::default() };
        let b = common::with_gpu(|ctx| bake(ctx, &scene, &options, &mut |_, _| {}).unwrap());
        // The same bake unstitched: the GPU's texels are this CPU
        // lightmap's (tests/radiosity.rs).
        let unstitched = lightmap(&b.atlas, &b.elements, &b.solution.irradiance, &options);
        let (count, jump, p95, within) = seams(&scene, &b.atlas, &b.lightmap);
        let (_, jump0, p95_0, within0) = seams(&scene, &b.atlas, &unstitched);
        println!(
            "{name} at {texel} m, {} charts, {count} seam points: jump mean {:.2}% (95th percentile {:.2}%) unstitched, {:.2}% ({:.2}%) stitched; one texel inside the charts {:.2}% unstitched, {:.2}% stitched",
            b.atlas.charts.len(),
            100.0 * jump0,
            100.0 * p95_0,
            100.0 * jump,
            100.0 * p95,
            100.0 * within0,
            100.0 * within
        );
        assert!(count > 50, "{name}: {count} seam points");
        // Unstitched, a seam is a line: its jump passes the texel's own
        // variation. Stitched, it is well within it.
        assert!(jump0 > within0, "{name}: unstitched seams would be invisible, and the test could not fail");
        assert!(jump < 0.1 * within && p95 < 0.03, "{name}: stitched seams jump {jump} (95th percentile {p95})");
        assert!(within < 1.25 * within0, "{name}: the stitch roughened the charts beside the seams");
    }
}
