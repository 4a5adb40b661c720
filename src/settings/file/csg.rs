//! `shape = "csg"`: a CSG solid from a tree of operations (lecture
//! sections 34 and 61), ray traced by interval lists (raytrace::csg).
//! The tree is the object's `csg` table; a node is either an operation,
//! `op = "union" | "intersection" | "difference"` with operands `a` and
//! `b` (tables of the same kind; a difference is a less b), or a leaf,
//! `shape = "sphere" | "box" | "cylinder"` with its size (`radius`;
//! `size`, full extents; `radius` and `height`, along y) and optionally
//! its own `albedo`. Any node may carry `translate`, `rotate_deg` and
//! `scale`, applied to its subtree, inside the object's own transform. The
//! syntax is in README.md, "Scene files".
//!
//! Oracle: tests/scene_files.rs (malformed trees refused by file, line,
//! object and key with the fix: the corpus's csg-*.toml); the drawn solid
//! in tests/raytrace_prims.rs.

use super::{finite, transform_of, SceneFileError, Source};
use crate::raytrace::csg::{Csg, CsgError, Op, Primitive, Solids, MAX_PRIMITIVES};
use crate::scene::csg::CsgObject;
use crate::scene::Material;
use glam::{DMat4, DVec3, Mat4, Vec3};
use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CsgSpec {
    op: Option<String>,
    a: Option<Box<Spanned<CsgSpec>>>,
    b: Option<Box<Spanned<CsgSpec>>>,
    shape: Option<String>,
    radius: Option<f32>,
    height: Option<f32>,
    size: Option<[f32; 3]>,
    albedo: Option<[f32; 3]>,
    #[serde(default)]
    translate: [f32; 3],
    #[serde(default)]
    rotate_deg: [f32; 3],
    #[serde(default = "super::objects::unit_scale")]
    scale: [f32; 3],
}

/// The solid named `name` (given at `source`, file:line) from its tree,
/// placed by `transform`, its leaves showing `material` unless they give
/// their own albedo.
pub(super) fn solid(
    src: &Source,
    (name, label, source): (&str, &str, String),
    spec: &Spanned<CsgSpec>,
    transform: Mat4,
    material: Material,
) -> Result<CsgObject, SceneFileError> {
    let mut materials = vec![material];
    let tree = node(src, label, "csg", spec, transform.as_dmat4(), &mut materials)?;
    let leaves = tree.leaves();
    if leaves > MAX_PRIMITIVES {
        return Err(src.error(
            spec,
            format!("{label}: csg"),
            format!("the tree has {leaves} primitives, more than the {MAX_PRIMITIVES} a CSG solid may have: split it into several objects"),
        ));
    }
    if let Err(CsgError::Degenerate { primitive, .. }) = Solids::new(std::slice::from_ref(&tree)) {
        return Err(src.error(
            spec,
            format!("{label}: csg"),
            format!("primitive {} (in tree order) is placed by a transform that cannot be inverted: give every size and scale non-zero, moderate values", primitive + 1),
        ));
    }
    Ok(CsgObject { name: name.into(), source, tree, materials })
}

fn node(
    src: &Source,
    label: &str,
    path: &str,
    spec: &Spanned<CsgSpec>,
    parent: DMat4,
    materials: &mut Vec<Material>,
) -> Result<Csg, SceneFileError> {
    let s = spec.get_ref();
    let err = |key: &str, message: String| src.error(spec, format!("{label}: {path}{key}"), message);
    if !finite(&s.translate) || !finite(&s.rotate_deg) || !finite(&s.scale) || s.scale.contains(&0.0) {
        return Err(err("", "translate, rotate_deg and scale must be finite, and no scale component zero".into()));
    }
    let to_world = parent * transform_of(s.translate, s.rotate_deg, s.scale).as_dmat4();
    match (&s.op, &s.shape) {
        (Some(_), Some(_)) => Err(err(
            "",
            "a node is an operation (op, with a and b) or a primitive (shape), not both: remove one".into(),
        )),
        (None, None) => Err(err(
            "",
            "give op = \"union\", \"intersection\" or \"difference\" with operands a and b, or shape = \"sphere\", \"box\" or \"cylinder\"".into(),
        )),
        (Some(op), None) => {
            let op = match op.as_str() {
                "union" => Op::Union,
                "intersection" => Op::Intersection,
                "difference" => Op::Difference,
                other => {
                    return Err(err(".op", format!("`{other}` is not one of: union, intersection, difference")))
                }
            };
            if s.radius.is_some() || s.height.is_some() || s.size.is_some() || s.albedo.is_some() {
                return Err(err(
                    "",
                    "radius, height, size and albedo belong to a primitive (shape = ...), not to an operation".into(),
                ));
            }
            let (Some(a), Some(b)) = (&s.a, &s.b) else {
                return Err(err("", "an operation needs both operands: a = { ... } and b = { ... }".into()));
            };
            let a = node(src, label, &format!("{path}.a"), a, to_world, materials)?;
            let b = node(src, label, &format!("{path}.b"), b, to_world, materials)?;
            Ok(Csg::Node(op, Box::new(a), Box::new(b)))
        }
        (None, Some(shape)) => {
            if s.a.is_some() || s.b.is_some() {
                return Err(err("", "a primitive has no operands: remove a and b, or give op instead of shape".into()));
            }
            let positive = |key: &str, v: Option<f32>, default: f32| match v.unwrap_or(default) {
                x if x.is_finite() && x > 0.0 => Ok(x as f64),
                x => Err(err(&format!(".{key}"), format!("{x} must be a positive number"))),
            };
            let unused = |key: &str, given: bool| {
                if given {
                    Err(err(&format!(".{key}"), format!("a {shape} has no {key}")))
                } else {
                    Ok(())
                }
            };
            let material = match s.albedo {
                None => 0,
                Some(a) if finite(&a) && a.iter().all(|x| (0.0..=1.0).contains(x)) => {
                    materials.push(Material { albedo: Vec3::from_array(a), ..materials[0] });
                    materials.len() as u32 - 1
                }
                Some(_) => return Err(err(".albedo", "must be three numbers in [0, 1]".into())),
            };
            let leaf = match shape.as_str() {
                "sphere" => {
                    unused("size", s.size.is_some())?;
                    unused("height", s.height.is_some())?;
                    Primitive::sphere(DVec3::ZERO, positive("radius", s.radius, 0.5)?, material)
                }
                "box" => {
                    unused("radius", s.radius.is_some())?;
                    unused("height", s.height.is_some())?;
                    let size = s.size.unwrap_or([1.0; 3]);
                    if !finite(&size) || size.iter().any(|&x| x <= 0.0) {
                        return Err(err(".size", "must be three positive numbers (the box's full extents)".into()));
                    }
                    Primitive::cuboid(DVec3::ZERO, Vec3::from_array(size).as_dvec3() / 2.0, material)
                }
                "cylinder" => {
                    unused("size", s.size.is_some())?;
                    let (r, h) = (positive("radius", s.radius, 0.5)?, positive("height", s.height, 1.0)?);
                    Primitive::cylinder(DVec3::ZERO, r, h / 2.0, material)
                }
                other => {
                    return Err(err(".shape", format!("`{other}` is not a CSG primitive: use sphere, box or cylinder")))
                }
            };
            Ok(Csg::Leaf(leaf.transformed(to_world)))
        }
    }
}
