//! An indexed triangle mesh of plain vectors, what the curve, patch and
//! sweep tessellators of `geom` return (the scene turns it into its own
//! mesh type): positions, unit normals (exact, from the surfaces'
//! partials), and triangles counter-clockwise seen from the normals' side.
//!
//! Oracle: its users' tests (areas, closedness after welding).

use glam::DVec3;

/// Why a tessellator made no mesh.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TessellationError {
    #[error("the tessellation would make more than {0} triangles: raise the tolerance")]
    Budget(usize),
    #[error("the surface is not finite at (u, v) = ({0}, {1})")]
    NotFinite(f64, f64),
}

#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    pub positions: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Add a vertex, returning its index.
    pub fn vertex(&mut self, position: DVec3, normal: DVec3) -> u32 {
        self.positions.push(position);
        self.normals.push(normal);
        self.positions.len() as u32 - 1
    }

    /// Add `other`'s vertices and triangles.
    pub fn append(&mut self, other: &TriMesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|i| i + base)));
    }

    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The sum of the triangles' areas.
    pub fn area(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                (b - a).cross(c - a).length() / 2.0
            })
            .sum()
    }

    /// The enclosed volume by the divergence theorem (for closed meshes).
    pub fn volume(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }
}
