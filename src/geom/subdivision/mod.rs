//! Subdivision surfaces (lecture section 28): Catmull–Clark and Doo–Sabin
//! as the generalised Lane–Riesenfeld algorithm of section 25 on polygon
//! meshes, closed or open, any number of levels.
//!
//! One level is doubling followed by n averaging steps: `refine` doubles
//! and averages once (linear subdivision, one quad per corner), `average`
//! does the rest: n = 2 is Doo–Sabin, n = 3 Catmull–Clark. Special
//! elements stay isolated as the lecture says: Catmull–Clark turns every
//! face into quads and keeps extraordinary vertices; Doo–Sabin turns
//! every vertex into a face of its valence and keeps n-gons.
//!
//! What each scheme does, exactly (details in `average.rs`):
//! - Catmull–Clark: Catmull and Clark's face, edge and vertex rules on quad
//!   meshes (so their limit-position mask holds); next to a non-quad face
//!   of the input the first level's edge points are the averaging form's,
//!   (v₁+v₂)/4 + (f₁+f₂)/8 + (the four neighbouring edge midpoints)/16,
//!   rather than (v₁+v₂+f₁+f₂)/4; from the second level on every face is a
//!   quad and the two agree. Boundaries and creases follow the cubic
//!   B-spline curve rules (boundary vertices of a single face are corners).
//!   Creases: edges whose faces meet at a dihedral angle above a threshold
//!   (`Scheme::CatmullClark::crease_angle`), and their halves at every
//!   level.
//! - Doo–Sabin: the averaging form, the new corner of face F at vertex v
//!   being (F + v + the two edge midpoints at v)/4, i.e. the weights
//!   1/2 + 1/4n on v, 1/8 + 1/4n on its two neighbours and 1/4n on the
//!   others of an n-gon (Doo and Sabin's own for quads: 9/16, 3/16, 1/16).
//!   The boundary polygon is cut as by Chaikin (the quadratic B-spline).
//!   No creases.
//!
//! Input: any polygon mesh whose faces are counter-clockwise from the
//! front and which meets the lecture's conditions (`topology.rs`), e.g.
//! triangles welded by position, optionally with coplanar pairs merged into
//! quads (`PolyMesh::from_triangles`). Output: a polygon mesh;
//! `PolyMesh::triangles` triangulates it (quads along the shorter
//! diagonal). Normals are the caller's (the scene file averages the faces'
//! normals).
//!
//! Oracle: `tests.rs`: Euler's formula and closed 2-manifolds at every
//! level, Catmull–Clark vertices against the limit-position mask
//! (Halstead et al. 1993), Doo–Sabin faces against their centroids (which
//! each level keeps), an open grid keeping its flat boundary, the
//! predicted triangle counts against the built ones, bad meshes refused.

mod average;
mod refine;
#[cfg(test)]
mod tests;
mod topology;

use glam::DVec3;
use std::collections::HashSet;
use topology::Topology;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubdivisionError {
    #[error("face {face} uses vertex {vertex}, but the mesh has {count} vertices")]
    IndexOutOfRange { face: usize, vertex: u32, count: usize },
    #[error(
        "face {face} has {corners} corners, {distinct} of them distinct: a face needs at least 3 different vertices"
    )]
    DegenerateFace { face: usize, corners: usize, distinct: usize },
    #[error(
        "the edge from {from} to {to} is on more than two faces, or on two of opposite orientation: \
         subdivision needs a consistently oriented 2-manifold (split or reorient the mesh there)"
    )]
    NonManifoldEdge { from: DVec3, to: DVec3 },
    #[error(
        "the vertex at {at} joins separate fans of faces (a non-manifold vertex): \
         subdivision needs a 2-manifold (split the mesh there)"
    )]
    NonManifoldVertex { at: DVec3 },
    #[error("the interior vertex at {at} is on only {valence} faces: subdivision needs at least 3")]
    LowValence { at: DVec3, valence: usize },
    #[error("faces {} and {} share more than one edge: subdivision needs them to share at most one", faces.0, faces.1)]
    SharedEdges { faces: (u32, u32) },
}

