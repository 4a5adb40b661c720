//! A two-level bounding-volume hierarchy over triangles (lecture sections
//! 62 and 63: a BLAS per mesh in its object space, instanced, and a TLAS
//! over the instances' world boxes), built on the CPU by binned SAH
//! (`sah.rs`) and flattened for the GPU (shaders/raytrace/bvh.glsl), with
//! the triangle test of section 58 (the plane's normal n and the
//! pseudo-inverse A⁺ of [v₁, v₂] precomputed per triangle, 9 floats).
//!
//! Why SAH on the CPU and not an LBVH from Morton codes (section 36): the
//! scenes are static (built once per scene load or bake, not per frame),
//! so build time matters little and tree quality is what every ray pays
//! for; SAH trees trace markedly faster than Morton-order LBVHs, whose
//! splits follow the space-filling curve and not the geometry. On lavapipe
//! the "GPU" is the same two CPU cores, so a GPU build would win nothing
//! over a CPU build either. The measured build times are in README's table.
//!
//! Instancing: `Bvh::instanced` takes meshes (world-independent triangle
//! lists) and placements (mesh, object-to-world transform, the world index
//! of its first triangle); a mesh placed several times is built once. A
//! ray meets an instance in its object space, o and d taken there by the
//! inverse transform with d not renormalised, so that t stays the world's
//! t and hits of different instances compare. A hit's `triangle` is the
//! placement's base plus the triangle's index in its mesh: the index in
//! the world-triangle order the caller used (`scene_bvh.rs`: objects in
//! order, each mesh's triangles in order). A transform without an inverse
//! (a zero scale) is baked into world space as a mesh of its own.
//! `Bvh::build` is the one-level case: one mesh placed once, unmoved.
//!
//! Flat layout (std430; `gpu_buffers`, in binding order from BVH_BINDING):
//! - nodes, `lo, first, hi, count` (32 bytes): the TLAS first (the root is
//!   node 0), then each BLAS. An inner node's children are `first` and
//!   `first + 1`; a leaf has `LEAF` in `count`; a TLAS leaf also has
//!   `INSTANCE` and `first` is its instance; a BLAS leaf holds the
//!   triangles `first..first + (count & !LEAF)`. No instances: node 0 is a
//!   leaf of no triangles.
//! - triangles, 4 × vec4: p₀ (w: its index in its mesh, as bits), n = v₁ ×
//!   v₂, and the rows of A⁺, (v₂ × n)/|n|² and (n × v₁)/|n|².
//! - instances, 4 × vec4: the three rows of the world-to-object affine map,
//!   then (BLAS root node, base triangle index, mirrored, 0) as uints.
//!   A mirroring transform (negative determinant) lists its world
//!   triangles with vertices 2 and 3 swapped, as `scene::Mesh::transformed`
//!   does so that front faces stay the outside: a hit there reports the
//!   weights swapped (those of the world list), and its front is the
//!   mesh's front.
//!
//! Oracle: the section-58 test below against the 3×3 solve in f64; the
//! traversals (`traverse.rs`, bvh.glsl) against the brute-force f64 loop
//! over every asset's world triangles (tests/raytrace_bvh.rs), instanced
//! and mirrored placements included.

use super::sah::{self, Bounds, Leaves};
pub use super::sah::{Node, LEAF, MAX_DEPTH};
/// The hit the traversals report (`traverse.rs`), where main had it.
pub use super::traverse::Hit;
use glam::{Mat4, Vec3, Vec4};

/// Set with `LEAF` in a TLAS leaf's `count`: its `first` is an instance.
pub const INSTANCE: u32 = 0x4000_0000;
const MAX_LEAF: usize = 4;

/// A triangle as the section-58 test uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub p0: Vec3,
    pub n: Vec3,
    pub r1: Vec3,
    pub r2: Vec3,
    /// Its index in its mesh.
    pub index: u32,
}

