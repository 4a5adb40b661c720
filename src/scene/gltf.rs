//! glTF 2.0 (`.gltf` with external or base64 buffers, and `.glb`) into the
//! scene model (lecture sections 2 and 5: scene representations, scene
//! trees and DAGs), parsed and validated by the `gltf` crate.
//!
//! - Triangles, strips and fans (converted to lists); points and lines are
//!   refused with an error naming the mesh and primitive. A primitive's
//!   accessors are checked and read in `gltf_primitive.rs`.
//! - Positions, normals (generated with a crease angle when absent:
//!   `attributes::crease_normals`), tangents (MikkTSpace when absent and a
//!   normal map needs them), TEXCOORD_0, TEXCOORD_1 and COLOR_0; sparse
//!   accessors (the `gltf` crate's readers apply them).
//! - Metallic-roughness materials with their five textures and samplers,
//!   alpha modes and double-sidedness (`gltf_material.rs` reads them into
//!   `material.rs`'s).
//! - The node hierarchy (TRS or matrix) walked as a DAG from the scene's
//!   roots: each primitive is one `Arc<Mesh>`, shared by every node that
//!   uses its mesh (uploaded once, drawn instanced). A node on its own
//!   path (a cycle) is an error; a mirroring transform gets a mesh of its
//!   own with the winding reversed.
//! - The first camera met (perspective or orthographic) and
//!   KHR_lights_punctual point, spot and directional lights. Light units
//!   are taken as radiometric (candela as W/sr, lux as W/m²); `range` is
//!   ignored (lights fall off with the inverse square only).
//!
//! - Each texture slot's `texCoord` (TEXCOORD_0 or TEXCOORD_1; higher sets
//!   are refused) and its KHR_texture_transform (offset, rotation, scale
//!   and texCoord override), as the material's `UvMap`s;
//!   KHR_materials_ior into `lighting.ior`, KHR_materials_emissive_strength
//!   multiplying the emission. Materials (and the default material, fully
//!   metallic and rough as glTF's defaults say) are shaded with glTF's own
//!   BRDF, `Model::MetallicRoughness`.
//!
//! - Node animations (translation, rotation, scale; step, linear, cubic
//!   spline) into `GltfScene::animation` (`gltf_animation.rs`).
//! - Skins and morph targets are not applied: a skinned mesh is drawn with
//!   its stored vertex positions (its bind pose) under its node's
//!   transform, a morphed one with its base positions (target weights
//!   ignored, `weights` channels not played).
//!
//! A file that requires an extension other than `EXTENSIONS` is refused
//! naming it; optional ones are ignored (listed in
//! `GltfScene::ignored_extensions`). Every failure names the file and the
//! object (buffer, image, accessor, mesh and primitive, node, material).
//! Oracle: tests/gltf.rs (the project's own asset against its generator's
//! numbers; a corpus of malformed files, each refused by name),
//! tests/conformance.rs (one small file per feature, against the CPU
//! reference and the specification) and the fuzz target `gltf_bytes`.

use super::material::{Material, Texture};
use super::{gltf_material, gltf_primitive};
use super::{Camera, Light, LightKind, Mesh, Node, Object};
use base64::Engine;
use glam::{Mat4, Vec3};
use std::collections::hash_map::{Entry, HashMap};
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, thiserror::Error)]
#[error("{path}: {what}: {message}")]
pub struct GltfError {
    pub path: String,
    pub what: String,
    pub message: String,
}

/// Limits that keep a hostile file from exhausting memory.
pub const MAX_TRIANGLES: usize = 4_000_000;
pub const MAX_INSTANCES: usize = 100_000;
pub const MAX_TEXTURE_SIDE: u32 = 8192;
pub const MAX_NODE_DEPTH: usize = 256;

/// How missing attributes are made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadOptions {
    /// Normals are generated smooth across edges whose faces meet at less
    /// than this angle, and flat across sharper ones (0: flat, as the glTF
    /// specification prescribes).
    pub crease_deg: f32,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions { crease_deg: 30.0 }
    }
}

