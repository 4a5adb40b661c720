//! The averaging steps that follow `refine::linear_split` (lecture section
//! 28): each step puts a vertex at every face's centroid and connects them
//! dually.
//!
//! - Doo–Sabin (n = 2): one more step, `dual`. On the boundary the dual is
//!   closed by one new vertex at the midpoint of each boundary edge (so the
//!   boundary polygon is cut as by Chaikin: the quadratic B-spline's
//!   Lane–Riesenfeld rule, section 25, applied to the boundary).
//! - Catmull–Clark (n = 3): two more steps, which bring back the split
//!   mesh's connectivity, so they are done at once as `catmull_clark`:
//!   each vertex moves to the average of the centroids of its faces. At an
//!   interior vertex of valence k the move is scaled by 4/k, which turns
//!   the averaging's vertex rule v/4 + Q/4 + R/2 into Catmull and Clark's
//!   (Q + 2R + (k − 3) v)/k (Q: mean of the face points, R: of the edge
//!   midpoints) and leaves k = 4 (every edge and face point) as it is.
//!   Boundary edges and sharp edges follow the cubic B-spline curve: their
//!   two averaging steps along the curve are (p + 2v + n)/4 over the split
//!   polygon, i.e. (p + 6v + n)/8 at old vertices and midpoints at new
//!   ones. A vertex on two such edges follows the curve; one on more (or a
//!   boundary vertex of a single face) is a corner and stays; one on a
//!   single sharp edge (a dart) is smooth.
//!
//! Oracle: `super::tests` (the Catmull–Clark limit-position mask, Doo–Sabin
//! face centroids, a flat grid's boundary, creases on a cube).

use super::topology::Topology;
use super::PolyMesh;
use glam::DVec3;
use std::collections::HashSet;

/// Catmull–Clark's last two averaging steps on a split mesh (all quads).
pub(super) fn catmull_clark(mesh: &PolyMesh, t: &Topology, sharp: &HashSet<(u32, u32)>) -> Vec<DVec3> {
    let p = &mesh.positions;
    let centroids: Vec<DVec3> = mesh.faces.iter().map(|f| super::centroid(p, f)).collect();
    let is_sharp = |a: u32, b: u32| sharp.contains(&(a.min(b), a.max(b)));
    (0..p.len() as u32)
        .map(|v| {
            let fan = t.fan(v);
            let mut curve: Vec<u32> =
                fan.iter().filter(|&&h| t.is_boundary(h) || is_sharp(v, t.target(h))).map(|&h| t.target(h)).collect();
            if let Some(&last) = fan.last() {
                let incoming = t.prev(last);
                if t.is_boundary(incoming) {
                    curve.push(t.origin[incoming as usize]);
                }
            }
            let here = p[v as usize];
            match curve.as_slice() {
                [a, b] if !(t.on_boundary(v) && fan.len() == 1) => (p[*a as usize] + 2.0 * here + p[*b as usize]) / 4.0,
                [] | [_] => {
                    let k = fan.len() as f64;
                    let mean = fan.iter().map(|&h| centroids[t.face[h as usize] as usize]).sum::<DVec3>() / k;
                    here + (mean - here) * (4.0 / k)
                }
                _ => here,
            }
        })
        .collect()
}

/// Doo–Sabin's last averaging step: the dual of a split mesh. Vertices: the
/// face centroids (face i at i), then the boundary half-edges' midpoints.
/// Faces: one per vertex of the split mesh, in its vertex order, through
/// the centroids of its fan (counter-clockwise) and, on the boundary, from
/// the outgoing boundary edge's midpoint to the incoming one's.
pub(super) fn dual(mesh: &PolyMesh, t: &Topology) -> PolyMesh {
    let p = &mesh.positions;
    let mut positions: Vec<DVec3> = mesh.faces.iter().map(|f| super::centroid(p, f)).collect();
    let mut boundary_point = vec![u32::MAX; t.half_edge_count()];
    for h in 0..t.half_edge_count() as u32 {
        if t.is_boundary(h) {
            boundary_point[h as usize] = positions.len() as u32;
            positions.push((p[t.origin[h as usize] as usize] + p[t.target(h) as usize]) / 2.0);
        }
    }
    let faces = (0..p.len() as u32)
        .map(|v| {
            let fan = t.fan(v);
            let mut face: Vec<u32> = fan.iter().map(|&h| t.face[h as usize]).collect();
            if let (true, Some(&last)) = (t.on_boundary(v), fan.last()) {
                face.insert(0, boundary_point[fan[0] as usize]);
                face.push(boundary_point[t.prev(last) as usize]);
            }
            face
        })
        .collect();
    PolyMesh { positions, faces }
}
