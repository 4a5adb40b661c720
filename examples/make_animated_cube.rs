//! Writes assets/animated_cube.gltf: a small glTF 2.0 file made by the
//! project itself, to exercise node animation (scene/animation.rs) with all
//! three interpolations on a two-node hierarchy: a node `bounce` that
//! bounces by a cubic-spline translation (two hops in four seconds, each
//! leaving the floor with the tangent of a parabola and stopping at the
//! top), carrying a node `spin` that turns once about y by linear
//! rotation (a key every quarter turn) and pulses by step scale (1 and 1.2,
//! every half second), which places the cube; a still ground, a camera and
//! a KHR_lights_punctual point light. One buffer, base64 in the file.
//!
//! `cargo run --example make_animated_cube [OUT_FILE]` (default
//! assets/animated_cube.gltf). tests/animation.rs regenerates it and checks
//! the committed file is byte-identical, and checks the loaded channels
//! against the keys below (`KEYS`, repeated there).

use base64::Engine;
use std::fmt::Write as _;

/// The cube's half side and the bounce's floor and top (the cube's centre).
const HALF: f32 = 0.25;
const FLOOR: f32 = HALF;
const TOP: f32 = 1.0;
/// The cubic spline's slope leaving the floor: 3 (TOP - FLOOR) per second
/// over one-second hops makes each hop rise monotonically to rest at TOP.
const LIFT: f32 = 3.0 * (TOP - FLOOR);

/// Flat-shaded triangles: positions, normals, u16 indices.
#[derive(Default)]
struct Geometry {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    indices: Vec<u16>,
}

impl Geometry {
    /// A quad from corner `o` along `u` and `v`, counter-clockwise seen
    /// from u × v.
    fn quad(&mut self, o: [f32; 3], u: [f32; 3], v: [f32; 3]) {
        let base = self.positions.len() as u16;
        let n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        for (a, b) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            self.positions.push([0, 1, 2].map(|k| o[k] + u[k] * a + v[k] * b));
            self.normals.push(n.map(|x| x / l));
        }
        self.indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
    }
}

fn cube(h: f32) -> Geometry {
    let mut g = Geometry::default();
    let d = 2.0 * h;
    for (o, u, v) in [
        ([-h, -h, h], [d, 0.0, 0.0], [0.0, d, 0.0]),
        ([h, -h, -h], [-d, 0.0, 0.0], [0.0, d, 0.0]),
        ([h, -h, h], [0.0, 0.0, -d], [0.0, d, 0.0]),
        ([-h, -h, -h], [0.0, 0.0, d], [0.0, d, 0.0]),
        ([-h, h, h], [d, 0.0, 0.0], [0.0, 0.0, -d]),
        ([-h, -h, -h], [d, 0.0, 0.0], [0.0, 0.0, d]),
    ] {
        g.quad(o, u, v);
    }
    g
}

/// The binary buffer and its views and accessors, as JSON.
#[derive(Default)]
struct Buffer {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Buffer {
    /// Append `bytes` as a view and an accessor of `kind` with `count`
    /// elements (and min/max where given); returns the accessor's index.
    fn push(&mut self, bytes: &[u8], count: usize, kind: &str, component: u32, extra: &str) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let view = self.views.len();
        self.views.push(format!(r#"{{"buffer":0,"byteOffset":{},"byteLength":{}}}"#, self.bin.len(), bytes.len()));
        self.bin.extend_from_slice(bytes);
        self.accessors.push(format!(
            r#"{{"bufferView":{view},"componentType":{component},"count":{count},"type":"{kind}"{extra}}}"#
        ));
        self.accessors.len() - 1
    }

    fn floats(&mut self, values: &[f32], kind: &str, width: usize, bounds: bool) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|x| x.to_le_bytes()).collect();
        let count = values.len() / width;
        let extra = if bounds {
            let column = |k: usize| values.iter().skip(k).step_by(width).copied();
            let lo: Vec<f32> = (0..width).map(|k| column(k).fold(f32::MAX, f32::min)).collect();
            let hi: Vec<f32> = (0..width).map(|k| column(k).fold(f32::MIN, f32::max)).collect();
            format!(r#","min":{lo:?},"max":{hi:?}"#)
        } else {
            String::new()
        };
        self.push(&bytes, count, kind, 5126, &extra)
    }

