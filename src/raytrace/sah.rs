//! The binned surface-area heuristic (lecture section 62: a hierarchy of
//! bounding boxes, built top-down), shared by both levels of the BVH: the
//! BLAS over a mesh's triangles and the TLAS over the instances' world
//! boxes (`bvh.rs`).
//!
//! Binning: `BINS` centroid bins per axis, the best boundary of the three
//! axes. It costs O(n) a level where a full sweep sorts, and its trees
//! trace within a few percent of the sweep's; the radiosity bake builds one
//! per bake over tens of thousands of triangles on two cores, so the build
//! must stay a small part of its preparation.
//!
//! Leaves (`Leaves`): a BLAS node becomes a leaf when the heuristic
//! prefers it (and it holds at most `max` items), when its centroids
//! coincide, or at depth `MAX_DEPTH`; a TLAS leaf holds one instance, so
//! the split is forced (SAH where it separates the centroids, otherwise
//! the median), and turns to median splits where the depth left would not
//! hold an unbalanced subtree: every leaf stays above `MAX_DEPTH`.
//!
//! Oracle: the traversals over these trees against brute force
//! (tests/raytrace_bvh.rs); the tests below for the depth guard.

use glam::{Mat4, Vec3};

/// Set in a leaf's `count`.
pub const LEAF: u32 = 0x8000_0000;
/// Each level's deepest node's depth + 1. The GPU's stack (BVH_STACK in
/// shaders/raytrace/bvh.glsl) holds one entry a level of both trees.
pub const MAX_DEPTH: usize = 32;
const BINS: usize = 12;
/// The cost of a box test against an item test's 1, for the heuristic.
const TRAVERSAL_COST: f32 = 1.0;

/// An axis-aligned box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub lo: Vec3,
    pub hi: Vec3,
}

impl Bounds {
    pub const EMPTY: Bounds = Bounds { lo: Vec3::splat(f32::INFINITY), hi: Vec3::splat(f32::NEG_INFINITY) };

    pub fn grow(self, p: Vec3) -> Bounds {
        Bounds { lo: self.lo.min(p), hi: self.hi.max(p) }
    }

    pub fn union(self, b: Bounds) -> Bounds {
        Bounds { lo: self.lo.min(b.lo), hi: self.hi.max(b.hi) }
    }

