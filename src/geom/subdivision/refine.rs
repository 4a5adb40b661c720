//! Doubling and the first averaging step of the generalised Lane–Riesenfeld
//! algorithm (lecture sections 25 and 28), done together: doubling makes a
//! face of every face, edge and vertex, all collapsed; averaging once puts a
//! vertex at each of their centroids (the face's centroid, the edge's
//! midpoint, the vertex itself) and a quad at each corner. This is linear
//! (bi-degree 1) subdivision: n = 1 of section 25's oracle.
//!
//! Oracle: `super::tests` (counts after one step; the cube's points).

use super::topology::Topology;
use super::PolyMesh;
use glam::DVec3;
use std::collections::HashSet;

/// Vertices of the result: the input's vertices (same numbers), then one
/// per edge (edge e at V + e), then one per face (face f at V + E + f).
/// Faces: one quad per corner, in half-edge order, each
/// (vertex, its outgoing edge's midpoint, face centroid, incoming edge's
/// midpoint), counter-clockwise as its face. `sharp` edges (vertex pairs,
/// smaller first) pass to both halves.
pub(super) fn linear_split(
    mesh: &PolyMesh,
    t: &Topology,
    sharp: &HashSet<(u32, u32)>,
) -> (PolyMesh, HashSet<(u32, u32)>) {
    let v_count = mesh.positions.len() as u32;
    let f_base = v_count + t.edge_count as u32;
    let mut positions = mesh.positions.clone();
    positions.resize(f_base as usize, DVec3::ZERO);
    for h in 0..t.half_edge_count() as u32 {
        let (a, b) = (t.origin[h as usize], t.target(h));
        positions[(v_count + t.edge[h as usize]) as usize] =
            (mesh.positions[a as usize] + mesh.positions[b as usize]) / 2.0;
    }
    positions.extend(mesh.faces.iter().map(|f| super::centroid(&mesh.positions, f)));
    let mut faces = Vec::with_capacity(t.half_edge_count());
    for f in 0..mesh.faces.len() {
        for h in t.face_half_edges(f) {
            let out = v_count + t.edge[h as usize];
            let incoming = v_count + t.edge[t.prev(h) as usize];
            faces.push(vec![t.origin[h as usize], out, f_base + f as u32, incoming]);
        }
    }
    let mut halves = HashSet::with_capacity(2 * sharp.len());
    for h in 0..t.half_edge_count() as u32 {
        let (a, b) = (t.origin[h as usize], t.target(h));
        if a < b && sharp.contains(&(a, b)) {
            let m = v_count + t.edge[h as usize];
            halves.insert((a, m));
            halves.insert((b, m));
        }
    }
    (PolyMesh { positions, faces }, halves)
}
