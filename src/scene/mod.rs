//! The scene model (lecture sections 2, 5, 7, 8): meshes, materials, point
//! lights and the camera with its projections. Knows nothing of Vulkan.
//!
//! Units are metres, the world is right-handed with y up, and front faces are
//! counter-clockwise seen from outside (DESIGN.md, Conventions).

pub mod attributes;
pub mod bounds;
pub mod camera;
pub mod color;
pub mod cornell;
pub mod file;
pub mod gltf;
pub mod halfedge;
pub mod light_views;
pub mod lighting;
pub mod material;
pub mod primitives;
pub mod stereo;
pub mod teapot;

pub use camera::{Camera, Frustum, Projection};
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
pub use material::{AlphaMode, Material, Texture};
use std::sync::Arc;

/// A triangle list: three consecutive vertices per triangle, counter-clockwise
/// seen from the side the normals point to. `uvs`, `tangents` and `colors`
/// are either empty (absent: the renderer uses (0, 0), no normal mapping
/// and white) or one per vertex. A tangent's w is the bitangent's sign:
/// bitangent = w · normal × tangent (glTF, MikkTSpace).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub tangents: Vec<Vec4>,
    pub colors: Vec<Vec4>,
}

impl Mesh {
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
}

impl Object {
    /// An object with a mesh of its own, already in world space.
    pub fn new(name: &str, mesh: Mesh, material: Material) -> Object {
        Object { name: name.into(), mesh: Arc::new(mesh), transform: Mat4::IDENTITY, material, casts_shadows: true }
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
}

/// Attenuation (1, 0, 0): the inverse-square law.
pub const INVERSE_SQUARE: Vec3 = Vec3::new(1.0, 0.0, 0.0);

/// Which path shades the opaque objects (`[render] path`, `--path`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RenderPath {
    /// Each object shaded as it is drawn (blended objects always are).
    #[default]
    Forward,
    /// A G-buffer pass, then one lighting pass over its pixels (lecture
    /// section 52).
    Deferred,
}

impl RenderPath {
    pub const ALL: [RenderPath; 2] = [RenderPath::Forward, RenderPath::Deferred];

    pub fn name(self) -> &'static str {
        match self {
            RenderPath::Forward => "forward",
            RenderPath::Deferred => "deferred",
        }
    }

    pub fn parse(s: &str) -> Option<RenderPath> {
        RenderPath::ALL.into_iter().find(|v| v.name() == s)
    }
}

/// Where the deferred lighting pass takes each pixel's world position from
/// (`[render] position`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PositionSource {
    /// Reconstructed from the depth buffer through (PV)⁻¹ (section 52).
    #[default]
    Depth,
    /// Written by the G-buffer pass into an RGBA32F attachment of its own.
    Stored,
}

impl PositionSource {
    pub const ALL: [PositionSource; 2] = [PositionSource::Depth, PositionSource::Stored];

    pub fn name(self) -> &'static str {
        match self {
            PositionSource::Depth => "depth",
            PositionSource::Stored => "stored",
        }
    }

    pub fn parse(s: &str) -> Option<PositionSource> {
        PositionSource::ALL.into_iter().find(|v| v.name() == s)
    }
}

/// How lights cast shadows (scene files' `[render] shadows`, the command
/// line's `--shadows`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shadows {
    /// Every light reaches every surface facing it.
    #[default]
    None,
    /// Stencil shadow volumes, depth fail (Carmack's reverse).
    Volumes,
    /// Stencil shadow volumes counted depth pass: wrong where the camera
    /// stands inside a volume; kept for the lecture's comparison.
    VolumesDepthPass,
    /// Shadow maps: a depth image rendered from each light, compared.
    Maps,
}

impl Shadows {
    pub const ALL: [Shadows; 4] = [Shadows::None, Shadows::Volumes, Shadows::VolumesDepthPass, Shadows::Maps];

    pub fn name(self) -> &'static str {
        match self {
            Shadows::None => "none",
            Shadows::Volumes => "volumes",
            Shadows::VolumesDepthPass => "volumes-depth-pass",
            Shadows::Maps => "maps",
        }
    }

    pub fn parse(s: &str) -> Option<Shadows> {
        Shadows::ALL.into_iter().find(|v| v.name() == s)
    }

    pub fn volumes(self) -> bool {
        matches!(self, Shadows::Volumes | Shadows::VolumesDepthPass)
    }
}

/// How a surface's normal and lighting vary across a triangle (lecture
/// section 55; scene files' `[render] shading`, the command line's
/// `--shading`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shading {
    /// Vertex normals interpolated, lit per pixel.
    #[default]
    Phong,
    /// Lit at the vertices, the irradiance interpolated (Mach bands show).
    Gouraud,
    /// The face's own normal, lit per pixel: facets show.
    Flat,
}

impl Shading {
    pub const ALL: [Shading; 3] = [Shading::Phong, Shading::Gouraud, Shading::Flat];

    pub fn name(self) -> &'static str {
        match self {
            Shading::Phong => "phong",
            Shading::Gouraud => "gouraud",
            Shading::Flat => "flat",
        }
    }

    pub fn parse(s: &str) -> Option<Shading> {
        Shading::ALL.into_iter().find(|v| v.name() == s)
    }
}

