//! A bounding-volume hierarchy of axis-aligned boxes over triangles
//! (lecture section 62), built on the CPU and flattened for the GPU, with
//! the lecture's triangle test of section 58 (the plane's normal n and the
//! pseudo-inverse A⁺ of [v₁, v₂] precomputed per triangle).
//!
//! Build: binned SAH (the surface-area heuristic over `BINS` centroid bins
//! per axis, the best of the three axes). Binning costs O(n) a level where
//! a full sweep sorts, and its trees trace within a few percent of the
//! sweep's; the bake builds one per bake over tens of thousands of
//! triangles, on two cores, so the build must stay a small part of t_prep.
//! A node becomes a leaf when the heuristic prefers it (and it holds at
//! most `MAX_LEAF` triangles), when its centroids coincide, or at depth
//! `MAX_DEPTH`, which bounds the GPU's traversal stack.
//!
//! Flat layout (std430, shaders/raytrace/bvh.glsl reads it): a node is
//! `lo, first, hi, count` (32 bytes); an inner node's children are nodes
//! `first` and `first + 1`; a leaf has `LEAF` set in `count` and holds the
//! triangles `first..first + (count & !LEAF)`. The root is node 0 (a leaf
//! of no triangles for an empty set). A triangle is 4 × vec4: p₀ (w: its
//! index in the caller's list, as bits), n = v₁ × v₂, and the rows of A⁺,
//! (v₂ × n)/|n|² and (n × v₁)/|n|².
//!
//! Queries (any ray; triangles hit from both sides): `any_hit` (shadow
//! rays: stops at the first hit before t_max) and `closest_hit`, both
//! near-first with an explicit stack, ray against box by slabs, in f32 as
//! the GPU runs them; `any_hit` is the CPU twin of the GLSL traversal
//! (closest hits have no GPU pass yet).
//!
//! Oracle: the tests below (every query against the brute-force f64
//! Möller–Trumbore loop of `reference::raycast` over the asset scenes'
//! triangles); the GPU traversal is checked through the bake's shadowed
//! L_e against `radiosity::bake::emission` (tests/radiosity.rs).

use glam::Vec3;

/// Set in a leaf's `count`.
pub const LEAF: u32 = 0x8000_0000;
/// The deepest node's depth + 1; the GPU's stack (BVH_STACK in
/// shaders/raytrace/bvh.glsl) holds one entry a level.
pub const MAX_DEPTH: usize = 64;
const BINS: usize = 12;
const MAX_LEAF: usize = 4;
/// The cost of a box test against a triangle test's 1, for the heuristic.
const TRAVERSAL_COST: f32 = 1.0;
/// A slab interval's far end is widened by this factor, three roundings
/// of f32 (pbrt's γ₃), so that a triangle lying on its box's face is not
/// missed by a box test rounded the wrong way.
const SLAB_SLACK: f32 = 1.0 + 3.0 * f32::EPSILON;

/// A flattened node, as the GPU reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub lo: [f32; 3],
    pub first: u32,
    pub hi: [f32; 3],
    pub count: u32,
}

/// A triangle as the section-58 test uses it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    pub p0: Vec3,
    pub n: Vec3,
    pub r1: Vec3,
    pub r2: Vec3,
    /// Its index in the list the BVH was built from.
    pub index: u32,
}

/// The nearest hit: distance, triangle (index in the caller's list), the
/// weights (u₁, u₂) of its second and third vertex, and whether the ray
/// met its front (counter-clockwise) face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub triangle: u32,
    pub u: f32,
    pub v: f32,
    pub front: bool,
}

#[derive(Debug, Clone)]
pub struct Bvh {
    pub nodes: Vec<Node>,
    /// In leaf order.
    pub triangles: Vec<Triangle>,
}

#[derive(Clone, Copy)]
struct Bounds {
    lo: Vec3,
    hi: Vec3,
}

