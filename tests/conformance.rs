//! glTF conformance (issue 15): the small files of tests/corpus/conformance/
//! (made by `cargo run --example make_conformance`, one feature each, in
//! the manner of the Khronos sample models) open directly as
//! `umbra render FILE.gltf` does, framed where they bring no camera, and
//! each renders on lavapipe as the CPU reference does (mean FLIP under the
//! golden threshold, zero validation messages) and as the specification
//! says: the default material is white metal, not black; the sparse
//! accessor moves the vertex it names; texCoord 1 reads TEXCOORD_1; the
//! texture transform's offset moves the lookup; a node matrix and the same
//! TRS give one image; vertex colours tint their corners; the file's camera
//! is used. Also: KHR_materials_ior, KHR_materials_emissive_strength and
//! the extension rules, on edited copies; and every glTF under assets/
//! opens directly, renders and frames.

mod common;

use glam::Vec3;
use std::path::{Path, PathBuf};
use umbra::scene::framing;
use umbra::scene::gltf::{self, LoadOptions};
use umbra::scene::lighting::Model;
use umbra::scene::Scene;
use umbra::settings::{file, Settings};

const SIZE: (u32, u32) = (96, 96);

fn corpus(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/conformance").join(format!("{name}.gltf"))
}

/// The file opened as the command line opens it, at SIZE.
fn open(name: &str) -> (Scene, Settings) {
    file::open(&corpus(name), |s| s.size.code(SIZE)).unwrap_or_else(|e| panic!("{e}"))
}

/// The GPU's image of `name`, checked against the CPU reference's.
fn render(name: &str) -> (Scene, umbra::render::Frame) {
    let (scene, settings) = open(name);
    let frame = common::render(scene.clone(), &settings);
    let exposure = common::plan(&scene, &settings).frame.exposure as f64;
    let reference = common::reference(&scene, &settings).display(exposure);
    let mean = common::flip_mean(&reference, &frame.ldr, SIZE.0, SIZE.1, None);
    println!("{name}: mean FLIP, GPU vs CPU reference {mean:.5}");
    assert!(mean < common::FLIP_THRESHOLD, "{name}: mean FLIP {mean} against the CPU reference");
    (scene, frame)
}

/// The 8-bit RGB of the pixel where world point `p` lands.
fn pixel(scene: &Scene, frame: &umbra::render::Frame, p: Vec3) -> [u8; 3] {
    let clip = scene.camera.view_proj(SIZE.0, SIZE.1) * p.extend(1.0);
    let ndc = clip.truncate() / clip.w;
    let x = ((ndc.x + 1.0) / 2.0 * SIZE.0 as f32) as usize;
    let y = ((ndc.y + 1.0) / 2.0 * SIZE.1 as f32) as usize;
    let i = 4 * (y * SIZE.0 as usize + x);
    [frame.ldr[i], frame.ldr[i + 1], frame.ldr[i + 2]]
}

#[test]
fn the_committed_conformance_files_are_what_their_generator_writes() {
    let exe = std::env::current_exe().unwrap();
    let generator = exe.parent().unwrap().parent().unwrap().join("examples").join("make_conformance");
    let dir = common::fresh_dir("conformance");
    let status = std::process::Command::new(&generator).arg(&dir).status().expect("run the generator");
    assert!(status.success());
    let committed = corpus("x").parent().unwrap().to_path_buf();
    let mut names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names.len(), std::fs::read_dir(&committed).unwrap().count());
    for name in names {
        let made = std::fs::read(dir.join(&name)).unwrap();
        let stored = std::fs::read(committed.join(&name)).unwrap();
        assert!(made == stored, "{name:?} differs: run `cargo run --example make_conformance`");
    }
}

#[test]
fn the_default_material_is_white_rough_metal_and_not_black() {
    let (scene, frame) = render("default-material");
    let m = &scene.objects[0].material;
    assert_eq!((m.albedo, m.metallic, m.roughness, m.lighting.model), (Vec3::ONE, 1.0, 1.0, Model::MetallicRoughness));
    let centre = pixel(&scene, &frame, Vec3::ZERO);
    assert!(centre.iter().all(|&c| c > 20), "the metal quad renders {centre:?}");
}

