//! Writes tests/corpus/conformance/: tiny glTF 2.0 files in the manner of
//! the Khronos sample models, one feature each, every buffer and image a
//! base64 data URI. Each is a unit quad (or three) in the xy-plane facing
//! +z, lit by a KHR_lights_punctual point light in front; all but
//! `camera.gltf` come without a camera, so umbra frames them.
//!
//! - `default-material`: no material (white, fully metallic and rough).
//! - `metallic-roughness-factors`: three quads, (metallic, roughness) =
//!   (0, 0.5), (1, 0.3), (0.5, 1).
//! - `metallic-roughness-textures`: a base colour and a metallic-roughness
//!   texture (2×2 each, nearest).
//! - `vertex-colors`: COLOR_0 red, green, blue, white at the corners.
//! - `sparse-accessor`: POSITION with a sparse substitution moving vertex 2
//!   from (0.5, 0.5, 0) to (0.7, 0.8, 0).
//! - `non-indexed`: two triangles without indices.
//! - `two-uv-sets`: TEXCOORD_0 on the red half of a red|green texture,
//!   TEXCOORD_1 on the green half; the base colour texture reads texCoord 1.
//! - `texture-offset`: TEXCOORD_0 on the red half, KHR_texture_transform
//!   offset (0.5, 0) onto the green half.
//! - `texture-transform`: offset, rotation, scale and a texCoord override
//!   (to TEXCOORD_1) on a 4×4 texture.
//! - `node-matrix` and `node-trs`: one node transform given both ways.
//! - `camera`: the quad seen by the file's own perspective camera.
//!
//! `cargo run --example make_conformance [OUT_DIR]` (default
//! tests/corpus/conformance). tests/conformance.rs regenerates them and
//! checks the committed files are byte-identical.

use base64::Engine;
use glam::{Mat4, Quat, Vec3};
use std::path::PathBuf;

fn png(width: u32, height: u32, pixel: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
    let mut img = image::RgbaImage::new(width, height);
    for (x, y, p) in img.enumerate_pixels_mut() {
        *p = image::Rgba(pixel(x, y));
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).expect("PNG encoding");
    out.into_inner()
}

