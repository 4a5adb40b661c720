//! Writes assets/textured/: a small glTF 2.0 scene made by the project
//! itself, to exercise the loader and the renderer: a hierarchy (three
//! instances of one crate mesh under a rotated parent), textures with two
//! samplers (bilinear with repeat and mirrored repeat on the ground, trilinear + clamp on the
//! crates), a normal map without tangents (MikkTSpace fills them in), a
//! blended pane, a double-sided alpha-masked fence (sharing the pane's
//! accessors), a camera and a KHR_lights_punctual point light.
//!
//! `cargo run --example make_textured_scene [OUT_DIR]` (default
//! assets/textured). tests/gltf.rs regenerates it and checks the committed
//! files are byte-identical.

use std::path::PathBuf;

#[path = "common/gltf_meshes.rs"]
mod gltf_meshes;
use gltf_meshes::{Buffers, Geometry};

fn png(width: u32, height: u32, pixel: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
    let mut img = image::RgbaImage::new(width, height);
    for (x, y, p) in img.enumerate_pixels_mut() {
        *p = image::Rgba(pixel(x, y));
    }
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).expect("PNG encoding");
    out.into_inner()
}

fn cube(h: f32) -> Geometry {
    let mut g = Geometry::default();
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([-h, -h, h], [2.0 * h, 0.0, 0.0], [0.0, 2.0 * h, 0.0]),
        ([h, -h, -h], [-2.0 * h, 0.0, 0.0], [0.0, 2.0 * h, 0.0]),
        ([h, -h, h], [0.0, 0.0, -2.0 * h], [0.0, 2.0 * h, 0.0]),
        ([-h, -h, -h], [0.0, 0.0, 2.0 * h], [0.0, 2.0 * h, 0.0]),
        ([-h, h, h], [2.0 * h, 0.0, 0.0], [0.0, 0.0, -2.0 * h]),
        ([-h, -h, -h], [2.0 * h, 0.0, 0.0], [0.0, 0.0, 2.0 * h]),
    ];
    for (o, u, v) in faces {
        g.quad(o, u, v, 1.0);
    }
    g
}

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "assets/textured".into()));
    std::fs::create_dir_all(&out).expect("output folder");
    let mut ground = Geometry::default();
    ground.quad([-2.0, 0.0, 2.0], [4.0, 0.0, 0.0], [0.0, 0.0, -4.0], 4.0);
    let crate_mesh = cube(0.25);
    let mut pane = Geometry::default();
    pane.quad([-0.6, 0.0, 0.0], [1.2, 0.0, 0.0], [0.0, 0.8, 0.0], 1.0);

    // The binary buffer: per mesh positions, normals, UVs, indices.
    let Buffers { bin, views, accessors } = Buffers::of(&[&ground, &crate_mesh, &pane]);
    let meshes_attrs = [0, 4, 8];
    let prim = |a: usize, material: usize| {
        format!(
            "{{\"attributes\":{{\"POSITION\":{a},\"NORMAL\":{},\"TEXCOORD_0\":{}}},\"indices\":{},\"material\":{material}}}",
            a + 1,
            a + 2,
            a + 3
        )
    };
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "umbra examples/make_textured_scene.rs"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{{"name": "lamp", "type": "point", "color": [1.0, 0.95, 0.85], "intensity": 6.0}}]}}}},
  "scene": 0,
  "scenes": [{{"name": "textured", "nodes": [0, 1, 5, 6, 7, 8]}}],
  "nodes": [
    {{"name": "ground", "mesh": 0}},
    {{"name": "crates", "rotation": [0.0, 0.17364818, 0.0, 0.98480775], "children": [2, 3, 4]}},
    {{"name": "crate a", "mesh": 1, "translation": [-0.7, 0.25, 0.0]}},
    {{"name": "crate b", "mesh": 1, "translation": [0.6, 0.25, 0.2]}},
    {{"name": "crate c", "mesh": 1, "translation": [-0.7, 0.7, 0.0], "rotation": [0.0, 0.38268343, 0.0, 0.9238795], "scale": [0.8, 0.8, 0.8]}},
    {{"name": "glass", "mesh": 2, "translation": [0.2, 0.0, 1.0]}},
    {{"name": "camera", "camera": 0, "translation": [0.0, 1.6, 4.0], "rotation": [-0.17364818, 0.0, 0.0, 0.98480775]}},
    {{"name": "lamp", "translation": [1.5, 3.0, 2.0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
    {{"name": "fence", "mesh": 3, "translation": [1.4, 0.0, -0.4], "rotation": [0.0, -0.25881905, 0.0, 0.9659258]}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.7, "znear": 0.05, "zfar": 50.0}}}}],
  "meshes": [
    {{"name": "ground", "primitives": [{}]}},
    {{"name": "crate", "primitives": [{}]}},
    {{"name": "pane", "primitives": [{}]}},
    {{"name": "fence", "primitives": [{}]}}
  ],
  "materials": [
    {{"name": "checker", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "metallicFactor": 0.0}}}},
    {{"name": "crate", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 1}}, "metallicFactor": 0.0, "roughnessFactor": 0.8}}, "normalTexture": {{"index": 2, "scale": 1.0}}}},
    {{"name": "glass", "pbrMetallicRoughness": {{"baseColorFactor": [0.3, 0.6, 1.0, 0.4], "metallicFactor": 0.0}}, "alphaMode": "BLEND"}},
    {{"name": "fence", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 3}}, "metallicFactor": 0.0}}, "alphaMode": "MASK", "alphaCutoff": 0.5, "doubleSided": true}}
  ],
  "textures": [{{"sampler": 0, "source": 0}}, {{"sampler": 1, "source": 1}}, {{"sampler": 1, "source": 2}}, {{"sampler": 1, "source": 3}}],
  "samplers": [
    {{"magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 33648}},
    {{"magFilter": 9729, "minFilter": 9987, "wrapS": 33071, "wrapT": 33071}}
  ],
  "images": [{{"uri": "checker.png"}}, {{"uri": "planks.png"}}, {{"uri": "bumps.png"}}, {{"uri": "fence.png"}}],
  "buffers": [{{"uri": "scene.bin", "byteLength": {}}}],
  "bufferViews": [{views}],
  "accessors": [{accessors}]
}}
"#,
        prim(meshes_attrs[0], 0),
        prim(meshes_attrs[1], 1),
        prim(meshes_attrs[2], 2),
        prim(meshes_attrs[2], 3),
        bin.len()
    );
    let write = |name: &str, bytes: &[u8]| std::fs::write(out.join(name), bytes).expect("write");
    write("scene.gltf", json.as_bytes());
    write("scene.bin", &bin);
    // An 8x8 checker (bilinear, repeated 4 times over the ground).
    write("checker.png", &png(8, 8, |x, y| if (x + y) % 2 == 0 { [230, 225, 210, 255] } else { [60, 70, 90, 255] }));
    // Planks: 4x4 texels of warm stripes, linearly filtered.
    let planks = [[186, 122, 60, 255], [150, 96, 48, 255], [205, 150, 84, 255], [120, 78, 40, 255]];
    write("planks.png", &png(4, 4, |x, y| planks[((x + 2 * y) % 4) as usize]));
    // Bumps: a tangent-space normal map tilting alternately along u and v.
    write(
        "bumps.png",
        &png(4, 4, |x, y| match (x + y) % 4 {
            0 => [128, 128, 255, 255],
            1 => [200, 128, 230, 255],
            2 => [128, 200, 230, 255],
            _ => [60, 128, 230, 255],
        }),
    );
    // Fence: opaque slats and transparent gaps, for the alpha mask.
    write("fence.png", &png(4, 4, |x, _| if x % 2 == 0 { [170, 190, 150, 255] } else { [170, 190, 150, 0] }));
    println!("wrote {}", out.display());
}
