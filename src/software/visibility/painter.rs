//! Painter's algorithm with the depth sort's overlap tests (lecture
//! section 39; Newell, Newell and Sancha). In NDC the projection is
//! parallel along +z (smaller z is nearer) and planes stay planes, so the
//! tests are exact there. Pieces are sorted by their farthest z; the
//! farthest, P, is painted unless some Q whose depth range overlaps it may
//! hide part of it. Q cannot when (1) their x extents or (2) y extents are
//! disjoint, (3) P lies wholly behind Q's plane, (4) Q wholly in front of
//! P's plane, or (5) their projections do not overlap. Otherwise, if Q lies
//! behind P's plane or P in front of Q's, Q is painted first (moved to the
//! head of the list and marked); a marked Q met again is a cyclic overlap
//! (`Splits::cyclic` counts these), and where neither plane test orders the
//! pair (interpenetrating pieces, or a cycle whose planes cut each other,
//! as the pinwheel of the test below): then P is split
//! by Q's plane (or Q by P's), in homogeneous coordinates with the plane
//! a X + b Y + c Z + d W = 0 (section 21), and the parts sorted back in.
//!
//! Oracle: tests/software.rs (the same visible triangle per pixel as the
//! z-buffer on every asset, the splits and cyclic splits reported).

use crate::software::clip::split;
use crate::software::pipeline::Piece;
use glam::{DVec2, DVec3, DVec4};
use std::collections::VecDeque;

/// Splits made: all of them, and those that broke a cyclic overlap.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Splits {
    pub splits: usize,
    pub cyclic: usize,
}

/// NDC tolerance of the tests: rounding, far below a pixel or a depth step.
const EPS: f64 = 1e-9;

struct Poly {
    piece: Piece,
    ndc: Vec<DVec3>,
    /// Its plane in NDC, (n, d), |n| = 1, the viewer (−z) on the positive side.
    plane: DVec4,
    lo: DVec3,
    hi: DVec3,
    marked: bool,
}

impl Poly {
    fn new(piece: Piece) -> Poly {
        let ndc: Vec<DVec3> = piece.polygon.iter().map(|v| v.clip.truncate() / v.clip.w).collect();
        // Newell's normal of the polygon.
        let n: DVec3 = (1..ndc.len() - 1).map(|i| (ndc[i] - ndc[0]).cross(ndc[i + 1] - ndc[0])).sum();
        let n = if n.z > 0.0 { -n.normalize() } else { n.normalize() };
        let plane = n.extend(-n.dot(ndc[0]));
        let lo = ndc.iter().fold(DVec3::MAX, |a, b| a.min(*b));
        let hi = ndc.iter().fold(DVec3::MIN, |a, b| a.max(*b));
        Poly { piece, ndc, plane, lo, hi, marked: false }
    }

    fn side(&self, p: DVec3) -> f64 {
        self.plane.dot(p.extend(1.0))
    }

    /// Wholly on the far side of (or on) `other`'s plane.
    fn behind(&self, other: &Poly) -> bool {
        self.ndc.iter().all(|&p| other.side(p) <= EPS)
    }

    /// Wholly on the viewer's side of (or on) `other`'s plane.
    fn in_front(&self, other: &Poly) -> bool {
        self.ndc.iter().all(|&p| other.side(p) >= -EPS)
    }

    fn crosses(&self, plane_of: &Poly) -> bool {
        self.ndc.iter().any(|&p| plane_of.side(p) > EPS) && self.ndc.iter().any(|&p| plane_of.side(p) < -EPS)
    }
}

/// Whether two convex polygons' projections overlap (more than touch):
/// no edge of either separates them.
fn projections_overlap(a: &Poly, b: &Poly) -> bool {
    let separates = |edge_of: &Poly| {
        let n = edge_of.ndc.len();
        (0..n).any(|i| {
            let (p, q) = (edge_of.ndc[i].truncate(), edge_of.ndc[(i + 1) % n].truncate());
            let axis = DVec2::new(q.y - p.y, p.x - q.x);
            let range = |poly: &Poly| {
                poly.ndc
                    .iter()
                    .map(|v| axis.dot(v.truncate()))
                    .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)))
            };
            let ((a0, a1), (b0, b1)) = (range(a), range(b));
            let eps = EPS * axis.length();
            a1 <= b0 + eps || b1 <= a0 + eps
        })
    };
    !separates(a) && !separates(b)
}

enum Action {
    Paint,
    Move(usize),
    Split { at: usize, cyclic: bool },
}

