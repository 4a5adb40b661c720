//! Adaptive tessellation of a parametric surface to a chord tolerance in
//! metres (lecture section 26's patches, drawn as triangles).
//!
//! The domain is first cut at its knots (each direction in at least two
//! cells), then every cell is split into four while its chord error
//! exceeds the tolerance, up to `MAX_DEPTH` levels. The chord error of a
//! cell is the largest distance between the surface and the cell's
//! interpolation at the cell's centre (against the mean of the four
//! corners, the bilinear interpolation there) and at its four edge
//! midpoints (against the edge's chord midpoint).
//!
//! Stitching: the quadtree is then restricted (balanced) so that
//! neighbouring leaves differ by at most one level, and each leaf becomes
//! a fan about its centre through its corners and through the midpoint of
//! each edge whose neighbour is split. A shared edge thus carries the same
//! vertices on both sides, so there are no cracks; vertices are keyed by
//! their integer position on the finest grid, so neighbours share them
//! exactly. A direction whose first and last edges coincide (a closed
//! surface's seam) is periodic: keys and neighbours wrap around it.
//! Collapsed edges (a sphere's poles) give zero-area triangles, which are
//! dropped. Normals are s_u × s_v normalised, taken a small step inside the
//! domain where that vanishes (at a pole).
//!
//! Oracle: the tests (the sphere's triangle centroids within the tolerance
//! of the sphere; every edge of the closed sphere and torus paired across
//! cells of different levels; normals against the winding; the budget);
//! closedness after welding in tests/curves.rs; the area convergence in
//! `sweep::spherical_product`.

use super::Surface;
use crate::geom::trimesh::{TessellationError, TriMesh};
use glam::DVec3;
use std::collections::{HashMap, HashSet};

/// The deepest split of a knot cell.
pub const MAX_DEPTH: u32 = 12;

/// A node of the quadtree: level and its cell's indices on that level's grid.
type Node = (u32, i64, i64);

struct Grid<'a> {
    s: &'a dyn Surface,
    /// The knot cells' bounds in u and v.
    breaks: [Vec<f64>; 2],
    periodic: [bool; 2],
}

impl Grid<'_> {
    fn cells(&self, axis: usize, level: u32) -> i64 {
        ((self.breaks[axis].len() - 1) as i64) << level
    }

    /// The parameter of grid line `i` on `level` along `axis`.
    fn param(&self, axis: usize, level: u32, i: i64) -> f64 {
        let b = &self.breaks[axis];
        let per = 1i64 << level;
        let cell = (i / per).min(b.len() as i64 - 2);
        let f = (i - cell * per) as f64 / per as f64;
        b[cell as usize] + (b[cell as usize + 1] - b[cell as usize]) * f
    }

    fn point(&self, level: u32, i: i64, j: i64) -> DVec3 {
        self.s.eval(self.param(0, level, i), self.param(1, level, j))[0]
    }

    /// The node's neighbour on the same level, wrapped; None outside.
    fn neighbour(&self, (l, i, j): Node, di: i64, dj: i64) -> Option<Node> {
        let wrap = |axis: usize, x: i64| {
            let n = self.cells(axis, l);
            if (0..n).contains(&x) {
                Some(x)
            } else if self.periodic[axis] {
                Some(x.rem_euclid(n))
            } else {
                None
            }
        };
        Some((l, wrap(0, i + di)?, wrap(1, j + dj)?))
    }

    fn chord_error(&self, (l, i, j): Node) -> f64 {
        let c = |a: i64, b: i64| self.point(l + 1, a, b);
        let (i2, j2) = (2 * i, 2 * j);
        let [p00, p20, p02, p22] = [c(i2, j2), c(i2 + 2, j2), c(i2, j2 + 2), c(i2 + 2, j2 + 2)];
        [
            (c(i2 + 1, j2 + 1), (p00 + p20 + p02 + p22) * 0.25),
            (c(i2 + 1, j2), (p00 + p20) * 0.5),
            (c(i2 + 1, j2 + 2), (p02 + p22) * 0.5),
            (c(i2, j2 + 1), (p00 + p02) * 0.5),
            (c(i2 + 2, j2 + 1), (p20 + p22) * 0.5),
        ]
        .iter()
        .map(|(s, chord)| (*s - *chord).length())
        .fold(0.0, f64::max)
    }
}