    /// A mesh's accessors: POSITION, NORMAL, indices.
    fn mesh(&mut self, g: &Geometry) -> [usize; 3] {
        let p = self.floats(&g.positions.concat(), "VEC3", 3, true);
        let n = self.floats(&g.normals.concat(), "VEC3", 3, false);
        let bytes: Vec<u8> = g.indices.iter().flat_map(|x| x.to_le_bytes()).collect();
        let i = self.push(&bytes, g.indices.len(), "SCALAR", 5123, "");
        [p, n, i]
    }
}

fn main() {
    let out = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "assets/animated_cube.gltf".into()));
    let mut b = Buffer::default();
    let cube = b.mesh(&cube(HALF));
    let mut ground = Geometry::default();
    ground.quad([-1.5, 0.0, 1.5], [3.0, 0.0, 0.0], [0.0, 0.0, -3.0]);
    let ground = b.mesh(&ground);

    // Linear rotation: a quarter turn about y a second.
    let turn_times = [0.0f32, 1.0, 2.0, 3.0, 4.0];
    let turns: Vec<f32> = turn_times
        .iter()
        .flat_map(|&t| {
            let half = t * std::f32::consts::FRAC_PI_4;
            [0.0, half.sin(), 0.0, half.cos()]
        })
        .collect();
    // Cubic-spline translation: (in-tangent, value, out-tangent) a key.
    let hop_times = [0.0f32, 1.0, 2.0, 3.0, 4.0];
    let hops: Vec<f32> = hop_times
        .iter()
        .enumerate()
        .flat_map(|(k, _)| {
            let (y, slope) = if k % 2 == 0 { (FLOOR, LIFT) } else { (TOP, 0.0) };
            [0.0, -slope, 0.0, 0.0, y, 0.0, 0.0, slope, 0.0]
        })
        .collect();
    // Step scale: 1 and 1.2 in turn, every half second.
    let pulse_times: Vec<f32> = (0..8).map(|k| k as f32 * 0.5).collect();
    let pulses: Vec<f32> = (0..8).flat_map(|k| [if k % 2 == 0 { 1.0 } else { 1.2 }; 3]).collect();
    let turn_in = b.floats(&turn_times, "SCALAR", 1, true);
    let turn_out = b.floats(&turns, "VEC4", 4, false);
    let hop_in = b.floats(&hop_times, "SCALAR", 1, true);
    let hop_out = b.floats(&hops, "VEC3", 3, false);
    let pulse_in = b.floats(&pulse_times, "SCALAR", 1, true);
    let pulse_out = b.floats(&pulses, "VEC3", 3, false);

    let prim = |[p, n, i]: [usize; 3], material: usize| {
        format!(r#"{{"attributes":{{"POSITION":{p},"NORMAL":{n}}},"indices":{i},"material":{material}}}"#)
    };
    let data = base64::engine::general_purpose::STANDARD.encode(&b.bin);
    let mut json = String::new();
    let _ = write!(
        json,
        r#"{{
  "asset": {{"version": "2.0", "generator": "umbra examples/make_animated_cube.rs"}},
  "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {{"KHR_lights_punctual": {{"lights": [{{"name": "lamp", "type": "point", "color": [1.0, 0.95, 0.85], "intensity": 8.0}}]}}}},
  "scene": 0,
  "scenes": [{{"name": "animated cube", "nodes": [0, 1, 3, 4]}}],
  "nodes": [
    {{"name": "ground", "mesh": 1}},
    {{"name": "bounce", "translation": [0.0, {FLOOR:?}, 0.0], "children": [2]}},
    {{"name": "spin", "mesh": 0}},
    {{"name": "camera", "camera": 0, "translation": [0.0, 1.3, 3.2], "rotation": [-0.09983342, 0.0, 0.0, 0.9950042]}},
    {{"name": "lamp", "translation": [1.5, 3.0, 2.0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}}
  ],
  "cameras": [{{"type": "perspective", "perspective": {{"yfov": 0.7, "znear": 0.05, "zfar": 50.0}}}}],
  "meshes": [
    {{"name": "cube", "primitives": [{}]}},
    {{"name": "ground", "primitives": [{}]}}
  ],
  "materials": [
    {{"name": "cube", "pbrMetallicRoughness": {{"baseColorFactor": [0.9, 0.45, 0.15, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.5}}}},
    {{"name": "ground", "pbrMetallicRoughness": {{"baseColorFactor": [0.6, 0.6, 0.6, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.9}}}}
  ],
  "animations": [
    {{
      "name": "bounce, spin and pulse",
      "channels": [
        {{"sampler": 0, "target": {{"node": 2, "path": "rotation"}}}},
        {{"sampler": 1, "target": {{"node": 1, "path": "translation"}}}},
        {{"sampler": 2, "target": {{"node": 2, "path": "scale"}}}}
      ],
      "samplers": [
        {{"input": {turn_in}, "output": {turn_out}, "interpolation": "LINEAR"}},
        {{"input": {hop_in}, "output": {hop_out}, "interpolation": "CUBICSPLINE"}},
        {{"input": {pulse_in}, "output": {pulse_out}, "interpolation": "STEP"}}
      ]
    }}
  ],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{data}"}}],
  "bufferViews": [
    {}
  ],
  "accessors": [
    {}
  ]
}}
"#,
        prim(cube, 0),
        prim(ground, 1),
        b.bin.len(),
        b.views.join(",\n    "),
        b.accessors.join(",\n    ")
    );
    std::fs::write(&out, json).expect("write the file");
    println!("wrote {}", out.display());
}