/// The pieces in painting order (farthest first), split where the tests
/// ask, and how many splits that took.
pub fn sort(pieces: Vec<Piece>) -> (Vec<Piece>, Splits) {
    let mut list: Vec<Poly> = pieces.into_iter().map(Poly::new).collect();
    list.sort_by(|a, b| b.hi.z.total_cmp(&a.hi.z));
    let mut list: VecDeque<Poly> = list.into();
    let mut out = Vec::with_capacity(list.len());
    let mut splits = Splits::default();
    // A guard against endless splitting of degenerate input: past it, the
    // rest is painted in depth order.
    let budget = 4 * list.len() + 1000;
    while let Some(p) = list.front() {
        let mut action = Action::Paint;
        if splits.splits < budget {
            for (k, q) in list.iter().enumerate().skip(1) {
                if q.hi.z <= p.lo.z + EPS {
                    break; // sorted by farthest z: no later Q reaches P's depths
                }
                let disjoint = p.hi.x <= q.lo.x + EPS
                    || q.hi.x <= p.lo.x + EPS
                    || p.hi.y <= q.lo.y + EPS
                    || q.hi.y <= p.lo.y + EPS;
                if disjoint || p.behind(q) || q.in_front(p) || !projections_overlap(p, q) {
                    continue;
                }
                action = if q.behind(p) || p.in_front(q) {
                    if q.marked {
                        Action::Split { at: k, cyclic: true }
                    } else {
                        Action::Move(k)
                    }
                } else {
                    Action::Split { at: k, cyclic: false }
                };
                break;
            }
        }
        match action {
            Action::Paint => out.push(list.pop_front().expect("not empty").piece),
            Action::Move(k) => {
                let mut q = list.remove(k).expect("in range");
                q.marked = true;
                list.push_front(q);
            }
            Action::Split { at, cyclic } => {
                // P by Q's plane where it crosses, else Q by P's.
                let (cut, by) = if list[0].crosses(&list[at]) { (0, at) } else { (at, 0) };
                if !list[cut].crosses(&list[by]) {
                    // Touching within rounding: paint P as it is.
                    out.push(list.pop_front().expect("not empty").piece);
                    continue;
                }
                let plane = list[by].plane;
                let piece = list.remove(cut).expect("in range").piece;
                let distance =
                    |v: &crate::software::clip::Vertex| plane.truncate().dot(v.clip.truncate()) + plane.w * v.clip.w;
                let (a, b) = split(&piece.polygon, distance);
                splits.splits += 1;
                splits.cyclic += usize::from(cyclic);
                for part in [a, b].into_iter().filter(|p| p.len() >= 3) {
                    let poly = Poly::new(Piece { polygon: part, ..piece.clone() });
                    let at = list.partition_point(|x| x.hi.z > poly.hi.z);
                    list.insert(at, poly);
                }
            }
        }
    }
    (out, splits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::software::clip::Vertex;
    use crate::software::raster::Viewport;
    use crate::software::visibility::{draw, zbuffer, Test};
    use glam::DVec4;

    /// Three bars in a pinwheel, each tilted in depth along its length, so
    /// that each lies over the next where they cross: the classic cyclic
    /// overlap no order of the three can paint.
    fn pinwheel() -> Vec<Piece> {
        (0..3)
            .map(|k| {
                let (s, c) = (k as f64 * 2.0 * std::f64::consts::PI / 3.0).sin_cos();
                let at = |x: f64, y: f64| {
                    let y = y + 0.3;
                    let clip = DVec4::new(c * x - s * y, s * x + c * y, 0.5 + 0.2 * x, 1.0);
                    Vertex { clip, world: clip.truncate(), bary: DVec3::ONE / 3.0 }
                };
                Piece { triangle: k, front: true, polygon: vec![at(-0.9, -0.12), at(0.9, -0.12), at(0.9, 0.12)] }
            })
            .collect()
    }

    #[test]
    fn a_cyclic_overlap_is_split_and_then_painted_as_the_zbuffer_sees_it() {
        let viewport = Viewport { width: 64, height: 64 };
        let (sorted, splits) = sort(pinwheel());
        println!("{} pieces after {} splits, {} of them cyclic", sorted.len(), splits.splits, splits.cyclic);
        // The bars' planes cut each other: the plane tests order no pair,
        // and each cycle is broken by a split at once, unmarked.
        assert!(splits.splits >= 1, "{splits:?}");
        let order: Vec<usize> = (0..sorted.len()).collect();
        let painted = draw(&sorted, &order, viewport, Test::Over, &|_, _| true);
        let z = zbuffer(&pinwheel(), viewport, &|_, _| true);
        let seen = |v: &[Option<super::super::Fragment>]| v.iter().map(|f| f.map(|f| f.triangle)).collect::<Vec<_>>();
        let (a, b) = (seen(&painted), seen(&z));
        let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
        assert!(b.iter().filter(|t| t.is_some()).count() > 300);
        assert_eq!(differ, 0);
        // Without the split, some order of the three is wrong somewhere.
        let unsplit = draw(&pinwheel(), &[0, 1, 2], viewport, Test::Over, &|_, _| true);
        assert!(seen(&unsplit).iter().zip(&b).any(|(x, y)| x != y));
    }
}
