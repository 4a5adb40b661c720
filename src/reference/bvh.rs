//! A bounding-volume hierarchy over a scene's triangles (lecture section 62)
//! for the CPU oracles: nearest front-facing hit along a ray, in f64.
//! Built by splitting at the median centroid along the longest axis of the
//! centroids' bounds; leaves hold at most four triangles.
//!
//! Oracle: the tests compare every query with the brute-force loop over all
//! triangles.

use super::raycast::{hit_triangle, world_triangles, Hit, WorldTriangle};
use crate::scene::Scene;
use glam::DVec3;

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: `count` triangles from `start`; inner: children at `start`
    /// and `start + 1`.
    start: usize,
    count: usize,
}

pub struct Bvh {
    nodes: Vec<Node>,
    triangles: Vec<WorldTriangle>,
}

const LEAF: usize = 4;

impl Bvh {
    pub fn new(scene: &Scene) -> Bvh {
        let mut triangles = world_triangles(scene);
        let mut nodes = vec![Node { lo: DVec3::ZERO, hi: DVec3::ZERO, start: 0, count: triangles.len() }];
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let Node { start, count, .. } = nodes[i];
            let tris = &mut triangles[start..start + count];
            let (lo, hi) =
                tris.iter().flat_map(|t| t.v).fold((DVec3::MAX, DVec3::MIN), |(lo, hi), p| (lo.min(p), hi.max(p)));
            nodes[i].lo = lo;
            nodes[i].hi = hi;
            if count <= LEAF {
                continue;
            }
            let centroid = |t: &WorldTriangle| (t.v[0] + t.v[1] + t.v[2]) / 3.0;
            let (clo, chi) =
                tris.iter().map(centroid).fold((DVec3::MAX, DVec3::MIN), |(lo, hi), c| (lo.min(c), hi.max(c)));
            let extent = chi - clo;
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let mid = count / 2;
            tris.select_nth_unstable_by(mid, |a, b| centroid(a)[axis].total_cmp(&centroid(b)[axis]));
            let first = nodes.len();
            nodes.push(Node { lo, hi, start, count: mid });
            nodes.push(Node { lo, hi, start: start + mid, count: count - mid });
            nodes[i] = Node { lo, hi, start: first, count: 0 };
            stack.extend([first, first + 1]);
        }
        Bvh { nodes, triangles }
    }

    /// Whether the ray meets the box before `t_max` (slab test). An axis the
    /// ray runs parallel to constrains only the origin (0 × inf would be NaN).
    fn meets(node: &Node, origin: DVec3, dir: DVec3, inv: DVec3, t_max: f64) -> bool {
        let (mut near, mut far) = (f64::NEG_INFINITY, f64::INFINITY);
        for k in 0..3 {
            if dir[k] == 0.0 {
                if origin[k] < node.lo[k] || origin[k] > node.hi[k] {
                    return false;
                }
                continue;
            }
            let (a, b) = ((node.lo[k] - origin[k]) * inv[k], (node.hi[k] - origin[k]) * inv[k]);
            near = near.max(a.min(b));
            far = far.min(a.max(b));
        }
        near <= far && far >= 0.0 && near <= t_max
    }

    /// Visit the triangles of every leaf whose box the ray meets before
    /// `t_max()` (read at each node, so a nearest-hit search prunes).
    fn visit(&self, origin: DVec3, dir: DVec3, t_max: &dyn Fn() -> f64, mut f: impl FnMut(&WorldTriangle)) {
        // An empty scene's root is a leaf of nothing, not an inner node.
        if self.triangles.is_empty() {
            return;
        }
        let inv = DVec3::ONE / dir;
        let mut stack = vec![0usize];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i];
            if !Self::meets(node, origin, dir, inv, t_max()) {
                continue;
            }
            if node.count == 0 {
                stack.extend([node.start, node.start + 1]);
                continue;
            }
            self.triangles[node.start..node.start + node.count].iter().for_each(&mut f);
        }
    }

    /// The nearest hit that `accept` takes.
    pub fn trace(&self, origin: DVec3, dir: DVec3, accept: &dyn Fn(&Hit) -> bool) -> Option<Hit> {
        let best: std::cell::Cell<Option<Hit>> = std::cell::Cell::new(None);
        let bound = || best.get().map_or(f64::INFINITY, |b| b.t);
        self.visit(origin, dir, &bound, |t| {
            if let Some(h) = hit_triangle(origin, dir, t) {
                if h.t < bound() && accept(&h) {
                    best.set(Some(h));
                }
            }
        });
        best.get()
    }

    /// Every hit along the ray, in no order.
    pub fn all_hits(&self, origin: DVec3, dir: DVec3) -> Vec<Hit> {
        let mut out = Vec::new();
        self.visit(origin, dir, &|| f64::INFINITY, |t| out.extend(hit_triangle(origin, dir, t)));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::raycast::trace;
    use crate::scene::{primitives, Material, Object};

    /// A scene with nothing to hit (a shadow test whose casters are all
    /// blended, say) misses everything instead of indexing past the root.
    #[test]
    fn an_empty_bvh_misses() {
        let mut scene = crate::scene::cornell::cornell_box();
        scene.objects.clear();
        let bvh = Bvh::new(&scene);
        assert!(bvh.trace(DVec3::ZERO, DVec3::NEG_Z, &|_| true).is_none());
        assert!(bvh.all_hits(DVec3::ZERO, DVec3::NEG_Z).is_empty());
    }

    #[test]
    fn the_bvh_finds_the_same_nearest_hits_as_brute_force() {
        let mut scene = crate::scene::cornell::cornell_box();
        let mut teapot = crate::scene::teapot::teapot(4, 0.05);
        for p in &mut teapot.positions {
            *p += glam::Vec3::new(0.2, 0.33, 0.25);
        }
        let material = Material::lambert(glam::Vec3::ONE, glam::Vec3::ZERO);
        scene.objects.push(Object::new("teapot", teapot, material));
        let mut ball = primitives::sphere(0.05, 12);
        for p in &mut ball.positions {
            *p += glam::Vec3::new(0.4, 0.1, 0.15);
        }
        scene.objects.push(Object::new("ball", ball, material));
        let bvh = Bvh::new(&scene);
        let triangles = world_triangles(&scene);
        let origin = scene.camera.position.as_dvec3();
        let mut hits = vec![0; scene.objects.len()];
        let targets = [DVec3::new(0.2, 0.36, 0.25) - origin, DVec3::new(0.4, 0.1, 0.15) - origin];
        for k in 0..4000 {
            // Half spread over the view, half around the teapot and the ball.
            let a = k as f64 * 0.618034;
            let jitter = DVec3::new((a * 7.0).sin(), (a * 3.0).cos(), (a * 5.0).sin());
            let dir = if k % 2 == 0 {
                DVec3::new(jitter.x * 0.3, jitter.y * 0.3, 1.0)
            } else {
                targets[k / 2 % 2] + jitter * 0.1
            };
            let dir = dir.normalize();
            let brute = trace(&triangles, origin, dir, &|_| true);
            let fast = bvh.trace(origin, dir, &|_| true);
            match (brute, fast) {
                (None, None) => {}
                (Some(b), Some(f)) => {
                    assert!((b.t - f.t).abs() < 1e-12 && b.object == f.object, "ray {k}");
                    assert!((b.normal() - f.normal()).length() < 1e-12, "ray {k}");
                    hits[b.object] += 1;
                }
                (b, f) => panic!("ray {k}: brute {:?}, bvh {:?}", b.map(|h| h.t), f.map(|h| h.t)),
            }
        }
        let n = hits.len();
        assert!(hits.iter().sum::<usize>() > 3000, "{hits:?}");
        assert!(hits[n - 2] > 100 && hits[n - 1] > 10, "teapot and ball hits: {hits:?}");
    }

    #[test]
    fn an_axis_parallel_ray_through_a_box_face_still_hits() {
        let mut scene = crate::scene::cornell::cornell_box();
        let tri = vec![glam::Vec3::new(0.0, -1.0, 0.0), glam::Vec3::new(1.0, 0.0, 0.0), glam::Vec3::new(0.0, 1.0, 0.0)];
        let mesh = crate::scene::Mesh { positions: tri, normals: vec![glam::Vec3::Z; 3], ..Default::default() };
        let material = Material::lambert(glam::Vec3::ONE, glam::Vec3::ZERO);
        scene.objects = vec![Object::new("tri", mesh, material)];
        let hit = Bvh::new(&scene).trace(DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, &|_| true);
        assert!(hit.is_some_and(|h| (h.t - 3.0).abs() < 1e-12), "the origin lies on the box's x = 0 face");
    }
}
