//! Bounding volumes (lecture section 35) and view-frustum culling over the
//! scene tree: a world AABB and bounding sphere per object and per node
//! (the union of its subtree's), and the six planes of a view volume taken
//! from its Vulkan clip matrix (Gribb and Hartmann's extraction: in clip
//! space the volume is -w <= x, y <= w, 0 <= z <= w).
//!
//! Culling walks the tree from the roots: a node wholly outside one plane
//! culls its whole subtree with one test, a node wholly inside keeps it
//! with one test, and only nodes that straddle the volume are opened. The
//! sphere is tried first (one dot product a plane) and the box only when
//! the sphere straddles.
//!
//! Oracle: the tests (boxes and spheres inside, outside and straddling; an
//! object behind the camera; on random trees and cameras, every object the
//! tree culls has all its vertices outside one plane, and the tree culls
//! every object the flat per-object test culls).

use super::Node;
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

    fn union(&self, other: &Aabb) -> Aabb {
        Aabb { lo: self.lo.min(other.lo), hi: self.hi.max(other.hi) }
    }
}

/// A world AABB and a bounding sphere about the box's centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub aabb: Aabb,
    pub centre: Vec3,
    pub radius: f32,
}

impl Bounds {
    /// Of a point set: the sphere's radius is the farthest point's distance
    /// from the box's centre (at most the box's half-diagonal).
    pub fn of(points: &[Vec3]) -> Bounds {
        let aabb = Aabb::of(points);
        let centre = aabb.centre();
        let radius = points.iter().map(|p| p.distance(centre)).fold(0.0, f32::max);
        Bounds { aabb, centre, radius }
    }

    /// Of a union: the boxes' union, and about its centre the smaller of
    /// the sphere holding every member's sphere and the box's circumsphere.
    pub fn union(members: &[Bounds]) -> Option<Bounds> {
        let aabb = members.iter().map(|b| b.aabb).reduce(|a, b| a.union(&b))?;
        let centre = aabb.centre();
        let spheres = members.iter().map(|b| b.centre.distance(centre) + b.radius).fold(0.0, f32::max);
        let radius = spheres.min((aabb.hi - aabb.lo).length() / 2.0);
        Some(Bounds { aabb, centre, radius })
    }
}

/// Where a bound lies against the view volume.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Outside,
    Inside,
    Straddles,
}

/// Planes (a, b, c, d) with unit normals, inside where a x + b y + c z + d >= 0.
#[derive(Debug, Clone, Copy)]
pub struct Frustum {
    pub planes: [Vec4; 6],
}

impl Frustum {
    /// From world-to-Vulkan-clip `m`.
    pub fn from_clip(m: Mat4) -> Frustum {
        let r = |i: usize| m.row(i);
        let w = r(3);
        let planes = [w + r(0), w - r(0), w + r(1), w - r(1), r(2), w - r(2)];
        Frustum { planes: planes.map(|p| p / p.truncate().length()) }
    }

    fn sphere(&self, centre: Vec3, radius: f32) -> Side {
        let mut side = Side::Inside;
        for p in &self.planes {
            let d = p.truncate().dot(centre) + p.w;
            if d < -radius {
                return Side::Outside;
            }
            if d < radius {
                side = Side::Straddles;
            }
        }
        side
    }

    fn aabb(&self, b: &Aabb) -> Side {
        let mut side = Side::Inside;
        for p in &self.planes {
            let n = p.truncate();
            // The corners farthest along and against the plane's normal.
            let far = Vec3::select(n.cmpge(Vec3::ZERO), b.hi, b.lo);
            let near = Vec3::select(n.cmpge(Vec3::ZERO), b.lo, b.hi);
            if n.dot(far) + p.w < 0.0 {
                return Side::Outside;
            }
            if n.dot(near) + p.w < 0.0 {
                side = Side::Straddles;
            }
        }
        side
    }

    /// The sphere first; the box where the sphere straddles. Outside only
    /// when one of them lies wholly outside one plane (conservative: a bound
    /// near a corner of the volume may be kept).
    pub fn classify(&self, b: &Bounds) -> Side {
        match self.sphere(b.centre, b.radius) {
            Side::Straddles => self.aabb(&b.aabb),
            decided => decided,
        }
    }

    pub fn intersects(&self, b: &Bounds) -> bool {
        self.classify(b) != Side::Outside
    }
}

/// Each node's bounds (None for a node that places no objects).
pub fn node_bounds(nodes: &[Node], objects: &[Bounds]) -> Vec<Option<Bounds>> {
    nodes.iter().map(|n| Bounds::union(&objects[n.objects.clone()])).collect()
}

/// What culling decided, and how many bounds it tested to decide it.
#[derive(Debug, Clone, PartialEq)]
pub struct Culling {
    /// Per object.
    pub visible: Vec<bool>,
    /// Subtrees culled whole, by one test of their root node.
    pub culled_subtrees: usize,
    pub tests: usize,
}