    /// Half the surface area (the heuristic needs only ratios); 0 if empty.
    fn half_area(self) -> f32 {
        let d = (self.hi - self.lo).max(Vec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    /// The box around this one's eight corners moved by `m`.
    pub fn transformed(self, m: Mat4) -> Bounds {
        (0..8).fold(Bounds::EMPTY, |b, k| {
            let pick = |bit: usize, axis: usize| if k >> bit & 1 == 0 { self.lo[axis] } else { self.hi[axis] };
            b.grow(m.transform_point3(Vec3::new(pick(0, 0), pick(1, 1), pick(2, 2))))
        })
    }
}

/// A flattened node, as the GPU reads it: `lo, first, hi, count`. An
/// inner node's children are nodes `first` and `first + 1`; a leaf has
/// `LEAF` set in `count`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Node {
    pub lo: [f32; 3],
    pub first: u32,
    pub hi: [f32; 3],
    pub count: u32,
}

/// When a node becomes a leaf.
#[derive(Debug, Clone, Copy)]
pub enum Leaves {
    /// When the heuristic prefers it and it holds at most this many items.
    Heuristic(usize),
    /// At one item.
    One,
}

/// A tree over items: the nodes (a leaf's `first..first + count` index
/// `order`) and the items' indices in leaf order. The root is node 0, a
/// leaf of no items for none.
#[derive(Debug, Clone)]
pub struct Tree {
    pub nodes: Vec<Node>,
    pub order: Vec<usize>,
}

/// ⌈log₂ n⌉ for n ≥ 1.
fn ceil_log2(n: usize) -> usize {
    (usize::BITS - (n.max(1) - 1).leading_zeros()) as usize
}

/// The tree over `items` (each its box and its centroid).
pub fn build(items: &[(Bounds, Vec3)], leaves: Leaves) -> Tree {
    let mut work_items: Vec<(Bounds, Vec3, usize)> = items.iter().enumerate().map(|(i, &(b, c))| (b, c, i)).collect();
    let mut nodes = vec![Node { lo: [0.0; 3], first: 0, hi: [0.0; 3], count: LEAF }];
    // (node, first item, count, depth)
    let mut work = vec![(0usize, 0usize, items.len(), 0usize)];
    while let Some((i, start, count, depth)) = work.pop() {
        if count == 0 {
            continue;
        }
        let slice = &mut work_items[start..start + count];
        let bounds = slice.iter().fold(Bounds::EMPTY, |b, t| b.union(t.0));
        let leaf = Node {
            lo: bounds.lo.to_array(),
            first: start as u32,
            hi: bounds.hi.to_array(),
            count: LEAF | count as u32,
        };
        nodes[i] = leaf;
        let mid = match leaves {
            _ if count <= 1 => None,
            Leaves::Heuristic(max) if depth + 1 < MAX_DEPTH => split(slice, bounds, Some(max)),
            Leaves::Heuristic(_) => None,
            // SAH while an unbalanced split still leaves room for median
            // splits below it.
            Leaves::One if depth + 1 + ceil_log2(count - 1) < MAX_DEPTH => {
                split(slice, bounds, None).or_else(|| Some(median(slice)))
            }
            Leaves::One => Some(median(slice)),
        };
        let Some(mid) = mid else { continue };
        let first = nodes.len();
        nodes.push(leaf);
        nodes.push(leaf);
        nodes[i].first = first as u32;
        nodes[i].count = 0;
        work.push((first, start, mid, depth + 1));
        work.push((first + 1, start + mid, count - mid, depth + 1));
    }
    Tree { nodes, order: work_items.into_iter().map(|t| t.2).collect() }
}

/// Halves `items` by their centroids along the widest axis of the
/// centroids' box; returns the left half's size.
fn median(items: &mut [(Bounds, Vec3, usize)]) -> usize {
    let centroids = items.iter().fold(Bounds::EMPTY, |b, t| b.grow(t.1));
    let axis = (centroids.hi - centroids.lo).max_position();
    let mid = items.len() / 2;
    items.select_nth_unstable_by(mid, |a, b| a.1[axis].total_cmp(&b.1[axis]));
    mid
}

/// The binned-SAH split of `items` (bounds `bounds`): partitions them in
/// place and returns the left part's size, or None when no boundary
/// separates the centroids, or when a leaf (of at most `max_leaf` items)
/// is better.
fn split(items: &mut [(Bounds, Vec3, usize)], bounds: Bounds, max_leaf: Option<usize>) -> Option<usize> {
    let centroids = items.iter().fold(Bounds::EMPTY, |b, t| b.grow(t.1));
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
        for t in items.iter() {
            let b = &mut bins[bin_of(axis, t.1)];
            *b = (b.0 + 1, b.1.union(t.0));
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
    let split_cost = TRAVERSAL_COST + if area > 0.0 { cost / area } else { items.len() as f32 };
    if max_leaf.is_some_and(|m| items.len() <= m && split_cost >= items.len() as f32) {
        return None;
    }
    // Partition: bins below k to the left.
    let mut mid = 0;
    for j in 0..items.len() {
        if bin_of(axis, items[j].1) < k {
            items.swap(j, mid);
            mid += 1;
        }
    }
    Some(mid)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The deepest leaf's depth and the largest leaf.
    fn shape(tree: &Tree) -> (usize, u32) {
        let (mut deepest, mut widest) = (0, 0);
        let mut stack = vec![(0usize, 0usize)];
        while let Some((i, d)) = stack.pop() {
            let n = tree.nodes[i];
            if n.count & LEAF == 0 {
                stack.extend([(n.first as usize, d + 1), (n.first as usize + 1, d + 1)]);
            } else {
                (deepest, widest) = (deepest.max(d), widest.max(n.count & !LEAF));
            }
        }
        (deepest, widest)
    }

    #[test]
    fn one_item_leaves_stay_within_the_depth_even_when_every_centroid_coincides() {
        // 5000 boxes at one point (no SAH split separates them) and 5000
        // on a geometric progression (SAH peels one off at a time).
        let same: Vec<_> = (0..5000).map(|_| (Bounds { lo: Vec3::ZERO, hi: Vec3::ONE }, Vec3::splat(0.5))).collect();
        let skewed: Vec<_> = (0..5000)
            .map(|i| {
                let x = 1.1f32.powi(i % 200) + i as f32 * 1e-3;
                (Bounds { lo: Vec3::splat(x), hi: Vec3::splat(x + 1.0) }, Vec3::splat(x + 0.5))
            })
            .collect();
        for items in [same, skewed] {
            let tree = build(&items, Leaves::One);
            let (depth, widest) = shape(&tree);
            eprintln!("{} items: depth {depth}, widest leaf {widest}", items.len());
            assert!(depth < MAX_DEPTH && widest == 1);
            let mut seen = tree.order.clone();
            seen.sort_unstable();
            assert_eq!(seen, (0..items.len()).collect::<Vec<_>>());
        }
    }

    #[test]
    fn a_transformed_box_holds_the_transformed_corners() {
        let b = Bounds { lo: Vec3::new(-1.0, 0.0, 2.0), hi: Vec3::new(1.0, 3.0, 4.0) };
        let m = Mat4::from_rotation_y(0.7) * Mat4::from_scale(Vec3::new(2.0, -1.0, 0.5));
        let t = b.transformed(m);
        for p in [b.lo, b.hi, Vec3::new(1.0, 0.0, 4.0)] {
            let q = m.transform_point3(p);
            assert!(q.cmpge(t.lo - 1e-6).all() && q.cmple(t.hi + 1e-6).all(), "{q} outside {t:?}");
        }
    }
}
