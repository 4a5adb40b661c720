//! Vertex attributes a mesh may lack: smooth normals with a crease angle
//! (lecture section 44, Gouraud and Phong shading need vertex normals) and
//! MikkTSpace tangents (the `mikktspace` crate) for normal maps.
//!
//! Oracle: the tests below (a cube keeps flat faces under a 30° crease and
//! a fine sphere's normals approach the radial direction; tangents are
//! orthogonal to the normals and follow +u on a planar grid).

use super::Mesh;
use glam::{Vec3, Vec4};
use std::collections::HashMap;

/// Corner normals for a triangle soup: at each corner, the average of the
/// face normals of the triangles sharing that position whose normal is
/// within `crease_deg` of this triangle's, weighted by the corner angle
/// (so the result does not depend on how a face is triangulated).
/// `crease_deg = 0` gives flat normals. Degenerate triangles get the
/// normal of their neighbours, or +y when they have none.
pub fn crease_normals(positions: &[Vec3], crease_deg: f32) -> Vec<Vec3> {
    let faces: Vec<Vec3> =
        positions.chunks_exact(3).map(|t| (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero()).collect();
    // Each corner's angle, once (degenerate corners weigh nothing).
    let angles: Vec<f32> = (0..positions.len())
        .map(|c| {
            let t = c / 3 * 3;
            let (p, a, b) = (positions[c], positions[t + (c + 1) % 3], positions[t + (c + 2) % 3]);
            nan_to_zero((a - p).angle_between(b - p))
        })
        .collect();
    let mut corners_at: HashMap<[u32; 3], Vec<usize>> = HashMap::new();
    for (c, p) in positions.iter().enumerate() {
        corners_at.entry(p.to_array().map(f32::to_bits)).or_default().push(c);
    }
    let cos_crease = crease_deg.to_radians().cos();
    (0..positions.len())
        .map(|c| {
            let own = faces[c / 3];
            let shared = &corners_at[&positions[c].to_array().map(f32::to_bits)];
            let sum: Vec3 = shared
                .iter()
                .filter(|&&o| o / 3 == c / 3 || (own != Vec3::ZERO && faces[o / 3].dot(own) >= cos_crease - 1e-6))
                .map(|&o| faces[o / 3] * angles[o])
                .sum();
            let n = sum.normalize_or_zero();
            if n != Vec3::ZERO {
                n
            } else {
                shared.iter().map(|&o| faces[o / 3]).sum::<Vec3>().try_normalize().unwrap_or(Vec3::Y)
            }
        })
        .collect()
}

fn nan_to_zero(x: f32) -> f32 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

struct Soup<'a> {
    mesh: &'a Mesh,
    tangents: Vec<Vec4>,
}

impl mikktspace::Geometry for Soup<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangle_count()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[face * 3 + vert].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[face * 3 + vert].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.mesh.uvs[face * 3 + vert].to_array()
    }
    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        self.tangents[face * 3 + vert] = Vec4::from_array(tangent);
    }
}

/// MikkTSpace tangents for a mesh with normals and UVs (`None` when it
/// has no UVs, or the generator gives up on it). Triangles without a
/// usable UV parametrisation get a tangent orthogonal to their normal.
pub fn mikktspace_tangents(mesh: &Mesh) -> Option<Vec<Vec4>> {
    if mesh.uvs.len() != mesh.positions.len() || mesh.normals.len() != mesh.positions.len() {
        return None;
    }
    let mut soup = Soup { mesh, tangents: vec![Vec4::ZERO; mesh.positions.len()] };
    if !mikktspace::generate_tangents(&mut soup) {
        return None;
    }
    let tangents = soup
        .tangents
        .into_iter()
        .zip(&mesh.normals)
        .map(|(t, n)| {
            if t.truncate().is_finite() && t.truncate().length() > 0.5 {
                t
            } else {
                n.any_orthonormal_vector().extend(1.0)
            }
        })
        .collect();
    Some(tangents)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::primitives;
    use glam::Vec2;

    #[test]
    fn a_cube_keeps_flat_faces_under_a_crease_angle_and_rounds_without_one() {
        let cube = primitives::cuboid(Vec3::ONE);
        let creased = crease_normals(&cube.positions, 30.0);
        for (n, flat) in creased.iter().zip(&cube.normals) {
            assert!(n.distance(*flat) < 1e-6, "{n} != {flat}");
        }
        let smooth = crease_normals(&cube.positions, 180.0);
        for (n, p) in smooth.iter().zip(&cube.positions) {
            // Corners are symmetric: the angle-weighted normal is the diagonal.
            assert!(n.distance(p.normalize()) < 1e-5, "{n} at {p}");
        }
    }

    #[test]
    fn generated_sphere_normals_approach_the_radial_direction() {
        let sphere = primitives::sphere(1.0, 64);
        let normals = crease_normals(&sphere.positions, 60.0);
        let worst = normals.iter().zip(&sphere.positions).map(|(n, p)| n.angle_between(*p)).fold(0.0, f32::max);
        assert!(worst < 3f32.to_radians(), "worst {} degrees", worst.to_degrees());
    }

    #[test]
    fn tangents_of_a_planar_grid_follow_u_and_are_orthogonal_to_the_normal() {
        let mut mesh = Mesh::default();
        mesh.push_quad([Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y], Vec3::Z);
        mesh.uvs = mesh.positions.iter().map(|p| Vec2::new(p.x, 1.0 - p.y)).collect();
        let tangents = mikktspace_tangents(&mesh).unwrap();
        for (t, n) in tangents.iter().zip(&mesh.normals) {
            assert!(t.truncate().distance(Vec3::X) < 1e-5, "{t}");
            assert!(t.truncate().dot(*n).abs() < 1e-6);
            // v grows downward while y grows upward: the bitangent is -y = w · n × t.
            assert_eq!(t.w, -1.0);
        }
    }
}
