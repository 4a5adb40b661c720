//! Ray-traced CSG solids by interval lists (lecture section 61): leaves
//! are spheres, boxes and capped cylinders, each placed by its own affine
//! transform (`primitive.rs`); a ray's intervals in the leaves are combined
//! by the tree's unions, intersections and differences as 1D set
//! operations on sorted lists (`merge.rs`), every endpoint carrying its
//! leaf and face, so the hit's normal and material are the leaf's.
//!
//! Flat layout (std430, read by shaders/raytrace/csg.glsl, its f32 twin):
//! - solids: `lo` (vec4), `hi` (vec4): the solid's world box; `nodes`
//!   (uvec4: first node, node count): its post-order nodes;
//! - nodes: one u32 each, post-order: `op << 30 | leaf` where op is
//!   `LEAF`, `UNION`, `INTERSECTION` or `DIFFERENCE` (an inner node pops
//!   the right operand's list, then the left's, and pushes the result);
//!   a leaf's low 30 bits index the primitives;
//! - primitives: the rows of the world-to-canonical affine matrix (3 ×
//!   vec4), then `uvec4(shape, material, 0, 0)`: 64 bytes.
//!
//! A solid is evaluated with an explicit stack of interval lists. Bound:
//! a solid has at most `MAX_PRIMITIVES` leaves (`Solids::new` refuses
//! more, naming the solid), which bounds both the stack's depth (post-order
//! never holds more lists than leaves) and every list's length (a list of
//! k leaves holds at most k intervals, `merge.rs`), so nothing is ever
//! truncated.
//!
//! The hit is the first endpoint with t_min < t < t_max over all solids:
//! an entry (`front`) or, for a ray starting inside, an exit. Its normal is
//! the solid's outward one there (a subtracted leaf's reversed).
//!
//! Oracle: tests/raytrace_prims.rs (analytic entry and exit t, normal and
//! leaf for each operation; the image of a solid against
//! `reference::csg`'s point-membership ray caster, and the GPU's hits
//! against these).

pub mod merge;
pub mod primitive;

use super::slabs::box_hit;
pub use crate::scene::csg::{Csg, Op, Primitive, Shape};
use glam::{DMat4, DVec3};
use primitive::{interval, world_normal, Endpoint};

/// The most leaves a solid may have: the evaluation stack's depth and
/// the longest interval list (csg.glsl's CSG_MAX_PRIMITIVES).
pub const MAX_PRIMITIVES: usize = 8;
/// Node codes (`op << 30`).
pub const LEAF: u32 = 0;
pub const UNION: u32 = 1;
pub const INTERSECTION: u32 = 2;
pub const DIFFERENCE: u32 = 3;

