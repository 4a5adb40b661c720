//! A ray through a CSG leaf (lecture section 61; the leaves' data, a
//! `Primitive`, is in `scene::csg`): a sphere, a box and a capped cylinder,
//! each in its canonical frame (the unit sphere; the cube [-1, 1]³; the
//! cylinder x² + z² ≤ 1, |y| ≤ 1) placed by an affine `to_world`. A ray
//! meets a convex leaf in at most one interval [t_in, t_out]: the ray is
//! carried to the leaf's frame (o' = W⁻¹o, d' = W⁻¹d, not renormalised, so
//! t is the world ray's), solved there, and each endpoint names the face it
//! crosses, from which the normal is rebuilt: n = W⁻ᵀ n'.
//!
//! Oracle: the analytic interval answers of tests/raytrace_prims.rs and the
//! unit tests below.

use crate::scene::csg::Shape;
use glam::{DMat4, DVec3, DVec4};

impl Shape {
    /// Its code in the flat layout (`csg.glsl`'s CSG_SPHERE, …).
    pub fn code(self) -> u32 {
        match self {
            Shape::Sphere => 0,
            Shape::Cuboid => 1,
            Shape::Cylinder => 2,
        }
    }
}

/// Faces named by endpoints: the sphere's one; the box's 2k (the plane
/// p_k = -1) and 2k + 1 (p_k = +1); the cylinder's side, top and bottom.
pub const SIDE: u32 = 0;
pub const TOP: u32 = 1;
pub const BOTTOM: u32 = 2;

/// One end of an interval: where the ray crosses a leaf's face, and
/// whether the surface is seen reversed (it bounds a subtracted solid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Endpoint {
    pub t: f64,
    /// The leaf's index in its solid's flat list.
    pub primitive: u32,
    pub face: u32,
    pub flip: bool,
}

/// The ray's interval in leaf `index` (`to_local` its world-to-canonical
/// matrix), or None. Touching rays (a zero-length interval) miss.
pub fn interval(shape: Shape, to_local: &DMat4, index: u32, o: DVec3, d: DVec3) -> Option<[Endpoint; 2]> {
    let o = to_local.transform_point3(o);
    let d = to_local.transform_vector3(d);
    let end = |t: f64, face: u32| Endpoint { t, primitive: index, face, flip: false };
    let ((t0, f0), (t1, f1)) = match shape {
        Shape::Sphere => {
            let (t0, t1) = quadratic(d.length_squared(), o.dot(d), d.length_squared() - o.cross(d).length_squared())?;
            ((t0, SIDE), (t1, SIDE))
        }
        Shape::Cuboid => {
            let mut near = (f64::NEG_INFINITY, 0);
            let mut far = (f64::INFINITY, 0);
            for k in 0..3 {
                let (a, b) = slab(o[k], d[k])?;
                // Entering through p_k = -1 when d_k > 0.
                let (fa, fb) = if d[k] > 0.0 { (2 * k, 2 * k + 1) } else { (2 * k + 1, 2 * k) };
                if a > near.0 {
                    near = (a, fa as u32);
                }
                if b < far.0 {
                    far = (b, fb as u32);
                }
            }
            (near, far)
        }
        Shape::Cylinder => {
            let a = d.x * d.x + d.z * d.z;
            let c = o.x * o.x + o.z * o.z - 1.0;
            let side = if a == 0.0 {
                if c > 0.0 {
                    return None;
                }
                (f64::NEG_INFINITY, f64::INFINITY)
            } else {
                quadratic(a, o.x * d.x + o.z * d.z, a - (o.x * d.z - o.z * d.x).powi(2))?
            };
            let (ya, yb) = slab(o.y, d.y)?;
            let (cap_in, cap_out) = if d.y > 0.0 { (BOTTOM, TOP) } else { (TOP, BOTTOM) };
            let near = if ya > side.0 { (ya, cap_in) } else { (side.0, SIDE) };
            let far = if yb < side.1 { (yb, cap_out) } else { (side.1, SIDE) };
            (near, far)
        }
    };
    (t0 < t1).then(|| [end(t0, f0), end(t1, f1)])
}

