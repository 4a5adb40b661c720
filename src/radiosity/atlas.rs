//! Charts and the lightmap (lecture section 51.3, the CPU preprocessing):
//! triangles are classified by the axis among ±e₁, ±e₂, ±e₃ nearest to
//! their normal; within a class, triangles sharing a vertex are joined by
//! union–find into charts; each chart is projected onto the plane normal to
//! its axis at `texel` metres per texel, its convex hull (Graham) turned to
//! its minimum-area bounding rectangle, width ≥ height; the rectangles,
//! with a gutter of `GUTTER` texels on every side so that filtering never
//! mixes charts, are packed by the binary-tree merge (`geom::packing`), and
//! each triangle vertex gets its lightmap position.
//!
//! Oracle: the tests below (every triangle inside its chart's rectangle, no
//! two charts' rectangles overlapping, lightmap areas equal to world areas
//! over texel², the Cornell box's walls one chart each).

use super::BakeError;
use crate::geom::hull::{graham, min_area_rectangle};
use crate::geom::packing::pack;
use crate::geom::union_find::UnionFind;
use crate::scene::Scene;
use glam::{DVec2, DVec3};
use std::collections::HashMap;

/// Texels of border around each chart.
pub const GUTTER: u32 = 2;
/// The largest lightmap side: its emission target is 4× that, 16384, the
/// largest image lavapipe makes.
pub const MAX_SIDE: u32 = 4096;

/// A scene triangle as the bake sees it.
#[derive(Debug, Clone, Copy)]
pub struct BakeTriangle {
    pub object: usize,
    /// Its index among the object's mesh triangles.
    pub index: usize,
    /// World positions, counter-clockwise seen from the front.
    pub world: [DVec3; 3],
    /// The unit geometric normal.
    pub normal: DVec3,
    /// Lightmap positions of the vertices, in texels (continuous: texel
    /// (x, y) is the square [x, x + 1] × [y, y + 1]).
    pub lightmap: [DVec2; 3],
    /// The mesh's texture coordinates (zero without).
    pub uv: [DVec2; 3],
    pub chart: usize,
}

impl BakeTriangle {
    pub fn area(&self) -> f64 {
        (self.world[1] - self.world[0]).cross(self.world[2] - self.world[0]).length() / 2.0
    }

    /// The barycentric weights (of the second and third vertex) of
    /// lightmap position `p`.
    pub fn barycentric(&self, p: DVec2) -> (f64, f64) {
        let [a, b, c] = self.lightmap;
        let det = (b - a).perp_dot(c - a);
        ((p - a).perp_dot(c - a) / det, (b - a).perp_dot(p - a) / det)
    }

    /// The world point at lightmap position `p` (the affine preimage).
    pub fn preimage(&self, p: DVec2) -> DVec3 {
        let (u, v) = self.barycentric(p);
        self.world[0] + (self.world[1] - self.world[0]) * u + (self.world[2] - self.world[0]) * v
    }

    /// The texture coordinates at lightmap position `p`.
    pub fn uv_at(&self, p: DVec2) -> DVec2 {
        let (u, v) = self.barycentric(p);
        self.uv[0] + (self.uv[1] - self.uv[0]) * u + (self.uv[2] - self.uv[0]) * v
    }

    /// The order of its vertices that runs counter-clockwise in the lightmap.
    pub fn ccw_order(&self) -> [usize; 3] {
        let [a, b, c] = self.lightmap;
        if (b - a).perp_dot(c - a) >= 0.0 {
            [0, 1, 2]
        } else {
            [0, 2, 1]
        }
    }

    /// The lightmap triangle, counter-clockwise.
    pub fn lightmap_ccw(&self) -> [DVec2; 3] {
        self.ccw_order().map(|k| self.lightmap[k])
    }
}

/// A chart: its triangles, the axis class (0..6: +x, −x, +y, −y, +z, −z)
/// and its rectangle in the lightmap, gutter included.
#[derive(Debug, Clone)]
pub struct Chart {
    pub class: usize,
    pub triangles: Vec<usize>,
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, Clone)]
pub struct Atlas {
    pub width: u32,
    pub height: u32,
    /// Metres per texel.
    pub texel: f64,
    pub triangles: Vec<BakeTriangle>,
    pub charts: Vec<Chart>,
}

