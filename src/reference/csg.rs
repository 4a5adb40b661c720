//! The oracle of ray-traced CSG (raytrace::csg), by point-membership
//! classification instead of interval lists: every place the ray crosses
//! a leaf's untrimmed boundary surfaces (a quadric's roots, a box's six
//! planes, a cylinder's side and cap planes) is a candidate, and the hit is
//! the nearest candidate where the tree's inside/outside test of the
//! points just before and just after it differ. The normal is the crossed
//! surface's, turned to face the side the ray comes from on an entry.
//! Also a small image of solids lit by one point light, for the golden
//! test (tests/raytrace_prims.rs), which shades any hit function's answers.
//!
//! Shares the tree's data (`Csg`, `Primitive`: shapes and placements) and
//! nothing of its evaluation.

use crate::scene::csg::{Csg, Op, Primitive, Shape};
use glam::{DMat4, DVec3};

/// A surface point seen along a ray.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    pub t: f64,
    /// Unit, facing against the ray on an entry, along it on an exit.
    pub normal: DVec3,
    pub material: u32,
    pub entering: bool,
}

/// Whether world point `p` lies in leaf `leaf`.
fn in_leaf(leaf: &Primitive, p: DVec3) -> bool {
    let q = leaf.to_world.inverse().transform_point3(p);
    match leaf.shape {
        Shape::Sphere => q.length_squared() <= 1.0,
        Shape::Cuboid => q.abs().max_element() <= 1.0,
        Shape::Cylinder => q.x * q.x + q.z * q.z <= 1.0 && q.y.abs() <= 1.0,
    }
}

/// Point-membership classification down the tree.
pub fn inside(tree: &Csg, p: DVec3) -> bool {
    match tree {
        Csg::Leaf(leaf) => in_leaf(leaf, p),
        Csg::Node(op, a, b) => match op {
            Op::Union => inside(a, p) || inside(b, p),
            Op::Intersection => inside(a, p) && inside(b, p),
            Op::Difference => inside(a, p) && !inside(b, p),
        },
    }
}

/// Where the ray crosses the leaf's boundary surfaces (untrimmed), with the
/// world normal there (unoriented) and the leaf's material.
fn crossings(leaf: &Primitive, o: DVec3, d: DVec3, out: &mut Vec<(f64, DVec3, u32)>) {
    let inverse = leaf.to_world.inverse();
    let (lo, ld) = (inverse.transform_point3(o), inverse.transform_vector3(d));
    let normal_matrix: DMat4 = inverse.transpose();
    let mut push = |t: f64, local: DVec3| {
        if t.is_finite() {
            out.push((t, normal_matrix.transform_vector3(local).normalize(), leaf.material));
        }
    };
    // Roots of |(o + t d)_S|² = 1 over the coordinates S, A t² + B t + C = 0.
    let quadric = |mask: DVec3, push: &mut dyn FnMut(f64, DVec3)| {
        let (a, b, c) = (
            (ld * ld * mask).element_sum(),
            2.0 * (lo * ld * mask).element_sum(),
            (lo * lo * mask).element_sum() - 1.0,
        );
        let disc = b * b - 4.0 * a * c;
        if a > 0.0 && disc >= 0.0 {
            for t in [(-b - disc.sqrt()) / (2.0 * a), (-b + disc.sqrt()) / (2.0 * a)] {
                push(t, (lo + ld * t) * mask);
            }
        }
    };
    let planes = |axes: &[usize], push: &mut dyn FnMut(f64, DVec3)| {
        for &k in axes {
            for side in [-1.0, 1.0] {
                let mut n = DVec3::ZERO;
                n[k] = side;
                push((side - lo[k]) / ld[k], n);
            }
        }
    };
    match leaf.shape {
        Shape::Sphere => quadric(DVec3::ONE, &mut push),
        Shape::Cuboid => planes(&[0, 1, 2], &mut push),
        Shape::Cylinder => {
            quadric(DVec3::new(1.0, 0.0, 1.0), &mut push);
            planes(&[1], &mut push);
        }
    }
}

