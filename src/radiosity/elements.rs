//! Elements and macroelements (lecture sections 51.3 and 51.4): every
//! lightmap texel that a triangle's image covers is clipped against each
//! covering triangle of its chart (Sutherland–Hodgman); a texel covered by
//! less than `MIN_COVER` of its square is unused; otherwise it is an
//! element, its area the world area of the covered part, its collocation
//! point the preimage of the centroid of its largest piece, and its
//! reflectance and emission the material's, textures included, averaged
//! over 4 × 4 samples of that piece (the lecture lets texture filtering
//! average them). Charts are joined by shared vertices alone, without the
//! lecture's test that their projections do not overlap: a chart that
//! folds over itself shares texels (its smaller pieces lose theirs). Elements are
//! numbered in texel order (i = w y + x), and a texel table gives each
//! used texel its element.
//!
//! Macroelements: each chart's rectangle is cut into `macro_size` ×
//! `macro_size` checkerboard cells; the elements of one chart's cell make
//! one macroelement, numbered densely in order of (chart, cell): here on
//! the CPU, in `macroelements.rs` on the GPU as the lecture does. The matrix
//! A (m × n) averages a vector over each macroelement's elements weighted
//! by their areas: each column has one entry.
//!
//! This is the CPU form of the lecture's GPU preprocessing, and the oracle
//! for it (`coverage.rs`, `macroelements.rs`, which the bake runs). Oracle
//! here: the tests below (element areas sum to the scene's area, every
//! collocation point lies on its triangle, A's rows sum to 1).

use super::atlas::Atlas;
use crate::geom::polygon::{area, bounds, centroid, clip, texel};
use crate::scene::Scene;
use glam::{DVec2, DVec3};

/// The least part of a texel's square a used texel's triangles cover.
pub const MIN_COVER: f64 = 1e-3;

#[derive(Debug, Clone, Copy)]
pub struct Element {
    pub x: u32,
    pub y: u32,
    /// The triangle (index into `Atlas::triangles`) of its largest piece.
    pub triangle: usize,
    /// The collocation point and the triangle's unit normal.
    pub point: DVec3,
    pub normal: DVec3,
    /// World area of the covered part, m².
    pub area: f64,
    /// The diffuse reflectance c (ρ = c/π), RGB.
    pub reflectance: DVec3,
    pub emission: DVec3,
    pub macroelement: usize,
}

#[derive(Debug, Clone)]
pub struct Elements {
    pub elements: Vec<Element>,
    /// Per texel (w y + x), its element, or None.
    pub texel_element: Vec<Option<u32>>,
    /// The number of macroelements, m.
    pub macroelements: usize,
}

/// What one texel accumulates: its covered area (in texels), and its
/// largest piece (area, triangle, centroid, the piece itself).
#[derive(Clone, Default)]
struct Coverage {
    covered: f64,
    world_area: f64,
    best: Option<(f64, usize, DVec2, Vec<DVec2>)>,
}

/// The elements of `atlas`, with macroelement cells of `macro_size` texels
/// (at least 1), numbered on the CPU.
pub fn elements(scene: &Scene, atlas: &Atlas, macro_size: u32) -> Elements {
    let mut e = texel_elements(scene, atlas);
    number_macroelements(atlas, &mut e, macro_size);
    e
}