/// How shadow maps are made (scene files' `[render.shadow_maps]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowMapSettings {
    /// Texels per side of one map (a spot light's, a cube face's, a
    /// cascade's).
    pub size: u32,
    /// Depth bias of the maps' rasterisation: constant (in the depth
    /// format's smallest steps) and slope-scaled (times the depth slope).
    pub bias_constant: f32,
    pub bias_slope: f32,
    /// Percentage-closer filtering over pcf × pcf texels (odd).
    pub pcf: u32,
    /// Cascades of a directional light, and the split scheme's λ: split i
    /// of k lies at λ n (f/n)^(i/k) + (1 − λ) (n + (f − n) i/k).
    pub cascades: u32,
    pub cascade_lambda: f32,
}

impl Default for ShadowMapSettings {
    fn default() -> Self {
        ShadowMapSettings { size: 1024, bias_constant: 2.0, bias_slope: 2.0, pcf: 3, cascades: 3, cascade_lambda: 0.75 }
    }
}

/// What shadow volumes do with a casting mesh that is not a closed
/// 2-manifold (scene files' `[render] open_casters`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OpenCasters {
    /// Refuse it, naming it and its open and non-manifold edges.
    #[default]
    Refuse,
    /// Give each of its faces the lecture's elementary volume (the face,
    /// a quad per edge, a far cap): right for any set of faces, at three
    /// quads a face instead of one per silhouette edge.
    Faces,
}

/// The most lights the renderer takes (shaders/common/lights.glsl).
pub const MAX_LIGHTS: usize = 64;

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
    pub shadows: Shadows,
    pub open_casters: OpenCasters,
    pub shadow_maps: ShadowMapSettings,
    /// User clip planes (a, b, c, d), world space: a point p is kept where
    /// a p.x + b p.y + c p.z + d >= 0 (lecture section 21). At most
    /// MAX_CLIP_PLANES.
    pub clip_planes: Vec<Vec4>,
    /// A stereo pair around `camera` instead of its one view.
    pub stereo: Option<stereo::Stereo>,
    /// How the display brings colours outside the sRGB gamut into it.
    pub gamut: color::Gamut,
    pub shading: Shading,
    /// Sky and ground radiance for materials with the hemispherical model
    /// (they reflect `ambient` from both when it is absent).
    pub hemisphere: Option<lighting::Hemisphere>,
    pub path: RenderPath,
    /// The deferred path's source of world positions.
    pub position: PositionSource,
    /// Whether the point lights stand in for the scene's emissive surfaces
    /// (the Cornell box's 16 samples of its light quad): a radiosity bake,
    /// which has the surfaces themselves, leaves them out, and so does a
    /// render with its lightmap.
    pub lights_stand_for_emitters: bool,
}

/// User clip planes a scene may have (every device umbra runs on has them).
pub const MAX_CLIP_PLANES: usize = 8;

/// Checked clip planes: finite, with a non-zero normal, at most
/// MAX_CLIP_PLANES; the error says which and why.
pub fn clip_planes(planes: &[[f32; 4]]) -> Result<Vec<Vec4>, String> {
    if planes.len() > MAX_CLIP_PLANES {
        return Err(format!("{} planes; at most {MAX_CLIP_PLANES}", planes.len()));
    }
    planes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let plane = Vec4::from_array(*p);
            if !plane.is_finite() || plane.truncate().length() < 1e-9 {
                return Err(format!("plane {} {p:?} needs finite numbers and a non-zero normal (a, b, c)", i + 1));
            }
            Ok(plane)
        })
        .collect()
}

/// Whether `p` is kept by every one of `planes`.
pub fn unclipped(planes: &[Vec4], p: glam::DVec3) -> bool {
    planes.iter().all(|c| c.as_dvec4().dot(p.extend(1.0)) >= 0.0)
}

impl Scene {
    /// A scene with nothing in it yet, seen by `camera`, with the default
    /// render settings (no shadows, Phong shading, no clip planes, gamut
    /// clipped, a single view).
    pub fn empty(name: &str, camera: Camera) -> Scene {
        Scene {
            name: name.into(),
            objects: Vec::new(),
            nodes: Vec::new(),
            lights: Vec::new(),
            textures: Vec::new(),
            ambient: Vec3::ZERO,
            camera,
            shadows: Shadows::None,
            open_casters: OpenCasters::Refuse,
            shadow_maps: ShadowMapSettings::default(),
            clip_planes: Vec::new(),
            stereo: None,
            gamut: color::Gamut::Clip,
            shading: Shading::Phong,
            hemisphere: None,
            path: RenderPath::Forward,
            position: PositionSource::Depth,
            lights_stand_for_emitters: false,
        }
    }

    /// Every material shaded by `model` instead of its own (the scene-wide
    /// override: `[render] lighting`, `--lighting`).
    pub fn override_lighting(&mut self, model: lighting::Model) {
        for o in &mut self.objects {
            o.material.lighting.model = model;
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
