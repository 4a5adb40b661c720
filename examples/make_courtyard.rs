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

use std::f32::consts::TAU;
use std::fmt::Write as _;
use std::path::PathBuf;

/// One mesh's vertex data: positions, normals, UVs and u16 indices.
#[derive(Default)]
struct Geometry {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u16>,
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f32; 3], s: f32) -> [f32; 3] {
    a.map(|x| x * s)
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|x| x / l)
}

impl Geometry {
    fn vertex(&mut self, p: [f32; 3], n: [f32; 3], uv: [f32; 2]) -> u16 {
        self.positions.push(p);
        self.normals.push(n);
        self.uvs.push(uv);
        (self.positions.len() - 1) as u16
    }

    /// A quad from corner `o` along `u` and `v` (counter-clockwise seen
    /// from u × v), UVs scaled by `s`.
    fn quad(&mut self, o: [f32; 3], u: [f32; 3], v: [f32; 3], s: f32) {
        let n = normalize(cross(u, v));
        let k = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .map(|(a, b)| self.vertex(add(o, add(scale(u, a), scale(v, b))), n, [a * s, (1.0 - b) * s]));
        self.indices.extend([k[0], k[1], k[2], k[0], k[2], k[3]]);
    }

    /// An axis-aligned box from `lo` to `hi`, outward faces.
    fn cuboid(&mut self, lo: [f32; 3], hi: [f32; 3]) {
        let d = [hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]];
        let (x, y, z) = ([d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]);
        let far = |a: [f32; 3]| add(lo, a);
        self.quad(far(z), x, y, 1.0); // +z
        self.quad(far(x), scale(x, -1.0), y, 1.0); // -z, from lo + x
        self.quad(far(add(x, z)), scale(z, -1.0), y, 1.0); // +x
        self.quad(lo, z, y, 1.0); // -x
        self.quad(far(add(y, z)), x, scale(z, -1.0), 1.0); // +y
        self.quad(lo, x, z, 1.0); // -y
    }

    /// A capped cylinder about y: radius `r`, from y = 0 to `h`, `sides`
    /// sides and `rings` bands.
    fn cylinder(&mut self, r: f32, h: f32, sides: u32, rings: u32) {
        let at = |k: u32| {
            let a = TAU * k as f32 / sides as f32;
            (a.cos(), a.sin())
        };
        for j in 0..=rings {
            for k in 0..=sides {
                let (c, s) = at(k);
                let y = h * j as f32 / rings as f32;
                self.vertex([r * c, y, -r * s], [c, 0.0, -s], [k as f32 / sides as f32, y]);
            }
        }
        let row = sides + 1;
        for j in 0..rings {
            for k in 0..sides {
                let a = (j * row + k) as u16;
                let (b, c, d) = (a + 1, a + 1 + row as u16, a + row as u16);
                self.indices.extend([a, b, c, a, c, d]);
            }
        }
        for (y, n) in [(h, 1.0f32), (0.0, -1.0)] {
            let centre = self.vertex([0.0, y, 0.0], [0.0, n, 0.0], [0.5, 0.5]);
            let first = self.positions.len() as u16;
            for k in 0..sides {
                let (c, s) = at(k);
                self.vertex([r * c, y, -r * s], [0.0, n, 0.0], [0.5 + c / 2.0, 0.5 + s / 2.0]);
            }
            for k in 0..sides as u16 {
                let (a, b) = (first + k, first + (k + 1) % sides as u16);
                // Counter-clockwise seen from the cap's outside.
                self.indices.extend(if n > 0.0 { [centre, a, b] } else { [centre, b, a] });
            }
        }
    }

    /// A torus about y: ring radius `big`, tube radius `small`.
    fn torus(&mut self, big: f32, small: f32, around: u32, tube: u32) {
        for i in 0..=around {
            let a = TAU * i as f32 / around as f32;
            for j in 0..=tube {
                let b = TAU * j as f32 / tube as f32;
                let n = [b.cos() * a.cos(), b.sin(), -b.cos() * a.sin()];
                let p = [(big + small * b.cos()) * a.cos(), small * b.sin(), -(big + small * b.cos()) * a.sin()];
                self.vertex(p, n, [i as f32 / around as f32, j as f32 / tube as f32]);
            }
        }
        let row = tube + 1;
        for i in 0..around {
            for j in 0..tube {
                let a = (i * row + j) as u16;
                let (b, c, d) = (a + row as u16, a + row as u16 + 1, a + 1);
                self.indices.extend([a, b, c, a, c, d]);
            }
        }
    }
}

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
    let mut bin: Vec<u8> = Vec::new();
    let mut views = String::new();
    let mut accessors = String::new();
    let mut view_count = 0;
    let mut push = |bin: &mut Vec<u8>, bytes: Vec<u8>, target: u32| {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let sep = if view_count > 0 { "," } else { "" };
        let (offset, length) = (bin.len(), bytes.len());
        let _ =
            write!(views, "{sep}{{\"buffer\":0,\"byteOffset\":{offset},\"byteLength\":{length},\"target\":{target}}}");
        bin.extend(bytes);
        view_count += 1;
        view_count - 1
    };
    let meshes = [&ground, &walls, &column, &fountain, &basin, &steps];
    for (m, g) in meshes.iter().enumerate() {
        let floats = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
        let p = push(&mut bin, floats(&g.positions.concat()), 34962);
        let n = push(&mut bin, floats(&g.normals.concat()), 34962);
        let t = push(&mut bin, floats(&g.uvs.concat()), 34962);
        let i = push(&mut bin, g.indices.iter().flat_map(|x| x.to_le_bytes()).collect(), 34963);
        let (lo, hi) = g.positions.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            ([0, 1, 2].map(|k| lo[k].min(p[k])), [0, 1, 2].map(|k| hi[k].max(p[k])))
        });
        let (count, indices) = (g.positions.len(), g.indices.len());
        let sep = if m > 0 { "," } else { "" };
        let _ = write!(
            accessors,
            "{sep}{{\"bufferView\":{p},\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\",\"min\":{lo:?},\"max\":{hi:?}}},\
             {{\"bufferView\":{n},\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\"}},\
             {{\"bufferView\":{t},\"componentType\":5126,\"count\":{count},\"type\":\"VEC2\"}},\
             {{\"bufferView\":{i},\"componentType\":5123,\"count\":{indices},\"type\":\"SCALAR\"}}"
        );
    }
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