/// The elements of `atlas`, their macroelements not yet numbered (all 0,
/// and m = 0): `number_macroelements` or `macroelements::on_gpu` do that.
pub fn texel_elements(scene: &Scene, atlas: &Atlas) -> Elements {
    let (w, h) = (atlas.width as usize, atlas.height as usize);
    let mut cover = vec![Coverage::default(); w * h];
    for (i, t) in atlas.triangles.iter().enumerate() {
        let tri = t.lightmap_ccw();
        let lightmap_area = area(&tri);
        if lightmap_area <= 0.0 {
            continue;
        }
        let to_world = t.area() / lightmap_area;
        let (lo, hi) = bounds(&tri);
        let (lo, hi) = (lo.floor(), hi.ceil());
        for y in (lo.y.max(0.0) as usize)..(hi.y as usize).min(h) {
            for x in (lo.x.max(0.0) as usize)..(hi.x as usize).min(w) {
                let piece = clip(&texel(x as f64, y as f64), &tri);
                if piece.len() < 3 {
                    continue;
                }
                let a = area(&piece);
                if a <= 0.0 {
                    continue;
                }
                let c = &mut cover[y * w + x];
                c.covered += a;
                c.world_area += a * to_world;
                if c.best.as_ref().is_none_or(|b| a > b.0) {
                    c.best = Some((a, i, centroid(&piece), piece));
                }
            }
        }
    }
    let mut out = Vec::new();
    let mut texel_element = vec![None; w * h];
    for (k, c) in cover.into_iter().enumerate() {
        let Some((_, triangle, centre, piece)) = c.best.filter(|_| c.covered >= MIN_COVER) else { continue };
        let (x, y) = ((k % w) as u32, (k / w) as u32);
        let point = atlas.triangles[triangle].preimage(centre);
        texel_element[k] = Some(out.len() as u32);
        out.push(element(scene, atlas, (x, y), triangle, (point, c.world_area), &piece));
    }
    Elements { elements: out, texel_element, macroelements: 0 }
}

/// Number the macroelements on the CPU: the elements of one chart's cell
/// (`macro_size` texels a side, at least 1) make one, numbered densely in
/// order of (chart, cell x, cell y). The oracle of `macroelements::on_gpu`.
pub fn number_macroelements(atlas: &Atlas, e: &mut Elements, macro_size: u32) {
    let macro_size = macro_size.max(1);
    let mut cells: Vec<((usize, u32, u32), usize)> = (e.elements.iter().enumerate())
        .map(|(k, x)| {
            let c = atlas.triangles[x.triangle].chart;
            let chart = &atlas.charts[c];
            ((c, (x.x - chart.x) / macro_size, (x.y - chart.y) / macro_size), k)
        })
        .collect();
    cells.sort();
    let mut macroelements = 0;
    for (k, &(cell, element)) in cells.iter().enumerate() {
        if k > 0 && cells[k - 1].0 != cell {
            macroelements += 1;
        }
        e.elements[element].macroelement = macroelements;
    }
    e.macroelements = if cells.is_empty() { 0 } else { macroelements + 1 };
}

/// The element of texel (x, y), its largest piece `piece` of `triangle`
/// (lightmap coordinates), its collocation point and world area: its
/// reflectance and emission averaged over the piece.
pub fn element(
    scene: &Scene,
    atlas: &Atlas,
    (x, y): (u32, u32),
    triangle: usize,
    (point, area): (DVec3, f64),
    piece: &[DVec2],
) -> Element {
    let t = &atlas.triangles[triangle];
    let m = &scene.objects[t.object].material;
    let uvs = sample_uvs(t, piece);
    Element {
        x,
        y,
        triangle,
        point,
        normal: t.normal,
        area,
        reflectance: mean_over(&uvs, &|uv| diffuse_colour(scene, m, uv)),
        emission: mean_over(&uvs, &|uv| emission(scene, m, uv)),
        macroelement: 0,
    }
}

/// The texture coordinates of the 4 × 4 points of the texel's piece that
/// lie in it (its centroid's when none does), where the lecture's filtered
/// texture read would sample.
fn sample_uvs(t: &super::atlas::BakeTriangle, piece: &[DVec2]) -> Vec<DVec2> {
    let (lo, hi) = bounds(piece);
    let inside =
        |p: DVec2| (0..piece.len()).all(|i| (piece[(i + 1) % piece.len()] - piece[i]).perp_dot(p - piece[i]) >= 0.0);
    let uvs: Vec<DVec2> = (0..16)
        .map(|k| lo + (hi - lo) * DVec2::new((k % 4) as f64 + 0.5, (k / 4) as f64 + 0.5) / 4.0)
        .filter(|&p| inside(p))
        .map(|p| t.uv_at(p))
        .collect();
    if uvs.is_empty() {
        vec![t.uv_at(centroid(piece))]
    } else {
        uvs
    }
}

