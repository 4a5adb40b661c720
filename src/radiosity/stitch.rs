//! Seam stitching of the lightmap (issue 17 item 3): where two charts meet
//! on one smooth surface (lecture section 51.3 cuts charts where the
//! normal's nearest axis changes, so a curved surface such as the teapot
//! is cut across its smooth parts), each side's bilinear lookup reads its
//! own chart's texels, and the two estimates of the same irradiance differ
//! by their discretisation errors: a visible line in the render. The
//! lecture's lightmap (section 51.6) has no remedy; this is the
//! least-squares stitch of production lightmappers (I. Castaño, "Lightmap
//! parameterization", The Witness blog, 2010).
//!
//! Seams are the mesh edges two triangles of one object share (the same
//! world endpoints) in different charts, where the mesh is smooth: both
//! triangles' vertex normals agree at both endpoints (a crease, such as
//! the Cornell box's corners, keeps its two sides apart). Along each, at
//! about two points a texel of its length, the two sides' lookups are the
//! GPU sampler's bilinear filter (texel centres at half-integers, clamped
//! to the edge) through each triangle's lightmap positions. The texels
//! those lookups touch are moved the least that makes them agree: per
//! colour channel, t minimises Σ_seam (lookup_a − lookup_b)² + λ Σ (t − t₀)²,
//! solved by conjugate gradients on (JᵀJ + λI) t = λ t₀ (λ = `WEIGHT`);
//! every other texel keeps its value.
//!
//! Oracle: tests/radiosity_seams.rs (the jump across the seams of the
//! teapot and the courtyard, stitched and not, against the variation over
//! a texel inside the charts, through `reference::texture::linear`) and
//! the tests below (a seam's two sides agree after the stitch, texels no
//! lookup touches keep their values, the Cornell box's creases are no
//! seams).

use super::atlas::{Atlas, BakeTriangle};
use crate::scene::Scene;
use glam::{DVec2, DVec3};
use std::collections::{BTreeMap, HashMap};

/// λ: how strongly a texel keeps its baked value against the seams'
/// agreement (a mismatch mode of JᵀJ's eigenvalue σ² is kept λ/(λ + σ²)).
pub const WEIGHT: f64 = 1e-3;
/// Vertex normals closer than this (cosine) make an edge smooth.
const SMOOTH: f32 = 0.999;
const MAX_ITERATIONS: usize = 2000;

/// A bilinear lookup: four texels (w y + x) and their weights.
type Footprint = [(usize, f64); 4];

/// One point of a seam: each side's lookup.
#[derive(Debug, Clone, Copy)]
pub struct SeamPoint {
    pub sides: [Footprint; 2],
}

/// The bilinear footprint at `p` (texels) of a `width` × `height` map.
fn footprint(p: DVec2, width: u32, height: u32) -> Footprint {
    let p = p - 0.5;
    let base = p.floor();
    let f = p - base;
    let at = |dx: i64, dy: i64| {
        let x = (base.x as i64 + dx).clamp(0, width as i64 - 1) as usize;
        let y = (base.y as i64 + dy).clamp(0, height as i64 - 1) as usize;
        y * width as usize + x
    };
    [
        (at(0, 0), (1.0 - f.x) * (1.0 - f.y)),
        (at(1, 0), f.x * (1.0 - f.y)),
        (at(0, 1), (1.0 - f.x) * f.y),
        (at(1, 1), f.x * f.y),
    ]
}

/// A vertex's key: its world position on a 1 µm grid.
fn key(p: DVec3) -> [i64; 3] {
    (p * 1e6).round().as_i64vec3().to_array()
}

/// The vertex normal of corner `k` of `t` (the mesh's, object space).
fn corner_normal(scene: &Scene, t: &BakeTriangle, k: usize) -> Option<glam::Vec3> {
    scene.objects[t.object].mesh.normals.get(3 * t.index + k).copied()
}

/// An edge: its object and its endpoints' keys, the lower first.
type EdgeKey = (usize, [[i64; 3]; 2]);