/// Hierarchical view-frustum culling (see the module docs).
pub fn cull(frustum: &Frustum, nodes: &[Node], nodes_bounds: &[Option<Bounds>], objects: &[Bounds]) -> Culling {
    let mut decided: Vec<Option<bool>> = vec![None; objects.len()];
    let (mut culled_subtrees, mut tests) = (0, 0);
    let mut i = 0;
    while i < nodes.len() {
        let node = &nodes[i];
        let side = match nodes_bounds[i] {
            None => Side::Outside,
            Some(b) => {
                tests += 1;
                frustum.classify(&b)
            }
        };
        if side == Side::Straddles {
            i += 1;
            continue;
        }
        culled_subtrees += usize::from(side == Side::Outside && !node.objects.is_empty());
        for d in &mut decided[node.objects.clone()] {
            *d = Some(side == Side::Inside);
        }
        i = node.subtree_end;
    }
    let visible = decided
        .iter()
        .zip(objects)
        .map(|(d, b)| {
            d.unwrap_or_else(|| {
                tests += 1;
                frustum.intersects(b)
            })
        })
        .collect();
    Culling { visible, culled_subtrees, tests }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;
    use crate::scene::Camera;

    fn cube(c: Vec3, r: f32) -> Bounds {
        Bounds::of(&[c - Vec3::splat(r), c + Vec3::splat(r)])
    }

    #[test]
    fn bounds_in_front_are_kept_and_bounds_behind_or_aside_are_culled() {
        let cam = cornell_box().camera;
        let f = Frustum::from_clip(cam.view_proj(512, 512));
        let ahead = cam.position + cam.direction;
        assert_eq!(f.classify(&cube(ahead, 0.05)), Side::Inside, "in front");
        assert_eq!(f.classify(&cube(cam.position - cam.direction, 0.05)), Side::Outside, "behind");
        assert_eq!(f.classify(&cube(ahead + Vec3::X * 5.0, 0.05)), Side::Outside, "far to the side");
        assert_eq!(f.classify(&cube(cam.position + cam.direction * 10.0, 0.05)), Side::Outside, "beyond far");
        assert_eq!(f.classify(&cube(cam.position, 0.5)), Side::Straddles, "straddling the eye");
        for o in cornell_box().objects {
            assert!(f.intersects(&Bounds::of(&o.world_positions().collect::<Vec<_>>())), "{} is in view", o.name);
        }
    }

    #[test]
    fn spheres_hold_their_points_and_unions_hold_their_members() {
        let points = [Vec3::new(-1.0, 0.0, 2.0), Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.0, 0.1, 2.0)];
        let b = Bounds::of(&points);
        assert!(points.iter().all(|p| p.distance(b.centre) <= b.radius + 1e-6));
        assert!(b.radius <= (b.aabb.hi - b.aabb.lo).length() / 2.0 + 1e-6);
        let far = [Vec3::new(4.0, -0.5, 2.5), Vec3::new(4.5, 0.5, 2.0)];
        let u = Bounds::union(&[b, Bounds::of(&far)]).unwrap();
        assert!(points.iter().chain(&far).all(|p| p.distance(u.centre) <= u.radius + 1e-5));
        assert!(points.iter().chain(&far).all(|p| p.cmpge(u.aabb.lo).all() && p.cmple(u.aabb.hi).all()));
        assert_eq!(Bounds::union(&[]), None);
    }

    /// A small deterministic generator (xorshift), for random trees.
    struct Rng(u64);

    impl Rng {
        fn unit(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }

        fn point(&mut self, spread: f32) -> Vec3 {
            Vec3::new(self.unit() - 0.5, self.unit() - 0.5, self.unit() - 0.5) * spread
        }
    }

    /// A random tree of random point clouds, built depth first as the glTF
    /// walk builds it.
    fn random_tree(rng: &mut Rng, depth: u32, centre: Vec3, nodes: &mut Vec<Node>, clouds: &mut Vec<Vec<Vec3>>) {
        let me = nodes.len();
        let first = clouds.len();
        nodes.push(Node { name: format!("n{me}"), subtree_end: 0, objects: 0..0 });
        for _ in 0..(rng.unit() * 3.0) as usize {
            let c = centre + rng.point(2.0);
            clouds.push((0..6).map(|_| c + rng.point(0.6)).collect());
        }
        if depth > 0 {
            for _ in 0..1 + (rng.unit() * 3.0) as usize {
                let c = centre + rng.point(8.0 / (4 - depth) as f32);
                random_tree(rng, depth - 1, c, nodes, clouds);
            }
        }
        nodes[me].subtree_end = nodes.len();
        nodes[me].objects = first..clouds.len();
    }

    #[test]
    fn tree_culling_is_sound_and_at_least_as_tight_as_testing_every_object() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let (mut saved, mut subtrees) = (0, 0);
        for trial in 0..200 {
            let (mut nodes, mut clouds) = (Vec::new(), Vec::new());
            random_tree(&mut rng, 3, Vec3::ZERO, &mut nodes, &mut clouds);
            let objects: Vec<Bounds> = clouds.iter().map(|c| Bounds::of(c)).collect();
            let camera = Camera {
                position: rng.point(12.0),
                direction: rng.point(2.0).normalize_or(Vec3::Z),
                near: 0.1,
                far: 10.0,
                ..cornell_box().camera
            };
            let f = Frustum::from_clip(camera.view_proj(64, 48));
            let tree = cull(&f, &nodes, &node_bounds(&nodes, &objects), &objects);
            for (i, cloud) in clouds.iter().enumerate() {
                let flat = f.intersects(&objects[i]);
                let outside_one_plane = f.planes.iter().any(|p| cloud.iter().all(|q| p.truncate().dot(*q) + p.w < 0.0));
                if !tree.visible[i] {
                    assert!(outside_one_plane, "trial {trial}: object {i} culled but not wholly outside a plane");
                }
                assert!(flat || !tree.visible[i], "trial {trial}: object {i} kept although flat culling drops it");
            }
            saved += objects.len() as i64 - tree.tests as i64;
            subtrees += tree.culled_subtrees;
        }
        assert!(subtrees > 100 && saved > 0, "the trees decided {subtrees} subtrees whole, saving {saved} tests");
    }
}
