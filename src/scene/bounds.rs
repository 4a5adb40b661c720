//! Bounding volumes (lecture section 35) and view-frustum culling: a world
//! AABB and bounding sphere per object, and the six planes of a view volume
//! taken from its Vulkan clip matrix (Gribb and Hartmann's extraction: in
//! clip space the volume is -w <= x, y <= w, 0 <= z <= w).
//!
//! Oracle: the tests (boxes inside, outside and straddling; an object behind
//! the camera).

use glam::{Mat4, Vec3, Vec4};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub lo: Vec3,
    pub hi: Vec3,
}

impl Aabb {
    pub fn of(points: &[Vec3]) -> Aabb {
        let (lo, hi) = points.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        Aabb { lo, hi }
    }

    pub fn centre(&self) -> Vec3 {
        (self.lo + self.hi) / 2.0
    }

    /// The sphere about the box's centre through its corners.
    pub fn sphere(&self) -> (Vec3, f32) {
        (self.centre(), (self.hi - self.lo).length() / 2.0)
    }
}

/// Planes (a, b, c, d), inside where a x + b y + c z + d >= 0.
#[derive(Debug, Clone, Copy)]
pub struct Frustum {
    pub planes: [Vec4; 6],
}

impl Frustum {
    /// From world-to-Vulkan-clip `m`.
    pub fn from_clip(m: Mat4) -> Frustum {
        let r = |i: usize| m.row(i);
        let w = r(3);
        Frustum { planes: [w + r(0), w - r(0), w + r(1), w - r(1), r(2), w - r(2)] }
    }

    /// False only when the box lies wholly outside one plane (conservative:
    /// a box near a corner of the volume may be kept).
    pub fn intersects(&self, b: &Aabb) -> bool {
        self.planes.iter().all(|p| {
            let n = p.truncate();
            // The corner farthest along the plane's normal.
            let far = Vec3::select(n.cmpge(Vec3::ZERO), b.hi, b.lo);
            n.dot(far) + p.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;

    #[test]
    fn boxes_in_front_are_kept_and_boxes_behind_or_aside_are_culled() {
        let cam = cornell_box().camera;
        let f = Frustum::from_clip(cam.view_proj(512, 512));
        let around = |c: Vec3, r: f32| Aabb { lo: c - Vec3::splat(r), hi: c + Vec3::splat(r) };
        let ahead = cam.position + cam.direction;
        assert!(f.intersects(&around(ahead, 0.05)), "in front");
        assert!(!f.intersects(&around(cam.position - cam.direction, 0.05)), "behind");
        assert!(!f.intersects(&around(ahead + Vec3::X * 5.0, 0.05)), "far to the side");
        assert!(!f.intersects(&around(cam.position + cam.direction * 10.0, 0.05)), "beyond the far plane");
        assert!(f.intersects(&around(cam.position, 0.5)), "straddling the eye");
        for o in cornell_box().objects {
            assert!(f.intersects(&Aabb::of(&o.world_positions().collect::<Vec<_>>())), "{} is in view", o.name);
        }
    }

    #[test]
    fn the_bounding_sphere_holds_the_box() {
        let b = Aabb { lo: Vec3::new(-1.0, 0.0, 2.0), hi: Vec3::new(1.0, 2.0, 3.0) };
        let (c, r) = b.sphere();
        for corner in [b.lo, b.hi, Vec3::new(b.lo.x, b.hi.y, b.lo.z)] {
            assert!((corner - c).length() <= r + 1e-6);
        }
    }
}
