//! Marching cubes and marching tetrahedra on a [`Grid`] (lecture sections
//! 67–68), the CPU twin of src/render/implicit.rs, step for step:
//! 1. every grid edge (`kinds` per corner: `id = kinds · corner + kind`)
//!    whose ends lie on opposite sides gets a vertex, numbered in edge-id
//!    order (a prefix sum of the crossing flags), placed by linear
//!    interpolation `p = p_a + s_a / (s_a − s_b) · (p_b − p_a)`, with the
//!    normal interpolated alike between the samples' central-difference
//!    gradients. Cells sharing an edge share its vertex: no cracks.
//! 2. every cell, in index order (x fastest), looks its case up in the
//!    method's table and emits its triangles' vertex indices.
//!
//! Oracle: the tests below: on a sampled sphere, closed meshes whose area
//! and volume converge at second order to 4πr² and 4/3 πr³ (a table is
//! printed), normals against the sphere's; on random fields with saddles
//! on shared faces, meshes without an open edge.

use super::table::{table, KIND_STEPS};
use super::{Grid, Method};
use glam::DVec3;

/// An indexed triangle mesh, counter-clockwise seen from outside.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Surface {
    pub positions: Vec<DVec3>,
    /// Unit normals, outward.
    pub normals: Vec<DVec3>,
    pub indices: Vec<u32>,
}

impl Surface {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Three positions and three normals per triangle, as f32: what a
    /// renderer's unindexed mesh holds.
    pub fn triangle_soup(&self) -> (Vec<glam::Vec3>, Vec<glam::Vec3>) {
        let corners = self.indices.iter().map(|&i| i as usize);
        (
            corners.clone().map(|i| self.positions[i].as_vec3()).collect(),
            corners.map(|i| self.normals[i].as_vec3()).collect(),
        )
    }

    fn triangles(&self) -> impl Iterator<Item = [DVec3; 3]> + '_ {
        self.indices.chunks_exact(3).map(|t| [0, 1, 2].map(|k| self.positions[t[k] as usize]))
    }

    pub fn area(&self) -> f64 {
        self.triangles().map(|[a, b, c]| 0.5 * (b - a).cross(c - a).length()).sum()
    }

    /// The enclosed volume by the divergence theorem (for a closed mesh).
    pub fn volume(&self) -> f64 {
        self.triangles().map(|[a, b, c]| a.dot(b.cross(c)) / 6.0).sum()
    }
}

/// Where edge `kind` of corner `at` ends, if inside the grid.
fn edge_end(grid: &Grid, at: [usize; 3], kind: usize) -> Option<[usize; 3]> {
    let end: [usize; 3] = std::array::from_fn(|a| at[a] + KIND_STEPS[kind][a]);
    (0..3).all(|a| end[a] <= grid.cells[a]).then_some(end)
}

/// Polygonise `grid`'s level set (its samples' zero) by `method`.
pub fn polygonise(grid: &Grid, method: Method) -> Surface {
    let kinds = method.kinds();
    let [px, py, pz] = grid.points();
    let position = |p: [usize; 3]| grid.min + grid.spacing * DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
    let mut surface = Surface::default();
    let mut vertex_of = vec![u32::MAX; kinds * px * py * pz];
    for k in 0..pz {
        for j in 0..py {
            for i in 0..px {
                let a = [i, j, k];
                let sa = f64::from(grid.values[grid.index(a)]);
                for kind in 0..kinds {
                    let Some(b) = edge_end(grid, a, kind) else { continue };
                    let sb = f64::from(grid.values[grid.index(b)]);
                    if (sa < 0.0) == (sb < 0.0) {
                        continue;
                    }
                    let t = sa / (sa - sb);
                    vertex_of[kinds * grid.index(a) + kind] = surface.positions.len() as u32;
                    surface.positions.push(position(a).lerp(position(b), t));
                    surface.normals.push(grid.gradient(a).lerp(grid.gradient(b), t).normalize_or_zero());
                }
            }
        }
    }
    let cases = table(method);
    let [cx, cy, cz] = grid.cells;
    for k in 0..cz {
        for j in 0..cy {
            for i in 0..cx {
                let corner = |c: u8| [i + usize::from(c & 1), j + usize::from(c >> 1 & 1), k + usize::from(c >> 2 & 1)];
                let case = (0..8u8).filter(|&c| grid.values[grid.index(corner(c))] < 0.0).fold(0, |m, c| m | 1 << c);
                for &code in cases.cases[case].iter().flatten() {
                    let id = kinds * grid.index(corner(code / 8)) + usize::from(code % 8);
                    debug_assert_ne!(vertex_of[id], u32::MAX, "a case's edge without a sign change");
                    surface.indices.push(vertex_of[id]);
                }
            }
        }
    }
    surface
}

#[cfg(test)]
mod tests {
    use super::super::field::{Combine, Field, Primitive, Sdf};
    use super::*;
    use std::collections::HashMap;

    /// Directed edges without their reverse, and edges used more than once
    /// per direction, over the index lists.
    fn open_and_repeated_edges(s: &Surface) -> (usize, usize) {
        let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
        for t in s.indices.chunks_exact(3) {
            for e in 0..3 {
                *directed.entry((t[e], t[(e + 1) % 3])).or_default() += 1;
            }
        }
        let open = directed.keys().filter(|&&(a, b)| !directed.contains_key(&(b, a))).count();
        let repeated = directed.values().filter(|&&n| n > 1).count();
        (open, repeated)
    }