impl Atlas {
    /// The world area of its triangles, m².
    pub fn area(&self) -> f64 {
        self.triangles.iter().map(|t| t.area()).sum()
    }
}

/// The axis class of a normal: the largest of n·(±eₖ).
pub fn axis_class(n: DVec3) -> usize {
    let dots = [n.x, -n.x, n.y, -n.y, n.z, -n.z];
    (0..6).max_by(|&a, &b| dots[a].total_cmp(&dots[b])).expect("six")
}

/// The two coordinates a class's plane keeps, as (u, v).
fn plane_coordinates(class: usize, p: DVec3) -> DVec2 {
    match class / 2 {
        0 => DVec2::new(p.z, p.y),
        1 => DVec2::new(p.x, p.z),
        _ => DVec2::new(p.x, p.y),
    }
}

/// Chart and pack the scene's triangles at `texel` metres per texel.
pub fn build(scene: &Scene, texel: f64) -> Result<Atlas, BakeError> {
    let refuse = |message: String| BakeError::Scene { scene: scene.name.clone(), message };
    if !(texel.is_finite() && texel > 0.0) {
        return Err(refuse(format!("texel size {texel} must be a positive number of metres")));
    }
    let mut triangles = Vec::new();
    for (object, o) in scene.objects.iter().enumerate() {
        let world: Vec<DVec3> = o.world_positions().map(|p| p.as_dvec3()).collect();
        let uv = |k: usize| o.mesh.uvs.get(k).map_or(DVec2::ZERO, |u| u.as_dvec2());
        for (index, t) in world.chunks_exact(3).enumerate() {
            let normal = (t[1] - t[0]).cross(t[2] - t[0]);
            if normal.length() < 1e-12 {
                continue; // degenerate: no area to light
            }
            let normal = normal.normalize();
            triangles.push(BakeTriangle {
                object,
                index,
                world: [t[0], t[1], t[2]],
                normal,
                lightmap: [DVec2::ZERO; 3],
                uv: [0, 1, 2].map(|k| uv(3 * index + k)),
                chart: 0,
            });
        }
    }
    // Triangles of one class sharing a vertex (positions to a micrometre).
    let key = |class: usize, p: DVec3| {
        let q = (p * 1e6).round();
        (class, q.x as i64, q.y as i64, q.z as i64)
    };
    let classes: Vec<usize> = triangles.iter().map(|t| axis_class(t.normal)).collect();
    let mut sets = UnionFind::new(triangles.len());
    let mut first_at: HashMap<(usize, i64, i64, i64), usize> = HashMap::new();
    for (i, t) in triangles.iter().enumerate() {
        for p in t.world {
            let other = *first_at.entry(key(classes[i], p)).or_insert(i);
            sets.union(i, other);
        }
    }
    let components = sets.components();
    let count = components.iter().max().map_or(0, |m| m + 1);
    let mut charts: Vec<Chart> =
        (0..count).map(|_| Chart { class: 0, triangles: Vec::new(), x: 0, y: 0, width: 0, height: 0 }).collect();
    for (i, &c) in components.iter().enumerate() {
        charts[c].class = classes[i];
        charts[c].triangles.push(i);
        triangles[i].chart = c;
    }
    // Each chart in its own rectangle frame, in texels.
    let mut local: Vec<Vec<[DVec2; 3]>> = Vec::with_capacity(charts.len());
    let mut sizes = Vec::with_capacity(charts.len());
    for chart in &charts {
        let projected: Vec<[DVec2; 3]> = (chart.triangles.iter())
            .map(|&i| triangles[i].world.map(|p| plane_coordinates(chart.class, p) / texel))
            .collect();
        let points: Vec<DVec2> = projected.iter().flatten().copied().collect();
        let rect = min_area_rectangle(&graham(&points));
        let too_big = rect.size.max_element() + 2.0 * GUTTER as f64 > MAX_SIDE as f64;
        if too_big {
            return Err(refuse(format!(
                "a chart of {} triangles is {:.0} texels wide at {texel} m per texel: use a larger texel size",
                chart.triangles.len(),
                rect.size.x
            )));
        }
        local.push(projected.iter().map(|t| t.map(|p| rect.to_frame(p))).collect());
        let side = |x: f64| (x.ceil() as u32).max(1) + 2 * GUTTER;
        sizes.push((side(rect.size.x), side(rect.size.y)));
    }
    let packing = pack(&sizes);
    if packing.width > MAX_SIDE || packing.height > MAX_SIDE {
        return Err(refuse(format!(
            "the lightmap would be {}x{} texels (at most {MAX_SIDE} a side): use a larger texel size",
            packing.width, packing.height
        )));
    }
    for (c, chart) in charts.iter_mut().enumerate() {
        let place = packing.placements[c];
        let (w, h) = sizes[c];
        (chart.x, chart.y) = (place.x, place.y);
        (chart.width, chart.height) = if place.transposed { (h, w) } else { (w, h) };
        let gutter = DVec2::splat(GUTTER as f64);
        for (k, &i) in chart.triangles.iter().enumerate() {
            triangles[i].lightmap = local[c][k].map(|q| {
                let q = q + gutter;
                let q = if place.transposed { DVec2::new(q.y, q.x) } else { q };
                q + DVec2::new(place.x as f64, place.y as f64)
            });
        }
    }
    Ok(Atlas { width: packing.width, height: packing.height, texel, triangles, charts })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::polygon::area;

    #[test]
    fn the_cornell_box_charts_pack_without_overlap_and_keep_areas() {
        let scene = crate::scene::cornell::cornell_box();
        let texel = 0.02;
        let atlas = build(&scene, texel).unwrap();
        println!(
            "{} triangles in {} charts, lightmap {}x{}",
            atlas.triangles.len(),
            atlas.charts.len(),
            atlas.width,
            atlas.height
        );
        for t in &atlas.triangles {
            let c = &atlas.charts[t.chart];
            // Lightmap area = world area / texel² (the projection is along
            // the axis: the area shrinks by the normal's component).
            let axis = [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z][c.class];
            let expected = t.area() * t.normal.dot(axis).abs() / (texel * texel);
            assert!((area(&t.lightmap).abs() - expected).abs() < 1e-6 * expected.max(1.0));
            for p in t.lightmap {
                let inside = |v: f64, lo: u32, size: u32| {
                    v >= (lo + GUTTER) as f64 - 1e-6 && v <= (lo + size - GUTTER) as f64 + 1e-6
                };
                assert!(inside(p.x, c.x, c.width) && inside(p.y, c.y, c.height), "{p} outside {c:?}");
            }
            // The preimage of a vertex's lightmap position is the vertex.
            assert!((t.preimage(t.lightmap[1]) - t.world[1]).length() < 1e-9);
        }
        for (i, a) in atlas.charts.iter().enumerate() {
            for b in &atlas.charts[i + 1..] {
                let apart =
                    a.x + a.width <= b.x || b.x + b.width <= a.x || a.y + a.height <= b.y || b.y + b.height <= a.y;
                assert!(apart, "charts overlap");
            }
        }
        // The five walls, the light and the blocks' faces: each flat face one chart.
        assert!(atlas.charts.len() >= 6 + 10 && atlas.charts.len() <= 24, "{} charts", atlas.charts.len());
    }

    #[test]
    fn a_bad_texel_size_is_refused_by_name() {
        let scene = crate::scene::cornell::cornell_box();
        for texel in [0.0, -1.0, f64::NAN] {
            let err = build(&scene, texel).unwrap_err().to_string();
            assert!(err.contains("cornell") && err.contains("texel size"), "{err}");
        }
        let err = build(&scene, 1e-5).unwrap_err().to_string();
        assert!(err.contains("larger texel size"), "{err}");
    }
}
