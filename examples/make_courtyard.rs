//! Writes assets/courtyard/: a glTF 2.0 model courtyard (1.6 m across) of
//! about 5,000 triangles made by the project itself, the radiosity bake's
//! larger test scene (issue 17 item 6): a textured stone ground, walls, a
//! colonnade of twelve instances of one column mesh (24-sided cylinders,
//! each many charts), a torus fountain rim on a basin, and three steps;
//! a camera and a KHR_lights_punctual point light. assets/courtyard.toml
//! adds the sun.
//!
//! `cargo run --example make_courtyard [OUT_DIR]` (default
//! assets/courtyard). tests/radiosity_scenes.rs regenerates it and checks
//! the committed files are byte-identical.

use std::path::PathBuf;

#[path = "common/gltf_meshes.rs"]
mod gltf_meshes;
use gltf_meshes::{Buffers, Geometry};

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "assets/courtyard".into()));
    std::fs::create_dir_all(&out).expect("output folder");
    let mut ground = Geometry::default();
    ground.quad([-3.0, 0.0, 3.0], [6.0, 0.0, 0.0], [0.0, 0.0, -6.0], 6.0);
    let mut walls = Geometry::default();
    walls.cuboid([-3.0, 0.0, -3.2], [3.0, 2.0, -3.0]);
    walls.cuboid([-3.2, 0.0, -3.2], [-3.0, 2.0, 3.0]);
    walls.cuboid([3.0, 0.0, -3.2], [3.2, 2.0, 3.0]);
    walls.cuboid([-3.0, 0.0, 3.0], [-0.6, 1.0, 3.2]);
    walls.cuboid([0.6, 0.0, 3.0], [3.0, 1.0, 3.2]);
    let mut column = Geometry::default();
    column.cylinder(0.12, 1.6, 24, 6);
    let mut fountain = Geometry::default();
    fountain.torus(0.6, 0.16, 32, 12);
    let mut basin = Geometry::default();
    basin.cylinder(0.55, 0.08, 32, 1);
    let mut steps = Geometry::default();
    // Stacked slabs, each 30 cm shallower than the one below.
    for k in 0..3 {
        let z = -3.0 + 0.3 * (3 - k) as f32;
        steps.cuboid([-0.8, 0.15 * k as f32, -3.0], [0.8, 0.15 * (k + 1) as f32, z]);
    }

    // The binary buffer: per mesh positions, normals, UVs, indices.
    let meshes = [&ground, &walls, &column, &fountain, &basin, &steps];
    let Buffers { bin, views, accessors } = Buffers::of(&meshes);
    let names = ["ground", "walls", "column", "fountain", "basin", "steps"];
    let materials = [0, 1, 1, 2, 1, 1];
    let mesh_json: Vec<String> = (0..meshes.len())
        .map(|m| {
            let a = 4 * m;
            format!(
                "{{\"name\":\"{}\",\"primitives\":[{{\"attributes\":{{\"POSITION\":{a},\"NORMAL\":{},\"TEXCOORD_0\":{}}},\"indices\":{},\"material\":{}}}]}}",
                names[m],
                a + 1,
                a + 2,
                a + 3,
                materials[m]
            )
        })
        .collect();
    // The colonnade: six columns a side along x = ±2.2.
    let mut nodes = vec![
        r#"{"name": "ground", "mesh": 0}"#.to_string(),
        r#"{"name": "walls", "mesh": 1}"#.to_string(),
        r#"{"name": "fountain", "mesh": 3, "translation": [0.0, 0.24, 0.6]}"#.to_string(),
        r#"{"name": "basin", "mesh": 4, "translation": [0.0, 0.0, 0.6]}"#.to_string(),
        r#"{"name": "steps", "mesh": 5}"#.to_string(),
        r#"{"name": "camera", "camera": 0, "translation": [0.0, 2.2, 5.5], "rotation": [-0.17364818, 0.0, 0.0, 0.98480775]}"#
            .to_string(),
        r#"{"name": "lamp", "translation": [1.0, 2.6, 1.5], "extensions": {"KHR_lights_punctual": {"light": 0}}}"#
            .to_string(),
    ];
    for side in [-2.2f32, 2.2] {
        for k in 0..6 {
            let z = -2.5 + k as f32;
            nodes.push(format!(
                "{{\"name\": \"column {}\", \"mesh\": 2, \"translation\": [{side:.1}, 0.0, {z:.1}]}}",
                nodes.len() - 6
            ));
        }
    }
    // Everything under one node that scales the 6.4 m courtyard to a
    // 1.6 m model: about 17,000 elements at the bake's default 2 cm texel.
    let children: Vec<String> = (0..nodes.len()).map(|k| k.to_string()).collect();
    nodes.push(format!(
        r#"{{"name": "courtyard", "scale": [0.25, 0.25, 0.25], "children": [{}]}}"#,
        children.join(", ")
    ));
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0", "generator": "umbra examples/make_courtyard.rs"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{{"name": "lamp", "type": "point", "color": [1.0, 0.9, 0.75], "intensity": 8.0}}]}}}},
  "scene": 0,
  "scenes": [{{"name": "courtyard", "nodes": [{}]}}],
  "nodes": [
    {}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.8, "znear": 0.05, "zfar": 50.0}}}}],
  "meshes": [
    {}
  ],
  "materials": [
    {{"name": "paving", "pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}, "metallicFactor": 0.0}}}},
    {{"name": "sandstone", "pbrMetallicRoughness": {{"baseColorFactor": [0.8, 0.7, 0.55, 1.0], "metallicFactor": 0.0}}}},
    {{"name": "copper", "pbrMetallicRoughness": {{"baseColorFactor": [0.35, 0.6, 0.5, 1.0], "metallicFactor": 0.0}}}}
  ],
  "textures": [{{"sampler": 0, "source": 0}}],
  "samplers": [{{"magFilter": 9729, "minFilter": 9729, "wrapS": 10497, "wrapT": 10497}}],
  "images": [{{"uri": "paving.png"}}],
  "buffers": [{{"uri": "scene.bin", "byteLength": {}}}],
  "bufferViews": [{views}],
  "accessors": [{accessors}]
}}
"#,
        nodes.len() - 1,
        nodes.join(",\n    "),
        mesh_json.join(",\n    "),
        bin.len()
    );
    let write = |name: &str, bytes: &[u8]| std::fs::write(out.join(name), bytes).expect("write");
    write("scene.gltf", json.as_bytes());
    write("scene.bin", &bin);
    // Paving: 4x4 flagstones of two greys, repeated 6 times over the ground.
    let mut img = image::RgbaImage::new(4, 4);
    for (x, y, p) in img.enumerate_pixels_mut() {
        *p = image::Rgba(if (x + y) % 2 == 0 { [200, 195, 185, 255] } else { [150, 145, 140, 255] });
    }
    let mut png = std::io::Cursor::new(Vec::new());
    img.write_to(&mut png, image::ImageFormat::Png).expect("PNG encoding");
    write("paving.png", &png.into_inner());
    let triangles: usize = [1, 1, 12, 1, 1, 1].iter().zip(meshes).map(|(n, g)| n * g.indices.len() / 3).sum();
    println!("wrote {} ({triangles} triangles)", out.display());
}
