//! The scene model (lecture sections 2, 5, 7, 8): meshes, materials, point
//! lights and the camera with its projections. Knows nothing of Vulkan.
//!
//! Units are metres, the world is right-handed with y up, and front faces are
//! counter-clockwise seen from outside (DESIGN.md, Conventions).

pub mod animation;
pub mod attributes;
pub mod bounds;
pub mod bump;
pub mod camera;
pub mod color;
pub mod cornell;
pub mod csg;
pub mod environment;
pub mod framing;
pub mod gltf;
mod gltf_animation;
mod gltf_material;
mod gltf_primitive;
pub mod halfedge;
pub mod light_block;
pub mod light_views;
pub mod lighting;
pub mod lightmap;
pub mod material;
pub mod primitives;
pub mod stereo;
pub mod teapot;

pub use camera::{Camera, Frustum, Projection};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
pub use material::{AlphaMode, Material, Optics, Slot, Texture, UvMap};
use std::sync::Arc;

/// A triangle list: three consecutive vertices per triangle, counter-clockwise
/// seen from the side the normals point to. `uvs` (TEXCOORD_0), `uvs1`
/// (TEXCOORD_1), `tangents` and `colors` are either empty (absent: the renderer uses (0, 0), no normal mapping
/// and white) or one per vertex. A tangent's w is the bitangent's sign:
/// bitangent = w · normal × tangent (glTF, MikkTSpace).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub uvs1: Vec<Vec2>,
    pub tangents: Vec<Vec4>,
    pub colors: Vec<Vec4>,
}

impl From<&crate::geom::implicit::Surface> for Mesh {
    /// A polygonised level set's triangles, unindexed, with the field's
    /// gradient normals.
    fn from(surface: &crate::geom::implicit::Surface) -> Mesh {
        let (positions, normals) = surface.triangle_soup();
        Mesh { positions, normals, ..Mesh::default() }
    }
}

impl Mesh {
    /// A triangle list from `geom`'s indexed mesh (curves, patches, sweeps
    /// tessellated with their exact normals).
    pub fn from_indexed(m: &crate::geom::trimesh::TriMesh) -> Mesh {
        let corners = m.triangles.iter().flatten().map(|&i| i as usize);
        Mesh {
            positions: corners.clone().map(|i| m.positions[i].as_vec3()).collect(),
            normals: corners.map(|i| m.normals[i].as_vec3()).collect(),
            ..Mesh::default()
        }
    }

    pub fn triangle_count(&self) -> usize {
        self.positions.len() / 3
    }

    /// The mesh under `m`: positions by `m`, normals by its inverse
    /// transpose and tangents by `m` (renormalised); a mirror (negative
    /// determinant) also reverses each triangle to stay counter-clockwise
    /// from outside, and flips the bitangent signs.
    pub fn transformed(&self, m: Mat4) -> Mesh {
        let normal_matrix = Mat3::from_mat4(m).inverse().transpose();
        let linear = Mat3::from_mat4(m);
        let mirror = m.determinant() < 0.0;
        let mut out = Mesh {
            positions: self.positions.iter().map(|p| m.transform_point3(*p)).collect(),
            normals: self.normals.iter().map(|n| (normal_matrix * *n).normalize()).collect(),
            uvs: self.uvs.clone(),
            uvs1: self.uvs1.clone(),
            tangents: self
                .tangents
                .iter()
                .map(|t| (linear * t.truncate()).normalize().extend(if mirror { -t.w } else { t.w }))
                .collect(),
            colors: self.colors.clone(),
        };
        if mirror {
            out.reverse_winding();
        }
        out
    }

