//! A scene's CSG solids (`shape = "csg"` objects of scene files, lecture
//! sections 34 and 61): trees of spheres, boxes and capped cylinders in
//! world space (the tree's data below: what ray tracing, `raytrace::csg`,
//! and its oracle, `reference::csg`, both read), whose leaves' material
//! ids index the solid's own `materials`. Only ray tracing draws them: the
//! raster paths refuse a scene that has any (`settings::csg`).
//!
//! Oracle: tests/scene_files.rs (the corpus refuses malformed trees by
//! name); tests/raytrace_prims.rs (the hits of such trees).

use super::Material;
use glam::{DMat4, DVec3};

#[derive(Debug, Clone, PartialEq)]
pub struct CsgObject {
    pub name: String,
    /// Where it was given (`file:line`), for messages.
    pub source: String,
    pub tree: Csg,
    /// Material 0 is the object's; a leaf that gives its own albedo has
    /// one after it.
    pub materials: Vec<Material>,
}

/// A set operation of a CSG tree's inner node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    Union,
    Intersection,
    /// The left operand less the right.
    Difference,
}

/// A CSG tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Csg {
    Leaf(Primitive),
    Node(Op, Box<Csg>, Box<Csg>),
}

impl Csg {
    pub fn union(a: Csg, b: Csg) -> Csg {
        Csg::Node(Op::Union, Box::new(a), Box::new(b))
    }

    pub fn intersection(a: Csg, b: Csg) -> Csg {
        Csg::Node(Op::Intersection, Box::new(a), Box::new(b))
    }

    pub fn difference(a: Csg, b: Csg) -> Csg {
        Csg::Node(Op::Difference, Box::new(a), Box::new(b))
    }

    pub fn leaves(&self) -> usize {
        match self {
            Csg::Leaf(_) => 1,
            Csg::Node(_, a, b) => a.leaves() + b.leaves(),
        }
    }

    /// A box holding the solid (empty, lo > hi, when an intersection is).
    pub fn bounds(&self) -> (DVec3, DVec3) {
        match self {
            Csg::Leaf(p) => p.bounds(),
            Csg::Node(op, a, b) => {
                let (a, b) = (a.bounds(), b.bounds());
                match op {
                    Op::Union => (a.0.min(b.0), a.1.max(b.1)),
                    Op::Intersection => (a.0.max(b.0), a.1.min(b.1)),
                    Op::Difference => a,
                }
            }
        }
    }
}

/// A leaf's canonical shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// |p| ≤ 1.
    Sphere,
    /// max |p_k| ≤ 1.
    Cuboid,
    /// x² + z² ≤ 1 and |y| ≤ 1.
    Cylinder,
}

/// A leaf: its shape placed in the world, and the material its surface
/// shows (an id of the caller's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Primitive {
    pub shape: Shape,
    /// Canonical frame to world: affine and invertible.
    pub to_world: DMat4,
    pub material: u32,
}

impl Primitive {
    pub fn sphere(centre: DVec3, radius: f64, material: u32) -> Primitive {
        let to_world = DMat4::from_translation(centre) * DMat4::from_scale(DVec3::splat(radius));
        Primitive { shape: Shape::Sphere, to_world, material }
    }

    /// The box centre ± half.
    pub fn cuboid(centre: DVec3, half: DVec3, material: u32) -> Primitive {
        let to_world = DMat4::from_translation(centre) * DMat4::from_scale(half);
        Primitive { shape: Shape::Cuboid, to_world, material }
    }

    /// The cylinder of `radius` about the y axis through `centre`, from
    /// y - half_height to y + half_height, capped.
    pub fn cylinder(centre: DVec3, radius: f64, half_height: f64, material: u32) -> Primitive {
        let to_world = DMat4::from_translation(centre) * DMat4::from_scale(DVec3::new(radius, half_height, radius));
        Primitive { shape: Shape::Cylinder, to_world, material }
    }

    /// The same leaf moved by `m` (applied after its own placement).
    pub fn transformed(self, m: DMat4) -> Primitive {
        Primitive { to_world: m * self.to_world, ..self }
    }

    /// World to canonical frame.
    pub fn to_local(&self) -> DMat4 {
        self.to_world.inverse()
    }

    /// The world box around it: the canonical cube's corners placed.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        let mut lo = DVec3::INFINITY;
        let mut hi = DVec3::NEG_INFINITY;
        for k in 0..8 {
            let c = DVec3::new(
                if k & 1 == 0 { -1.0 } else { 1.0 },
                if k & 2 == 0 { -1.0 } else { 1.0 },
                if k & 4 == 0 { -1.0 } else { 1.0 },
            );
            let p = self.to_world.transform_point3(c);
            lo = lo.min(p);
            hi = hi.max(p);
        }
        (lo, hi)
    }
}