impl Triangle {
    /// The section-58 record of triangle `v`, or None when it has no area.
    pub fn new(v: [Vec3; 3], index: u32) -> Option<Triangle> {
        let (v1, v2) = (v[1] - v[0], v[2] - v[0]);
        let n = v1.cross(v2);
        let n2 = n.length_squared();
        (n2 > 0.0 && n2.is_finite()).then(|| Triangle {
            p0: v[0],
            n,
            r1: v2.cross(n) / n2,
            r2: n.cross(v1) / n2,
            index,
        })
    }

    /// Section 58: t = ⟨n, p₀ − a⟩ / ⟨n, w⟩ in (0, t_max), then (u₁, u₂) =
    /// A⁺ (a + t w − p₀) inside the triangle: (t, u₁, u₂, ⟨n, w⟩).
    pub fn hit(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<(f32, f32, f32, f32)> {
        let dn = self.n.dot(d);
        if dn == 0.0 {
            return None;
        }
        let t = self.n.dot(self.p0 - o) / dn;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let b = o + d * t - self.p0;
        let (u, v) = (self.r1.dot(b), self.r2.dot(b));
        (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then_some((t, u, v, dn))
    }
}

/// A placed BLAS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instance {
    /// The rows of the world-to-object affine map.
    pub to_object: [Vec4; 3],
    /// Its BLAS's root node.
    pub root: u32,
    /// The world index of its mesh's first triangle.
    pub base: u32,
    /// Whether the transform mirrors (its world triangles' vertices 2 and
    /// 3 swapped).
    pub mirrored: bool,
}

impl Instance {
    /// The ray in the instance's object space, d not renormalised.
    pub fn ray(&self, o: Vec3, d: Vec3) -> (Vec3, Vec3) {
        let r = &self.to_object;
        let apply = |v: Vec3, w: f32| Vec3::new(r[0].dot(v.extend(w)), r[1].dot(v.extend(w)), r[2].dot(v.extend(w)));
        (apply(o, 1.0), apply(d, 0.0))
    }
}

/// Where a mesh goes: which one, its object-to-world transform (affine),
/// and the world index of its first triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub mesh: usize,
    pub to_world: Mat4,
    pub base: u32,
}

#[derive(Debug, Clone)]
pub struct Bvh {
    /// The TLAS's nodes, then each BLAS's.
    pub nodes: Vec<Node>,
    /// Each BLAS's triangles in leaf order.
    pub triangles: Vec<Triangle>,
    pub instances: Vec<Instance>,
    /// How many of `nodes` are the TLAS's, and how many BLASes follow.
    pub tlas_nodes: usize,
    pub blases: usize,
}

/// A BLAS: its nodes (tree-local indices) and triangles in leaf order.
fn blas(triangles: &[[Vec3; 3]]) -> (Vec<Node>, Vec<Triangle>) {
    let (records, items): (Vec<Triangle>, Vec<(Bounds, Vec3)>) = (triangles.iter().enumerate())
        .filter_map(|(i, v)| {
            let b = v.iter().fold(Bounds::EMPTY, |b, &p| b.grow(p));
            Triangle::new(*v, i as u32).map(|t| (t, (b, (v[0] + v[1] + v[2]) / 3.0)))
        })
        .unzip();
    let tree = sah::build(&items, Leaves::Heuristic(MAX_LEAF));
    (tree.nodes, tree.order.into_iter().map(|k| records[k]).collect())
}

impl Bvh {
    /// The one-level case: the BVH of `triangles` (world space,
    /// counter-clockwise seen from the front), one instance unmoved;
    /// triangles without area are left out, as no ray can hit them.
    pub fn build(triangles: &[[Vec3; 3]]) -> Bvh {
        Bvh::instanced(&[triangles], &[Placement { mesh: 0, to_world: Mat4::IDENTITY, base: 0 }])
    }