    /// Swap the second and third vertex of every triangle.
    fn reverse_winding(&mut self) {
        fn swap<T>(v: &mut [T]) {
            for t in v.chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
        swap(&mut self.positions);
        swap(&mut self.normals);
        swap(&mut self.uvs);
        swap(&mut self.uvs1);
        swap(&mut self.tangents);
        swap(&mut self.colors);
    }

    /// Append a quad `a b c d` (in order around it) as the triangles
    /// (a, b, c) and (a, c, d), oriented so they face `toward` (a point on
    /// the quad's front side). Measured quads need not be planar, so each
    /// triangle gets its own flat normal.
    pub fn push_quad(&mut self, quad: [Vec3; 4], toward: Vec3) {
        let [a, b, c, d] = quad;
        let facing = (c - a).cross(d - b).dot(toward - a) >= 0.0;
        let (b, d) = if facing { (b, d) } else { (d, b) };
        for t in [[a, b, c], [a, c, d]] {
            let n = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
            self.positions.extend_from_slice(&t);
            self.normals.extend_from_slice(&[n; 3]);
        }
    }
}

/// An instance of a mesh: objects holding the same `Arc<Mesh>` share it
/// (the renderer uploads it once and draws them instanced). The transform
/// maps the mesh to world space and has a positive determinant (scene
/// files bake mirrors into a mesh of their own).
#[derive(Debug, Clone)]
pub struct Object {
    pub name: String,
    pub mesh: Arc<Mesh>,
    pub transform: Mat4,
    pub material: Material,
    /// Whether it occludes lights (for shadow volumes a caster must be a
    /// closed 2-manifold).
    pub casts_shadows: bool,
    /// The mesh tessellates the sphere of this radius about its origin
    /// (a scene file's `shape = "sphere"`): the ray tracer intersects that
    /// sphere (lecture section 59) where the transform keeps it one.
    pub sphere: Option<f32>,
    /// The mesh tessellates these bicubic Bézier nets (mesh space: a scene
    /// file's unreshaped `shape = "teapot"`): the ray tracers hit them
    /// directly (lecture section 60) when `true_surfaces` is on.
    pub patches: Option<Arc<Vec<crate::geom::bezier::Net>>>,
}

impl Object {
    /// An object with a mesh of its own, already in world space.
    pub fn new(name: &str, mesh: Mesh, material: Material) -> Object {
        Object {
            name: name.into(),
            mesh: Arc::new(mesh),
            transform: Mat4::IDENTITY,
            material,
            casts_shadows: true,
            sphere: None,
            patches: None,
        }
    }

    /// The sphere the ray tracer intersects instead of the mesh: its world
    /// centre and radius, when `sphere` is set and the transform is a
    /// similarity (uniform scale, rotation, translation; under any other
    /// the sphere became an ellipsoid, and its tessellation is traced).
    pub fn analytic_sphere(&self) -> Option<(glam::DVec3, f64)> {
        let r = self.sphere? as f64;
        let m = self.transform.as_dmat4();
        let [x, y, z] = [m.x_axis, m.y_axis, m.z_axis].map(|c| c.truncate());
        let s = x.length();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * s * s;
        let similar = close(y.length_squared(), s * s)
            && close(z.length_squared(), s * s)
            && close(x.dot(y), 0.0)
            && close(y.dot(z), 0.0)
            && close(z.dot(x), 0.0)
            && m.row(3) == glam::DVec4::W;
        (similar && s > 0.0).then(|| (m.w_axis.truncate(), r * s))
    }

    /// The mesh in world space.
    pub fn world_mesh(&self) -> Mesh {
        if self.transform == Mat4::IDENTITY {
            (*self.mesh).clone()
        } else {
            self.mesh.transformed(self.transform)
        }
    }

    /// World-space vertex positions.
    pub fn world_positions(&self) -> impl Iterator<Item = Vec3> + '_ {
        self.mesh.positions.iter().map(|p| self.transform.transform_point3(*p))
    }

    /// Whether it occludes lights: it says it casts shadows, and it is not
    /// blended (see-through surfaces take and cast no shadows, with either
    /// technique and in the oracle).
    pub fn occludes(&self) -> bool {
        self.casts_shadows && self.material.alpha_mode != AlphaMode::Blend
    }
}

/// A node of the scene tree (lecture section 34: scene trees and DAGs): a
/// glTF node, or a glTF file placed by a scene file, as the walk met it (a
/// node reached along two paths is two entries). Nodes are in depth-first
/// order, so a node's descendants are the entries up to `subtree_end`, and
/// the objects its subtree places are one contiguous range. Objects outside
/// every node (built-in objects) are roots of their own.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub name: String,
    /// One past the last descendant's index in `Scene::nodes`.
    pub subtree_end: usize,
    /// The objects of the whole subtree, as indices into `Scene::objects`.
    pub objects: std::ops::Range<usize>,
}

/// How a light emits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// From a point, isotropic, or with a cosine lobe about `lobe_axis`
    /// (one patch of a Lambertian area light).
    Point { lobe_axis: Option<Vec3> },
    /// From a point along `direction`: full intensity inside the inner cone,
    /// smoothly to none at the outer cone (half-angles, radians).
    Spot { direction: Vec3, inner: f32, outer: f32 },
    /// From infinitely far, travelling along `direction`.
    Directional { direction: Vec3 },
}

