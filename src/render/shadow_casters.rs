//! A scene's shadow-volume casters (lecture section 40, on the half-edge
//! B-rep of section 33): each occluding object's world triangles welded
//! into a half-edge mesh (`scene/halfedge.rs`), refused unless it is a
//! closed 2-manifold, or with [`OpenCasters::Faces`] an open one cast face
//! by face (the lecture's elementary volumes); flattened by
//! `geom/shadow_casters.rs` into what the extrusion shader reads.
//!
//! Oracle: the tests below (a closed box has every neighbour, and its
//! silhouette from a light is the ring of edges between faces toward and
//! away from the light; an open box and a masked caster are refused by
//! name with their edge counts); the GPU's volumes against the ray-cast
//! oracle in tests/shadows.rs.

use crate::geom::shadow_casters::Casters;
use crate::scene::halfedge::HalfEdgeMesh;
use crate::scene::{AlphaMode, Scene};
use crate::settings::OpenCasters;
use glam::Vec3;

/// Welding tolerance for casters (metres): corners closer than this are one
/// vertex, so that a mesh written with split vertices is still closed.
pub const WELD_TOLERANCE: f32 = 1e-5;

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

/// The occluding objects of `scene`, each checked closed unless `open`
/// casts open ones face by face.
pub fn casters(scene: &Scene, open: OpenCasters) -> Result<Casters, CasterError> {
    let mut out = Casters::default();
    for o in scene.objects.iter().filter(|o| o.occludes()) {
        if let AlphaMode::Mask { .. } = o.material.alpha_mode {
            return Err(CasterError::Masked { scene: scene.name.clone(), object: o.name.clone() });
        }
        let world: Vec<Vec3> = o.world_positions().collect();
        let mesh = HalfEdgeMesh::from_triangles(&world, WELD_TOLERANCE);
        if mesh.is_closed_manifold() {
            push_closed(&mut out, &mesh);
        } else if open == OpenCasters::Faces {
            out.push_faces(&world);
        } else {
            let first_open =
                mesh.open_edges.first().map_or(String::new(), |e| format!(", the first from {} to {}", e.from, e.to));
            return Err(CasterError::NotClosed {
                scene: scene.name.clone(),
                object: o.name.clone(),
                open: mesh.open_edges.len(),
                non_manifold: mesh.non_manifold_edges.len(),
                first_open,
            });
        }
    }
    Ok(out)
}

/// A closed mesh's welded corners and, per edge, the face across its twin.
fn push_closed(out: &mut Casters, mesh: &HalfEdgeMesh) {
    let faces = mesh.face_count() as u32;
    let corners = (0..3 * faces).map(|h| mesh.positions[mesh.origin(h) as usize]);
    let across_edge = |h: u32| mesh.face(mesh.twin(h).expect("closed: every half-edge has a twin"));
    let across = (0..faces).map(|f| [0, 1, 2].map(|k| across_edge(3 * f + k)));
    out.push_closed(corners, across);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{cornell, primitives, Material, Object};
    use glam::Vec4;

    fn scene_of(objects: Vec<Object>) -> Scene {
        Scene { name: "test".into(), objects, ..cornell::cornell_box() }
    }

    #[test]
    fn a_closed_box_has_every_neighbour_and_a_ring_for_its_silhouette() {
        let boxed = Object::new("box", primitives::cuboid(Vec3::ONE), Material::lambert(Vec3::ONE, Vec3::ZERO));
        let c = casters(&scene_of(vec![boxed]), OpenCasters::Refuse).unwrap();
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
        let c = casters(&cornell::cornell_box(), OpenCasters::Refuse).unwrap();
        assert_eq!(c.triangle_count(), 2 * 12, "two blocks of six quads");
    }

    #[test]
    fn an_open_mesh_is_refused_by_name() {
        let mut open = primitives::cuboid(Vec3::ONE);
        open.positions.truncate(30); // drop the last face: four open edges
        open.normals.truncate(30);
        let o = Object::new("lidless", open, Material::lambert(Vec3::ONE, Vec3::ZERO));
        let e = casters(&scene_of(vec![o]), OpenCasters::Refuse).unwrap_err();
        let CasterError::NotClosed { object, open, non_manifold, .. } = &e else { panic!("{e}") };
        assert_eq!((object.as_str(), *open, *non_manifold), ("lidless", 4, 0));
        assert!(e.to_string().contains("object `lidless` cannot cast shadow volumes"), "{e}");
        assert!(e.to_string().contains("set `casts_shadows = false`"), "{e}");
    }

    #[test]
    fn masked_casters_are_refused_and_blended_ones_cast_nothing() {
        let material = |alpha_mode| Material { alpha_mode, ..Material::lambert(Vec3::ONE, Vec3::ZERO) };
        let cube = |m| Object::new("fence", primitives::cuboid(Vec3::ONE), m);
        let masked = cube(material(AlphaMode::Mask { cutoff: 0.5 }));
        let e = casters(&scene_of(vec![masked]), OpenCasters::Refuse).unwrap_err();
        assert!(
            matches!(e, CasterError::Masked { .. }) && e.to_string().contains("`fence` has an alpha-masked"),
            "{e}"
        );
        let blended = cube(material(AlphaMode::Blend));
        assert_eq!(casters(&scene_of(vec![blended]), OpenCasters::Refuse).unwrap().triangle_count(), 0);
    }

    #[test]
    fn an_open_mesh_may_be_cast_face_by_face() {
        let teapot =
            Object::new("teapot", crate::scene::teapot::teapot(4, 1.0), Material::lambert(Vec3::ONE, Vec3::ZERO));
        let faces = teapot.mesh.positions.len() / 3;
        let c = casters(&scene_of(vec![teapot]), OpenCasters::Faces).unwrap();
        assert_eq!(c.triangle_count(), faces);
        assert!(c.across.iter().all(|a| *a == [crate::geom::shadow_casters::OPEN; 3]));
    }
}