#[test]
fn metallic_roughness_factors_and_textures_render_as_the_reference() {
    let (scene, _) = render("metallic-roughness-factors");
    let factors: Vec<(f32, f32)> = scene.objects.iter().map(|o| (o.material.metallic, o.material.roughness)).collect();
    assert_eq!(factors, [(0.0, 0.5), (1.0, 0.3), (0.5, 1.0)]);
    let (scene, _) = render("metallic-roughness-textures");
    let m = &scene.objects[0].material;
    assert!(m.base_color_texture.is_some() && m.metallic_roughness_texture.is_some());
}

#[test]
fn vertex_colours_tint_their_corners() {
    let (scene, frame) = render("vertex-colors");
    let [r, g, b] = pixel(&scene, &frame, Vec3::new(-0.45, -0.45, 0.0));
    assert!(r > 2 * g.max(b), "the red corner renders {:?}", [r, g, b]);
    let [r, g, b] = pixel(&scene, &frame, Vec3::new(0.45, -0.45, 0.0));
    assert!(g > 2 * r.max(b), "the green corner renders {:?}", [r, g, b]);
}

#[test]
fn the_sparse_accessor_moves_the_vertex_it_names() {
    let (scene, frame) = render("sparse-accessor");
    let positions = &scene.objects[0].mesh.positions;
    assert!(positions.contains(&Vec3::new(0.7, 0.8, 0.0)), "{positions:?}");
    assert!(!positions.contains(&Vec3::new(0.5, 0.5, 0.0)), "{positions:?}");
    // The moved corner's neighbourhood is covered.
    assert!(pixel(&scene, &frame, Vec3::new(0.6, 0.65, 0.0)).iter().any(|&c| c > 20));
}

#[test]
fn non_indexed_triangles_render() {
    let (scene, frame) = render("non-indexed");
    assert_eq!(scene.objects[0].mesh.triangle_count(), 2);
    assert!(pixel(&scene, &frame, Vec3::ZERO).iter().all(|&c| c > 20));
}

fn green(rgb: [u8; 3]) -> bool {
    let [r, g, b] = rgb;
    g > 40 && g > 4 * r.max(b)
}

#[test]
fn tex_coord_1_reads_the_second_uv_set() {
    let (scene, frame) = render("two-uv-sets");
    assert_eq!(scene.objects[0].material.uv_map(umbra::scene::Slot::BaseColor).set, 1);
    // TEXCOORD_0 lies on the red texel, TEXCOORD_1 on the green one.
    let centre = pixel(&scene, &frame, Vec3::ZERO);
    assert!(green(centre), "{centre:?}");
}

#[test]
fn the_texture_transform_offsets_the_lookup_and_applies_whole() {
    let (scene, frame) = render("texture-offset");
    let centre = pixel(&scene, &frame, Vec3::ZERO);
    assert!(green(centre), "offset (0.5, 0) should move the red lookup onto green: {centre:?}");
    let (scene, _) = render("texture-transform");
    let map = scene.objects[0].material.uv_map(umbra::scene::Slot::BaseColor);
    assert_eq!(
        (map.set, map.offset.to_array(), map.rotation, map.scale.to_array()),
        (1, [0.25, -0.1], 0.4, [1.5, 0.75])
    );
}

#[test]
fn a_node_matrix_and_the_same_trs_give_the_same_image() {
    let (matrix, a) = render("node-matrix");
    let (trs, b) = render("node-trs");
    let (ta, tb) = (matrix.objects[0].transform, trs.objects[0].transform);
    assert!(ta.abs_diff_eq(tb, 1e-6), "{ta} vs {tb}");
    assert_ne!(ta, glam::Mat4::IDENTITY);
    let mean = common::flip_mean(&a.ldr, &b.ldr, SIZE.0, SIZE.1, None);
    assert!(mean < common::FLIP_THRESHOLD, "mean FLIP {mean} between the matrix and the TRS renders");
}