    fn sphere(r: f64) -> Field {
        let centre = DVec3::new(0.013, -0.021, 0.007);
        Field::Sdf(Sdf {
            shapes: vec![Primitive::Sphere { centre, radius: r }],
            combine: Combine::Union,
            subtract: vec![],
        })
    }

    fn sphere_grid(n: usize) -> Grid {
        Grid::sample(&sphere(0.8), 0.0, DVec3::splat(-1.0), DVec3::splat(1.0), [n; 3])
    }

    #[test]
    fn sphere_meshes_are_closed_with_outward_normals() {
        for method in [Method::Cubes, Method::Tetrahedra] {
            let s = polygonise(&sphere_grid(12), method);
            assert_eq!(open_and_repeated_edges(&s), (0, 0), "{method:?}");
            let centre = DVec3::new(0.013, -0.021, 0.007);
            for (p, n) in s.positions.iter().zip(&s.normals) {
                assert!(((*p - centre).length() - 0.8).abs() < 0.02, "{method:?}: {p} off the sphere");
                assert!(n.dot((*p - centre).normalize()) > 0.99, "{method:?}: normal {n} at {p}");
            }
            for t in s.indices.chunks_exact(3) {
                let [a, b, c] = [0, 1, 2].map(|k| s.positions[t[k] as usize]);
                let facing = (b - a).cross(c - a).dot(a - centre);
                assert!(facing > 0.0, "{method:?}: triangle {t:?} faces inward");
            }
        }
    }

    /// Area and volume against 4πr² and 4/3 πr³ as the grid refines: the
    /// errors fall as h² (observed order from each halving of h).
    #[test]
    fn sphere_area_and_volume_converge_at_second_order() {
        let r = 0.8;
        let (area, volume) = (4.0 * std::f64::consts::PI * r * r, 4.0 / 3.0 * std::f64::consts::PI * r.powi(3));
        for method in [Method::Cubes, Method::Tetrahedra] {
            println!("{method:?}: grid | area error | order | volume error | order");
            let mut last: Option<(f64, f64)> = None;
            let mut orders = Vec::new();
            for n in [6, 12, 24, 48] {
                let s = polygonise(&sphere_grid(n), method);
                let (ea, ev) = (((s.area() - area) / area).abs(), ((s.volume() - volume) / volume).abs());
                let order = last.map(|(la, lv)| ((la / ea).log2(), (lv / ev).log2()));
                let shown =
                    order.map_or(["-".to_string(), "-".to_string()], |(a, v)| [format!("{a:.3}"), format!("{v:.3}")]);
                println!("{method:?}: {n}^3 | {ea:.3e} | {} | {ev:.3e} | {}", shown[0], shown[1]);
                orders.extend(order);
                last = Some((ea, ev));
            }
            for (a, v) in orders {
                assert!((1.8..2.2).contains(&a) && (1.8..2.2).contains(&v), "{method:?}: orders {a:.2}, {v:.2}");
            }
        }
    }

    /// Random fields on a 6³-corner grid whose border is outside: every
    /// sign pattern of the 4³ interior corners closes, so every ambiguous
    /// face (saddle) the rule resolves is resolved alike by its two cells.
    #[test]
    fn random_fields_with_saddles_give_closed_meshes() {
        let mut rng = crate::test_random::Lcg(19);
        let mut saddles = 0;
        for _ in 0..300 {
            let cells = [5, 5, 5];
            let values: Vec<f32> = (0..216)
                .map(|n| {
                    let (i, j, k) = (n % 6, (n / 6) % 6, n / 36);
                    let border = [i, j, k].iter().any(|&c| c == 0 || c == 5);
                    let magnitude = 0.1 + rng.unit() as f32;
                    if border || rng.unit() < 0.5 {
                        magnitude
                    } else {
                        -magnitude
                    }
                })
                .collect();
            let grid = Grid { cells, min: DVec3::ZERO, spacing: DVec3::ONE, values, range: (0.0, 0.0) };
            saddles += count_saddle_faces(&grid);
            for method in [Method::Cubes, Method::Tetrahedra] {
                let s = polygonise(&grid, method);
                assert_eq!(open_and_repeated_edges(&s), (0, 0), "{method:?}");
            }
        }
        println!("{saddles} saddle faces inside the grids, all closed");
        assert!(saddles > 1000);
    }

    /// Interior faces (shared by two cells) whose diagonal corners agree
    /// and whose adjacent corners differ.
    fn count_saddle_faces(grid: &Grid) -> usize {
        let inside = |p: [usize; 3]| grid.values[grid.index(p)] < 0.0;
        let mut n = 0;
        for k in 0..grid.cells[2] {
            for j in 0..grid.cells[1] {
                for i in 1..grid.cells[0] {
                    let q = [[i, j, k], [i, j + 1, k], [i, j + 1, k + 1], [i, j, k + 1]].map(inside);
                    n += usize::from(q[0] == q[2] && q[1] == q[3] && q[0] != q[1]);
                }
            }
        }
        n
    }
}
