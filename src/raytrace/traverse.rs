//! The CPU twin of shaders/raytrace/bvh.glsl's traversal (lecture
//! sections 62 and 63), in f32 as the GPU runs it: near-first with one
//! explicit stack for both levels, ray against box by slabs, the section-58
//! triangle test. Entering a TLAS leaf takes the ray into its instance's
//! object space and walks its BLAS; the stack depth at entry marks where
//! the BLAS's entries end, and popping back to it brings the world ray
//! back. A pushed box is skipped when the ray enters it beyond the
//! nearest hit so far (t is the world's t in both spaces).
//!
//! `Stats` counts what a ray costs (nodes visited, boxes tested, triangles
//! tested, instances entered): the traversal-statistics table of README
//! (tests/raytrace_bvh.rs and benches/raytrace.rs print it).
//!
//! Oracle: tests/raytrace_bvh.rs, against the brute-force f64
//! Möller–Trumbore loop over `reference::raycast::world_triangles` (every
//! asset, and four placed teapots, one mirrored); the tests below for the
//! corner cases.

use super::bvh::{Bvh, INSTANCE, LEAF, MAX_DEPTH};
use glam::Vec3;

/// A slab interval's far end is widened by this factor, three roundings
/// of f32 (pbrt's γ₃), so that a triangle lying on its box's face is not
/// missed by a box test rounded the wrong way.
const SLAB_SLACK: f32 = 1.0 + 3.0 * f32::EPSILON;

/// The nearest hit: distance, triangle (its world index), the weights
/// (u₁, u₂) of its second and third vertex, and whether the ray met its
/// front (counter-clockwise) face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub triangle: u32,
    pub u: f32,
    pub v: f32,
    pub front: bool,
}

/// What rays cost, summed over the rays counted.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Stats {
    pub rays: u64,
    pub nodes: u64,
    pub boxes: u64,
    pub triangles: u64,
    pub instances: u64,
}

impl Stats {
    /// Per ray: nodes visited, boxes tested, triangles tested, instances
    /// entered.
    pub fn per_ray(&self) -> [f64; 4] {
        let r = self.rays.max(1) as f64;
        [self.nodes, self.boxes, self.triangles, self.instances].map(|x| x as f64 / r)
    }
}

/// 1/d per axis, a zero component replaced by a tiny one of the same
/// sign (no 0 × ∞ in the slabs).
fn inverse(d: Vec3) -> Vec3 {
    let safe = |x: f32| if x.abs() < 1e-30 { 1e-30f32.copysign(x) } else { x };
    Vec3::ONE / Vec3::new(safe(d.x), safe(d.y), safe(d.z))
}

/// The ray in the space being walked.
#[derive(Clone, Copy)]
struct Ray {
    o: Vec3,
    d: Vec3,
    inv: Vec3,
}

impl Ray {
    fn new(o: Vec3, d: Vec3) -> Ray {
        Ray { o, d, inv: inverse(d) }
    }
}

/// A leaf's triangles and the instance they are walked in.
struct Leaf {
    first: usize,
    count: usize,
    base: u32,
    mirrored: bool,
}

impl Bvh {
    /// Where `ray` enters node `i`'s box before t_max, or None.
    fn enters(&self, i: u32, ray: &Ray, t_max: f32, stats: &mut Stats) -> Option<f32> {
        stats.boxes += 1;
        let n = &self.nodes[i as usize];
        let (a, b) = ((Vec3::from(n.lo) - ray.o) * ray.inv, (Vec3::from(n.hi) - ray.o) * ray.inv);
        let (near, far) = (a.min(b), a.max(b));
        let t_near = near.max_element().max(0.0);
        let t_far = far.min_element().min(t_max) * SLAB_SLACK;
        (t_near <= t_far).then_some(t_near)
    }