    /// The two-level BVH of `meshes` placed by `placements`.
    pub fn instanced(meshes: &[&[[Vec3; 3]]], placements: &[Placement]) -> Bvh {
        let mut baked: Vec<Vec<[Vec3; 3]>> = Vec::new();
        // (mesh, or baked mesh meshes.len() + k; to_world; to_object; base)
        let mut placed = Vec::new();
        for p in placements {
            let inverse = p.to_world.inverse();
            if p.to_world.determinant() != 0.0 && inverse.is_finite() {
                placed.push((p.mesh, p.to_world, inverse, p.base));
            } else {
                baked.push(meshes[p.mesh].iter().map(|t| t.map(|v| p.to_world.transform_point3(v))).collect());
                placed.push((meshes.len() + baked.len() - 1, Mat4::IDENTITY, Mat4::IDENTITY, p.base));
            }
        }
        let mesh = |m: usize| if m < meshes.len() { meshes[m] } else { baked[m - meshes.len()].as_slice() };
        // One BLAS per mesh placed, built once.
        let mut blases: Vec<Option<(Vec<Node>, Vec<Triangle>)>> = vec![None; meshes.len() + baked.len()];
        for &(m, ..) in &placed {
            if blases[m].is_none() {
                blases[m] = Some(blas(mesh(m)));
            }
        }
        let placed: Vec<_> =
            placed.into_iter().filter(|p| blases[p.0].as_ref().is_some_and(|b| !b.1.is_empty())).collect();
        let items: Vec<(Bounds, Vec3)> = (placed.iter())
            .map(|&(m, to_world, ..)| {
                let root = blases[m].as_ref().unwrap().0[0];
                let world = Bounds { lo: root.lo.into(), hi: root.hi.into() }.transformed(to_world);
                (world, (world.lo + world.hi) / 2.0)
            })
            .collect();
        let tlas = sah::build(&items, Leaves::One);
        let mut nodes: Vec<Node> = (tlas.nodes.iter())
            .map(|&n| match n.count {
                c if c == LEAF | 1 => Node { first: tlas.order[n.first as usize] as u32, count: LEAF | INSTANCE, ..n },
                _ => n,
            })
            .collect();
        let tlas_nodes = nodes.len();
        let (mut triangles, mut roots) = (Vec::new(), vec![0u32; blases.len()]);
        let mut built = 0;
        for (m, b) in blases.iter().enumerate() {
            let Some((blas_nodes, blas_triangles)) = b.as_ref().filter(|b| !b.1.is_empty()) else { continue };
            let (node_offset, triangle_offset) = (nodes.len() as u32, triangles.len() as u32);
            roots[m] = node_offset;
            nodes.extend(blas_nodes.iter().map(|&n| {
                let offset = if n.count & LEAF != 0 { triangle_offset } else { node_offset };
                Node { first: n.first + offset, ..n }
            }));
            triangles.extend_from_slice(blas_triangles);
            built += 1;
        }
        let instances = (placed.iter())
            .map(|&(m, to_world, to_object, base)| Instance {
                to_object: [0, 1, 2].map(|r| to_object.row(r)),
                root: roots[m],
                base,
                mirrored: to_world.determinant() < 0.0,
            })
            .collect();
        Bvh { nodes, triangles, instances, tlas_nodes, blases: built }
    }