fn leaves<'a>(tree: &'a Csg, out: &mut Vec<&'a Primitive>) {
    match tree {
        Csg::Leaf(p) => out.push(p),
        Csg::Node(_, a, b) => {
            leaves(a, out);
            leaves(b, out);
        }
    }
}

/// The nearest boundary point of `tree` along o + t d (d unit), t > t_min.
pub fn hit(tree: &Csg, o: DVec3, d: DVec3, t_min: f64) -> Option<SurfaceHit> {
    let mut prims = Vec::new();
    leaves(tree, &mut prims);
    let mut candidates = Vec::new();
    for p in prims {
        crossings(p, o, d, &mut candidates);
    }
    candidates.retain(|c| c.0 > t_min);
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    const STEP: f64 = 1e-7;
    candidates.into_iter().find_map(|(t, n, material)| {
        let before = inside(tree, o + d * (t - STEP));
        let after = inside(tree, o + d * (t + STEP));
        (before != after).then(|| {
            let against = if n.dot(d) > 0.0 { -n } else { n };
            SurfaceHit { t, normal: if after { against } else { -against }, material, entering: after }
        })
    })
}

/// The nearest hit over several solids.
pub fn hit_any(trees: &[Csg], o: DVec3, d: DVec3, t_min: f64) -> Option<SurfaceHit> {
    trees.iter().filter_map(|t| hit(t, o, d, t_min)).min_by(|a, b| a.t.total_cmp(&b.t))
}

/// A pinhole view for the test images.
#[derive(Debug, Clone, Copy)]
pub struct View {
    pub eye: DVec3,
    pub target: DVec3,
    pub fov_y_deg: f64,
}

/// The unit ray through each pixel's centre, rows from the top.
pub fn primary_rays(view: &View, width: u32, height: u32) -> Vec<(DVec3, DVec3)> {
    let forward = (view.target - view.eye).normalize();
    let right = forward.cross(DVec3::Y).normalize();
    let up = right.cross(forward);
    let half = (view.fov_y_deg.to_radians() / 2.0).tan();
    let aspect = width as f64 / height as f64;
    let mut rays = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let sx = (2.0 * (x as f64 + 0.5) / width as f64 - 1.0) * half * aspect;
            let sy = (1.0 - 2.0 * (y as f64 + 0.5) / height as f64) * half;
            rays.push((view.eye, (forward + right * sx + up * sy).normalize()));
        }
    }
    rays
}

/// Albedo of material id `m` (a fixed palette, cycled).
pub fn albedo(m: u32) -> DVec3 {
    const PALETTE: [[f64; 3]; 4] = [[0.8, 0.3, 0.2], [0.2, 0.6, 0.8], [0.9, 0.8, 0.3], [0.4, 0.8, 0.4]];
    DVec3::from_array(PALETTE[m as usize % PALETTE.len()])
}

/// RGBA8 sRGB of hits along `rays`: Lambert from a point light at
/// `light` (unshadowed) plus an ambient term, a grey background.
pub fn shade(rays: &[(DVec3, DVec3)], hits: &[Option<SurfaceHit>], light: DVec3) -> Vec<u8> {
    let encode = |x: f64| (super::color::srgb_encode(x.clamp(0.0, 1.0)) * 255.0).round() as u8;
    rays.iter()
        .zip(hits)
        .flat_map(|((o, d), h)| {
            let c = match h {
                None => DVec3::splat(0.05),
                Some(h) => {
                    let p = *o + *d * h.t;
                    let l = (light - p).normalize();
                    albedo(h.material) * (0.1 + 0.9 * h.normal.dot(l).max(0.0))
                }
            };
            [encode(c.x), encode(c.y), encode(c.z), 255]
        })
        .collect()
}
