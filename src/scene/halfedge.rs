//! Half-edge meshes, the lecture's B-rep (section 33): built from triangles
//! with vertices welded by position, with twin, next, previous, face and
//! vertex queries, and a check for closed 2-manifolds that reports open
//! (boundary) and non-manifold edges with their counts and positions.
//! Shadow volumes (silhouettes) and subdivision build on this.
//!
//! Each triangle's three half-edges are stored consecutively, so `next` and
//! `prev` are arithmetic and face `f` owns half-edges 3f..3f+3. A half-edge
//! has a twin when exactly one half-edge runs the other way along its edge;
//! an edge with more than two half-edges, or two in the same direction
//! (inconsistent orientation), is non-manifold and its half-edges get none.
//!
//! Oracle: the tests (Euler's formula on a closed cube, the boundary of an
//! open box, a fin of three triangles on one edge).

use glam::Vec3;
use std::collections::HashMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HalfEdge {
    /// The vertex it starts at.
    pub origin: u32,
    /// The opposite half-edge of the same edge, if the edge is manifold and
    /// not on the boundary.
    pub twin: Option<u32>,
}

/// An undirected edge's problem, with its end points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeReport {
    pub from: Vec3,
    pub to: Vec3,
    /// How many half-edges run along it.
    pub half_edges: usize,
}

#[derive(Debug, Clone)]
pub struct HalfEdgeMesh {
    /// Welded vertex positions.
    pub positions: Vec<Vec3>,
    /// Three per face, in face order.
    pub half_edges: Vec<HalfEdge>,
    /// One outgoing half-edge per vertex (the first found).
    vertex_out: Vec<u32>,
    /// Input triangles dropped because welding collapsed them.
    pub degenerate_triangles: usize,
    /// Edges with one half-edge.
    pub open_edges: Vec<EdgeReport>,
    /// Edges with more than two half-edges or inconsistent orientation.
    pub non_manifold_edges: Vec<EdgeReport>,
}

/// Weld positions closer than `tolerance` (per axis, through a grid of that
/// cell size, looking at neighbouring cells). Returns the welded positions
/// and each input vertex's welded index.
fn weld(positions: &[Vec3], tolerance: f32) -> (Vec<Vec3>, Vec<u32>) {
    let cell = tolerance.max(f32::MIN_POSITIVE);
    let key = |p: Vec3| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64, (p.z / cell).floor() as i64);
    let mut grid: HashMap<(i64, i64, i64), Vec<u32>> = HashMap::new();
    let mut welded: Vec<Vec3> = Vec::new();
    let mut map = Vec::with_capacity(positions.len());
    for &p in positions {
        let (kx, ky, kz) = key(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let cell = (kx.saturating_add(dx), ky.saturating_add(dy), kz.saturating_add(dz));
                    if let Some(ids) = grid.get(&cell) {
                        if let Some(&i) =
                            ids.iter().find(|&&i| (welded[i as usize] - p).abs().max_element() <= tolerance)
                        {
                            found = Some(i);
                            break 'search;
                        }
                    }
                }
            }
        }
        let i = found.unwrap_or_else(|| {
            welded.push(p);
            let i = welded.len() as u32 - 1;
            grid.entry((kx, ky, kz)).or_default().push(i);
            i
        });
        map.push(i);
    }
    (welded, map)
}