/// The points along every smooth seam of `atlas`.
pub fn seam_points(scene: &Scene, atlas: &Atlas) -> Vec<SeamPoint> {
    let tris = &atlas.triangles;
    // (object, endpoints by key) → the triangles with that edge, each with
    // its corners at the lower and the higher key.
    // Ordered, so that the points (and the solve's sums) are the same every
    // bake.
    let mut edges: BTreeMap<EdgeKey, Vec<(usize, [usize; 2])>> = BTreeMap::new();
    for (t, tri) in tris.iter().enumerate() {
        for i in 0..3 {
            let j = (i + 1) % 3;
            let (a, b) = (key(tri.world[i]), key(tri.world[j]));
            let (ends, corners) = if a <= b { ([a, b], [i, j]) } else { ([b, a], [j, i]) };
            edges.entry((tri.object, ends)).or_default().push((t, corners));
        }
    }
    let mut points = Vec::new();
    for sides in edges.values() {
        let [(a, ca), (b, cb)] = sides[..] else { continue };
        let (ta, tb) = (&tris[a], &tris[b]);
        let smooth = (0..2).all(|e| match (corner_normal(scene, ta, ca[e]), corner_normal(scene, tb, cb[e])) {
            (Some(na), Some(nb)) => na.dot(nb) >= SMOOTH,
            _ => false,
        });
        if ta.chart == tb.chart || !smooth {
            continue;
        }
        let ends = |t: &BakeTriangle, c: [usize; 2]| (t.lightmap[c[0]], t.lightmap[c[1]]);
        let ((a0, a1), (b0, b1)) = (ends(ta, ca), ends(tb, cb));
        let count = (2.0 * a0.distance(a1).max(b0.distance(b1))).ceil().max(3.0) as usize;
        for k in 0..count {
            let s = (k as f64 + 0.5) / count as f64;
            let (w, h) = (atlas.width, atlas.height);
            points.push(SeamPoint { sides: [footprint(a0.lerp(a1, s), w, h), footprint(b0.lerp(b1, s), w, h)] });
        }
    }
    points
}

/// The seam's mismatch at a point: side a's lookup less side b's.
fn mismatch(point: &SeamPoint, value: impl Fn(usize) -> DVec3) -> DVec3 {
    let side = |f: &Footprint| f.iter().map(|&(t, w)| value(t) * w).sum::<DVec3>();
    side(&point.sides[0]) - side(&point.sides[1])
}