fn data_uri(mime: &str, bytes: &[u8]) -> String {
    format!("data:{mime};base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes))
}

/// The red|green 2×1 texture and a 4×4 one of sixteen colours.
fn red_green() -> Vec<u8> {
    png(2, 1, |x, _| if x == 0 { [255, 0, 0, 255] } else { [0, 255, 0, 255] })
}

fn sixteen() -> Vec<u8> {
    png(4, 4, |x, y| [(x * 80) as u8, (y * 80) as u8, 255 - ((x + y) * 30) as u8, 255])
}

/// A glTF file under construction: one buffer, accessors appended.
#[derive(Default)]
struct File {
    bytes: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl File {
    /// Append floats as an accessor of `kind` (VEC2, VEC3, VEC4), with min and
    /// max for positions.
    fn floats(&mut self, kind: &str, width: usize, data: &[f32], bounds: bool) -> usize {
        let view = self.view(data.iter().flat_map(|x| x.to_le_bytes()).collect());
        let count = data.len() / width;
        let minmax = if bounds {
            let col = |k: usize| data.iter().skip(k).step_by(width).copied();
            let min: Vec<String> = (0..width).map(|k| col(k).fold(f32::MAX, f32::min).to_string()).collect();
            let max: Vec<String> = (0..width).map(|k| col(k).fold(f32::MIN, f32::max).to_string()).collect();
            format!(r#", "min": [{}], "max": [{}]"#, min.join(", "), max.join(", "))
        } else {
            String::new()
        };
        self.accessors.push(format!(
            r#"{{"bufferView": {view}, "componentType": 5126, "count": {count}, "type": "{kind}"{minmax}}}"#
        ));
        self.accessors.len() - 1
    }

    fn indices(&mut self, data: &[u16]) -> usize {
        let view = self.view(data.iter().flat_map(|x| x.to_le_bytes()).collect());
        self.accessors.push(format!(
            r#"{{"bufferView": {view}, "componentType": 5123, "count": {}, "type": "SCALAR"}}"#,
            data.len()
        ));
        self.accessors.len() - 1
    }

    fn view(&mut self, mut data: Vec<u8>) -> usize {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        let offset = self.bytes.len();
        self.views.push(format!(r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}}}"#, data.len()));
        self.bytes.append(&mut data);
        self.views.len() - 1
    }
}

/// What a file varies.
#[derive(Default)]
struct Spec {
    /// Materials' JSON, and for each mesh its material index (None: none).
    materials: Vec<String>,
    meshes: Vec<Option<usize>>,
    /// Each mesh's node: translations along x.
    spread: bool,
    uv0: Option<[f32; 8]>,
    uv1: Option<[f32; 8]>,
    colors: bool,
    indexed: bool,
    sparse: bool,
    /// The mesh node's transform JSON fields.
    transform: String,
    images: Vec<Vec<u8>>,
    camera: bool,
    extensions: Vec<&'static str>,
}

const QUAD: [f32; 12] = [-0.5, -0.5, 0.0, 0.5, -0.5, 0.0, 0.5, 0.5, 0.0, -0.5, 0.5, 0.0];
const QUAD_UV: [f32; 8] = [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0];
const CORNERS: [u16; 6] = [0, 1, 2, 0, 2, 3];

fn gltf(spec: &Spec) -> String {
    let mut f = File::default();
    // Non-indexed: the six corners written out.
    let expand = |data: &[f32], width: usize| -> Vec<f32> {
        if spec.indexed {
            data.to_vec()
        } else {
            CORNERS.iter().flat_map(|&c| data[c as usize * width..][..width].to_vec()).collect()
        }
    };
    let position = f.floats("VEC3", 3, &expand(&QUAD, 3), true);
    let mut attributes = vec![format!(r#""POSITION": {position}"#)];
    let normal = f.floats("VEC3", 3, &expand(&[0.0, 0.0, 1.0].repeat(4), 3), false);
    attributes.push(format!(r#""NORMAL": {normal}"#));
    for (name, uv) in [("TEXCOORD_0", spec.uv0), ("TEXCOORD_1", spec.uv1)] {
        if let Some(uv) = uv {
            let a = f.floats("VEC2", 2, &expand(&uv, 2), false);
            attributes.push(format!(r#""{name}": {a}"#));
        }
    }
    if spec.colors {
        let rgba = [1.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        let a = f.floats("VEC4", 4, &expand(&rgba, 4), false);
        attributes.push(format!(r#""COLOR_0": {a}"#));
    }
    if spec.sparse {
        // Vertex 2 moved to (0.7, 0.8, 0); the bounds include it.
        let indices = f.view(2u16.to_le_bytes().to_vec());
        let values = f.view([0.7f32, 0.8, 0.0].iter().flat_map(|x| x.to_le_bytes()).collect());
        let base = &mut f.accessors[position];
        base.truncate(base.len() - 1);
        base.push_str(&format!(
            r#", "sparse": {{"count": 1, "indices": {{"bufferView": {indices}, "componentType": 5123}}, "values": {{"bufferView": {values}}}}}}}"#
        ));
        *base = base.replace(r#""max": [0.5, 0.5, 0]"#, r#""max": [0.7, 0.8, 0]"#);
    }
    let indices = spec.indexed.then(|| f.indices(&CORNERS));
    let attributes = attributes.join(", ");
    let meshes: Vec<String> = spec
        .meshes
        .iter()
        .map(|m| {
            let material = m.map_or(String::new(), |i| format!(r#", "material": {i}"#));
            let indices = indices.map_or(String::new(), |i| format!(r#", "indices": {i}"#));
            format!(r#"{{"primitives": [{{"attributes": {{{attributes}}}{indices}{material}}}]}}"#)
        })
        .collect();
    let mut nodes: Vec<String> = (0..spec.meshes.len())
        .map(|i| {
            let x = if spec.spread { (i as f32 - 1.0) * 1.1 } else { 0.0 };
            let transform = if spec.transform.is_empty() && x != 0.0 {
                format!(r#", "translation": [{x}, 0, 0]"#)
            } else {
                spec.transform.clone()
            };
            format!(r#"{{"mesh": {i}{transform}}}"#)
        })
        .collect();
    let mut extensions_used = vec!["KHR_lights_punctual"];
    extensions_used.extend(&spec.extensions);
    nodes.push(r#"{"translation": [0.3, 0.4, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}}"#.into());
    if spec.camera {
        nodes.push(r#"{"translation": [0.2, 0.1, 2.0], "camera": 0}"#.into());
    }
    let roots: Vec<String> = (0..nodes.len()).map(|i| i.to_string()).collect();
    let images: Vec<String> =
        spec.images.iter().map(|png| format!(r#"{{"uri": "{}"}}"#, data_uri("image/png", png))).collect();
    let textures: Vec<String> = (0..images.len()).map(|i| format!(r#"{{"source": {i}, "sampler": 0}}"#)).collect();
    let used: Vec<String> = extensions_used.iter().map(|e| format!("\"{e}\"")).collect();
    let mut out = String::from("{\n");
    out += "  \"asset\": {\"version\": \"2.0\", \"generator\": \"umbra make_conformance\"},\n";
    out += &format!("  \"extensionsUsed\": [{}],\n", used.join(", "));
    out += "  \"extensions\": {\"KHR_lights_punctual\": {\"lights\": [{\"type\": \"point\", \"intensity\": 3.0}]}},\n";
    out += &format!("  \"scene\": 0,\n  \"scenes\": [{{\"nodes\": [{}]}}],\n", roots.join(", "));
    out += &format!("  \"nodes\": [\n    {}\n  ],\n", nodes.join(",\n    "));
    out += &format!("  \"meshes\": [\n    {}\n  ],\n", meshes.join(",\n    "));
    if !spec.materials.is_empty() {
        out += &format!("  \"materials\": [\n    {}\n  ],\n", spec.materials.join(",\n    "));
    }
    if spec.camera {
        out += "  \"cameras\": [{\"type\": \"perspective\", \"perspective\": {\"yfov\": 0.7, \"znear\": 0.1, \"zfar\": 10}}],\n";
    }
    if !images.is_empty() {
        out += "  \"samplers\": [{\"magFilter\": 9728, \"minFilter\": 9728, \"wrapS\": 33071, \"wrapT\": 33071}],\n";
        out += &format!("  \"images\": [\n    {}\n  ],\n", images.join(",\n    "));
        out += &format!("  \"textures\": [{}],\n", textures.join(", "));
    }
    out += &format!("  \"accessors\": [\n    {}\n  ],\n", f.accessors.join(",\n    "));
    out += &format!("  \"bufferViews\": [\n    {}\n  ],\n", f.views.join(",\n    "));
    out += &format!(
        "  \"buffers\": [{{\"byteLength\": {}, \"uri\": \"{}\"}}]\n}}\n",
        f.bytes.len(),
        data_uri("application/octet-stream", &f.bytes)
    );
    out
}

/// The node transform both files give: T · R · S.
fn trs() -> (Vec3, Quat, Vec3) {
    (Vec3::new(0.1, -0.1, 0.2), Quat::from_rotation_y(25f32.to_radians()), Vec3::new(1.2, 0.8, 1.0))
}

fn files() -> Vec<(&'static str, Spec)> {
    let one = |material: Option<&str>| Spec {
        materials: material.map(String::from).into_iter().collect(),
        meshes: vec![material.map(|_| 0)],
        indexed: true,
        ..Default::default()
    };
    let (t, r, s) = trs();
    let matrix = Mat4::from_scale_rotation_translation(s, r, t).to_cols_array().map(|x| x.to_string()).join(", ");
    let textured = |material: &str, uv1: Option<[f32; 8]>, uv0: [f32; 8], image: Vec<u8>| Spec {
        uv0: Some(uv0),
        uv1,
        images: vec![image],
        ..one(Some(material))
    };
    let red_half = [0.25, 0.5].repeat(4).try_into().unwrap();
    let green_half = [0.75, 0.5].repeat(4).try_into().unwrap();
    let transform = r#"{"name": "transformed", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 0, "extensions": {"KHR_texture_transform": {"offset": [0.25, -0.1], "rotation": 0.4, "scale": [1.5, 0.75], "texCoord": 1}}}, "metallicFactor": 0}}"#;
    vec![
        ("default-material", one(None)),
        (
            "metallic-roughness-factors",
            Spec {
                materials: [(0.0, 0.5), (1.0, 0.3), (0.5, 1.0)]
                    .map(|(m, r)| {
                        format!(
                            r#"{{"pbrMetallicRoughness": {{"baseColorFactor": [0.9, 0.6, 0.3, 1], "metallicFactor": {m}, "roughnessFactor": {r}}}}}"#
                        )
                    })
                    .to_vec(),
                meshes: vec![Some(0), Some(1), Some(2)],
                spread: true,
                indexed: true,
                ..Default::default()
            },
        ),
        (
            "metallic-roughness-textures",
            Spec {
                uv0: Some(QUAD_UV),
                images: vec![
                    png(2, 2, |x, y| [[200, 60, 40, 255], [40, 200, 60, 255], [60, 40, 200, 255], [220, 220, 220, 255]][(2 * y + x) as usize]),
                    png(2, 2, |x, y| [0, [60, 250][x as usize], [0, 255][y as usize], 255]),
                ],
                ..one(Some(
                    r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}, "metallicRoughnessTexture": {"index": 1}}}"#,
                ))
            },
        ),
        ("vertex-colors", Spec { colors: true, ..one(Some(r#"{"pbrMetallicRoughness": {"metallicFactor": 0}}"#)) }),
        ("sparse-accessor", Spec { sparse: true, ..one(None) }),
        ("non-indexed", Spec { indexed: false, ..one(Some(r#"{"pbrMetallicRoughness": {"metallicFactor": 0}}"#)) }),
        (
            "two-uv-sets",
            textured(
                r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": 1}, "metallicFactor": 0}}"#,
                Some(green_half),
                red_half,
                red_green(),
            ),
        ),
        (
            "texture-offset",
            Spec {
                extensions: vec!["KHR_texture_transform"],
                ..textured(
                    r#"{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0]}}}, "metallicFactor": 0}}"#,
                    None,
                    red_half,
                    red_green(),
                )
            },
        ),
        (
            "texture-transform",
            Spec {
                extensions: vec!["KHR_texture_transform"],
                ..textured(transform, Some([0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0]), QUAD_UV, sixteen())
            },
        ),
        ("node-matrix", Spec { transform: format!(r#", "matrix": [{matrix}]"#), ..one(None) }),
        (
            "node-trs",
            Spec {
                transform: format!(
                    r#", "translation": [{}, {}, {}], "rotation": [{}, {}, {}, {}], "scale": [{}, {}, {}]"#,
                    t.x, t.y, t.z, r.x, r.y, r.z, r.w, s.x, s.y, s.z
                ),
                ..one(None)
            },
        ),
        ("camera", Spec { camera: true, ..one(Some(r#"{"pbrMetallicRoughness": {"metallicFactor": 0}}"#)) }),
    ]
}

fn main() {
    let out = std::env::args().nth(1).map_or_else(|| PathBuf::from("tests/corpus/conformance"), PathBuf::from);
    std::fs::create_dir_all(&out).expect("create the output folder");
    for (name, spec) in files() {
        let path = out.join(format!("{name}.gltf"));
        std::fs::write(&path, gltf(&spec)).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
    }
    println!("wrote {}", out.display());
}
