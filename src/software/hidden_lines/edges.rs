//! The edges of a hidden-line drawing (lecture sections 33, 37, 38): each
//! object's world mesh cut by the view volume's near and far planes and
//! the user clip planes (each triangle clipped as a convex polygon in
//! world space by `software::clip`'s Sutherland–Hodgman, against planes
//! taken from the clip matrix: clipping in clip space), then welded and linked by `scene::halfedge` (its grid
//! weld, its twins), and its edges classified for one view:
//! - boundary: an edge with one face (a cut by a clip plane makes these
//!   too), or a non-manifold one (more than two faces, or two that
//!   disagree in orientation): always drawn;
//! - silhouette: between a front face and a back or edge-on one;
//! - crease: between two faces of the same facing whose normals differ by
//!   more than the crease angle (0° between coplanar faces, 90° at a
//!   cube's edge);
//! - none: everything else, edges between coplanar faces (normals within
//!   [`COPLANAR_DEG`]) whatever the crease angle, such as a quad's
//!   diagonal or the fan that re-triangulates a clipped triangle.
//!
//! Oracle: the tests below (a cube's edges by class), and the drawings
//! against ray casts in tests/hidden_lines.rs.

use super::view::{Facing, View};
use super::Error;
use crate::scene::halfedge::HalfEdgeMesh;
use crate::scene::Scene;
use crate::software::clip::clip_polygon;
use glam::{DVec3, DVec4};
use std::collections::HashMap;

/// Faces whose normals are closer than this (degrees) are coplanar: the
/// edge between them is never drawn.
pub const COPLANAR_DEG: f64 = 0.01;

/// What kind of line an edge is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    Silhouette,
    Crease,
    Boundary,
}

impl Class {
    pub const ALL: [Class; 3] = [Class::Silhouette, Class::Crease, Class::Boundary];

    pub fn name(self) -> &'static str {
        match self {
            Class::Silhouette => "silhouette",
            Class::Crease => "crease",
            Class::Boundary => "boundary",
        }
    }
}

/// A triangle of the welded surface.
#[derive(Debug, Clone, Copy)]
pub struct Face {
    /// Counter-clockwise from the front.
    pub v: [u32; 3],
    /// Unit normal.
    pub normal: DVec3,
    /// Whether its back hides too (a double-sided material).
    pub double_sided: bool,
}

/// An undirected edge and the faces along it.
#[derive(Debug, Clone)]
pub struct Edge {
    pub v: [u32; 2],
    /// Each face along it, and whether that face runs from `v[0]` to `v[1]`.
    pub faces: Vec<(u32, bool)>,
}

/// Every object of a scene, clipped and welded, in one numbering.
#[derive(Debug, Clone, Default)]
pub struct Surface {
    pub positions: Vec<DVec3>,
    pub faces: Vec<Face>,
    pub edges: Vec<Edge>,
}