/// What a glTF file holds, in world space of the file. Texture indices in
/// the materials index `textures`.
#[derive(Debug, Clone, Default)]
pub struct GltfScene {
    pub objects: Vec<Object>,
    /// The node tree as walked (see [`Node`]), over `objects`.
    pub nodes: Vec<Node>,
    pub textures: Vec<Texture>,
    pub lights: Vec<Light>,
    pub camera: Option<Camera>,
    /// Material names, by glTF material index, for overrides.
    pub material_names: Vec<Option<String>>,
    /// For each object, its glTF material index (None: the default material).
    pub object_materials: Vec<Option<usize>>,
    /// The optional extensions the file uses that umbra ignores (not in
    /// `EXTENSIONS`), for the caller to note.
    pub ignored_extensions: Vec<String>,
    /// For each entry of `nodes`, its glTF node index.
    pub node_indices: Vec<usize>,
    /// Its node animations over `nodes` and `objects` (None: none).
    pub animation: Option<super::animation::SceneAnimation>,
}

/// The glTF extensions umbra applies; a file that requires any other is refused.
pub const EXTENSIONS: [&str; 4] =
    ["KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_texture_transform"];

/// Load a `.gltf` or `.glb` file; external buffers and images are read
/// relative to its folder.
pub fn load(path: &Path, options: &LoadOptions) -> Result<GltfScene, GltfError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| GltfError {
        path: name.clone(),
        what: "the file".into(),
        message: format!("cannot read it: {e}"),
    })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse(&name, &bytes, options, &|uri| std::fs::read(base.join(uri)).map_err(|e| e.to_string()))
}

/// Parse glTF or GLB bytes; `path` names the file in errors and `read`
/// fetches an external URI (already percent-decoded, relative to the file).
pub fn parse(
    path: &str,
    bytes: &[u8],
    options: &LoadOptions,
    read: &dyn Fn(&str) -> Result<Vec<u8>, String>,
) -> Result<GltfScene, GltfError> {
    let err = |what: &str, message: String| GltfError { path: path.into(), what: what.into(), message };
    glb_header_length(bytes).map_err(|m| err("the GLB header", m))?;
    let gltf = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| err("the file", describe(&e)))?;
    validate(gltf.document.as_json()).map_err(|(what, message)| err(&what, message))?;
    let loader = Loader { doc: &gltf.document, options, err: &err };
    let buffers = loader.buffers(gltf.blob.as_deref(), read)?;
    let textures = loader.textures(&buffers, read)?;
    let materials: Vec<Material> =
        gltf.materials().map(|m| gltf_material::material(&m, &err)).collect::<Result<_, _>>()?;
    let meshes = loader.meshes(&buffers, &materials)?;
    let mut out = GltfScene {
        textures,
        material_names: gltf.materials().map(|m| m.name().map(String::from)).collect(),
        ignored_extensions: gltf.extensions_used().filter(|e| !EXTENSIONS.contains(e)).map(String::from).collect(),
        ..Default::default()
    };
    loader.walk(&meshes, &materials, &mut out)?;
    out.animation = super::gltf_animation::read(&gltf.document, &buffers, &out).map_err(|(w, m)| err(&w, m))?;
    Ok(out)
}

/// The one GLB header check gltf 1.4 does not make before using it: a
/// declared total length below the 12-byte header itself (its subtraction
/// overflows: a panic in debug builds).
fn glb_header_length(bytes: &[u8]) -> Result<(), String> {
    let Some(length) = bytes.strip_prefix(b"glTF").and_then(|b| b.get(4..8)) else { return Ok(()) };
    let length = u32::from_le_bytes(length.try_into().expect("four bytes"));
    if length < 12 {
        return Err(format!("declares a total length of {length} bytes, less than the 12-byte header itself"));
    }
    Ok(())
}