fn children((l, i, j): Node) -> [Node; 4] {
    [(l + 1, 2 * i, 2 * j), (l + 1, 2 * i + 1, 2 * j), (l + 1, 2 * i, 2 * j + 1), (l + 1, 2 * i + 1, 2 * j + 1)]
}

/// The knots of one direction, each knot cell halved when there is only one.
fn breaks(mut b: Vec<f64>) -> Vec<f64> {
    if b.len() == 2 {
        b.insert(1, 0.5 * (b[0] + b[1]));
    }
    b
}

/// Whether the surface's first and last edges along `axis` coincide.
fn is_periodic(s: &dyn Surface, axis: usize) -> bool {
    let [du, dv] = s.domain();
    let (d, other) = if axis == 0 { (du, dv) } else { (dv, du) };
    let at = |x: f64, y: f64| if axis == 0 { s.eval(x, y)[0] } else { s.eval(y, x)[0] };
    let samples: Vec<f64> = (0..=6).map(|k| other.0 + (other.1 - other.0) * (k as f64 + 0.31) / 7.0).collect();
    let scale = samples.iter().fold(1.0f64, |m, &y| m.max(at(d.0, y).length()));
    samples.iter().all(|&y| (at(d.0, y) - at(d.1, y)).length() <= 1e-9 * scale)
}

/// Triangles for `s` whose chord error is at most `tolerance`, at most
/// `max_triangles` of them.
pub fn tessellate(s: &dyn Surface, tolerance: f64, max_triangles: usize) -> Result<TriMesh, TessellationError> {
    let [bu, bv] = s.breakpoints();
    let grid = Grid { s, breaks: [breaks(bu), breaks(bv)], periodic: [is_periodic(s, 0), is_periodic(s, 1)] };
    let mut internal: HashSet<Node> = HashSet::new();
    let mut leaves: HashSet<Node> = HashSet::new();
    let mut work: Vec<Node> =
        (0..grid.cells(0, 0)).flat_map(|i| (0..grid.cells(1, 0)).map(move |j| (0, i, j))).collect();
    // Each leaf makes at most 8 triangles.
    let over = |leaves: usize| leaves * 8 > max_triangles.saturating_mul(2).max(64);
    // A chord error falls about 4 times per split, so a knot cell of error
    // e needs about e / tolerance leaves: refuse at once a tolerance that
    // would need 16 times the budget, rather than build towards it.
    let predicted: f64 = work.iter().map(|&n| (grid.chord_error(n) / tolerance).max(1.0) * 4.0).sum();
    if predicted > 16.0 * max_triangles as f64 {
        return Err(TessellationError::Budget(max_triangles));
    }
    while let Some(n) = work.pop() {
        if n.0 < MAX_DEPTH && grid.chord_error(n) > tolerance {
            internal.insert(n);
            work.extend(children(n));
        } else {
            leaves.insert(n);
            if over(leaves.len()) {
                return Err(TessellationError::Budget(max_triangles));
            }
        }
    }
    // Restrict: split a leaf while a neighbour's child next to it is split.
    let mut work: Vec<Node> = leaves.iter().copied().collect();
    while let Some(n) = work.pop() {
        if !leaves.contains(&n) {
            continue;
        }
        let finer_than_one = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|&(di, dj)| {
            grid.neighbour(n, di, dj).is_some_and(|m| {
                internal.contains(&m)
                    && children(m).iter().any(|c| {
                        // The child on the side facing n.
                        let faces = match (di, dj) {
                            (1, 0) => c.1 == 2 * m.1,
                            (-1, 0) => c.1 == 2 * m.1 + 1,
                            (0, 1) => c.2 == 2 * m.2,
                            _ => c.2 == 2 * m.2 + 1,
                        };
                        faces && internal.contains(c)
                    })
            })
        });
        if finer_than_one {
            leaves.remove(&n);
            internal.insert(n);
            for c in children(n) {
                leaves.insert(c);
                work.push(c);
            }
            if over(leaves.len()) {
                return Err(TessellationError::Budget(max_triangles));
            }
            // Coarser leaves around n may now be two levels apart.
            for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                let Some(mut m) = grid.neighbour(n, di, dj) else { continue };
                while m.0 > 0 && !leaves.contains(&m) && !internal.contains(&m) {
                    m = (m.0 - 1, m.1 >> 1, m.2 >> 1);
                }
                if leaves.contains(&m) {
                    work.push(m);
                }
            }
        }
    }
    triangulate(&grid, &leaves, &internal, max_triangles)
}