/// Which scheme, i.e. how many averaging steps follow the doubling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scheme {
    /// n = 3. Edges whose faces meet at more than `crease_angle` (radians,
    /// between their normals) are sharp.
    CatmullClark { crease_angle: Option<f64> },
    /// n = 2.
    DooSabin,
}

/// A polygon mesh: positions, and faces as loops of vertex numbers,
/// counter-clockwise from the front. Every vertex is on a face.
#[derive(Debug, Clone, PartialEq)]
pub struct PolyMesh {
    positions: Vec<DVec3>,
    faces: Vec<Vec<u32>>,
}

impl PolyMesh {
    /// Vertices no face uses are dropped (the rest are renumbered in order).
    pub fn new(positions: Vec<DVec3>, faces: Vec<Vec<u32>>) -> Result<PolyMesh, SubdivisionError> {
        let count = positions.len();
        let mut renumber = vec![u32::MAX; count];
        for (face, corners) in faces.iter().enumerate() {
            for &vertex in corners {
                *renumber.get_mut(vertex as usize).ok_or(SubdivisionError::IndexOutOfRange {
                    face,
                    vertex,
                    count,
                })? = 0;
            }
        }
        let mut kept = Vec::with_capacity(count);
        for (v, r) in renumber.iter_mut().enumerate() {
            if *r == 0 {
                *r = kept.len() as u32;
                kept.push(positions[v]);
            }
        }
        let faces = faces.into_iter().map(|f| f.into_iter().map(|v| renumber[v as usize]).collect()).collect();
        Ok(PolyMesh { positions: kept, faces })
    }

    /// Welded triangles (counter-clockwise), each pair of coplanar
    /// triangles that share the longest edge of both merged into one quad
    /// (such a quad is convex; two triangles are coplanar when their
    /// normals agree to 1e-9).
    pub fn from_triangles(positions: Vec<DVec3>, triangles: &[[u32; 3]]) -> Result<PolyMesh, SubdivisionError> {
        let faces: Vec<Vec<u32>> = triangles.iter().map(|t| t.to_vec()).collect();
        let mesh = PolyMesh::new(positions, faces)?;
        let t = Topology::new(&mesh)?;
        let p = &mesh.positions;
        let length = |h: u32| p[t.origin[h as usize] as usize].distance(p[t.target(h) as usize]);
        let longest = |f: usize| {
            t.face_half_edges(f).fold(t.face_half_edges(f).start, |m, h| if length(h) > length(m) { h } else { m })
        };
        let normal = |f: usize| newell_normal(p, &mesh.faces[f]).normalize_or_zero();
        let mut merged = vec![false; mesh.faces.len()];
        let mut faces = Vec::with_capacity(mesh.faces.len());
        for f in 0..mesh.faces.len() {
            if merged[f] {
                continue;
            }
            let h = longest(f);
            let twin = t.twin[h as usize];
            let g = if twin == topology::NONE { f } else { t.face[twin as usize] as usize };
            if g > f && !merged[g] && longest(g) == twin && normal(f).dot(normal(g)) > 1.0 - 1e-9 {
                merged[g] = true;
                let (a, b, c) = (t.origin[h as usize], t.target(h), t.origin[t.prev(h) as usize]);
                let d = t.origin[t.prev(twin) as usize];
                faces.push(vec![a, d, b, c]);
            } else {
                faces.push(mesh.faces[f].clone());
            }
        }
        Ok(PolyMesh { positions: mesh.positions, faces })
    }

    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    pub fn faces(&self) -> &[Vec<u32>] {
        &self.faces
    }

    /// Triangles, counter-clockwise as the faces: quads split along their
    /// shorter diagonal, other faces as fans from their first corner.
    pub fn triangles(&self) -> Vec<[u32; 3]> {
        let p = |v: u32| self.positions[v as usize];
        let mut out = Vec::new();
        for f in &self.faces {
            if let [a, b, c, d] = f[..] {
                if p(a).distance_squared(p(c)) <= p(b).distance_squared(p(d)) {
                    out.extend([[a, b, c], [a, c, d]]);
                } else {
                    out.extend([[a, b, d], [b, c, d]]);
                }
            } else {
                out.extend(f[1..].windows(2).map(|w| [f[0], w[0], w[1]]));
            }
        }
        out
    }
}

