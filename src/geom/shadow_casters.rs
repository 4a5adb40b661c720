//! Shadow-volume casters (lecture section 40, on the half-edge B-rep of
//! section 33): each casting object's world triangles welded into a
//! half-edge mesh, refused unless it is a closed 2-manifold, and flattened
//! into what the extrusion compute shader reads: three corners per
//! triangle and, per edge, the triangle across it. An open mesh may instead
//! be cast face by face (the lecture's elementary volumes).
//!
//! Oracle: the tests (a closed box has every neighbour, and its silhouette
//! from a light is the ring of edges between faces toward and away from the
//! light; an open box and a fin are refused by name with their edge
//! counts). The GPU's volumes are checked against the ray-cast oracle in
//! tests/shadows.rs.

use crate::scene::halfedge::HalfEdgeMesh;
use crate::scene::{AlphaMode, Object, Scene};
use glam::Vec3;

/// Welding tolerance for casters (metres): corners closer than this are one
/// vertex, so that a mesh written with split vertices is still closed.
pub const WELD_TOLERANCE: f32 = 1e-5;

/// `across` of a triangle of an open mesh cast face by face
/// (`open_faces`): it has no neighbours.
pub const OPEN: u32 = u32::MAX;

/// The casters of a scene, flattened.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Casters {
    /// Three welded world-space corners per triangle, counter-clockwise
    /// from outside.
    pub corners: Vec<Vec3>,
    /// Per triangle, the triangle across each edge (corner k to k + 1);
    /// [`OPEN`] for a triangle of an open mesh cast face by face.
    pub across: Vec<[u32; 3]>,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CasterError {
    #[error(
        "scene `{scene}`: object `{object}` cannot cast shadow volumes: it is not a closed 2-manifold \
         ({open} open edges{first_open}, {non_manifold} non-manifold edges); close the mesh, \
         set `casts_shadows = false` on it, or cast open meshes face by face (`[render] open_casters = \"faces\"`)"
    )]
    NotClosed {
        scene: String,
        object: String,
        open: usize,
        non_manifold: usize,
        /// The first open edge's end points, where there is one.
        first_open: String,
    },
    #[error(
        "scene `{scene}`: object `{object}` has an alpha-masked material, whose holes a shadow volume \
         cannot follow; use shadow maps, or set `casts_shadows = false` on it"
    )]
    Masked { scene: String, object: String },
}

/// Whether an object occludes lights: it says it does, and it is not
/// blended (see-through surfaces take and cast no shadows, with either
/// technique and in the oracle).
pub fn casts(o: &Object) -> bool {
    o.casts_shadows && o.material.alpha_mode != AlphaMode::Blend
}

impl Casters {
    pub fn triangle_count(&self) -> usize {
        self.across.len()
    }

    /// The casting objects of `scene`, each checked closed.
    /// `open_faces`: cast an open mesh face by face instead of refusing it.
    pub fn of(scene: &Scene, open_faces: bool) -> Result<Casters, CasterError> {
        let mut out = Casters::default();
        for o in scene.objects.iter().filter(|o| casts(o)) {
            if let AlphaMode::Mask { .. } = o.material.alpha_mode {
                return Err(CasterError::Masked { scene: scene.name.clone(), object: o.name.clone() });
            }
            let world: Vec<Vec3> = o.world_positions().collect();
            let mesh = HalfEdgeMesh::from_triangles(&world, WELD_TOLERANCE);
            if !mesh.is_closed_manifold() && open_faces {
                out.corners.extend(&world);
                out.across.extend(std::iter::repeat_n([OPEN; 3], world.len() / 3));
                continue;
            }
            if !mesh.is_closed_manifold() {
                let first_open = mesh
                    .open_edges
                    .first()
                    .map_or(String::new(), |e| format!(", the first from {} to {}", e.from, e.to));
                return Err(CasterError::NotClosed {
                    scene: scene.name.clone(),
                    object: o.name.clone(),
                    open: mesh.open_edges.len(),
                    non_manifold: mesh.non_manifold_edges.len(),
                    first_open,
                });
            }
            out.append(&mesh);
        }
        Ok(out)
    }

    fn append(&mut self, mesh: &HalfEdgeMesh) {
        let first = self.across.len() as u32;
        for f in 0..mesh.face_count() as u32 {
            let h = 3 * f;
            self.corners.extend((h..h + 3).map(|e| mesh.positions[mesh.origin(e) as usize]));
            let across = |e: u32| first + mesh.face(mesh.twin(e).expect("closed: every half-edge has a twin"));
            self.across.push([across(h), across(h + 1), across(h + 2)]);
        }
    }

    fn triangle(&self, t: usize) -> [Vec3; 3] {
        [self.corners[3 * t], self.corners[3 * t + 1], self.corners[3 * t + 2]]
    }