/// The roots of a t² + 2 b t + c with a > 0, in order, if two, from
/// the discriminant b² − a c given as `disc`: for |o + t d|² = 1 it is
/// |d|² − |o × d|² (Lagrange's identity), free of b² − a c's cancellation
/// on rays far from the leaf (the f32 twin needs it).
fn quadratic(a: f64, b: f64, disc: f64) -> Option<(f64, f64)> {
    if disc.is_nan() || disc <= 0.0 {
        return None;
    }
    let s = disc.sqrt();
    Some(((-b - s) / a, (-b + s) / a))
}

/// Where o + t d lies in -1 ≤ x ≤ 1: all t when d = 0 and |o| ≤ 1.
fn slab(o: f64, d: f64) -> Option<(f64, f64)> {
    if d == 0.0 {
        return (o.abs() <= 1.0).then_some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let (a, b) = ((-1.0 - o) / d, (1.0 - o) / d);
    Some((a.min(b), a.max(b)))
}

/// The canonical frame's outward normal of `face` at canonical point `p`.
pub fn local_normal(shape: Shape, face: u32, p: DVec3) -> DVec3 {
    match (shape, face) {
        (Shape::Sphere, _) => p,
        (Shape::Cuboid, f) => {
            let mut n = DVec3::ZERO;
            n[(f / 2) as usize] = if f % 2 == 1 { 1.0 } else { -1.0 };
            n
        }
        (Shape::Cylinder, TOP) => DVec3::Y,
        (Shape::Cylinder, BOTTOM) => DVec3::NEG_Y,
        (Shape::Cylinder, _) => DVec3::new(p.x, 0.0, p.z),
    }
}

/// The world unit normal of endpoint `e` of the ray (o, d) on the leaf
/// whose world-to-canonical matrix is `to_local`: W⁻ᵀ n', reversed when
/// the endpoint is flipped.
pub fn world_normal(shape: Shape, to_local: &DMat4, e: &Endpoint, o: DVec3, d: DVec3) -> DVec3 {
    let p = to_local.transform_point3(o + d * e.t);
    let n = local_normal(shape, e.face, p);
    let w = to_local.transpose() * DVec4::new(n.x, n.y, n.z, 0.0);
    let n = w.truncate().normalize();
    if e.flip {
        -n
    } else {
        n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::csg::Primitive;

    fn ends(p: &Primitive, o: DVec3, d: DVec3) -> Option<(f64, f64, u32, u32)> {
        interval(p.shape, &p.to_local(), 0, o, d).map(|[a, b]| (a.t, b.t, a.face, b.face))
    }

    #[test]
    fn a_unit_ray_through_each_leaf_enters_and_leaves_where_its_faces_are() {
        let (o, d) = (DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z);
        let sphere = Primitive::sphere(DVec3::ZERO, 2.0, 0);
        assert_eq!(ends(&sphere, o, d), Some((3.0, 7.0, SIDE, SIDE)));
        let cube = Primitive::cuboid(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.5), 0);
        assert_eq!(ends(&cube, o, d), Some((4.5, 5.5, 5, 4)));
        let cyl = Primitive::cylinder(DVec3::ZERO, 1.0, 3.0, 0);
        assert_eq!(ends(&cyl, o, d), Some((4.0, 6.0, SIDE, SIDE)));
        // Down the cylinder's axis: in through the top cap, out the bottom.
        let tall = Primitive::cylinder(DVec3::ZERO, 1.0, 4.0, 0);
        assert_eq!(ends(&tall, DVec3::new(0.5, 10.0, 0.0), DVec3::NEG_Y), Some((6.0, 14.0, TOP, BOTTOM)));
        // Beside it, parallel to the axis: a miss.
        assert_eq!(ends(&cyl, DVec3::new(1.5, 10.0, 0.0), DVec3::NEG_Y), None);
    }

    #[test]
    fn a_tangent_ray_misses() {
        let sphere = Primitive::sphere(DVec3::ZERO, 1.0, 0);
        assert_eq!(ends(&sphere, DVec3::new(1.0, 0.0, 5.0), DVec3::NEG_Z), None);
    }
}
