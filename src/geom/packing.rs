//! Rectangle packing by the lecture's binary-tree merge (section 51.3): a
//! forest of one-rectangle trees in a priority queue, narrower first, then
//! lower; the two at the front are popped and joined under a parent that
//! stacks them along its short side (heights add, the width is the wider
//! one's), turned a quarter if it came out taller than wide, and pushed
//! back, until one tree holds them all. A depth-first walk then gives each
//! rectangle its corner and whether it was turned (transposed). The lecture
//! does not spell out how a parent combines its children; stacking is the
//! natural reading, and it is what this does.
//!
//! Oracle: the tests below (no two rectangles overlap, each inside the
//! result, sizes kept up to transposition; the packed area against the sum).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Where a rectangle went: its corner, and whether it is transposed
/// (its width runs along y).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Placement {
    pub x: u32,
    pub y: u32,
    pub transposed: bool,
}

/// The packing of the rectangles `sizes` (width, height) into one
/// `width` × `height` rectangle, width ≥ height.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Packing {
    pub width: u32,
    pub height: u32,
    pub placements: Vec<Placement>,
}

enum Node {
    Leaf(usize),
    /// `second` sits on top of `first` (y offset first's height).
    Stack(Box<Tree>, Box<Tree>),
}

struct Tree {
    /// As laid out before `turned`.
    w: u32,
    h: u32,
    /// The subtree transposed (its own w, h swapped).
    turned: bool,
    node: Node,
}

impl Tree {
    fn size(&self) -> (u32, u32) {
        if self.turned {
            (self.h, self.w)
        } else {
            (self.w, self.h)
        }
    }

    /// Place the leaves: `origin` is where this subtree's corner goes, and
    /// `flip` whether everything above has transposed it.
    fn place(&self, origin: (u32, u32), flip: bool, out: &mut [Placement]) {
        let flip = flip ^ self.turned;
        match &self.node {
            Node::Leaf(i) => out[*i] = Placement { x: origin.0, y: origin.1, transposed: flip },
            Node::Stack(first, second) => {
                let below = first.size().1;
                // In this subtree's own frame the second sits at (0, below);
                // transposed, that is (below, 0).
                let offset = if flip { (below, 0) } else { (0, below) };
                first.place(origin, flip, out);
                second.place((origin.0 + offset.0, origin.1 + offset.1), flip, out);
            }
        }
    }
}

/// Pack `sizes` (each at least 1 × 1).
pub fn pack(sizes: &[(u32, u32)]) -> Packing {
    let mut trees: Vec<Option<Tree>> = Vec::new();
    let mut heap = BinaryHeap::new();
    let push = |trees: &mut Vec<Option<Tree>>, heap: &mut BinaryHeap<Reverse<(u32, u32, usize)>>, t: Tree| {
        let (w, h) = t.size();
        heap.push(Reverse((w, h, trees.len())));
        trees.push(Some(t));
    };
    for (i, &(w, h)) in sizes.iter().enumerate() {
        let t = Tree { w, h, turned: false, node: Node::Leaf(i) };
        let turned = w < h;
        push(&mut trees, &mut heap, Tree { turned, ..t });
    }
    while heap.len() > 1 {
        let Reverse((_, _, a)) = heap.pop().expect("two trees");
        let Reverse((_, _, b)) = heap.pop().expect("two trees");
        let (first, second) = (trees[a].take().expect("once"), trees[b].take().expect("once"));
        let ((w1, h1), (w2, h2)) = (first.size(), second.size());
        let (w, h) = (w1.max(w2), h1 + h2);
        let parent = Tree { w, h, turned: w < h, node: Node::Stack(Box::new(first), Box::new(second)) };
        push(&mut trees, &mut heap, parent);
    }
    let mut placements = vec![Placement { x: 0, y: 0, transposed: false }; sizes.len()];
    let Some(Reverse((_, _, root))) = heap.pop() else {
        return Packing { width: 0, height: 0, placements };
    };
    let root = trees[root].take().expect("the root");
    root.place((0, 0), false, &mut placements);
    let (width, height) = root.size();
    Packing { width, height, placements }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(sizes: &[(u32, u32)]) -> Packing {
        let p = pack(sizes);
        assert!(p.width >= p.height);
        let rects: Vec<(u32, u32, u32, u32)> = sizes
            .iter()
            .zip(&p.placements)
            .map(|(&(w, h), pl)| {
                let (w, h) = if pl.transposed { (h, w) } else { (w, h) };
                assert!(
                    pl.x + w <= p.width && pl.y + h <= p.height,
                    "outside: {pl:?} {w}x{h} in {}x{}",
                    p.width,
                    p.height
                );
                (pl.x, pl.y, w, h)
            })
            .collect();
        for i in 0..rects.len() {
            for j in i + 1..rects.len() {
                let (a, b) = (rects[i], rects[j]);
                let apart = a.0 + a.2 <= b.0 || b.0 + b.2 <= a.0 || a.1 + a.3 <= b.1 || b.1 + b.3 <= a.1;
                assert!(apart, "{i} and {j} overlap: {a:?} {b:?}");
            }
        }
        p
    }

    #[test]
    fn packed_rectangles_never_overlap_and_stay_inside() {
        let mut random = crate::test_random::Lcg(3);
        let mut next = |n: u32| 1 + random.below(n as u64) as u32;
        for count in [1, 2, 3, 7, 40, 200] {
            let sizes: Vec<(u32, u32)> = (0..count).map(|_| (next(30), next(12))).collect();
            let p = check(&sizes);
            let area: u64 = sizes.iter().map(|&(w, h)| w as u64 * h as u64).sum();
            let packed = p.width as u64 * p.height as u64;
            println!(
                "{count} rectangles: {area} texels in {}x{} = {packed} ({:.0}% used)",
                p.width,
                p.height,
                100.0 * area as f64 / packed as f64
            );
            assert!(packed >= area);
        }
        // Equal squares stack into a square-ish whole: four 8x8 into 16x16.
        let p = check(&[(8, 8); 4]);
        assert_eq!((p.width, p.height), (16, 16));
    }
}
