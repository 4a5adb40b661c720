//! Shadow-volume casters, flattened (lecture section 40): what the
//! extrusion compute shader reads, three corners per triangle and, per
//! edge, the triangle across it, built from plain data (a closed mesh's
//! corners and the faces across its edges, or triangles cast face by face,
//! the lecture's elementary volumes); and the silhouette rule the shader
//! applies, stated on the CPU. The scene's casters are welded and checked
//! closed above, in `render/shadow_casters.rs`.
//!
//! Oracle: the tests below (a tetrahedron's silhouette from a light, by
//! hand), those of `render/shadow_casters.rs` on welded meshes, and the
//! GPU's volumes against the ray-cast oracle in tests/shadows.rs.

use glam::{Vec3, Vec4};

/// `across` of a triangle cast face by face: it has no neighbours.
pub const OPEN: u32 = u32::MAX;

/// Casters, flattened.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Casters {
    /// Three world-space corners per triangle, counter-clockwise from
    /// outside.
    pub corners: Vec<Vec3>,
    /// Per triangle, the triangle across each edge (corner k to k + 1);
    /// [`OPEN`] for a triangle cast face by face.
    pub across: Vec<[u32; 3]>,
}

impl Casters {
    pub fn triangle_count(&self) -> usize {
        self.across.len()
    }

    /// Append a closed mesh: `corners` three per face, counter-clockwise
    /// from outside, and per face the mesh's own face across each of its
    /// edges (numbered from 0 within the mesh).
    pub fn push_closed(&mut self, corners: impl IntoIterator<Item = Vec3>, across: impl IntoIterator<Item = [u32; 3]>) {
        let first = self.across.len() as u32;
        self.corners.extend(corners);
        self.across.extend(across.into_iter().map(|a| a.map(|f| first + f)));
        debug_assert_eq!(self.corners.len(), 3 * self.across.len(), "three corners a face");
    }

    /// Append triangles (three corners each) cast face by face.
    pub fn push_faces(&mut self, corners: &[Vec3]) {
        self.corners.extend(corners);
        self.across.extend(std::iter::repeat_n([OPEN; 3], corners.len() / 3));
    }

    fn triangle(&self, t: usize) -> [Vec3; 3] {
        [self.corners[3 * t], self.corners[3 * t + 1], self.corners[3 * t + 2]]
    }

    /// Whether triangle `t` faces a light at homogeneous `light` (w = 1: a
    /// point; w = 0: the direction toward a directional light), as the
    /// extrusion shader decides it.
    pub fn faces(&self, t: usize, light: Vec4) -> bool {
        let [a, b, c] = self.triangle(t);
        (b - a).cross(c - a).dot(light.truncate() - a * light.w) > 0.0
    }

    /// The silhouette from `light`: the edges (triangle, edge index) of
    /// triangles facing away whose neighbour across faces the light. The
    /// CPU statement of the shader's rule, for tests and counts.
    pub fn silhouette(&self, light: Vec4) -> Vec<(usize, usize)> {
        (0..self.triangle_count())
            .filter(|&t| self.across[t][0] != OPEN && !self.faces(t, light))
            .flat_map(|t| (0..3).map(move |k| (t, k)))
            .filter(|&(t, k)| self.faces(self.across[t][k] as usize, light))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tetrahedron (0, x, y, z): its four faces outward and, per edge,
    /// the face across (worked out by hand).
    fn tetrahedron(offset: Vec3) -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let [a, b, c, d] = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z].map(|p| p + offset);
        let corners = vec![a, c, b, a, b, d, a, d, c, b, c, d];
        (corners, vec![[2, 3, 1], [0, 3, 2], [1, 3, 0], [0, 2, 1]])
    }

    #[test]
    fn a_tetrahedrons_silhouette_from_beyond_its_slanted_face_is_that_faces_ring() {
        let mut c = Casters::default();
        let (corners, across) = tetrahedron(Vec3::ZERO);
        c.push_closed(corners, across);
        let toward = Vec4::new(1.0, 1.0, 1.0, 0.0);
        assert_eq!((0..4).filter(|&t| c.faces(t, toward)).collect::<Vec<_>>(), [3]);
        // Each face away from the light meets the slanted one along its edge 1.
        assert_eq!(c.silhouette(toward), [(0, 1), (1, 1), (2, 1)]);
        // From below the base (a point light): the base alone faces it.
        let below = Vec4::new(0.2, 0.2, -5.0, 1.0);
        assert_eq!(c.silhouette(below).len(), 3);
        assert!(c.silhouette(below).iter().all(|&(t, _)| t != 0));
    }

    #[test]
    fn a_second_mesh_numbers_its_neighbours_after_the_first_and_faces_have_none() {
        let mut c = Casters::default();
        for offset in [Vec3::ZERO, Vec3::splat(3.0)] {
            let (corners, across) = tetrahedron(offset);
            c.push_closed(corners, across);
        }
        assert_eq!(c.across[4], [6, 7, 5]);
        let (corners, _) = tetrahedron(-Vec3::splat(3.0));
        c.push_faces(&corners);
        assert_eq!((c.triangle_count(), c.corners.len()), (12, 36));
        assert!(c.across[8..].iter().all(|a| *a == [OPEN; 3]));
        // The open faces give no silhouette; each tetrahedron gives its own.
        assert_eq!(c.silhouette(Vec4::new(1.0, 1.0, 1.0, 0.0)).len(), 6);
    }
}