    /// The buffers bvh.glsl reads, as (name, std430 bytes) in binding
    /// order from BVH_BINDING (BVH_BINDINGS of them). Each holds at least
    /// one record: an empty storage buffer cannot be bound.
    pub fn gpu_buffers(&self) -> Vec<(&'static str, Vec<u8>)> {
        let nodes = (self.nodes.iter()).flat_map(|n| {
            let [a, b, c] = n.lo.map(f32::to_bits);
            let [d, e, f] = n.hi.map(f32::to_bits);
            [a, b, c, n.first, d, e, f, n.count]
        });
        let bits = |v: Vec3, w: u32| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits(), w];
        let triangles =
            (self.triangles.iter()).flat_map(|t| [bits(t.p0, t.index), bits(t.n, 0), bits(t.r1, 0), bits(t.r2, 0)]);
        let instances = (self.instances.iter()).flat_map(|i| {
            let rows = i.to_object.map(|r| r.to_array().map(f32::to_bits));
            [rows[0], rows[1], rows[2], [i.root, i.base, i.mirrored as u32, 0]]
        });
        let bytes = |words: Vec<u32>, record: usize| {
            let mut b: Vec<u8> = words.into_iter().flat_map(u32::to_le_bytes).collect();
            b.resize(b.len().max(record), 0);
            b
        };
        vec![
            ("BVH nodes", bytes(nodes.collect(), 32)),
            ("BVH triangles", bytes(triangles.flatten().collect(), 64)),
            ("BVH instances", bytes(instances.flatten().collect(), 64)),
        ]
    }

    /// The deepest leaf's depth in the TLAS and in any BLAS (a root's is 0).
    pub fn depths(&self) -> (usize, usize) {
        let (mut tlas, mut blas) = (0, 0);
        let mut stack = vec![(0usize, 0usize, false)];
        stack.extend(self.instances.iter().map(|i| (i.root as usize, 0, true)));
        while let Some((i, d, in_blas)) = stack.pop() {
            let n = self.nodes[i];
            if n.count & LEAF == 0 {
                stack.extend([(n.first as usize, d + 1, in_blas), (n.first as usize + 1, d + 1, in_blas)]);
            } else if in_blas {
                blas = blas.max(d);
            } else {
                tlas = tlas.max(d);
            }
        }
        (tlas, blas)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_random::Lcg;
    use glam::{DMat3, DVec3};

    /// The 3×3 system [v₁, v₂, −w] (u₁, u₂, t)ᵀ = a − p₀ solved in f64
    /// (Cramer's rule): (t, u₁, u₂) when the matrix is invertible.
    fn solve(v: [DVec3; 3], a: DVec3, w: DVec3) -> Option<(f64, f64, f64)> {
        let m = DMat3::from_cols(v[1] - v[0], v[2] - v[0], -w);
        let det = m.determinant();
        (det != 0.0).then(|| {
            let x = m.inverse() * (a - v[0]);
            (x.z, x.x, x.y)
        })
    }

    #[test]
    fn the_section_58_test_with_n_and_a_plus_is_the_3x3_solve_in_f64() {
        // Random triangles and rays: general ones, rays within 1e-3 rad of
        // the plane (near-parallel), and rays aimed within 1e-5 of an edge
        // (in barycentric weight).
        let mut random = Lcg(58);
        let (mut worst_t, mut worst_uv, mut worst_pinv) = (0.0f64, 0.0f64, 0.0f64);
        let (mut hits, mut split_decisions) = (0, 0);
        let cases = 20_000;
        for c in 0..cases {
            let point = |random: &mut Lcg| DVec3::new(random.unit(), random.unit(), random.unit()) * 4.0 - 2.0;
            let v = [point(&mut random), point(&mut random), point(&mut random)];
            let vf = v.map(|p| p.as_vec3());
            let Some(tri) = Triangle::new(vf, 0) else { continue };
            let v = vf.map(|p| p.as_dvec3());
            // A⁺ = (AᵀA)⁻¹Aᵀ from its definition, against the rows kept.
            let (v1, v2) = (v[1] - v[0], v[2] - v[0]);
            let g = [[v1.dot(v1), v1.dot(v2)], [v1.dot(v2), v2.dot(v2)]];
            let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
            let rows = [(v1 * g[1][1] - v2 * g[0][1]) / det, (v2 * g[0][0] - v1 * g[1][0]) / det];
            // f32 rounding relative to the conditioning ‖A‖‖A⁺‖ squared.
            let norm = |a: DVec3, b: DVec3| (a.length_squared() + b.length_squared()).sqrt();
            let cond = norm(v1, v2) * norm(rows[0], rows[1]);
            for (kept, exact) in [tri.r1, tri.r2].iter().zip(rows) {
                let rel = (kept.as_dvec3() - exact).length() / exact.length();
                worst_pinv = worst_pinv.max(rel / (f64::from(f32::EPSILON) * cond * cond));
            }
            // The aim: a point of the plane by weights (u₁, u₂), maybe
            // within 1e-5 of an edge.
            let (mut u1, mut u2) = (random.unit() * 1.4 - 0.2, random.unit() * 1.4 - 0.2);
            if c % 3 == 1 {
                match random.below(3) {
                    0 => u1 = (random.unit() - 0.5) * 2e-5,
                    1 => u2 = (random.unit() - 0.5) * 2e-5,
                    _ => u2 = 1.0 - u1 + (random.unit() - 0.5) * 2e-5,
                }
            }
            let target = v[0] + v1 * u1 + v2 * u2;
            let normal = v1.cross(v2).normalize();
            let mut a = point(&mut random) * 2.0;
            if c % 3 == 2 {
                // Near-parallel: from a point 1e-3 of the distance off the plane.
                let along = target - a - normal * normal.dot(target - a);
                a = target - along.normalize() * 3.0 + normal * 3e-3;
            }
            let w = (target - a).normalize();
            let (af, wf) = (a.as_vec3(), w.as_vec3());
            let (a, w) = (af.as_dvec3(), wf.as_dvec3());
            let Some((t, e1, e2)) = solve(v, a, w) else { continue };
            let inside = t > 0.0 && e1 >= 0.0 && e2 >= 0.0 && e1 + e2 <= 1.0;
            let cos = normal.dot(w).abs();
            // f32's rounding over a ray this long, amplified by the angle.
            let scale = (a - v[0]).length() + v1.length() + v2.length();
            let margin = e1.min(e2).min(1.0 - e1 - e2).abs();
            // The hit point's rounding through A⁺ (its norm: the rows').
            let uv_scale = (rows[0].length_squared() + rows[1].length_squared()).sqrt() * scale / cos.max(1e-6);
            let uv_bound = 1e-5 * uv_scale;
            match tri.hit(af, wf, f32::MAX) {
                Some((tf, uf, vf, _)) => {
                    hits += 1;
                    worst_t = worst_t.max((tf as f64 - t).abs() * cos / scale);
                    let duv = (uf as f64 - e1).abs().max((vf as f64 - e2).abs());
                    worst_uv = worst_uv.max(duv / uv_scale);
                    assert!((tf as f64 - t).abs() <= 1e-5 * scale / cos.max(1e-6), "case {c}: t {tf} vs {t}");
                    assert!(duv <= uv_bound, "case {c}: (u1, u2) ({uf}, {vf}) vs ({e1}, {e2})");
                    if !inside {
                        split_decisions += 1;
                        assert!(margin <= uv_bound, "case {c}: hit {margin} outside");
                    }
                }
                None if inside => {
                    split_decisions += 1;
                    assert!(margin <= uv_bound, "case {c}: missed {margin} inside (t {t})");
                }
                None => {}
            }
        }
        eprintln!(
            "section 58 vs 3x3 solve: {cases} cases, {hits} hits, {split_decisions} decided otherwise within \
             rounding of an edge; worst |Δt|·cos/scale {worst_t:.2e}, |Δuv|/(|A+|·scale/cos) {worst_uv:.2e}, A+ rows rel./(eps·cond²) {worst_pinv:.2}"
        );
        assert!(worst_pinv < 4.0, "A+ rows {worst_pinv}");
        assert!(worst_t < 1e-5 && worst_uv < 1e-5);
        assert!(hits > cases / 10 && split_decisions < cases / 100);
    }

    #[test]
    fn a_shared_mesh_is_built_once_and_a_singular_placement_is_baked() {
        let quad = [
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0)],
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
        ];
        let at = |x: f32, base| Placement { mesh: 0, to_world: Mat4::from_translation(Vec3::X * x), base };
        let flat = Placement { mesh: 0, to_world: Mat4::from_scale(Vec3::new(1.0, 1.0, 0.0)), base: 6 };
        let bvh = Bvh::instanced(&[&quad], &[at(0.0, 0), at(2.0, 2), at(4.0, 4), flat]);
        assert_eq!((bvh.instances.len(), bvh.blases, bvh.triangles.len()), (4, 2, 4));
        assert_eq!(bvh.gpu_buffers().iter().map(|b| b.1.len()).collect::<Vec<_>>(), [32 * bvh.nodes.len(), 256, 256]);
    }
}