/// A light. `intensity` is radiant intensity (W/sr, RGB) for point and spot
/// lights, and irradiance normal to the light (W/m², RGB) for directional
/// ones; `position` is unused by directional lights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub position: Vec3,
    pub intensity: Vec3,
    pub kind: LightKind,
    /// Whether objects shadow it (when the scene has shadows at all).
    pub casts_shadows: bool,
    /// The lecture's distance attenuation (a, b, c): point and spot lights
    /// give intensity / (a d² + b d + c) at distance d (section 41).
    /// INVERSE_SQUARE is the physical law; directional lights ignore it.
    pub attenuation: Vec3,
    /// Whether it glows when glow is on (a scene file's `glow = true`):
    /// drawn as a billboard (settings/glow.rs) into the glow's sources.
    pub glow: bool,
}

/// Attenuation (1, 0, 0): the inverse-square law.
pub const INVERSE_SQUARE: Vec3 = Vec3::new(1.0, 0.0, 0.0);

/// The most lights the renderer takes (shaders/common/lights.glsl).
pub const MAX_LIGHTS: usize = 64;

/// A mesh that is the polygonised level set of `grid` (a scene file's
/// `shape = "implicit"`, lecture sections 67–68): made on the CPU when the
/// file loads (`geom::implicit`: its errors and triangle budget, and the
/// mesh the CPU reference and the software path draw), and again in
/// compute by the renderer (`render/implicit.rs`), whose mesh the GPU
/// paths draw in its place (the same vertices and indices: tests/implicit.rs).
#[derive(Debug, Clone)]
pub struct ImplicitSurface {
    /// The CPU's mesh, shared by every object drawing this surface.
    pub mesh: Arc<Mesh>,
    pub grid: Arc<crate::geom::implicit::Grid>,
    pub method: crate::geom::implicit::Method,
}

#[derive(Debug, Clone)]
pub struct Scene {
    pub name: String,
    pub objects: Vec<Object>,
    /// The scene tree over `objects`, for culling whole subtrees.
    pub nodes: Vec<Node>,
    pub lights: Vec<Light>,
    /// The textures materials refer to by index.
    pub textures: Vec<Texture>,
    /// Ambient radiance: every surface reflects albedo times this.
    pub ambient: Vec3,
    pub camera: Camera,
    /// Sky and ground radiance for materials with the hemispherical model
    /// (they reflect `ambient` from both when it is absent).
    pub hemisphere: Option<lighting::Hemisphere>,
    /// Whether the point lights stand in for the scene's emissive surfaces
    /// (the Cornell box's 16 samples of its light quad): a radiosity bake,
    /// which has the surfaces themselves, leaves them out, and so does a
    /// render with its lightmap.
    pub lights_stand_for_emitters: bool,
    /// The distant light around the scene (image-based lighting), added to
    /// the ambient and the lights; None: no environment light, a black
    /// background.
    pub environment: Option<environment::Environment>,
    /// The glTF node animations that move its objects (None: nothing
    /// moves); the viewer plays them (`animation.rs`).
    pub animation: Option<Arc<animation::SceneAnimation>>,
    /// Meshes that are implicit surfaces, which the renderer polygonises again in compute.
    pub implicit: Vec<ImplicitSurface>,
    /// CSG solids (`csg.rs`): only ray tracing draws them.
    pub csg: Vec<csg::CsgObject>,
}

/// Whether `p` is kept by every one of `planes`.
pub fn unclipped(planes: &[Vec4], p: glam::DVec3) -> bool {
    planes.iter().all(|c| c.as_dvec4().dot(p.extend(1.0)) >= 0.0)
}

impl Scene {
    /// A scene with nothing in it yet, seen by `camera`.
    pub fn empty(name: &str, camera: Camera) -> Scene {
        Scene {
            name: name.into(),
            objects: Vec::new(),
            nodes: Vec::new(),
            lights: Vec::new(),
            textures: Vec::new(),
            ambient: Vec3::ZERO,
            camera,
            hemisphere: None,
            lights_stand_for_emitters: false,
            environment: None,
            animation: None,
            implicit: Vec::new(),
            csg: Vec::new(),
        }
    }

    /// The hemisphere hemispherical materials reflect.
    pub fn sky_and_ground(&self) -> lighting::Hemisphere {
        self.hemisphere.unwrap_or(lighting::Hemisphere { sky: self.ambient, ground: self.ambient, zenith: Vec3::Y })
    }

    /// A built-in scene by name.
    pub fn builtin(name: &str) -> Option<Scene> {
        match name {
            "cornell" => Some(cornell::cornell_box()),
            _ => None,
        }
    }

    pub const BUILTIN: &'static [&'static str] = &["cornell"];
}
