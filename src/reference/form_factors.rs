//! Form factors on the CPU (lecture section 51.2 and 51.5): closed forms
//! for two parallel, directly opposed rectangles, two perpendicular ones
//! sharing an edge, and a point under a coaxial disc; and the hemicube's
//! row of G for one element by casting a ray through each pixel's centre
//! (Möller–Trumbore against every bake triangle), each pixel giving its
//! weight to the macroelement it sees. The oracle of the GPU's hemicube
//! passes, and checked itself against the closed forms (tests below and
//! tests/radiosity.rs). What it shares with the GPU path is its input: the
//! atlas and the CPU's elements, and the hemicube's pixels as
//! `Hemicube::pixels` derives them from the faces' geometry (the GPU's
//! weights come from its face cameras, `Hemicube::tile_weights`; hemicube.rs
//! checks the two agree); visibility, by rays, is its own.

use crate::radiosity::atlas::Atlas;
use crate::radiosity::elements::{Element, Elements};
use crate::radiosity::hemicube::{Hemicube, Pixel};
use glam::DVec2;
use std::f64::consts::PI;

/// F between two directly opposed, parallel a × b rectangles at distance c.
pub fn parallel_rectangles(a: f64, b: f64, c: f64) -> f64 {
    let (x, y) = (a / c, b / c);
    let (x1, y1) = ((1.0 + x * x).sqrt(), (1.0 + y * y).sqrt());
    2.0 / (PI * x * y)
        * (((1.0 + x * x) * (1.0 + y * y) / (1.0 + x * x + y * y)).sqrt().ln()
            + x * y1 * (x / y1).atan()
            + y * x1 * (y / x1).atan()
            - x * x.atan()
            - y * y.atan())
}

/// F from a w × h rectangle to a w × l one standing on their common edge
/// of length w, at right angles.
pub fn perpendicular_rectangles(w: f64, h: f64, l: f64) -> f64 {
    let (hh, ww) = (h / l, w / l);
    let (h2, w2) = (hh * hh, ww * ww);
    let s = (h2 + w2).sqrt();
    let log = ((1.0 + w2) * (1.0 + h2) / (1.0 + w2 + h2)).ln()
        + w2 * (w2 * (1.0 + w2 + h2) / ((1.0 + w2) * (w2 + h2))).ln()
        + h2 * (h2 * (1.0 + h2 + w2) / ((1.0 + h2) * (h2 + w2))).ln();
    (ww * (1.0 / ww).atan() + hh * (1.0 / hh).atan() - s * (1.0 / s).atan() + log / 4.0) / (PI * ww)
}

/// F from a differential element to a coaxial parallel disc of radius r at
/// height h.
pub fn point_to_disc(r: f64, h: f64) -> f64 {
    r * r / (r * r + h * h)
}

/// Row i of G (n × m) for element `e`: per macroelement, the summed
/// weights of the hemicube's `pixels` (`cube.pixels()`, computed once for
/// every row) whose centre ray sees it first (rays that see nothing, a
/// back face or an unused texel give theirs to nobody), the cube oriented
/// as the GPU's (`Hemicube::element_frame`, from the element's index).
pub fn hemicube_row(
    atlas: &Atlas,
    elements: &Elements,
    e: &Element,
    (cube, pixels): (&Hemicube, &[Pixel]),
) -> Vec<(usize, f64)> {
    let index = elements.texel_element[(e.y * atlas.width + e.x) as usize].expect("an element's texel") as usize;
    let f = cube.element_frame(e.normal, index);
    let origin = e.point + e.normal * 1e-9;
    let mut row: Vec<(usize, f64)> = Vec::new();
    for pixel in pixels {
        let d = (f * pixel.centre).normalize();
        let nearest = (atlas.triangles.iter().enumerate())
            .filter_map(|(k, t)| {
                let [a, b, c] = t.world;
                super::raycast::intersect(origin, d, a, b, c)
                    .map(|(s, u, v)| (s, k, u, v))
                    .or_else(|| super::raycast::intersect(origin, d, a, c, b).map(|(s, v, u)| (s, usize::MAX, u, v)))
            })
            .filter(|h| h.0 > 1e-9)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let Some((_, k, u, v)) = nearest.filter(|h| h.1 != usize::MAX) else { continue };
        let t = &atlas.triangles[k];
        let at: DVec2 = t.lightmap[0] + (t.lightmap[1] - t.lightmap[0]) * u + (t.lightmap[2] - t.lightmap[0]) * v;
        let texel = (at.y.floor() as i64 * atlas.width as i64 + at.x.floor() as i64) as usize;
        let Some(j) = elements.texel_element.get(texel).copied().flatten() else { continue };
        let m = elements.elements[j as usize].macroelement;
        match row.iter_mut().find(|(id, _)| *id == m) {
            Some(entry) => entry.1 += pixel.weight,
            None => row.push((m, pixel.weight)),
        }
    }
    row.sort_by_key(|&(m, _)| m);
    row
}

/// F from the elements `from` to the macroelements `to`:
/// (1/A) Σᵢ Aᵢ Σⱼ Gᵢⱼ / π.
pub fn assembled(atlas: &Atlas, elements: &Elements, cube: &Hemicube, from: &[usize], to: &[usize]) -> f64 {
    let area: f64 = from.iter().map(|&i| elements.elements[i].area).sum();
    let pixels = cube.pixels();
    let sum: f64 = from
        .iter()
        .map(|&i| {
            let e = &elements.elements[i];
            let row = hemicube_row(atlas, elements, e, (cube, &pixels));
            e.area * row.iter().filter(|(m, _)| to.contains(m)).map(|(_, g)| g).sum::<f64>()
        })
        .sum();
    sum / area / PI
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_closed_forms_give_the_textbook_values() {
        assert!((parallel_rectangles(1.0, 1.0, 1.0) - 0.199825).abs() < 1e-6);
        assert!((perpendicular_rectangles(1.0, 1.0, 1.0) - 0.200044).abs() < 1e-6);
        assert!((point_to_disc(1.0, 1.0) - 0.5).abs() < 1e-15);
        // Far apart, parallel plates follow A cos² / (π d²).
        assert!((parallel_rectangles(0.01, 0.01, 1.0) / (1e-4 / PI) - 1.0).abs() < 1e-3);
    }
}
