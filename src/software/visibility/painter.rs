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
    /// Moved to the head of the list, to be painted before `cause` (an id).
    marked: bool,
    id: usize,
    cause: Option<usize>,
}

impl Poly {
    fn new(piece: Piece, id: usize) -> Poly {
        let ndc: Vec<DVec3> = piece.polygon.iter().map(|v| v.clip.truncate() / v.clip.w).collect();
        // Newell's normal of the polygon.
        let n: DVec3 = (1..ndc.len() - 1).map(|i| (ndc[i] - ndc[0]).cross(ndc[i + 1] - ndc[0])).sum();
        let n = if n.z > 0.0 { -n.normalize() } else { n.normalize() };
        let plane = n.extend(-n.dot(ndc[0]));
        let lo = ndc.iter().fold(DVec3::MAX, |a, b| a.min(*b));
        let hi = ndc.iter().fold(DVec3::MIN, |a, b| a.max(*b));
        Poly { piece, ndc, plane, lo, hi, marked: false, id, cause: None }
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

/// The plane (NDC, (n, d)) to split a cyclic overlap by, and which piece
/// to split: the first piece of the cycle that crosses another's plane,
/// the pair at hand first. The cycle is P, the piece P was moved to be
/// painted before, that piece's own cause, and so on back to Q. Where no
/// piece of the cycle crosses another's plane (flat sticks can be so
/// placed), P is halved across its longest image extent by a plane along
/// the view direction: the halves overlap fewer of the others, and
/// repeated halving ends the cycle.
fn cyclic_cut(list: &VecDeque<Poly>, q: usize) -> (usize, DVec4) {
    let mut cycle = vec![0, q];
    let mut at = list[0].cause;
    while let Some(id) = at {
        match list.iter().position(|x| x.id == id) {
            Some(k) if !cycle.contains(&k) => {
                cycle.push(k);
                at = list[k].cause;
            }
            _ => break,
        }
    }
    for &cut in &cycle {
        if let Some(&by) = cycle.iter().find(|&&by| by != cut && list[cut].crosses(&list[by])) {
            return (cut, list[by].plane);
        }
    }
    let p = &list[0];
    let extent = (p.hi - p.lo).truncate();
    let n = if extent.x >= extent.y { DVec3::X } else { DVec3::Y };
    (0, n.extend(-n.dot((p.lo + p.hi) / 2.0)))
}

/// Insert a new (unmarked) piece before the first unmarked one whose
/// farthest z is no farther: the unmarked pieces stay sorted by their
/// farthest z, which the scan's early stop relies on.
fn insert_sorted(list: &mut VecDeque<Poly>, poly: Poly) {
    let at = list.iter().position(|x| !x.marked && x.hi.z <= poly.hi.z).unwrap_or(list.len());
    list.insert(at, poly);
}

/// The pieces in painting order (farthest first), split where the tests
/// ask, and how many splits that took.
pub fn sort(pieces: Vec<Piece>) -> (Vec<Piece>, Splits) {
    let mut list: Vec<Poly> = pieces.into_iter().enumerate().map(|(i, p)| Poly::new(p, i)).collect();
    let mut next_id = list.len();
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
                    // The unmarked pieces are sorted by farthest z: no later
                    // one reaches P's depths. Marked ones were moved out of
                    // that order, to the head.
                    if q.marked {
                        continue;
                    }
                    break;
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
                q.cause = Some(list[0].id);
                list.push_front(q);
            }
            Action::Split { at, cyclic } => {
                // P by Q's plane where it crosses, else Q by P's; in a
                // cycle whose pair at hand is consistent, by `cyclic_cut`.
                let (cut, plane) = if list[0].crosses(&list[at]) {
                    (0, list[at].plane)
                } else if list[at].crosses(&list[0]) {
                    (at, list[0].plane)
                } else if cyclic {
                    cyclic_cut(&list, at)
                } else {
                    // Touching within rounding: paint P as it is.
                    out.push(list.pop_front().expect("not empty").piece);
                    continue;
                };
                let piece = list.remove(cut).expect("in range").piece;
                let distance =
                    |v: &crate::software::clip::Vertex| plane.truncate().dot(v.clip.truncate()) + plane.w * v.clip.w;
                let (a, b) = split(&piece.polygon, distance);
                splits.splits += 1;
                splits.cyclic += usize::from(cyclic);
                for part in [a, b].into_iter().filter(|p| p.len() >= 3) {
                    insert_sorted(&mut list, Poly::new(Piece { polygon: part, ..piece.clone() }, next_id));
                    next_id += 1;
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

    /// Three flat sticks along the sides of a triangle, past its corners,
    /// each over the next where they overlap (stick k runs from corner k
    /// to corner k + 1 with depth a + b u + t v, u along it, v toward the
    /// triangle's centre): a cycle of pieces that do not intersect.
    fn sticks(depths: [[f64; 3]; 3]) -> Vec<Piece> {
        let corner = |k: usize| {
            let a = std::f64::consts::FRAC_PI_2 + k as f64 * 2.0 * std::f64::consts::PI / 3.0;
            DVec2::new(a.cos(), a.sin()) * 0.6
        };
        (0..3)
            .map(|k| {
                let (p0, p1) = (corner(k), corner((k + 1) % 3));
                let d = (p1 - p0).normalize();
                let c = (p0 + p1) / 2.0;
                let n = if d.perp().dot(-c) < 0.0 { -d.perp() } else { d.perp() };
                let length = (p1 - p0).length() / 2.0 + 0.25;
                let [a, b, t] = depths[k];
                let at = |u: f64, v: f64| {
                    let q = c + d * u + n * v;
                    let clip = DVec4::new(q.x, q.y, a + b * u + t * v, 1.0);
                    Vertex { clip, world: clip.truncate(), bary: DVec3::ONE / 3.0 }
                };
                let polygon = vec![at(-length, -0.06), at(length, -0.06), at(length, 0.06), at(-length, 0.06)];
                // Counter-clockwise in the image either way: the fan is what is drawn.
                Piece { triangle: k, front: true, polygon }
            })
            .collect()
    }

    #[test]
    fn a_cycle_of_three_sticks_is_split_and_painted_as_the_zbuffer_sees_it() {
        let viewport = Viewport { width: 96, height: 96 };
        // Found by a random search as cycles the sort painted wrong (13, 9
        // and 29 pixels) before Moves kept the list's order (the early stop
        // skipped pieces a Move had put out of order) and a cycle met at a
        // consistent pair was split instead of painted.
        for depths in [
            [[0.538, 0.1397, -0.101], [0.3703, 0.02825, 1.1415], [0.4463, -0.0234, 1.8426]],
            [[0.6491, 0.06668, 1.5528], [0.3164, -0.1676, 1.0624], [0.3565, 0.36, 0.3975]],
            [[0.377, -0.0202, 1.7555], [0.561, 0.1685, 1.6137], [0.6888, 0.2211, 0.677]],
        ] {
            let (sorted, splits) = sort(sticks(depths));
            let order: Vec<usize> = (0..sorted.len()).collect();
            let painted = draw(&sorted, &order, viewport, Test::Over, &|_, _| true);
            let z = zbuffer(&sticks(depths), viewport, &|_, _| true);
            let seen =
                |v: &[Option<super::super::Fragment>]| v.iter().map(|f| f.map(|f| f.triangle)).collect::<Vec<_>>();
            let (a, b) = (seen(&painted), seen(&z));
            let differ = a.iter().zip(&b).filter(|(x, y)| x != y).count();
            println!("{} pieces after {splits:?}; {differ} pixels differ from the z-buffer", sorted.len());
            assert!(b.iter().filter(|t| t.is_some()).count() > 300);
            assert_eq!(differ, 0, "{depths:?}");
            assert!(splits.cyclic >= 1, "{splits:?}");
            // A cycle: no order of the three whole sticks is right.
            for order in [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]] {
                let whole = draw(&sticks(depths), &order, viewport, Test::Over, &|_, _| true);
                assert!(seen(&whole).iter().zip(&b).any(|(x, y)| x != y), "{order:?} paints {depths:?}");
            }
        }
    }
}