/// The glTF validator, after the checks that gltf 1.4 assumes and does not
/// make (a panic inside it, and under a fuzzer's abort-on-panic hook no
/// `catch_unwind` helps): the validator indexes the accessors by each
/// primitive's POSITION unchecked, and an image's source unwraps its
/// mimeType or uri.
fn validate(root: &gltf::json::Root) -> Result<(), (String, String)> {
    use gltf::json::mesh::Semantic;
    use gltf::json::validation::{Checked, Validate};
    if let Some(e) = root.extensions_required.iter().find(|e| !EXTENSIONS.contains(&e.as_str())) {
        return Err((
            "the file".into(),
            format!("requires the extension {e}, which umbra does not support (it supports {})", EXTENSIONS.join(", ")),
        ));
    }
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(index) = prim.attributes.get(&Checked::Valid(Semantic::Positions)) {
                if index.value() >= root.accessors.len() {
                    let what = format!("{} primitive {p}", label("mesh", m, mesh.name.as_deref()));
                    let message = format!(
                        "invalid glTF: its POSITION is accessor {}, but the file has {} accessors",
                        index.value(),
                        root.accessors.len()
                    );
                    return Err((what, message));
                }
            }
        }
    }
    for (i, image) in root.images.iter().enumerate() {
        // gltf 1.4's `Image::source` unwraps both (the specification
        // requires them; its validator does not check).
        let missing = match (&image.buffer_view, &image.mime_type, &image.uri) {
            (Some(_), None, _) => Some("has a bufferView but no mimeType: add \"mimeType\": \"image/png\" (or jpeg)"),
            (None, _, None) => Some("has neither a uri nor a bufferView"),
            _ => None,
        };
        if let Some(m) = missing {
            return Err((label("image", i, image.name.as_deref()), format!("invalid glTF: {m}")));
        }
    }
    let mut errors = Vec::new();
    root.validate(root, gltf::json::Path::new, &mut |path, error| errors.push((path(), error)));
    if errors.is_empty() {
        Ok(())
    } else {
        Err(("the file".into(), describe(&gltf::Error::Validation(errors))))
    }
}

fn describe(e: &gltf::Error) -> String {
    match e {
        gltf::Error::Validation(list) => {
            let shown: Vec<String> = list.iter().take(4).map(|(p, e)| format!("{p}: {e}")).collect();
            let more = if list.len() > 4 { format!(" (and {} more)", list.len() - 4) } else { String::new() };
            format!("invalid glTF: {}{more}", shown.join("; "))
        }
        other => format!("not a valid glTF or GLB file: {other}"),
    }
}

/// One primitive, ready to instance: its mesh and glTF material index.
struct Primitive {
    label: String,
    mesh: Arc<Mesh>,
    material: Option<usize>,
}

struct Loader<'a> {
    doc: &'a gltf::Document,
    options: &'a LoadOptions,
    err: &'a dyn Fn(&str, String) -> GltfError,
}

pub(super) fn label(kind: &str, index: usize, name: Option<&str>) -> String {
    match name {
        Some(n) => format!("{kind} {index} `{n}`"),
        None => format!("{kind} {index}"),
    }
}

/// The bytes of a `data:` URI (base64 only).
fn data_uri(uri: &str) -> Option<Result<Vec<u8>, String>> {
    let rest = uri.strip_prefix("data:")?;
    Some(match rest.split_once(";base64,") {
        Some((_, data)) => {
            base64::engine::general_purpose::STANDARD.decode(data).map_err(|e| format!("bad base64: {e}"))
        }
        None => Err("only base64 data URIs are supported".into()),
    })
}

