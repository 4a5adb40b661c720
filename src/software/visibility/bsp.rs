//! A BSP tree of the scene (lecture section 36), built once in world
//! space and traversed per view back to front, painter-style: at each node
//! the far side (away from the eye), then the node's own faces, then the
//! near side. Faces are inserted in turn; one crossing a node's plane is
//! split there (Sutherland–Hodgman, `clip::split`, the attributes carried
//! along) and each part goes down its own side. The splitting face at each
//! node is chosen among a handful of candidates by the lecture's heuristic:
//! the fewest faces split, then the most even division. Where even the best
//! of them leaves one side empty (every face of a convex solid does: such a
//! chain would make the tree as tall as the face count and its build
//! quadratic), the node splits by an extra plane instead, as section 36
//! says to balance the tree: axis-aligned through the median centroid along
//! the faces' longest spread, holding only the faces that lie in it. The
//! traversal is the same for either kind of node. Build and traversal use
//! explicit stacks.
//!
//! Oracle: tests/software.rs (the same visible triangle per pixel as the
//! z-buffer on every asset, and on a 20k-triangle sphere, whose tree must be
//! O(log n) deep).

use crate::reference::raycast::WorldTriangle;
use crate::software::clip::{split, Vertex};
use crate::software::pipeline::{assemble, Piece};
use glam::{DVec3, DVec4};
use rayon::prelude::*;

/// A face: a convex piece of a source triangle, world space.
#[derive(Debug, Clone)]
struct Face {
    triangle: usize,
    polygon: Vec<Vertex>,
}

#[derive(Debug)]
struct Node {
    /// (n, d) with |n| = 1: the plane n · p + d = 0, n toward the front.
    plane: DVec4,
    faces: Vec<Face>,
    front: Option<usize>,
    back: Option<usize>,
}

pub struct Bsp {
    nodes: Vec<Node>,
    root: Option<usize>,
    depth: usize,
    double_sided: Vec<bool>,
}

/// How far from a plane a point still lies on it (metres): the f32 world
/// positions' rounding, well under any feature of a scene.
const ON_PLANE: f64 = 1e-6;

/// Candidate splitting faces tried at each node.
const CANDIDATES: usize = 8;

/// The fewest faces a node balances with an extra plane when its best
/// face leaves one side empty: below it, a chain of face planes is short,
/// and the extra planes' splits would cost more pieces than they save
/// depth (on the 20k-triangle sphere of tests/software.rs, 4 gives 134k
/// nodes at depth 27, 16 gives 40k at depth 28, 64 gives 20k at depth 46).
const BALANCE_FROM: usize = 16;

fn plane_of(t: &WorldTriangle) -> DVec4 {
    let n = (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).normalize();
    n.extend(-n.dot(t.v[0]))
}

enum Side {
    On,
    Front,
    Back,
    Both,
}

fn side(plane: DVec4, polygon: &[Vertex]) -> Side {
    let d = polygon.iter().map(|v| plane.dot(v.world.extend(1.0)));
    let (lo, hi) = d.fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
    match (lo >= -ON_PLANE, hi <= ON_PLANE) {
        (true, true) => Side::On,
        (true, false) => Side::Front,
        (false, true) => Side::Back,
        (false, false) => Side::Both,
    }
}

/// The faces on a plane, in front of it and behind it; one crossing it is
/// split there and each part goes down its own side.
fn partition(plane: DVec4, faces: &[Face]) -> (Vec<Face>, Vec<Face>, Vec<Face>) {
    let (mut on, mut front, mut back) = (Vec::new(), Vec::new(), Vec::new());
    for f in faces {
        match side(plane, &f.polygon) {
            Side::On => on.push(f.clone()),
            Side::Front => front.push(f.clone()),
            Side::Back => back.push(f.clone()),
            Side::Both => {
                let (a, b) = split(&f.polygon, |v| plane.dot(v.world.extend(1.0)));
                for (part, to) in [(a, &mut front), (b, &mut back)] {
                    if !part.is_empty() {
                        to.push(Face { triangle: f.triangle, polygon: part });
                    }
                }
            }
        }
    }
    (on, front, back)
}

/// Section 36's extra plane to balance the tree: axis-aligned, through the
/// median of the faces' centroids along the axis where they spread
/// widest. None where they do not spread at all.
fn balancing_plane(faces: &[Face]) -> Option<DVec4> {
    let mut centroids: Vec<DVec3> =
        (faces.iter()).map(|f| f.polygon.iter().map(|v| v.world).sum::<DVec3>() / f.polygon.len() as f64).collect();
    let (lo, hi) = centroids.iter().fold((DVec3::MAX, DVec3::MIN), |(lo, hi), c| (lo.min(*c), hi.max(*c)));
    let extent = hi - lo;
    let axis = (0..3).max_by(|&a, &b| extent[a].total_cmp(&extent[b])).expect("three axes");
    if extent[axis] <= ON_PLANE {
        return None;
    }
    let middle = centroids.len() / 2;
    let (_, median, _) = centroids.select_nth_unstable_by(middle, |a, b| a[axis].total_cmp(&b[axis]));
    let n = DVec3::AXES[axis];
    Some(n.extend(-median[axis]))
}