impl HalfEdgeMesh {
    /// Build from a triangle list (three positions per triangle, counter-
    /// clockwise seen from the front), welding vertices within `tolerance`.
    pub fn from_triangles(triangles: &[Vec3], tolerance: f32) -> HalfEdgeMesh {
        let (positions, map) = weld(triangles, tolerance);
        let mut half_edges = Vec::new();
        let mut degenerate = 0;
        for t in map.chunks_exact(3) {
            if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] {
                degenerate += 1;
                continue;
            }
            half_edges.extend(t.iter().map(|&origin| HalfEdge { origin, twin: None }));
        }
        let mut mesh = HalfEdgeMesh {
            positions,
            half_edges,
            vertex_out: Vec::new(),
            degenerate_triangles: degenerate,
            open_edges: Vec::new(),
            non_manifold_edges: Vec::new(),
        };
        mesh.link();
        mesh
    }

    /// Pair twins and find open and non-manifold edges.
    fn link(&mut self) {
        let mut by_edge: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
        for h in 0..self.half_edges.len() as u32 {
            let (a, b) = (self.origin(h), self.target(h));
            by_edge.entry((a.min(b), a.max(b))).or_default().push(h);
        }
        let mut edges: Vec<_> = by_edge.into_iter().collect();
        edges.sort_by_key(|(k, _)| *k);
        for ((a, b), hs) in edges {
            let report =
                EdgeReport { from: self.positions[a as usize], to: self.positions[b as usize], half_edges: hs.len() };
            match hs.as_slice() {
                [_] => self.open_edges.push(report),
                [h0, h1] if self.origin(*h0) != self.origin(*h1) => {
                    self.half_edges[*h0 as usize].twin = Some(*h1);
                    self.half_edges[*h1 as usize].twin = Some(*h0);
                }
                _ => self.non_manifold_edges.push(report),
            }
        }
        self.vertex_out = vec![u32::MAX; self.positions.len()];
        for (h, he) in self.half_edges.iter().enumerate().rev() {
            self.vertex_out[he.origin as usize] = h as u32;
        }
    }

    pub fn face_count(&self) -> usize {
        self.half_edges.len() / 3
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Undirected edges: twinned pairs count once.
    pub fn edge_count(&self) -> usize {
        let twinned = self.half_edges.iter().filter(|h| h.twin.is_some()).count();
        (self.half_edges.len() - twinned) + twinned / 2
    }

    /// V - E + F; 2 for a closed surface of genus 0.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertex_count() as i64 - self.edge_count() as i64 + self.face_count() as i64
    }

    pub fn is_closed_manifold(&self) -> bool {
        self.open_edges.is_empty() && self.non_manifold_edges.is_empty()
    }

    pub fn next(&self, h: u32) -> u32 {
        h - h % 3 + (h + 1) % 3
    }

    pub fn prev(&self, h: u32) -> u32 {
        h - h % 3 + (h + 2) % 3
    }

    pub fn twin(&self, h: u32) -> Option<u32> {
        self.half_edges[h as usize].twin
    }

    pub fn face(&self, h: u32) -> u32 {
        h / 3
    }

    pub fn origin(&self, h: u32) -> u32 {
        self.half_edges[h as usize].origin
    }

    pub fn target(&self, h: u32) -> u32 {
        self.origin(self.next(h))
    }

    /// A half-edge leaving vertex `v`, if any face uses it.
    pub fn outgoing(&self, v: u32) -> Option<u32> {
        self.vertex_out.get(v as usize).copied().filter(|&h| h != u32::MAX)
    }

    /// The half-edges leaving `v`, turning around it through twins; stops at
    /// a boundary (so on a boundary vertex only one side's fan is seen).
    pub fn outgoing_fan(&self, v: u32) -> Vec<u32> {
        let mut fan = Vec::new();
        let Some(start) = self.outgoing(v) else { return fan };
        let mut h = start;
        loop {
            fan.push(h);
            match self.twin(self.prev(h)) {
                Some(t) if t != start => h = t,
                _ => break,
            }
            if fan.len() > self.half_edges.len() {
                break; // a non-manifold vertex; never loop forever
            }
        }
        fan
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Mesh;

    /// A unit cube as 12 triangles with unshared vertices (as a triangle list).
    fn cube() -> Mesh {
        let c = Vec3::splat(0.5);
        let mut m = Mesh::default();
        let v = |x: f32, y: f32, z: f32| Vec3::new(x, y, z);
        let faces = [
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)],
            [v(0., 0., 1.), v(1., 0., 1.), v(1., 1., 1.), v(0., 1., 1.)],
            [v(0., 0., 0.), v(1., 0., 0.), v(1., 0., 1.), v(0., 0., 1.)],
            [v(0., 1., 0.), v(1., 1., 0.), v(1., 1., 1.), v(0., 1., 1.)],
            [v(0., 0., 0.), v(0., 1., 0.), v(0., 1., 1.), v(0., 0., 1.)],
            [v(1., 0., 0.), v(1., 1., 0.), v(1., 1., 1.), v(1., 0., 1.)],
        ];
        for f in faces {
            let centre = (f[0] + f[2]) / 2.0;
            m.push_quad(f, centre + (centre - c));
        }
        m
    }

    #[test]
    fn a_closed_cube_satisfies_euler_and_every_half_edge_has_a_twin() {
        let mesh = HalfEdgeMesh::from_triangles(&cube().positions, 1e-5);
        assert_eq!((mesh.vertex_count(), mesh.edge_count(), mesh.face_count()), (8, 18, 12));
        assert_eq!(mesh.euler_characteristic(), 2);
        assert!(mesh.is_closed_manifold());
        for h in 0..mesh.half_edges.len() as u32 {
            let t = mesh.twin(h).expect("every half-edge has a twin");
            assert_eq!(mesh.twin(t), Some(h));
            assert_eq!((mesh.origin(t), mesh.target(t)), (mesh.target(h), mesh.origin(h)));
            assert_eq!(mesh.next(mesh.prev(h)), h);
        }
        // Around a corner of a cube: three faces, hence 3 to 6 outgoing half-edges.
        for v in 0..8 {
            let fan = mesh.outgoing_fan(v);
            assert!((3..=6).contains(&fan.len()), "vertex {v}: {}", fan.len());
            assert!(fan.iter().all(|&h| mesh.origin(h) == v));
        }
    }

    #[test]
    fn an_open_box_reports_exactly_its_boundary_edges() {
        let mut m = cube();
        // Drop the top face (y = 1): its two triangles.
        let keep: Vec<usize> = (0..m.triangle_count())
            .filter(|&t| !m.positions[3 * t..3 * t + 3].iter().all(|p| (p.y - 1.0).abs() < 1e-6))
            .collect();
        assert_eq!(keep.len(), 10);
        m.positions = keep.iter().flat_map(|&t| m.positions[3 * t..3 * t + 3].to_vec()).collect();
        let mesh = HalfEdgeMesh::from_triangles(&m.positions, 1e-5);
        assert!(!mesh.is_closed_manifold());
        assert_eq!(mesh.open_edges.len(), 4);
        assert!(mesh.non_manifold_edges.is_empty());
        for e in &mesh.open_edges {
            assert!((e.from.y - 1.0).abs() < 1e-6 && (e.to.y - 1.0).abs() < 1e-6, "{e:?} is not on the rim");
            assert_eq!(e.half_edges, 1);
        }
        assert_eq!(mesh.euler_characteristic(), 1, "a disc");
    }

    #[test]
    fn three_triangles_on_one_edge_are_reported_non_manifold() {
        let (a, b) = (Vec3::ZERO, Vec3::X);
        let tris = [a, b, Vec3::Y, b, a, Vec3::Z, a, b, Vec3::new(0.5, -1.0, 0.3)];
        let mesh = HalfEdgeMesh::from_triangles(&tris, 1e-6);
        assert_eq!(mesh.non_manifold_edges.len(), 1);
        let e = mesh.non_manifold_edges[0];
        assert_eq!((e.from, e.to, e.half_edges), (a, b, 3));
        assert!(!mesh.is_closed_manifold());
    }

    #[test]
    fn welding_merges_nearby_positions_and_drops_collapsed_triangles() {
        let eps = 1e-7;
        let tris = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::X + Vec3::splat(eps),
            Vec3::ONE,
            Vec3::Y,
            Vec3::ZERO,
            Vec3::splat(eps),
            Vec3::Z,
        ];
        let mesh = HalfEdgeMesh::from_triangles(&tris, 1e-5);
        assert_eq!(mesh.vertex_count(), 5, "X and X+eps, 0 and eps are one vertex each");
        assert_eq!(mesh.degenerate_triangles, 1);
        assert_eq!(mesh.face_count(), 2);
    }
}