/// Stitch `texels` (RGBA, w y + x) along `points`; returns how many texels
/// moved.
pub fn stitch(texels: &mut [[f32; 4]], points: &[SeamPoint]) -> usize {
    // The texels the lookups touch, numbered densely.
    let mut index: HashMap<usize, usize> = HashMap::new();
    for f in points.iter().flat_map(|p| p.sides.iter().flatten()) {
        let next = index.len();
        index.entry(f.0).or_insert(next);
    }
    let mut texel_of = vec![0; index.len()];
    index.iter().for_each(|(&t, &i)| texel_of[i] = t);
    let t0: Vec<DVec3> =
        texel_of.iter().map(|&t| DVec3::from_array(texels[t].map(f64::from)[..3].try_into().unwrap())).collect();
    // The points in the dense numbering.
    let dense: Vec<SeamPoint> =
        (points.iter()).map(|p| SeamPoint { sides: p.sides.map(|f| f.map(|(t, w)| (index[&t], w))) }).collect();
    // x ↦ (JᵀJ + λI) x.
    let apply = |x: &[DVec3]| -> Vec<DVec3> {
        let mut y: Vec<DVec3> = x.iter().map(|&v| v * WEIGHT).collect();
        for p in &dense {
            let r = mismatch(p, |i| x[i]);
            for (side, sign) in p.sides.iter().zip([1.0, -1.0]) {
                for &(i, w) in side {
                    y[i] += r * (w * sign);
                }
            }
        }
        y
    };
    // Jacobi's preconditioner: the diagonal λ + Σ w².
    let mut diagonal = vec![WEIGHT; texel_of.len()];
    for p in &dense {
        for side in &p.sides {
            // A texel twice in one footprint (clamped at the map's edge)
            // has the sum of its weights.
            for (k, &(i, _)) in side.iter().enumerate() {
                if side[..k].iter().all(|&(j, _)| j != i) {
                    let w: f64 = side.iter().filter(|&&(j, _)| j == i).map(|&(_, w)| w).sum();
                    diagonal[i] += w * w;
                }
            }
        }
    }
    let dot = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(x, y)| *x * *y).sum::<DVec3>();
    let precondition = |r: &[DVec3]| -> Vec<DVec3> { r.iter().zip(&diagonal).map(|(&r, &d)| r / d).collect() };
    // Preconditioned conjugate gradients per channel (the three share J),
    // from x = t₀, until the residual is a millionth of the first one's.
    let mut x = t0.clone();
    let ax = apply(&x);
    let mut r: Vec<DVec3> = t0.iter().zip(&ax).map(|(&t, &a)| t * WEIGHT - a).collect();
    let mut z = precondition(&r);
    let mut p = z.clone();
    let mut rz = dot(&r, &z);
    let floor = dot(&r, &r) * 1e-12;
    for _ in 0..MAX_ITERATIONS {
        if dot(&r, &r).cmple(floor).all() {
            break;
        }
        let ap = apply(&p);
        let pap = dot(&p, &ap);
        let alpha = DVec3::select(pap.cmpgt(DVec3::ZERO), rz / pap, DVec3::ZERO);
        x.iter_mut().zip(&p).for_each(|(x, &p)| *x += alpha * p);
        r.iter_mut().zip(&ap).for_each(|(r, &a)| *r -= alpha * a);
        z = precondition(&r);
        let next = dot(&r, &z);
        let beta = DVec3::select(rz.cmpgt(DVec3::ZERO), next / rz, DVec3::ZERO);
        p.iter_mut().zip(&z).for_each(|(p, &z)| *p = z + beta * *p);
        rz = next;
    }
    for (i, &t) in texel_of.iter().enumerate() {
        let v = x[i].max(DVec3::ZERO);
        texels[t] = [v.x as f32, v.y as f32, v.z as f32, texels[t][3]];
    }
    texel_of.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_seams_two_sides_agree_after_the_stitch_and_untouched_texels_keep_their_values() {
        // A 6×1 map: texels 0–1 are one chart's, 3–4 the other's, 2 and 5
        // nobody's; the seam reads 0–1 at 1.5 (their midpoint) on one side
        // and 3–4 at 4.0 on the other.
        let mut texels = [
            [1.0, 2.0, 0.5, 1.0],
            [3.0, 2.0, 0.5, 1.0],
            [9.0; 4],
            [2.0, 1.0, 0.5, 1.0],
            [2.0, 1.0, 0.5, 1.0],
            [7.0; 4],
        ];
        let point = SeamPoint { sides: [footprint(DVec2::new(1.0, 0.5), 6, 1), footprint(DVec2::new(4.0, 0.5), 6, 1)] };
        let before = mismatch(&point, |t| DVec3::from_array(texels[t].map(f64::from)[..3].try_into().unwrap()));
        assert_eq!(before, DVec3::new(0.0, 1.0, 0.0));
        assert_eq!(stitch(&mut texels, &[point]), 4);
        let after = mismatch(&point, |t| DVec3::from_array(texels[t].map(f64::from)[..3].try_into().unwrap()));
        // λ/(λ + σ²) of the mismatch is left, σ² = Σ w² = 4 × (½)².
        let kept = WEIGHT / (WEIGHT + 1.0);
        assert!((after.y - kept).abs() < 1e-4 * kept, "{after}");
        assert_eq!((after.x, after.z), (0.0, 0.0));
        assert_eq!((texels[2], texels[5]), ([9.0; 4], [7.0; 4]));
        assert!(texels.iter().all(|t| t[3] != 0.0));
    }

    #[test]
    fn the_cornell_boxs_creases_are_no_seams_and_the_teapots_smooth_charts_meet_in_seams() {
        let cornell = crate::scene::cornell::cornell_box();
        let atlas = crate::radiosity::atlas::build(&cornell, 0.05).unwrap();
        assert!(seam_points(&cornell, &atlas).is_empty());
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/teapot.toml");
        let teapot = crate::settings::file::load(&path).unwrap().0;
        let atlas = crate::radiosity::atlas::build(&teapot, 0.05).unwrap();
        assert!(seam_points(&teapot, &atlas).len() > 100);
    }
}