impl Bsp {
    /// The tree of every triangle that `which` takes.
    pub fn new(triangles: &[WorldTriangle], which: &(dyn Fn(&WorldTriangle) -> bool + Sync)) -> Bsp {
        let faces: Vec<Face> = (triangles.iter().enumerate())
            .filter(|(_, t)| which(t) && (t.v[1] - t.v[0]).cross(t.v[2] - t.v[0]).length_squared() > 0.0)
            .map(|(i, t)| Face {
                triangle: i,
                polygon: [0, 1, 2]
                    .map(|k| Vertex { clip: DVec4::ZERO, world: t.v[k], bary: [DVec3::X, DVec3::Y, DVec3::Z][k] })
                    .to_vec(),
            })
            .collect();
        let mut nodes: Vec<Node> = Vec::new();
        // Faces, the parent's slot (node, front side?) the new node fills,
        // and the new node's depth (the root's is 1).
        type Work = (Vec<Face>, Option<(usize, bool)>, usize);
        let mut work: Vec<Work> = vec![(faces, None, 1)];
        let (mut root, mut depth) = (None, 0);
        while let Some((faces, parent, level)) = work.pop() {
            if faces.is_empty() {
                continue;
            }
            let count = faces.len();
            let (mut plane, lopsided) = Self::choose(triangles, &faces);
            let extra = (lopsided && count >= BALANCE_FROM).then(|| balancing_plane(&faces)).flatten();
            let (on, front, back) = match extra.map(|extra| (extra, partition(extra, &faces))) {
                // Taken only where both sides shrink, so the build ends.
                Some((extra, division)) if division.1.len() < count && division.2.len() < count => {
                    plane = extra;
                    division
                }
                _ => partition(plane, &faces),
            };
            let id = nodes.len();
            nodes.push(Node { plane, faces: on, front: None, back: None });
            depth = depth.max(level);
            match parent {
                None => root = Some(id),
                Some((p, true)) => nodes[p].front = Some(id),
                Some((p, false)) => nodes[p].back = Some(id),
            }
            work.push((front, Some((id, true)), level + 1));
            work.push((back, Some((id, false)), level + 1));
        }
        Bsp { nodes, root, depth, double_sided: triangles.iter().map(|t| t.double_sided).collect() }
    }

    /// The lecture's heuristic over a few evenly spaced candidates: fewest
    /// splits, then the most even division; and whether the best of them
    /// still leaves one side empty (as every face of a convex solid does).
    fn choose(triangles: &[WorldTriangle], faces: &[Face]) -> (DVec4, bool) {
        let step = faces.len().div_ceil(CANDIDATES).max(1);
        (0..faces.len())
            .step_by(step)
            .map(|c| {
                let plane = plane_of(&triangles[faces[c].triangle]);
                let (mut splits, mut front, mut back) = (0i64, 0i64, 0i64);
                for f in faces {
                    match side(plane, &f.polygon) {
                        Side::Both => splits += 1,
                        Side::Front => front += 1,
                        Side::Back => back += 1,
                        Side::On => {}
                    }
                }
                (splits * 8 + (front - back).abs(), (plane, front == 0 || back == 0))
            })
            .min_by_key(|(score, _)| *score)
            .map(|(_, choice)| choice)
            .expect("faces is not empty")
    }

    pub fn nodes(&self) -> usize {
        self.nodes.len()
    }

    /// The longest path from the root to a leaf, in nodes.
    pub fn depth(&self) -> usize {
        self.depth
    }

    /// Every face, back to front from the centre of projection `eye`
    /// (homogeneous: w = 0 for a parallel projection), through the
    /// pipeline's clipping and culling.
    pub fn back_to_front(&self, eye: DVec4, to_clip: &(dyn Fn(DVec3) -> DVec4 + Sync), planes: &[DVec4]) -> Vec<Piece> {
        enum Step {
            Visit(usize),
            Emit(usize),
        }
        let mut ordered: Vec<&Face> = Vec::new();
        let mut stack: Vec<Step> = self.root.map(Step::Visit).into_iter().collect();
        while let Some(step) = stack.pop() {
            match step {
                Step::Emit(n) => ordered.extend(&self.nodes[n].faces),
                Step::Visit(n) => {
                    let node = &self.nodes[n];
                    let eye_in_front = node.plane.dot(eye) >= 0.0;
                    let (far, near) = if eye_in_front { (node.back, node.front) } else { (node.front, node.back) };
                    // Popped in reverse: far side, the node's faces, near side.
                    stack.extend(near.map(Step::Visit));
                    stack.push(Step::Emit(n));
                    stack.extend(far.map(Step::Visit));
                }
            }
        }
        ordered
            .par_iter()
            .filter_map(|f| {
                let polygon = f.polygon.iter().map(|v| Vertex { clip: to_clip(v.world), ..*v }).collect();
                assemble(polygon, f.triangle, self.double_sided[f.triangle], planes)
            })
            .collect()
    }
}