    /// Near-first traversal: `leaf(leaf, ray, t_max)` returns the new
    /// t_max (smaller after a hit), or None to stop.
    fn traverse(
        &self,
        o: Vec3,
        d: Vec3,
        mut t_max: f32,
        stats: &mut Stats,
        mut leaf: impl FnMut(&Leaf, &Ray, f32, &mut Stats) -> Option<f32>,
    ) {
        stats.rays += 1;
        let world = Ray::new(o, d);
        let mut ray = world;
        if self.enters(0, &ray, t_max, stats).is_none() {
            return;
        }
        let mut stack: Vec<(u32, f32)> = Vec::with_capacity(2 * MAX_DEPTH);
        // The stack depth where the instance walked was entered, and its
        // base triangle and mirroring.
        let mut floor: Option<usize> = None;
        let (mut base, mut mirrored) = (0, false);
        let mut i = 0u32;
        loop {
            stats.nodes += 1;
            let n = self.nodes[i as usize];
            if n.count == LEAF | INSTANCE {
                let inst = &self.instances[n.first as usize];
                stats.instances += 1;
                let (oo, od) = inst.ray(o, d);
                ray = Ray::new(oo, od);
                (floor, base, mirrored) = (Some(stack.len()), inst.base, inst.mirrored);
                i = inst.root;
                continue;
            }
            if n.count & LEAF != 0 {
                let at = Leaf { first: n.first as usize, count: (n.count & !LEAF) as usize, base, mirrored };
                match leaf(&at, &ray, t_max, stats) {
                    Some(t) => t_max = t,
                    None => return,
                }
            } else {
                let a = self.enters(n.first, &ray, t_max, stats);
                let b = self.enters(n.first + 1, &ray, t_max, stats);
                match (a, b) {
                    (Some(ta), Some(tb)) => {
                        let (near, far, t_far) =
                            if ta <= tb { (n.first, n.first + 1, tb) } else { (n.first + 1, n.first, ta) };
                        stack.push((far, t_far));
                        i = near;
                        continue;
                    }
                    (Some(_), None) => {
                        i = n.first;
                        continue;
                    }
                    (None, Some(_)) => {
                        i = n.first + 1;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // The next pushed box that the ray still enters before t_max,
            // leaving the instance when its entries are spent.
            loop {
                if floor == Some(stack.len()) {
                    (ray, floor) = (world, None);
                }
                let Some((next, t)) = stack.pop() else { return };
                if t <= t_max {
                    i = next;
                    break;
                }
            }
        }
    }

    /// Whether the ray from `o` along `d` meets a triangle at 0 < t < t_max.
    pub fn any_hit(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.any_hit_counted(o, d, t_max, &mut Stats::default())
    }

    /// `any_hit`, counting its cost into `stats`.
    pub fn any_hit_counted(&self, o: Vec3, d: Vec3, t_max: f32, stats: &mut Stats) -> bool {
        let mut hit = false;
        self.traverse(o, d, t_max, stats, |leaf, ray, t_max, stats| {
            for k in leaf.first..leaf.first + leaf.count {
                stats.triangles += 1;
                if self.triangles[k].hit(ray.o, ray.d, t_max).is_some() {
                    hit = true;
                    return None;
                }
            }
            Some(t_max)
        });
        hit
    }

    /// The nearest triangle the ray meets at 0 < t < t_max.
    pub fn closest_hit(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<Hit> {
        self.closest_hit_counted(o, d, t_max, &mut Stats::default())
    }

    /// `closest_hit`, counting its cost into `stats`.
    pub fn closest_hit_counted(&self, o: Vec3, d: Vec3, t_max: f32, stats: &mut Stats) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        self.traverse(o, d, t_max, stats, |leaf, ray, mut t_max, stats| {
            for k in leaf.first..leaf.first + leaf.count {
                stats.triangles += 1;
                let tri = &self.triangles[k];
                if let Some((t, u, v, dn)) = tri.hit(ray.o, ray.d, t_max) {
                    t_max = t;
                    let (u, v) = if leaf.mirrored { (v, u) } else { (u, v) };
                    best = Some(Hit { t, triangle: leaf.base + tri.index, u, v, front: dn < 0.0 });
                }
            }
            Some(t_max)
        });
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_empty_bvh_misses_and_still_has_bytes_to_bind() {
        let bvh = Bvh::build(&[]);
        assert!(!bvh.any_hit(Vec3::ZERO, Vec3::Z, f32::MAX));
        assert!(bvh.closest_hit(Vec3::ZERO, Vec3::Z, f32::MAX).is_none());
        let sizes: Vec<usize> = bvh.gpu_buffers().iter().map(|b| b.1.len()).collect();
        assert_eq!(sizes, [32, 64, 64]);
        let none = Bvh::instanced(&[], &[]);
        assert!(!none.any_hit(Vec3::ZERO, Vec3::Z, f32::MAX) && none.nodes.len() == 1);
    }

    #[test]
    fn an_axis_parallel_ray_along_a_box_face_hits_the_triangle_on_it() {
        // Two triangles in the plane x = 0 (their box is flat in x) and a
        // ray along y through them, then one that runs in the plane z = 0
        // against a triangle standing on it.
        let tris = [
            [Vec3::new(0.0, 0.0, -1.0), Vec3::new(0.0, 2.0, 1.0), Vec3::new(0.0, 0.0, 1.0)],
            [Vec3::new(0.0, 3.0, -1.0), Vec3::new(0.0, 5.0, 1.0), Vec3::new(0.0, 3.0, 1.0)],
        ];
        let bvh = Bvh::build(&tris);
        let h = bvh.closest_hit(Vec3::new(-1.0, 0.5, 0.2), Vec3::X, f32::MAX).unwrap();
        assert!((h.t - 1.0).abs() < 1e-6 && h.triangle == 0);
        assert!(bvh.any_hit(Vec3::new(1.0, 4.0, 0.5), -Vec3::X, 2.0));
        assert!(!bvh.any_hit(Vec3::new(1.0, 4.0, 0.5), -Vec3::X, 0.5), "t_max before the face");
    }
}