fn percent_decode(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |b: u8| (b as char).to_digit(16);
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

impl Loader<'_> {
    fn fetch(
        &self,
        what: &str,
        uri: &str,
        read: &dyn Fn(&str) -> Result<Vec<u8>, String>,
    ) -> Result<Vec<u8>, GltfError> {
        match data_uri(uri) {
            Some(data) => data.map_err(|m| (self.err)(what, m)),
            None => {
                let file = percent_decode(uri);
                if Path::new(&file).is_absolute() || file.contains("://") {
                    return Err((self.err)(
                        what,
                        format!("`{uri}` is not a relative path: put the file beside the glTF"),
                    ));
                }
                read(&file).map_err(|m| (self.err)(what, format!("cannot read `{file}`: {m}")))
            }
        }
    }

    fn buffers(
        &self,
        blob: Option<&[u8]>,
        read: &dyn Fn(&str) -> Result<Vec<u8>, String>,
    ) -> Result<Vec<Vec<u8>>, GltfError> {
        let mut out = Vec::new();
        for b in self.doc.buffers() {
            let what = label("buffer", b.index(), b.name());
            let mut data = match b.source() {
                gltf::buffer::Source::Bin => match blob {
                    Some(blob) => blob.to_vec(),
                    None => return Err((self.err)(&what, "refers to the GLB binary chunk, which is missing".into())),
                },
                gltf::buffer::Source::Uri(uri) => self.fetch(&what, uri, read)?,
            };
            if data.len() < b.length() {
                return Err((self.err)(
                    &what,
                    format!("has {} bytes but declares byteLength {}: the file is truncated", data.len(), b.length()),
                ));
            }
            data.truncate(b.length());
            out.push(data);
        }
        Ok(out)
    }

    fn textures(
        &self,
        buffers: &[Vec<u8>],
        read: &dyn Fn(&str) -> Result<Vec<u8>, String>,
    ) -> Result<Vec<Texture>, GltfError> {
        let mut decoded: HashMap<usize, image::RgbaImage> = HashMap::new();
        let mut out = Vec::new();
        for t in self.doc.textures() {
            let image = t.source();
            let img = match decoded.entry(image.index()) {
                Entry::Occupied(e) => e.into_mut(),
                Entry::Vacant(e) => e.insert(self.decode(&image, buffers, read)?),
            };
            out.push(Texture {
                name: t.name().or(image.name()).map_or_else(|| format!("texture {}", t.index()), String::from),
                width: img.width(),
                height: img.height(),
                rgba: img.as_raw().clone(),
                sampler: gltf_material::sampler(&t.sampler()),
            });
        }
        Ok(out)
    }

    /// An image's pixels, from its buffer view or URI.
    fn decode(
        &self,
        image: &gltf::Image,
        buffers: &[Vec<u8>],
        read: &dyn Fn(&str) -> Result<Vec<u8>, String>,
    ) -> Result<image::RgbaImage, GltfError> {
        let what = label("image", image.index(), image.name());
        let bytes = match image.source() {
            gltf::image::Source::View { view, .. } => {
                let data = &buffers[view.buffer().index()];
                view.offset()
                    .checked_add(view.length())
                    .and_then(|end| data.get(view.offset()..end))
                    .ok_or_else(|| (self.err)(&what, "its buffer view lies outside its buffer".into()))?
                    .to_vec()
            }
            gltf::image::Source::Uri { uri, .. } => self.fetch(&what, uri, read)?,
        };
        let img = image::load_from_memory(&bytes)
            .map_err(|e| (self.err)(&what, format!("cannot decode it: {e} (PNG and JPEG are supported)")))?;
        if img.width() > MAX_TEXTURE_SIDE || img.height() > MAX_TEXTURE_SIDE {
            return Err((self.err)(
                &what,
                format!("is {}×{}; at most {MAX_TEXTURE_SIDE} per side", img.width(), img.height()),
            ));
        }
        Ok(img.to_rgba8())
    }

    fn meshes(&self, buffers: &[Vec<u8>], materials: &[Material]) -> Result<Vec<Vec<Primitive>>, GltfError> {
        let mut budget = MAX_TRIANGLES;
        let mut out = Vec::new();
        for mesh in self.doc.meshes() {
            let mut prims = Vec::new();
            for p in mesh.primitives() {
                let what = format!("{} primitive {}", label("mesh", mesh.index(), mesh.name()), p.index());
                let material = p.material().index();
                let normal_mapped = material.is_some_and(|i| materials[i].normal_texture.is_some());
                let m = gltf_primitive::read(&p, buffers, normal_mapped, self.options.crease_deg, &mut budget)
                    .map_err(|m| (self.err)(&what, m))?;
                prims.push(Primitive { label: what, mesh: Arc::new(m), material });
            }
            out.push(prims);
        }
        Ok(out)
    }

    fn walk(&self, meshes: &[Vec<Primitive>], materials: &[Material], out: &mut GltfScene) -> Result<(), GltfError> {
        let roots: Vec<gltf::Node> = match self.doc.default_scene().or_else(|| self.doc.scenes().next()) {
            Some(s) => s.nodes().collect(),
            None => {
                let children: std::collections::HashSet<usize> =
                    self.doc.nodes().flat_map(|n| n.children().map(|c| c.index())).collect();
                self.doc.nodes().filter(|n| !children.contains(&n.index())).collect()
            }
        };
        let mut path = Vec::new();
        for root in roots {
            self.node(&root, Mat4::IDENTITY, &mut path, meshes, materials, out)?;
        }
        Ok(())
    }

    fn node(
        &self,
        node: &gltf::Node,
        parent: Mat4,
        path: &mut Vec<usize>,
        meshes: &[Vec<Primitive>],
        materials: &[Material],
        out: &mut GltfScene,
    ) -> Result<(), GltfError> {
        let what = label("node", node.index(), node.name());
        if path.contains(&node.index()) {
            return Err((self.err)(&what, "is its own ancestor: the node hierarchy has a cycle".into()));
        }
        if path.len() >= MAX_NODE_DEPTH {
            return Err((self.err)(&what, format!("is nested deeper than {MAX_NODE_DEPTH} levels")));
        }
        let me = out.nodes.len();
        let first_object = out.objects.len();
        out.nodes.push(Node { name: node.name().unwrap_or(&what).into(), subtree_end: 0, objects: 0..0 });
        out.node_indices.push(node.index());
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        let world = parent * local;
        if !world.is_finite() {
            return Err((self.err)(&what, "has a non-finite transform".into()));
        }
        if let Some(mesh) = node.mesh() {
            let det = world.determinant();
            let normal_matrix_finite = glam::Mat3::from_mat4(world).inverse().transpose().is_finite();
            for prim in &meshes[mesh.index()] {
                if out.objects.len() >= MAX_INSTANCES {
                    return Err((self.err)(&what, format!("the file places more than {MAX_INSTANCES} mesh instances")));
                }
                if det.abs() < 1e-30 || !normal_matrix_finite {
                    continue; // scaled to nothing: invisible
                }
                let material = prim.material.map_or_else(gltf_material::default_material, |i| materials[i]);
                let name = format!("{} / {}", node.name().unwrap_or(&what), prim.label);
                let object = if det < 0.0 {
                    Object::new(&name, prim.mesh.transformed(world), material)
                } else {
                    Object {
                        name,
                        mesh: prim.mesh.clone(),
                        transform: world,
                        material,
                        casts_shadows: true,
                        sphere: None,
                        patches: None,
                    }
                };
                out.objects.push(object);
                out.object_materials.push(prim.material);
            }
        }
        if let Some(camera) = node.camera() {
            if out.camera.is_none() {
                out.camera = Some(self.camera(&camera, world, &what)?);
            }
        }
        if let Some(light) = node.light() {
            out.lights.push(punctual(&light, world));
        }
        path.push(node.index());
        for child in node.children() {
            self.node(&child, world, path, meshes, materials, out)?;
        }
        path.pop();
        out.nodes[me].subtree_end = out.nodes.len();
        out.nodes[me].objects = first_object..out.objects.len();
        Ok(())
    }

    fn camera(&self, c: &gltf::Camera, world: Mat4, what: &str) -> Result<Camera, GltfError> {
        let position = world.transform_point3(Vec3::ZERO);
        let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or_zero();
        let up = world.transform_vector3(Vec3::Y).normalize_or_zero();
        if direction == Vec3::ZERO || up == Vec3::ZERO {
            return Err((self.err)(what, "its camera's transform is degenerate".into()));
        }
        const FOCAL: f64 = 0.035;
        let (film_height, near, far, orthographic) = match c.projection() {
            gltf::camera::Projection::Perspective(p) => {
                let near = p.znear() as f64;
                let far = p.zfar().map_or(near * 1e4, |f| f as f64);
                (2.0 * FOCAL * (p.yfov() as f64 / 2.0).tan(), near, far, None)
            }
            gltf::camera::Projection::Orthographic(o) => {
                (0.024, o.znear() as f64, o.zfar() as f64, Some(o.ymag() as f64))
            }
        };
        let ok = film_height.is_finite() && film_height > 0.0 && near > 0.0 && far > near && far.is_finite();
        if !ok {
            return Err((self.err)(what, "its camera needs 0 < znear < zfar and 0 < yfov < π".into()));
        }
        Ok(Camera {
            position,
            direction,
            up,
            focal_length: FOCAL,
            film_width: film_height,
            film_height,
            near,
            far,
            orthographic,
            window: None,
            oblique: None,
            pixel_aspect: 1.0,
        })
    }
}

fn punctual(l: &gltf::khr_lights_punctual::Light, world: Mat4) -> Light {
    use gltf::khr_lights_punctual::Kind;
    let intensity = Vec3::from_array(l.color()) * l.intensity();
    let position = world.transform_point3(Vec3::ZERO);
    let direction = world.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z);
    let kind = match l.kind() {
        Kind::Point => LightKind::Point { lobe_axis: None },
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            LightKind::Spot { direction, inner: inner_cone_angle, outer: outer_cone_angle }
        }
        Kind::Directional => LightKind::Directional { direction },
    };
    Light { position, intensity, kind, casts_shadows: true, attenuation: crate::scene::INVERSE_SQUARE, glow: false }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_escapes_in_uris_are_decoded() {
        assert_eq!(percent_decode("my%20file.bin"), "my file.bin");
        assert_eq!(percent_decode("100%"), "100%");
        assert_eq!(percent_decode("%4"), "%4");
    }
}
