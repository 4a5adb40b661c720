//! What the asset generators share (`#[path]`-included by each example):
//! a mesh's vertex data with the quads, boxes, cylinders and tori they are
//! built of, and the glTF binary buffer with its views and accessors.

#![allow(dead_code)] // each generator uses some of it

use std::f32::consts::TAU;
use std::fmt::Write as _;

/// One mesh's vertex data: positions, normals, UVs and u16 indices.
#[derive(Default)]
pub struct Geometry {
    pub positions: Vec<[f32; 3]>,
    pub normals: Vec<[f32; 3]>,
    pub uvs: Vec<[f32; 2]>,
    pub indices: Vec<u16>,
}

pub fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn scale(a: [f32; 3], s: f32) -> [f32; 3] {
    a.map(|x| x * s)
}

pub fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

pub fn normalize(a: [f32; 3]) -> [f32; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    a.map(|x| x / l)
}

impl Geometry {
    pub fn vertex(&mut self, p: [f32; 3], n: [f32; 3], uv: [f32; 2]) -> u16 {
        self.positions.push(p);
        self.normals.push(n);
        self.uvs.push(uv);
        (self.positions.len() - 1) as u16
    }

    /// A quad from corner `o` along `u` and `v` (counter-clockwise seen
    /// from u × v), UVs (0, 0) at o + v to (s, s) at o + u.
    pub fn quad(&mut self, o: [f32; 3], u: [f32; 3], v: [f32; 3], s: f32) {
        let base = self.positions.len() as u16;
        let n = normalize(cross(u, v));
        for (a, b) in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            self.vertex([0, 1, 2].map(|k| o[k] + u[k] * a + v[k] * b), n, [a * s, (1.0 - b) * s]);
        }
        self.indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
    }

    /// An axis-aligned box from `lo` to `hi`, outward faces.
    pub fn cuboid(&mut self, lo: [f32; 3], hi: [f32; 3]) {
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
    pub fn cylinder(&mut self, r: f32, h: f32, sides: u32, rings: u32) {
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
    pub fn torus(&mut self, big: f32, small: f32, around: u32, tube: u32) {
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

/// The glTF binary buffer of some meshes: per mesh its positions, normals,
/// UVs and indices, each a buffer view (4-byte aligned) and an accessor,
/// in that order (mesh m's accessors are 4 m .. 4 m + 3).
pub struct Buffers {
    pub bin: Vec<u8>,
    /// The `bufferViews` and `accessors` arrays' contents, JSON.
    pub views: String,
    pub accessors: String,
}

impl Buffers {
    pub fn of(meshes: &[&Geometry]) -> Buffers {
        let mut b = Buffers { bin: Vec::new(), views: String::new(), accessors: String::new() };
        let mut view_count = 0;
        let mut push = |b: &mut Buffers, bytes: Vec<u8>, target: u32| {
            while !b.bin.len().is_multiple_of(4) {
                b.bin.push(0);
            }
            let sep = if view_count > 0 { "," } else { "" };
            let (offset, length) = (b.bin.len(), bytes.len());
            let _ = write!(
                b.views,
                "{sep}{{\"buffer\":0,\"byteOffset\":{offset},\"byteLength\":{length},\"target\":{target}}}"
            );
            b.bin.extend(bytes);
            view_count += 1;
            view_count - 1
        };
        for (m, g) in meshes.iter().enumerate() {
            let floats = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
            let p = push(&mut b, floats(&g.positions.concat()), 34962);
            let n = push(&mut b, floats(&g.normals.concat()), 34962);
            let t = push(&mut b, floats(&g.uvs.concat()), 34962);
            let i = push(&mut b, g.indices.iter().flat_map(|x| x.to_le_bytes()).collect(), 34963);
            let (lo, hi) = g.positions.iter().fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
                ([0, 1, 2].map(|k| lo[k].min(p[k])), [0, 1, 2].map(|k| hi[k].max(p[k])))
            });
            let (count, indices) = (g.positions.len(), g.indices.len());
            let sep = if m > 0 { "," } else { "" };
            let _ = write!(
                b.accessors,
                "{sep}{{\"bufferView\":{p},\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\",\"min\":{lo:?},\"max\":{hi:?}}},\
                 {{\"bufferView\":{n},\"componentType\":5126,\"count\":{count},\"type\":\"VEC3\"}},\
                 {{\"bufferView\":{t},\"componentType\":5126,\"count\":{count},\"type\":\"VEC2\"}},\
                 {{\"bufferView\":{i},\"componentType\":5123,\"count\":{indices},\"type\":\"SCALAR\"}}"
            );
        }
        b
    }
}