    /// Whether triangle `t` faces a light at homogeneous `light` (w = 1: a
    /// point; w = 0: the direction toward a directional light), as the
    /// extrusion shader decides it.
    pub fn faces(&self, t: usize, light: glam::Vec4) -> bool {
        let [a, b, c] = self.triangle(t);
        (b - a).cross(c - a).dot(light.truncate() - a * light.w) > 0.0
    }

    /// The silhouette from `light`: the edges (triangle, edge index) of
    /// triangles facing away whose neighbour across faces the light. The
    /// CPU statement of the shader's rule, for tests and counts.
    pub fn silhouette(&self, light: glam::Vec4) -> Vec<(usize, usize)> {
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
    use crate::scene::{cornell, primitives, Material};
    use glam::Vec4;

    fn scene_of(objects: Vec<Object>) -> Scene {
        Scene { name: "test".into(), objects, ..cornell::cornell_box() }
    }

    #[test]
    fn a_closed_box_has_every_neighbour_and_a_ring_for_its_silhouette() {
        let boxed = Object::new("box", primitives::cuboid(Vec3::ONE), Material::lambert(Vec3::ONE, Vec3::ZERO));
        let c = Casters::of(&scene_of(vec![boxed]), false).unwrap();
        assert_eq!(c.triangle_count(), 12);
        for t in 0..12 {
            for k in 0..3 {
                let n = c.across[t][k] as usize;
                assert!(c.across[n].contains(&(t as u32)), "neighbours are mutual");
            }
        }
        // From straight above: the top faces the light, the bottom and the
        // sides face away; the silhouette is the top's four edges.
        let above = Vec4::new(0.0, 10.0, 0.0, 1.0);
        let ring = c.silhouette(above);
        assert_eq!(ring.len(), 4);
        for (t, k) in ring {
            let [a, b] = [c.corners[3 * t + k], c.corners[3 * t + (k + 1) % 3]];
            assert!(a.y == 1.0 && b.y == 1.0, "a top edge: {a} {b}");
        }
        // From a corner direction: three faces toward, three away, six edges.
        assert_eq!(c.silhouette(Vec4::new(1.0, 2.0, 3.0, 0.0)).len(), 6);
    }

    #[test]
    fn the_cornell_boxes_blocks_are_closed_and_its_walls_cast_nothing() {
        let c = Casters::of(&cornell::cornell_box(), false).unwrap();
        assert_eq!(c.triangle_count(), 2 * 12, "two blocks of six quads");
    }

    #[test]
    fn an_open_mesh_is_refused_by_name() {
        let mut open = primitives::cuboid(Vec3::ONE);
        open.positions.truncate(30); // drop the last face: four open edges
        open.normals.truncate(30);
        let o = Object::new("lidless", open, Material::lambert(Vec3::ONE, Vec3::ZERO));
        let e = Casters::of(&scene_of(vec![o]), false).unwrap_err();
        let CasterError::NotClosed { object, open, non_manifold, .. } = &e else { panic!("{e}") };
        assert_eq!((object.as_str(), *open, *non_manifold), ("lidless", 4, 0));
        assert!(e.to_string().contains("object `lidless` cannot cast shadow volumes"), "{e}");
        assert!(e.to_string().contains("set `casts_shadows = false`"), "{e}");
    }

    #[test]
    fn masked_casters_are_refused_and_blended_ones_cast_nothing() {
        let material = |alpha_mode| Material { alpha_mode, ..Material::lambert(Vec3::ONE, Vec3::ZERO) };
        let cube = |m| Object::new("fence", primitives::cuboid(Vec3::ONE), m);
        let masked = cube(material(crate::scene::AlphaMode::Mask { cutoff: 0.5 }));
        let e = Casters::of(&scene_of(vec![masked]), false).unwrap_err();
        assert!(
            matches!(e, CasterError::Masked { .. }) && e.to_string().contains("`fence` has an alpha-masked"),
            "{e}"
        );
        let blended = cube(material(crate::scene::AlphaMode::Blend));
        assert_eq!(Casters::of(&scene_of(vec![blended]), false).unwrap().triangle_count(), 0);
    }

    #[test]
    fn an_open_mesh_may_be_cast_face_by_face() {
        let teapot =
            Object::new("teapot", crate::scene::teapot::teapot(4, 1.0), Material::lambert(Vec3::ONE, Vec3::ZERO));
        let faces = teapot.mesh.positions.len() / 3;
        let c = Casters::of(&scene_of(vec![teapot]), true).unwrap();
        assert_eq!(c.triangle_count(), faces);
        assert!(c.across.iter().all(|a| *a == [OPEN; 3]));
    }
}
