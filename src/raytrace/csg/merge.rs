//! One-dimensional CSG (lecture section 61): the set operations on two
//! sorted lists of disjoint intervals, by one sweep over both lists'
//! endpoints in t order, tracking whether the ray is inside each operand;
//! an endpoint is kept where the combined predicate changes. The endpoints
//! that a difference takes from its subtrahend are flipped (their surface
//! bounds the result from the other side). Empty intervals are dropped and
//! touching ones joined, so coincident faces leave no sliver (the
//! regularised operations of section 34, along the ray).
//!
//! Length bound: a convex leaf gives at most one interval, and a union,
//! intersection or difference of lists of a and b intervals has at most
//! a + b, so a solid of k leaves never holds more than k intervals (2k
//! endpoints) in any list: `MAX_PRIMITIVES` bounds both.
//!
//! Oracle: the analytic answers of tests/raytrace_prims.rs, and the unit
//! tests below.

use super::primitive::Endpoint;
use crate::scene::csg::Op;

impl Op {
    fn inside(self, a: bool, b: bool) -> bool {
        match self {
            Op::Union => a || b,
            Op::Intersection => a && b,
            Op::Difference => a && !b,
        }
    }
}

/// `a op b`, both lists of endpoints in t order (entry, exit, entry, …).
pub fn merge(op: Op, a: &[Endpoint], b: &[Endpoint]) -> Vec<Endpoint> {
    let mut out: Vec<Endpoint> = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    let (mut in_a, mut in_b, mut inside) = (false, false, false);
    while i < a.len() || j < b.len() {
        let from_a = j == b.len() || (i < a.len() && a[i].t <= b[j].t);
        let e = if from_a {
            in_a = !in_a;
            i += 1;
            a[i - 1]
        } else {
            in_b = !in_b;
            j += 1;
            let mut e = b[j - 1];
            e.flip ^= op == Op::Difference;
            e
        };
        let now = op.inside(in_a, in_b);
        if now == inside {
            continue;
        }
        inside = now;
        match out.last() {
            // An entry where the last interval ended joins the two; an
            // exit where the open one began empties it.
            Some(last) if last.t >= e.t => {
                out.pop();
            }
            _ => out.push(e),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn list(ts: &[f64], primitive: u32) -> Vec<Endpoint> {
        ts.iter().enumerate().map(|(k, &t)| Endpoint { t, primitive, face: k as u32 % 2, flip: false }).collect()
    }

    fn ts(l: &[Endpoint]) -> Vec<f64> {
        l.iter().map(|e| e.t).collect()
    }

    #[test]
    fn the_three_operations_on_two_overlapping_intervals() {
        let (a, b) = (list(&[1.0, 4.0], 0), list(&[2.0, 6.0], 1));
        assert_eq!(ts(&merge(Op::Union, &a, &b)), [1.0, 6.0]);
        assert_eq!(ts(&merge(Op::Intersection, &a, &b)), [2.0, 4.0]);
        let d = merge(Op::Difference, &a, &b);
        assert_eq!(ts(&d), [1.0, 2.0]);
        assert_eq!((d[1].primitive, d[1].flip), (1, true), "the exit is the subtrahend's entry, reversed");
        let d = merge(Op::Difference, &b, &a);
        assert_eq!(ts(&d), [4.0, 6.0]);
        assert_eq!((d[0].primitive, d[0].flip), (0, true), "the entry is the subtrahend's exit, reversed");
    }

    #[test]
    fn a_hole_splits_an_interval_and_touching_intervals_join() {
        let (a, b) = (list(&[0.0, 10.0], 0), list(&[3.0, 5.0], 1));
        assert_eq!(ts(&merge(Op::Difference, &a, &b)), [0.0, 3.0, 5.0, 10.0]);
        let (a, b) = (list(&[0.0, 2.0], 0), list(&[2.0, 5.0], 1));
        assert_eq!(ts(&merge(Op::Union, &a, &b)), [0.0, 5.0]);
        // Coincident faces: the difference leaves no sliver.
        let (a, b) = (list(&[0.0, 2.0], 0), list(&[0.0, 2.0], 1));
        assert!(merge(Op::Difference, &a, &b).is_empty());
        assert!(merge(Op::Intersection, &list(&[0.0, 1.0], 0), &list(&[1.0, 2.0], 1)).is_empty());
    }
}