/// The mean of a face's corners.
fn centroid(positions: &[DVec3], face: &[u32]) -> DVec3 {
    face.iter().map(|&v| positions[v as usize]).sum::<DVec3>() / face.len() as f64
}

/// Newell's normal of a polygon: twice its area along its normal.
fn newell_normal(positions: &[DVec3], face: &[u32]) -> DVec3 {
    let n = face.len();
    (0..n).map(|i| positions[face[i] as usize].cross(positions[face[(i + 1) % n] as usize])).sum()
}

/// Edges (vertex pairs, smaller first) whose two faces' normals differ by
/// more than `angle` radians.
fn sharp_edges(mesh: &PolyMesh, t: &Topology, angle: f64) -> HashSet<(u32, u32)> {
    let normals: Vec<DVec3> =
        mesh.faces.iter().map(|f| newell_normal(&mesh.positions, f).normalize_or_zero()).collect();
    let cos = angle.cos();
    (0..t.half_edge_count() as u32)
        .filter(|&h| {
            let twin = t.twin[h as usize];
            twin != topology::NONE
                && h < twin
                && normals[t.face[h as usize] as usize].dot(normals[t.face[twin as usize] as usize]) < cos
        })
        .map(|h| {
            let (a, b) = (t.origin[h as usize], t.target(h));
            (a.min(b), a.max(b))
        })
        .collect()
}

/// `levels` levels of `scheme`. Numbering, for following elements across
/// levels: Catmull–Clark keeps the input's vertices first (vertex i of the
/// input is vertex i of the result); a level of Doo–Sabin makes one face
/// per vertex, then per edge, then per face of its input (face f of the
/// input gives face V + E + f, which keeps its centroid).
pub fn subdivide(mesh: &PolyMesh, scheme: Scheme, levels: u32) -> Result<PolyMesh, SubdivisionError> {
    let mut mesh = mesh.clone();
    let mut t = Topology::new(&mesh)?;
    let mut sharp = match scheme {
        Scheme::CatmullClark { crease_angle: Some(a) } => sharp_edges(&mesh, &t, a),
        _ => HashSet::new(),
    };
    for _ in 0..levels {
        let (split, halves) = refine::linear_split(&mesh, &t, &sharp);
        let st = Topology::new(&split)?;
        mesh = match scheme {
            Scheme::CatmullClark { .. } => {
                PolyMesh { positions: average::catmull_clark(&split, &st, &halves), faces: split.faces }
            }
            Scheme::DooSabin => average::dual(&split, &st),
        };
        sharp = halves;
        t = Topology::new(&mesh)?;
    }
    Ok(mesh)
}

/// How many triangles `PolyMesh::triangles` of `subdivide(mesh, scheme,
/// levels)` will have, from counts alone (vertices V, edges E, faces F,
/// corners C, boundary edges B), without building it. Saturates.
pub fn predicted_triangles(mesh: &PolyMesh, scheme: Scheme, levels: u32) -> Result<u64, SubdivisionError> {
    let t = Topology::new(mesh)?;
    let boundary = (0..t.half_edge_count() as u32).filter(|&h| t.is_boundary(h)).count() as u64;
    let (mut v, mut e, mut f) = (mesh.positions.len() as u64, t.edge_count as u64, mesh.faces.len() as u64);
    let (mut c, mut b) = (t.half_edge_count() as u64, boundary);
    for _ in 0..levels {
        // The split: V + E + F vertices, 2E + C edges, C quads.
        let (sv, se, sf, sc, sb) = (v + e + f, (2 * e).saturating_add(c), c, c.saturating_mul(4), 2 * b);
        (v, e, f, c, b) = match scheme {
            Scheme::CatmullClark { .. } => (sv, se, sf, sc, sb),
            // The dual, closed by a vertex on each boundary edge.
            Scheme::DooSabin => (sf + sb, se + sb, sv, sc.saturating_add(2 * sb), sb),
        };
    }
    let _ = v;
    Ok(c.saturating_sub(2 * f))
}