/// The mean of `f` over `uvs` (at least one).
fn mean_over(uvs: &[DVec2], f: &dyn Fn(DVec2) -> DVec3) -> DVec3 {
    uvs.iter().map(|&uv| f(uv)).sum::<DVec3>() / uvs.len() as f64
}

/// A texture slot at uv (white when empty), as the renderer reads it.
fn slot(scene: &Scene, texture: Option<usize>, uv: DVec2, srgb: bool) -> glam::DVec4 {
    texture.map_or(glam::DVec4::ONE, |i| crate::reference::texture::sample(&scene.textures[i], uv, srgb))
}

/// The diffuse colour c = base × (1 − metallic), textures included
/// (vertex colours are not: the bake reads only texture coordinates).
fn diffuse_colour(scene: &Scene, m: &crate::scene::Material, uv: DVec2) -> DVec3 {
    let base = m.albedo.as_dvec3() * slot(scene, m.base_color_texture, uv, true).truncate();
    base * (1.0 - m.metallic as f64 * slot(scene, m.metallic_roughness_texture, uv, false).z)
}

/// The emitted radiance, the emissive texture included.
fn emission(scene: &Scene, m: &crate::scene::Material, uv: DVec2) -> DVec3 {
    m.emission.as_dvec3() * slot(scene, m.emissive_texture, uv, true).truncate()
}

impl Elements {
    /// The matrix A (m × n) as, per element, its macroelement and its
    /// weight: its area over the macroelement's.
    pub fn averaging(&self) -> Vec<(usize, f64)> {
        let mut totals = vec![0.0; self.macroelements];
        for e in &self.elements {
            totals[e.macroelement] += e.area;
        }
        self.elements.iter().map(|e| (e.macroelement, e.area / totals[e.macroelement])).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cornell_elements_cover_its_area_lie_on_their_triangles_and_average_to_one() {
        let scene = crate::scene::cornell::cornell_box();
        let atlas = crate::radiosity::atlas::build(&scene, 0.02).unwrap();
        let e = elements(&scene, &atlas, 4);
        let total = atlas.area();
        let covered: f64 = e.elements.iter().map(|x| x.area).sum();
        println!(
            "{} elements, {} macroelements, area {covered:.6} of {total:.6} m²",
            e.elements.len(),
            e.macroelements
        );
        // Texels covered by less than MIN_COVER drop out: a sliver of area.
        assert!((covered - total).abs() < 1e-3 * total, "{covered} vs {total}");
        for x in &e.elements {
            let t = &atlas.triangles[x.triangle];
            // On the triangle's plane, inside it.
            let [a, b, c] = t.world;
            assert!((x.point - a).dot(t.normal).abs() < 1e-9);
            let inside =
                [(a, b), (b, c), (c, a)].iter().all(|&(p, q)| (q - p).cross(x.point - p).dot(t.normal) >= -1e-9);
            assert!(inside, "a collocation point off its triangle");
            assert_eq!(
                e.texel_element[(x.y * atlas.width + x.x) as usize].map(|i| &e.elements[i as usize].point),
                Some(&x.point)
            );
        }
        let mut rows = vec![0.0; e.macroelements];
        for (m, w) in e.averaging() {
            rows[m] += w;
        }
        assert!(rows.iter().all(|r| (r - 1.0).abs() < 1e-12), "a row of A does not sum to 1");
        assert!(e.macroelements * 4 < e.elements.len() && e.macroelements > 18);
    }
}
