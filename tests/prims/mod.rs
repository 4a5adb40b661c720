//! Cases shared by tests/raytrace_prims.rs and tests/raytrace_bezier.rs:
//! the random CSG trees and the teapot's patches and rays.
#![allow(dead_code)]

use glam::{DMat4, DVec3, DVec4};
use umbra::raytrace::bezier::Patches;
use umbra::raytrace::csg::{Csg, Primitive};

pub use umbra::test_random::Lcg;

/// A random tree of `leaves` leaves in [-1, 1]³.
pub fn random_tree(rng: &mut Lcg, leaves: usize) -> Csg {
    if leaves == 1 {
        let centre = rng.vec(-0.6, 0.6);
        let material = (rng.unit() * 4.0) as u32;
        let p = match (rng.unit() * 3.0) as u32 {
            0 => Primitive::sphere(centre, rng.range(0.3, 0.9), material),
            1 => Primitive::cuboid(centre, rng.vec(0.2, 0.8), material),
            _ => Primitive::cylinder(centre, rng.range(0.2, 0.7), rng.range(0.3, 0.9), material),
        };
        let axis = rng.direction();
        return Csg::Leaf(p.transformed(DMat4::from_axis_angle(axis, rng.range(0.0, 3.0))));
    }
    let left = 1 + (rng.unit() * (leaves - 1) as f64) as usize;
    let (a, b) = (random_tree(rng, left), random_tree(rng, leaves - left));
    match (rng.unit() * 3.0) as u32 {
        0 => Csg::union(a, b),
        1 => Csg::intersection(a, b),
        _ => Csg::difference(a, b),
    }
}

/// `tree` moved by `m`.
pub fn transformed(tree: Csg, m: DMat4) -> Csg {
    match tree {
        Csg::Leaf(p) => Csg::Leaf(p.transformed(m)),
        Csg::Node(op, a, b) => Csg::Node(op, Box::new(transformed(*a, m)), Box::new(transformed(*b, m))),
    }
}

/// The teapot's 32 patches, y up as the mesh is (x, z, −y), size 1.
pub fn teapot() -> Patches {
    let y_up = DMat4::from_cols(DVec4::X, DVec4::NEG_Z, DVec4::Y, DVec4::W);
    Patches::new(&umbra::scene::teapot::patches(), y_up, 5)
}

/// Rays from a sphere around the teapot through random points of its box.
pub fn teapot_rays(count: usize) -> Vec<(DVec3, DVec3)> {
    let mut rng = Lcg(60);
    let centre = DVec3::new(0.0, 1.5, 0.0);
    (0..count)
        .map(|_| {
            let o = centre + rng.direction() * 8.0;
            let target = DVec3::new(rng.range(-3.0, 3.4), rng.range(0.0, 3.2), rng.range(-2.0, 2.0));
            (o, (target - o).normalize())
        })
        .collect()
}

/// Rays onto the points where teapot patches collapse an edge (the lid's
/// knob top, the bottom's centre), and just beside them: the hit is the
/// data's height there, and on the patch.
pub fn collapsed_edge_rays() -> Vec<(DVec3, DVec3, f64)> {
    let top = umbra::scene::teapot::patches().iter().flatten().flatten().map(|p| p.z).fold(f64::MIN, f64::max);
    let mut rays = Vec::new();
    for offset in [0.0, 1e-7, 1e-4, 0.01] {
        rays.push((DVec3::new(offset, 10.0, 0.0), DVec3::NEG_Y, 10.0 - top));
        rays.push((DVec3::new(0.0, -10.0, offset), DVec3::Y, 10.0));
    }
    rays
}