fn triangulate(
    grid: &Grid,
    leaves: &HashSet<Node>,
    internal: &HashSet<Node>,
    max_triangles: usize,
) -> Result<TriMesh, TessellationError> {
    let [du, dv] = grid.s.domain();
    let centre = (0.5 * (du.0 + du.1), 0.5 * (dv.0 + dv.1));
    let d = MAX_DEPTH + 1;
    let mut mesh = TriMesh::default();
    let mut keyed: HashMap<(i64, i64), u32> = HashMap::new();
    let mut vertex =
        |mesh: &mut TriMesh, (u, v): (f64, f64), key: Option<(i64, i64)>| -> Result<u32, TessellationError> {
            if let Some(k) = key {
                if let Some(&i) = keyed.get(&k) {
                    return Ok(i);
                }
            }
            let [p, su, sv] = grid.s.eval(u, v);
            let mut n = su.cross(sv);
            if n.length() <= 1e-12 * (su.length() + sv.length()).max(1e-300).powi(2) {
                let (u2, v2) = (u + (centre.0 - u) * 1e-5, v + (centre.1 - v) * 1e-5);
                let [_, a, b] = grid.s.eval(u2, v2);
                n = a.cross(b);
            }
            if !p.is_finite() || !n.is_finite() {
                return Err(TessellationError::NotFinite(u, v));
            }
            let i = mesh.vertex(p, n.normalize_or(DVec3::Y));
            if let Some(k) = key {
                keyed.insert(k, i);
            }
            Ok(i)
        };
    let mut sorted: Vec<&Node> = leaves.iter().collect();
    sorted.sort();
    for &n in sorted {
        let (l, i, j) = n;
        let shift = d - l;
        // Grid line (a, b) on level l + 1, as a key on the finest level.
        let key = |a: i64, b: i64| {
            let (mut x, mut y) = (a << (shift - 1), b << (shift - 1));
            if grid.periodic[0] {
                x = x.rem_euclid(grid.cells(0, d));
            }
            if grid.periodic[1] {
                y = y.rem_euclid(grid.cells(1, d));
            }
            (x, y)
        };
        let at = |a: i64, b: i64| (grid.param(0, l + 1, a), grid.param(1, l + 1, b));
        let split = |di: i64, dj: i64| grid.neighbour(n, di, dj).is_some_and(|m| internal.contains(&m));
        let (i2, j2) = (2 * i, 2 * j);
        // The boundary, counter-clockwise in (u, v).
        let mut ring = vec![(i2, j2)];
        if split(0, -1) {
            ring.push((i2 + 1, j2));
        }
        ring.push((i2 + 2, j2));
        if split(1, 0) {
            ring.push((i2 + 2, j2 + 1));
        }
        ring.push((i2 + 2, j2 + 2));
        if split(0, 1) {
            ring.push((i2 + 1, j2 + 2));
        }
        ring.push((i2, j2 + 2));
        if split(-1, 0) {
            ring.push((i2, j2 + 1));
        }
        let c = vertex(&mut mesh, at(i2 + 1, j2 + 1), None)?;
        let ids =
            ring.iter().map(|&(a, b)| vertex(&mut mesh, at(a, b), Some(key(a, b)))).collect::<Result<Vec<_>, _>>()?;
        for k in 0..ids.len() {
            let t = [c, ids[k], ids[(k + 1) % ids.len()]];
            let [a, b, e] = t.map(|x| mesh.positions[x as usize]);
            if (b - a).cross(e - a).length() > 1e-14 * (b - a).length_squared().max((e - a).length_squared()) {
                mesh.triangles.push(t);
            }
        }
        if mesh.triangles.len() > max_triangles {
            return Err(TessellationError::Budget(max_triangles));
        }
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::patches::presets::sphere;
    use crate::geom::patches::tensor::{tests::net, TensorProduct};

    /// The unit sphere's tessellation: the worst depth of a triangle's
    /// centroid below the sphere, and the triangle count.
    fn chord_errors(s: &dyn Surface, tol: f64) -> (f64, usize) {
        let m = tessellate(s, tol, 1_000_000).unwrap();
        let worst = m
            .triangles
            .iter()
            .map(|t| (t.map(|i| m.positions[i as usize]).iter().sum::<DVec3>() / 3.0).length())
            .map(|r| (r - 1.0).abs())
            .fold(0.0, f64::max);
        (worst, m.triangle_count())
    }

    #[test]
    fn the_sphere_is_within_the_tolerance() {
        let s = sphere(1.0);
        for tol in [1e-2, 1e-3] {
            let (worst, n) = chord_errors(&s, tol);
            println!("unit NURBS sphere, tolerance {tol}: {n} triangles, worst centroid depth {worst:.2e}");
            assert!(worst <= tol, "{worst}");
        }
    }

    #[test]
    fn normals_are_unit_and_agree_with_the_winding() {
        let b = TensorProduct::new(
            [2, 3],
            vec![0., 0., 0., 0.4, 1., 1., 1.],
            vec![0., 0., 0., 0., 0.5, 1., 1., 1., 1.],
            net(4, 5),
        )
        .unwrap();
        for s in [&b as &dyn Surface, &sphere(1.0)] {
            let m = tessellate(s, 1e-3, 1_000_000).unwrap();
            for t in &m.triangles {
                let [a, b, c] = t.map(|i| m.positions[i as usize]);
                let g = (b - a).cross(c - a);
                let avg: DVec3 = t.iter().map(|&i| m.normals[i as usize]).sum();
                assert!(g.dot(avg) > 0.0);
            }
            assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-12));
        }
    }

    /// Every edge of a closed surface's tessellation is shared by exactly
    /// two triangles once coincident positions (the seams, the poles) are
    /// merged, although the cells differ in level (without the midpoints in
    /// the fans, the sphere here had 324 unpaired edges).
    #[test]
    fn closed_surfaces_are_watertight_across_levels() {
        use crate::geom::patches::presets::torus;
        for (name, s) in [("sphere", Box::new(sphere(1.0)) as Box<dyn Surface>), ("torus", Box::new(torus(1.0, 0.6)))] {
            let m = tessellate(s.as_ref(), 2e-3, 1_000_000).unwrap();
            let key = |i: u32| (m.positions[i as usize] * 1e9).round().as_i64vec3().to_array();
            let mut edges: HashMap<([i64; 3], [i64; 3]), i32> = HashMap::new();
            for t in &m.triangles {
                for k in 0..3 {
                    let (a, b) = (key(t[k]), key(t[(k + 1) % 3]));
                    // +1 one way, -1 the other: consistently oriented pairs cancel.
                    *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
                }
            }
            let unpaired = edges.values().filter(|&&c| c != 0).count();
            println!("{name}: {} triangles, {unpaired} unpaired edges", m.triangle_count());
            assert_eq!(unpaired, 0);
        }
    }

    #[test]
    fn the_budget_is_kept() {
        assert_eq!(tessellate(&sphere(1.0), 1e-7, 1000), Err(TessellationError::Budget(1000)));
    }
}
