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

use std::fmt::Write as _;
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

/// One mesh's vertex data: positions, normals, UVs and u16 indices.
#[derive(Default)]
struct Geometry {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u16>,
}

impl Geometry {
    /// A quad from corner `o` along `u` and `v` (counter-clockwise seen
    /// from u × v), UVs (0, 0) at o + v to (s, s) at o + u.
    fn quad(&mut self, o: [f32; 3], u: [f32; 3], v: [f32; 3], s: f32) {
        let base = self.positions.len() as u16;
        let n = normalize(cross(u, v));
        for (a, b) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            self.positions.push([0, 1, 2].map(|k| o[k] + u[k] * a + v[k] * b));
            self.normals.push(n);
            self.uvs.push([a * s, (1.0 - b) * s]);
        }
        self.indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
    }
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|x| x / l)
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
    let mut bin: Vec<u8> = Vec::new();
    let mut views = String::new();
    let mut accessors = String::new();
    let mut view_count = 0;
    let mut push = |bin: &mut Vec<u8>, bytes: Vec<u8>, target: u32| {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let _ = write!(
            views,
            "{}{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{},\"target\":{target}}}",
            if view_count > 0 { "," } else { "" },
            bin.len(),
            bytes.len()
        );
        bin.extend(bytes);
        view_count += 1;
        view_count - 1
    };
    let mut meshes_attrs = Vec::new();
    let mut accessor_count = 0;
    for g in [&ground, &crate_mesh, &pane] {
        let floats = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let p = push(&mut bin, floats(&g.positions.concat()), 34962);
        let n = push(&mut bin, floats(&g.normals.concat()), 34962);
        let t = push(&mut bin, floats(&g.uvs.concat()), 34962);
        let i = push(&mut bin, g.indices.iter().flat_map(|x| x.to_le_bytes()).collect(), 34963);
        let (lo, hi) = g.positions.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            ([0, 1, 2].map(|k| lo[k].min(p[k])), [0, 1, 2].map(|k| hi[k].max(p[k])))
        });
        let count = g.positions.len();
        let sep = if accessor_count > 0 { "," } else { "" };
        let _ = write!(
            accessors,
            "{sep}{{\"bufferView\":{p},\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\",\"min\":{lo:?},\"max\":{hi:?}}},\
             {{\"bufferView\":{n},\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\"}},\
             {{\"bufferView\":{t},\"componentType\":5126,\"count\":{count},\"type\":\"VEC2\"}},\
             {{\"bufferView\":{i},\"componentType\":5123,\"count\":{},\"type\":\"SCALAR\"}}",
            g.indices.len()
        );
        meshes_attrs.push(accessor_count);
        accessor_count += 4;
    }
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