impl Surface {
    /// The scene's objects cut by `planes` (each keeps k · (p, 1) >= 0).
    /// A non-finite vertex is an error naming the object.
    pub fn new(scene: &Scene, planes: &[DVec4]) -> Result<Surface, Error> {
        let mut surface = Surface::default();
        for object in &scene.objects {
            let mesh = object.world_mesh();
            if let Some(i) = mesh.positions.iter().position(|p| !p.is_finite()) {
                return Err(Error::NonFinite { object: object.name.clone(), vertex: i });
            }
            let mut triangles = Vec::with_capacity(mesh.positions.len());
            for t in mesh.positions.chunks_exact(3) {
                let mut polygon: Vec<DVec3> = t.iter().map(|p| p.as_dvec3()).collect();
                for &k in planes {
                    polygon = clip_polygon(&polygon, |p| k.dot(p.extend(1.0)));
                    if polygon.is_empty() {
                        break;
                    }
                }
                for i in 2..polygon.len() {
                    triangles.extend([polygon[0], polygon[i - 1], polygon[i]].map(|p| p.as_vec3()));
                }
            }
            let extent =
                triangles.iter().fold((glam::Vec3::MAX, glam::Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
            let tolerance = 1e-5 * (extent.1 - extent.0).max_element().max(0.0);
            surface.push(&HalfEdgeMesh::from_triangles(&triangles, tolerance), object.material.double_sided);
        }
        Ok(surface)
    }

    /// Append a welded mesh.
    fn push(&mut self, mesh: &HalfEdgeMesh, double_sided: bool) {
        let (first_vertex, first_face) = (self.positions.len() as u32, self.faces.len() as u32);
        self.positions.extend(mesh.positions.iter().map(|p| p.as_dvec3()));
        for f in 0..mesh.face_count() as u32 {
            let v = [0, 1, 2].map(|k| mesh.origin(3 * f + k));
            let p = v.map(|i| mesh.positions[i as usize].as_dvec3());
            let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize_or_zero();
            self.faces.push(Face { v: v.map(|i| first_vertex + i), normal, double_sided });
        }
        // Twinned half-edges make one edge; the others are grouped by their
        // end points (one: a boundary; more: non-manifold).
        let mut open: HashMap<(u32, u32), Vec<(u32, bool)>> = HashMap::new();
        for h in 0..mesh.half_edges.len() as u32 {
            let (a, b) = (mesh.origin(h), mesh.target(h));
            let face = first_face + mesh.face(h);
            match mesh.twin(h) {
                Some(t) if h < t => self.edges.push(Edge {
                    v: [first_vertex + a, first_vertex + b],
                    faces: vec![(face, true), (first_face + mesh.face(t), false)],
                }),
                Some(_) => {}
                None => open.entry((a.min(b), a.max(b))).or_default().push((face, a < b)),
            }
        }
        let mut open: Vec<_> = open.into_iter().collect();
        open.sort_by_key(|(k, _)| *k);
        for ((a, b), faces) in open {
            self.edges.push(Edge { v: [first_vertex + a, first_vertex + b], faces });
        }
    }

    /// Each face's facing in `view`.
    pub fn facings(&self, view: &View) -> Vec<Facing> {
        self.faces.iter().map(|f| view.facing(self.positions[f.v[0] as usize], f.normal)).collect()
    }

    /// Edge `e`'s class in a view with these `facings`, or None where it
    /// is not drawn; `crease_deg` is the crease angle.
    pub fn class(&self, e: usize, facings: &[Facing], crease_deg: f64) -> Option<Class> {
        let faces = &self.edges[e].faces;
        let [(f, f_forward), (g, g_forward)] = faces.as_slice() else { return Some(Class::Boundary) };
        if f_forward == g_forward {
            return Some(Class::Boundary); // two faces that disagree in orientation
        }
        let (sf, sg) = (facings[*f as usize], facings[*g as usize]);
        if (sf == Facing::Front) != (sg == Facing::Front) {
            return Some(Class::Silhouette);
        }
        let cos = self.faces[*f as usize].normal.dot(self.faces[*g as usize].normal);
        let limit = crease_deg.max(COPLANAR_DEG).to_radians().cos();
        (cos < limit).then_some(Class::Crease)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::scene::{primitives, Material, Object};

    pub(crate) fn cube_scene() -> Scene {
        let mut scene = crate::scene::cornell::cornell_box();
        let material = Material::lambert(glam::Vec3::ONE, glam::Vec3::ZERO);
        scene.objects = vec![Object::new("cube", primitives::cuboid(glam::Vec3::splat(0.5)), material)];
        scene
    }

    /// A camera seeing three faces of the cube, none edge-on.
    pub(crate) fn general_camera(scene: &Scene) -> crate::scene::Camera {
        let mut camera = scene.camera;
        camera.position = glam::Vec3::new(2.0, 1.5, 3.0);
        camera.direction = -camera.position.normalize();
        camera.up = glam::Vec3::Y;
        camera.far = 20.0;
        camera
    }

    #[test]
    fn a_cube_welds_to_8_vertices_and_18_edges_and_its_diagonals_are_never_drawn() {
        let scene = cube_scene();
        let surface = Surface::new(&scene, &[]).unwrap();
        assert_eq!((surface.positions.len(), surface.edges.len(), surface.faces.len()), (8, 18, 12));
        let view = View::new(&general_camera(&scene), (64, 64));
        let facings = surface.facings(&view);
        assert_eq!(facings.iter().filter(|f| **f == Facing::Front).count(), 6, "three faces seen");
        let mut count: HashMap<Option<Class>, usize> = HashMap::new();
        for e in 0..surface.edges.len() {
            *count.entry(surface.class(e, &facings, 30.0)).or_default() += 1;
        }
        // Six silhouette edges around, three creases between the visible
        // faces, three between the hidden ones; six diagonals.
        assert_eq!(count[&Some(Class::Silhouette)], 6);
        assert_eq!(count[&Some(Class::Crease)], 6);
        assert_eq!(count[&None], 6);
        assert!(!count.contains_key(&Some(Class::Boundary)));
        // Creases above 91 degrees: none left; a cube has nothing sharper.
        let sharper = (0..18).filter(|&e| surface.class(e, &facings, 91.0) == Some(Class::Crease)).count();
        assert_eq!(sharper, 0);
    }

    #[test]
    fn a_clip_plane_cuts_the_cube_open_with_boundary_edges_along_the_cut() {
        let scene = cube_scene();
        let cut = DVec4::new(0.0, -1.0, 0.0, 0.1); // keep y <= 0.1
        let surface = Surface::new(&scene, &[cut]).unwrap();
        assert!(surface.positions.iter().all(|p| p.y <= 0.1 + 1e-6));
        let view = View::new(&scene.camera, (64, 64));
        let facings = surface.facings(&view);
        let rim: Vec<_> = (0..surface.edges.len())
            .filter(|&e| surface.class(e, &facings, 30.0) == Some(Class::Boundary))
            .map(|e| surface.edges[e].v.map(|v| surface.positions[v as usize]))
            .collect();
        assert!(!rim.is_empty());
        assert!(rim.iter().flatten().all(|p| (p.y - 0.1).abs() < 1e-6), "boundaries lie on the cut: {rim:?}");
        // The rim is the square at y = 0.1, its four sides once each (cut
        // triangles' pieces are welded back together along it).
        let length: f64 = rim.iter().map(|[a, b]| (*a - *b).length()).sum();
        assert!((length - 4.0).abs() < 1e-5, "{length}");
    }

    #[test]
    fn a_non_finite_vertex_is_refused_by_object() {
        let mut scene = cube_scene();
        let mut mesh = (*scene.objects[0].mesh).clone();
        mesh.positions[4].x = f32::NAN;
        scene.objects[0].mesh = std::sync::Arc::new(mesh);
        let e = Surface::new(&scene, &[]).unwrap_err().to_string();
        assert!(e.contains("`cube`") && e.contains("vertex 4"), "{e}");
    }
}