impl Csg {
    /// Post-order nodes, leaves numbered from `first` in `leaves`.
    fn flatten(&self, nodes: &mut Vec<u32>, leaves: &mut Vec<Primitive>) {
        match self {
            Csg::Leaf(p) => {
                nodes.push(LEAF << 30 | leaves.len() as u32);
                leaves.push(*p);
            }
            Csg::Node(op, a, b) => {
                a.flatten(nodes, leaves);
                b.flatten(nodes, leaves);
                let code = match op {
                    Op::Union => UNION,
                    Op::Intersection => INTERSECTION,
                    Op::Difference => DIFFERENCE,
                };
                nodes.push(code << 30);
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsgError {
    #[error("solid {solid} has {leaves} primitives, more than the {MAX_PRIMITIVES} a CSG solid may have: split it into several solids")]
    TooManyPrimitives { solid: usize, leaves: usize },
    #[error("solid {solid}, primitive {primitive}: its transform is not finite and invertible: give it a non-zero, finite size and transform")]
    Degenerate { solid: usize, primitive: usize },
}

/// A leaf as evaluated: its world-to-canonical matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatPrimitive {
    pub shape: Shape,
    pub to_local: DMat4,
    pub material: u32,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatSolid {
    pub lo: DVec3,
    pub hi: DVec3,
    pub first_node: u32,
    pub node_count: u32,
}

/// Solids flattened for the GPU, and their CPU evaluation.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Solids {
    pub solids: Vec<FlatSolid>,
    pub nodes: Vec<u32>,
    pub primitives: Vec<FlatPrimitive>,
}

/// The nearest surface point of a ray on the solids.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CsgHit {
    pub t: f64,
    /// The solid's outward unit normal.
    pub normal: DVec3,
    /// Whether the ray enters the solid there.
    pub front: bool,
    pub solid: u32,
    /// The leaf's index in `Solids::primitives`.
    pub primitive: u32,
    pub material: u32,
}

impl Solids {
    pub fn new(trees: &[Csg]) -> Result<Solids, CsgError> {
        let mut out = Solids::default();
        for (solid, tree) in trees.iter().enumerate() {
            let leaves = tree.leaves();
            if leaves > MAX_PRIMITIVES {
                return Err(CsgError::TooManyPrimitives { solid, leaves });
            }
            let (mut nodes, mut prims) = (Vec::new(), Vec::new());
            tree.flatten(&mut nodes, &mut prims);
            let first = out.primitives.len() as u32;
            for (primitive, p) in prims.iter().enumerate() {
                let to_local = p.to_local();
                // Finite in f64 and in the GPU's f32 too.
                let finite = to_local.as_mat4().is_finite() && p.to_world.as_mat4().is_finite();
                if !finite || !to_local.is_finite() || !p.to_world.is_finite() || p.to_world.determinant() == 0.0 {
                    return Err(CsgError::Degenerate { solid, primitive });
                }
                out.primitives.push(FlatPrimitive { shape: p.shape, to_local, material: p.material });
            }
            let (lo, hi) = tree.bounds();
            out.solids.push(FlatSolid { lo, hi, first_node: out.nodes.len() as u32, node_count: nodes.len() as u32 });
            out.nodes.extend(nodes.iter().map(|&n| if n >> 30 == LEAF { n + first } else { n }));
        }
        Ok(out)
    }

    /// Solid `s`'s interval list along the ray, by its post-order nodes on
    /// an explicit stack.
    pub fn intervals(&self, s: usize, o: DVec3, d: DVec3) -> Vec<Endpoint> {
        let solid = &self.solids[s];
        let mut stack: Vec<Vec<Endpoint>> = Vec::with_capacity(MAX_PRIMITIVES);
        let nodes = &self.nodes[solid.first_node as usize..(solid.first_node + solid.node_count) as usize];
        for &n in nodes {
            let op = match n >> 30 {
                LEAF => {
                    let index = n & 0x3fff_ffff;
                    let p = &self.primitives[index as usize];
                    stack.push(interval(p.shape, &p.to_local, index, o, d).map_or(Vec::new(), Vec::from));
                    continue;
                }
                UNION => Op::Union,
                INTERSECTION => Op::Intersection,
                _ => Op::Difference,
            };
            let b = stack.pop().expect("a post-order tree");
            let a = stack.pop().expect("a post-order tree");
            stack.push(merge::merge(op, &a, &b));
        }
        stack.pop().expect("a post-order tree")
    }

    /// The nearest hit with t_min < t < t_max over all solids.
    pub fn closest_hit(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<CsgHit> {
        let mut best: Option<CsgHit> = None;
        for (s, solid) in self.solids.iter().enumerate() {
            let limit = best.map_or(t_max, |b| b.t);
            if !box_hit(solid.lo, solid.hi, o, d, t_min, limit) {
                continue;
            }
            let list = self.intervals(s, o, d);
            let Some(k) = list.iter().position(|e| e.t > t_min) else { continue };
            let e = list[k];
            if e.t >= limit {
                continue;
            }
            let p = &self.primitives[e.primitive as usize];
            best = Some(CsgHit {
                t: e.t,
                normal: world_normal(p.shape, &p.to_local, &e, o, d),
                front: k % 2 == 0,
                solid: s as u32,
                primitive: e.primitive,
                material: p.material,
            });
        }
        best
    }

    /// The std430 buffers, in binding order from CSG_BINDING: (name, bytes).
    pub fn gpu_buffers(&self) -> Vec<(&'static str, Vec<u8>)> {
        let f = |x: f64| (x as f32).to_bits();
        let solids = self.solids.iter().flat_map(|s| {
            [f(s.lo.x), f(s.lo.y), f(s.lo.z), 0, f(s.hi.x), f(s.hi.y), f(s.hi.z), 0, s.first_node, s.node_count, 0, 0]
        });
        let prims = self.primitives.iter().flat_map(|p| {
            let r = p.to_local.transpose();
            let row = |k: usize| {
                let c = r.col(k);
                [f(c.x), f(c.y), f(c.z), f(c.w)]
            };
            [row(0), row(1), row(2), [p.shape.code(), p.material, 0, 0]].into_iter().flatten()
        });
        let bytes = |w: Vec<u32>| w.into_iter().flat_map(u32::to_le_bytes).collect::<Vec<u8>>();
        vec![
            ("csg solids", bytes(solids.collect())),
            ("csg nodes", bytes(self.nodes.clone())),
            ("csg primitives", bytes(prims.collect())),
        ]
    }
}

/// A sphere less a box corner, drilled through along x by a cylinder,
/// standing on the intersection of a box and a sphere (a rounded slab):
/// every operation and leaf kind, with materials 0 to 3 (the golden image
/// of tests/raytrace_prims.rs and benches/prims.rs).
pub fn drilled_ball() -> Csg {
    let drill = Primitive::cylinder(DVec3::ZERO, 0.3, 1.5, 2).transformed(DMat4::from_rotation_z(90f64.to_radians()));
    let body = Csg::difference(
        Csg::difference(
            Csg::Leaf(Primitive::sphere(DVec3::ZERO, 0.9, 0)),
            Csg::Leaf(Primitive::cuboid(DVec3::splat(0.5), DVec3::splat(0.5), 1)),
        ),
        Csg::Leaf(drill),
    );
    let slab = Csg::intersection(
        Csg::Leaf(Primitive::cuboid(DVec3::new(0.0, -0.95, 0.0), DVec3::new(0.95, 0.15, 0.95), 3)),
        Csg::Leaf(Primitive::sphere(DVec3::new(0.0, -0.95, 0.0), 1.25, 3)),
    );
    Csg::union(body, slab)
}