impl Bounds {
    const EMPTY: Bounds = Bounds { lo: Vec3::splat(f32::INFINITY), hi: Vec3::splat(f32::NEG_INFINITY) };

    fn grow(self, p: Vec3) -> Bounds {
        Bounds { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    fn union(self, b: Bounds) -> Bounds {
        Bounds { lo: self.lo.min(b.lo), hi: self.hi.max(b.hi) }
    }

    /// Half the surface area (the heuristic needs only ratios); 0 if empty.
    fn half_area(self) -> f32 {
        let d = (self.hi - self.lo).max(Vec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }
}

/// The section-58 record of triangle `v`, or None when it has no area.
fn prepared(v: [Vec3; 3], index: u32) -> Option<Triangle> {
    let (v1, v2) = (v[1] - v[0], v[2] - v[0]);
    let n = v1.cross(v2);
    let n2 = n.length_squared();
    (n2 > 0.0 && n2.is_finite()).then(|| Triangle { p0: v[0], n, r1: v2.cross(n) / n2, r2: n.cross(v1) / n2, index })
}

/// 1/d per axis, a zero component replaced by a tiny one of the same
/// sign (no 0 × ∞ in the slabs).
fn inverse(d: Vec3) -> Vec3 {
    let safe = |x: f32| if x.abs() < 1e-30 { 1e-30f32.copysign(x) } else { x };
    Vec3::ONE / Vec3::new(safe(d.x), safe(d.y), safe(d.z))
}

impl Bvh {
    /// The BVH of `triangles` (counter-clockwise seen from the front);
    /// triangles without area are left out, as no ray can hit them.
    pub fn build(triangles: &[[Vec3; 3]]) -> Bvh {
        let mut tris: Vec<(Triangle, Bounds, Vec3)> = (triangles.iter().enumerate())
            .filter_map(|(i, v)| {
                let b = v.iter().fold(Bounds::EMPTY, |b, &p| b.grow(p));
                prepared(*v, i as u32).map(|t| (t, b, (v[0] + v[1] + v[2]) / 3.0))
            })
            .collect();
        let mut nodes = vec![Node { lo: [0.0; 3], first: 0, hi: [0.0; 3], count: LEAF }];
        // (node, first triangle, count, depth)
        let mut work = vec![(0usize, 0usize, tris.len(), 0usize)];
        while let Some((i, start, count, depth)) = work.pop() {
            let slice = &mut tris[start..start + count];
            let bounds = slice.iter().fold(Bounds::EMPTY, |b, t| b.union(t.1));
            let leaf = Node {
                lo: bounds.lo.to_array(),
                first: start as u32,
                hi: bounds.hi.to_array(),
                count: LEAF | count as u32,
            };
            nodes[i] = leaf;
            if count <= 1 || depth + 1 >= MAX_DEPTH {
                continue;
            }
            let Some(mid) = split(slice, bounds) else { continue };
            let first = nodes.len();
            nodes.push(leaf);
            nodes.push(leaf);
            nodes[i].first = first as u32;
            nodes[i].count = 0;
            work.push((first, start, mid, depth + 1));
            work.push((first + 1, start + mid, count - mid, depth + 1));
        }
        if tris.is_empty() {
            nodes[0] = Node { lo: [0.0; 3], first: 0, hi: [0.0; 3], count: LEAF };
        }
        Bvh { nodes, triangles: tris.into_iter().map(|t| t.0).collect() }
    }

    /// The nodes as std430 bytes.
    pub fn node_bytes(&self) -> Vec<u8> {
        (self.nodes.iter())
            .flat_map(|n| {
                let [a, b, c] = n.lo.map(f32::to_bits);
                let [d, e, f] = n.hi.map(f32::to_bits);
                [a, b, c, n.first, d, e, f, n.count]
            })
            .flat_map(u32::to_le_bytes)
            .collect()
    }

    /// The triangles as std430 bytes (at least one record: an empty
    /// storage buffer cannot be bound; the root leaf then holds none).
    pub fn triangle_bytes(&self) -> Vec<u8> {
        let record = |t: &Triangle| {
            let v = |x: Vec3, w: f32| [x.x, x.y, x.z, w];
            [v(t.p0, f32::from_bits(t.index)), v(t.n, 0.0), v(t.r1, 0.0), v(t.r2, 0.0)]
        };
        let bytes: Vec<u8> = (self.triangles.iter()).flat_map(record).flatten().flat_map(f32::to_le_bytes).collect();
        if bytes.is_empty() {
            vec![0; 64]
        } else {
            bytes
        }
    }

    /// The deepest leaf's depth (the root's is 0).
    pub fn depth(&self) -> usize {
        let mut deepest = 0;
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            deepest = deepest.max(d);
            let n = self.nodes[i];
            if n.count & LEAF == 0 {
                stack.extend([(n.first as usize, d + 1), (n.first as usize + 1, d + 1)]);
            }
        }
        deepest
    }

    /// Where the ray enters node `i`'s box before `t_max`, or None.
    fn enters(&self, i: u32, o: Vec3, inv: Vec3, t_max: f32) -> Option<f32> {
        let n = &self.nodes[i as usize];
        let (a, b) = ((Vec3::from(n.lo) - o) * inv, (Vec3::from(n.hi) - o) * inv);
        let (near, far) = (a.min(b), a.max(b));
        let t_near = near.max_element().max(0.0);
        let t_far = far.min_element().min(t_max) * SLAB_SLACK;
        (t_near <= t_far).then_some(t_near)
    }

    /// The section-58 test of leaf-order triangle `k`: (t, u₁, u₂, front)
    /// for 0 < t < t_max.
    fn hits(&self, k: usize, o: Vec3, d: Vec3, t_max: f32) -> Option<(f32, f32, f32, bool)> {
        let tri = &self.triangles[k];
        let dn = tri.n.dot(d);
        if dn == 0.0 {
            return None;
        }
        let t = tri.n.dot(tri.p0 - o) / dn;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let b = o + d * t - tri.p0;
        let (u, v) = (tri.r1.dot(b), tri.r2.dot(b));
        (u >= 0.0 && v >= 0.0 && u + v <= 1.0).then_some((t, u, v, dn < 0.0))
    }

    /// Near-first traversal: `leaf(first, count, t_max)` returns the new
    /// t_max (smaller after a hit), or None to stop.
    fn traverse(&self, o: Vec3, d: Vec3, mut t_max: f32, mut leaf: impl FnMut(usize, usize, f32) -> Option<f32>) {
        let inv = inverse(d);
        if self.enters(0, o, inv, t_max).is_none() {
            return;
        }
        let mut stack: Vec<(u32, f32)> = Vec::with_capacity(MAX_DEPTH);
        let mut i = 0u32;
        loop {
            let n = self.nodes[i as usize];
            if n.count & LEAF != 0 {
                match leaf(n.first as usize, (n.count & !LEAF) as usize, t_max) {
                    Some(t) => t_max = t,
                    None => return,
                }
            } else {
                let (a, b) = (self.enters(n.first, o, inv, t_max), self.enters(n.first + 1, o, inv, t_max));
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
            // The next pushed box that the ray still enters before t_max.
            loop {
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
        let mut hit = false;
        self.traverse(o, d, t_max, |first, count, t_max| {
            hit = (first..first + count).any(|k| self.hits(k, o, d, t_max).is_some());
            (!hit).then_some(t_max)
        });
        hit
    }

    /// The nearest triangle the ray meets at 0 < t < t_max.
    pub fn closest_hit(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        self.traverse(o, d, t_max, |first, count, mut t_max| {
            for k in first..first + count {
                if let Some((t, u, v, front)) = self.hits(k, o, d, t_max) {
                    t_max = t;
                    best = Some(Hit { t, triangle: self.triangles[k].index, u, v, front });
                }
            }
            Some(t_max)
        });
        best
    }
}

/// The binned-SAH split of `tris` (bounds `bounds`): partitions them in
/// place and returns the left part's size, or None when a leaf is better.
fn split(tris: &mut [(Triangle, Bounds, Vec3)], bounds: Bounds) -> Option<usize> {
    let centroids = tris.iter().fold(Bounds::EMPTY, |b, t| b.grow(t.2));
    let extent = centroids.hi - centroids.lo;
    let bin_of = |axis: usize, c: Vec3| {
        let k = ((c[axis] - centroids.lo[axis]) / extent[axis] * BINS as f32) as usize;
        k.min(BINS - 1)
    };
    // (cost, axis, the first bin on the right)
    let mut best: Option<(f32, usize, usize)> = None;
    for axis in 0..3 {
        if extent[axis].is_nan() || extent[axis] <= 0.0 {
            continue;
        }
        let mut bins = [(0usize, Bounds::EMPTY); BINS];
        for t in tris.iter() {
            let b = &mut bins[bin_of(axis, t.2)];
            *b = (b.0 + 1, b.1.union(t.1));
        }
        // Sweep: left areas and counts for each boundary, then right.
        let mut left = [(0usize, 0.0f32); BINS];
        let mut acc = (0usize, Bounds::EMPTY);
        for k in 0..BINS - 1 {
            acc = (acc.0 + bins[k].0, acc.1.union(bins[k].1));
            left[k + 1] = (acc.0, acc.1.half_area());
        }
        let mut acc = (0usize, Bounds::EMPTY);
        for k in (1..BINS).rev() {
            acc = (acc.0 + bins[k].0, acc.1.union(bins[k].1));
            let (nl, al) = left[k];
            if nl == 0 || acc.0 == 0 {
                continue;
            }
            let cost = al * nl as f32 + acc.1.half_area() * acc.0 as f32;
            if best.is_none_or(|b| cost < b.0) {
                best = Some((cost, axis, k));
            }
        }
    }
    let (cost, axis, k) = best?;
    let area = bounds.half_area();
    let split_cost = TRAVERSAL_COST + if area > 0.0 { cost / area } else { tris.len() as f32 };
    if tris.len() <= MAX_LEAF && split_cost >= tris.len() as f32 {
        return None;
    }
    // Partition: bins below k to the left.
    let mut mid = 0;
    for j in 0..tris.len() {
        if bin_of(axis, tris[j].2) < k {
            tris.swap(j, mid);
            mid += 1;
        }
    }
    Some(mid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::raycast::intersect;
    use crate::test_random::Lcg;
    use glam::DVec3;

    /// The assets' triangles, world space, as the bake sees them.
    fn asset_triangles(name: &str) -> Vec<[Vec3; 3]> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(name);
        let scene = crate::settings::file::load(&path).unwrap().0;
        let mut out = Vec::new();
        for o in &scene.objects {
            let p: Vec<Vec3> = o.world_positions().collect();
            out.extend(p.chunks_exact(3).map(|t| [t[0], t[1], t[2]]));
        }
        out
    }

    /// The brute-force loop in f64 (Möller–Trumbore, both faces): the
    /// nearest (t, triangle) at 0 < t < t_max, and the smallest distance of
    /// its barycentric weights from its edges.
    fn brute(tris: &[[Vec3; 3]], o: DVec3, d: DVec3, t_max: f64) -> Option<(f64, u32, f64)> {
        let mut best: Option<(f64, u32, f64)> = None;
        for (i, t) in tris.iter().enumerate() {
            let [a, b, c] = t.map(|p| p.as_dvec3());
            let hit = intersect(o, d, a, b, c).or_else(|| intersect(o, d, a, c, b).map(|(t, v, u)| (t, u, v)));
            if let Some((t, u, v)) = hit {
                if t < t_max && best.is_none_or(|b| t < b.0) {
                    best = Some((t, i as u32, u.min(v).min(1.0 - u - v)));
                }
            }
        }
        best
    }

    #[test]
    fn closest_and_any_hits_are_the_brute_force_loops_over_the_assets_triangles() {
        let mut random = Lcg(17);
        for asset in ["teapot.toml", "textured.toml"] {
            let tris = asset_triangles(asset);
            let bvh = Bvh::build(&tris);
            assert!(bvh.depth() < MAX_DEPTH);
            let bounds = tris.iter().flatten().fold(Bounds::EMPTY, |b, &p| b.grow(p));
            let size = (bounds.hi - bounds.lo).as_dvec3();
            let lo = bounds.lo.as_dvec3();
            let (mut hits, mut edges) = (0, 0);
            let rays = 3000;
            for r in 0..rays {
                let mut point = || lo + DVec3::new(random.unit(), random.unit(), random.unit()) * size;
                // From anywhere in the bounds toward a triangle's centroid
                // (so that most rays hit), or in any direction.
                let o = point();
                let target = if r % 3 == 0 {
                    point()
                } else {
                    let t = tris[random.below(tris.len() as u64) as usize];
                    ((t[0] + t[1] + t[2]) / 3.0).as_dvec3()
                };
                let d = (target - o).normalize();
                let t_max = if r % 2 == 0 { f64::from(f32::MAX) } else { random.unit() * size.length() };
                let (of, df) = (o.as_vec3(), d.as_vec3());
                let expected = brute(&tris, of.as_dvec3(), df.as_dvec3(), t_max);
                let closest = bvh.closest_hit(of, df, t_max as f32);
                let any = bvh.any_hit(of, df, t_max as f32);
                // A ray within f32 rounding of an edge (or of t_max) may
                // go either way; none of those count.
                let near_edge = expected.is_some_and(|e| e.2 < 1e-4 || (t_max - e.0).abs() < 1e-4 * t_max);
                if near_edge {
                    edges += 1;
                    continue;
                }
                assert_eq!(any, expected.is_some(), "{asset}, ray {r}: any hit");
                match (expected, closest) {
                    (None, None) => {}
                    (Some((t, i, _)), Some(h)) => {
                        hits += 1;
                        let close = (h.t as f64 - t).abs() <= 1e-4 * t.max(1e-3);
                        assert!(close, "{asset}, ray {r}: t {} vs {t} (triangles {} and {i})", h.t, h.triangle);
                        // Another triangle at the same distance (a shared
                        // edge, or coincident faces) is as near.
                        if h.triangle != i {
                            let other = brute(&tris[h.triangle as usize..=h.triangle as usize], o, d, t_max);
                            assert!(other.is_some_and(|x| (x.0 - t).abs() <= 1e-4 * t.max(1e-3)), "{asset}, ray {r}");
                        }
                        let tri = tris[h.triangle as usize];
                        let at = tri[0] * (1.0 - h.u - h.v) + tri[1] * h.u + tri[2] * h.v;
                        assert!((at - (of + df * h.t)).length() < 1e-4 * (1.0 + h.t), "{asset}, ray {r}: (u, v)");
                    }
                    (e, c) => panic!("{asset}, ray {r}: brute force {e:?}, BVH {c:?}"),
                }
            }
            println!(
                "{asset}: {} triangles, {} nodes, depth {}; {rays} rays, {hits} hits, {edges} within rounding of an edge",
                tris.len(),
                bvh.nodes.len(),
                bvh.depth()
            );
            assert!(hits > rays / 2 && edges < rays / 50, "{hits} hits, {edges} at edges");
        }
    }

    #[test]
    fn an_empty_bvh_misses_and_still_has_bytes_to_bind() {
        let bvh = Bvh::build(&[]);
        assert!(!bvh.any_hit(Vec3::ZERO, Vec3::Z, f32::MAX));
        assert!(bvh.closest_hit(Vec3::ZERO, Vec3::Z, f32::MAX).is_none());
        assert_eq!((bvh.node_bytes().len(), bvh.triangle_bytes().len()), (32, 64));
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