#[test]
fn the_files_camera_is_used() {
    let (scene, frame) = render("camera");
    let c = scene.camera;
    assert_eq!((c.position, c.direction), (Vec3::new(0.2, 0.1, 2.0), Vec3::NEG_Z));
    let yfov = 2.0 * (c.film_height / (2.0 * c.focal_length)).atan();
    assert!((yfov - 0.7).abs() < 1e-6 && c.near == 0.1f32 as f64 && c.far == 10.0, "{c:?}");
    assert!(pixel(&scene, &frame, Vec3::ZERO).iter().all(|&c| c > 20));
}

/// `name` with `edit` applied to its text, parsed.
fn edited(name: &str, edit: impl Fn(String) -> String) -> Result<gltf::GltfScene, gltf::GltfError> {
    let text = edit(std::fs::read_to_string(corpus(name)).unwrap());
    gltf::parse(name, text.as_bytes(), &LoadOptions::default(), &|_| Err("no external files".into()))
}

#[test]
fn ior_emissive_strength_and_the_extension_rules() {
    fn material(ext: &str) -> impl Fn(String) -> String + '_ {
        move |t: String| {
            t.replace(
                r#""metallicFactor": 0}}"#,
                &format!(r#""metallicFactor": 0}}, "emissiveFactor": [0.5, 0.25, 1], "extensions": {{{ext}}}}}"#),
            )
        }
    }
    let ior = edited("camera", material(r#""KHR_materials_ior": {"ior": 1.33}"#)).unwrap();
    assert_eq!(ior.objects[0].material.lighting.ior, 1.33);
    let strong = edited("camera", material(r#""KHR_materials_emissive_strength": {"emissiveStrength": 4}"#)).unwrap();
    assert_eq!(strong.objects[0].material.emission, Vec3::new(2.0, 1.0, 4.0));
    let err = edited("camera", material(r#""KHR_materials_ior": {"ior": 0}"#)).unwrap_err().to_string();
    assert!(err.contains("ior = 0 (F0 = 1) is not supported"), "{err}");
    // An optional extension umbra lacks is noted; a required one refused by name.
    let used = |t: String| t.replace(r#""extensionsUsed": ["#, r#""extensionsUsed": ["KHR_materials_sheen", "#);
    assert_eq!(edited("camera", used).unwrap().ignored_extensions, ["KHR_materials_sheen"]);
    let required = |t: String| {
        t.replace(r#""extensionsUsed""#, r#""extensionsRequired": ["EXT_meshopt_compression"], "extensionsUsed""#)
    };
    let err = edited("camera", required).unwrap_err().to_string();
    assert!(err.contains("requires the extension EXT_meshopt_compression"), "{err}");
}

fn gltf_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            gltf_files(&p, out);
        } else if file::is_gltf(&p) {
            out.push(p);
        }
    }
}

#[test]
fn every_gltf_under_assets_opens_directly_renders_and_frames() {
    let mut files = Vec::new();
    gltf_files(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets"), &mut files);
    assert!(!files.is_empty());
    for path in files {
        let (scene, settings) = file::open(&path, |s| s.size.code((64, 48))).unwrap_or_else(|e| panic!("{e}"));
        assert!(!scene.objects.is_empty(), "{}", path.display());
        let b = framing::scene_bounds(&scene).unwrap();
        let camera = framing::frame(b.centre, b.radius, 64, 48);
        let planes = umbra::scene::bounds::Frustum::from_clip(camera.view_proj(64, 48)).planes;
        assert!(planes.iter().all(|p| p.truncate().dot(b.centre) + p.w >= b.radius * 0.999), "{}", path.display());
        let framed = Scene { camera, ..scene.clone() };
        for s in [scene, framed] {
            let frame = common::render(s, &settings);
            assert!(
                frame.ldr.chunks_exact(4).any(|p| p[..3].iter().any(|&c| c > 20)),
                "{} renders black",
                path.display()
            );
        }
    }
}
