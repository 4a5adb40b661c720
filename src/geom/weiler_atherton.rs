//! Weiler–Atherton polygon Booleans (lecture section 20): union,
//! intersection and difference of polygons made of several closed contours
//! (holes, disconnected pieces).
//!
//! Orientation: the lecture keeps the interior on the **right** of each
//! contour. Here, in a y-up frame, the interior is on the **left**: outer
//! contours counter-clockwise, holes clockwise, so that the shoelace formula
//! gives the area with holes subtracted. That is the lecture's convention
//! mirrored (read "left" for its "right", or flip y as on a y-down screen);
//! nothing else changes. Input contours may come in either orientation: they
//! are oriented by nesting (a contour inside an odd number of the polygon's
//! other contours is a hole); output contours follow the convention.
//!
//! The algorithm, as the slides: (1) one directed graph of both boundaries;
//! (2) every edge split at every crossing with the other polygon's edges, the
//! crossing a vertex of both; (3) each piece marked by whether it runs inside
//! the other polygon (a point-in-polygon test of its midpoint, so a contour
//! without crossings is classified whole); (4) walks along kept pieces from
//! unvisited ones until back at the start: at a crossing the walk switches
//! to the other polygon's outgoing piece that runs into this polygon's
//! interior, and in general position it is the only kept piece leaving that
//! vertex. The intersection keeps the pieces of each polygon inside the
//! other. The complement reverses every contour and flips "inside"; union is
//! the complement of the intersection of complements, difference A − B is
//! A ∩ complement(B), as the lecture builds them.
//!
//! Degenerate cases (a vertex on the other polygon's edge, shared vertices,
//! collinear overlapping edges): B is moved by the fixed vector
//! ε·(1, √2), ε = 2⁻³² times the largest coordinate magnitude (at least 1),
//! which puts every such case in general position unless it is itself
//! ε-close to a degeneracy. The result is that of the moved B (B's own
//! vertices are output where they were given; crossings are those of the
//! moved B), so areas are off by at most about ε times the perimeters.
//! Polygons that only touch stay separate: the union of two squares sharing
//! an edge is two contours (or one with a slit ε wide), with the right
//! area. Refused, with an error: a contour with under three vertices, a
//! non-finite coordinate or zero area; a polygon whose own contours cross;
//! a configuration the perturbation left degenerate (a predicate exactly 0,
//! or a walk that finds no single way on).
//!
//! Oracle: the tests below: areas against the shoelace formula of the
//! expected result on hand-made cases (overlapping squares, a square with a
//! hole minus another, disjoint, nested, shared edges, stars); random
//! polygons with holes: inclusion–exclusion of areas and Monte Carlo points
//! (in the result, with winding number 1, iff the Boolean of their
//! membership in A and B).

use super::polygon::area;
use glam::DVec2;

/// Which Boolean.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Operation {
    Union,
    Intersection,
    /// A − B.
    Difference,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BooleanError {
    #[error(
        "polygon {polygon}, contour {contour}: {reason}; give every contour at least three finite vertices \
         enclosing a non-zero area"
    )]
    BadContour { polygon: char, contour: usize, reason: &'static str },
    #[error(
        "polygon {polygon}: contours {first} and {second} cross each other; split it so that its boundary \
         curves do not cross"
    )]
    SelfCrossing { polygon: char, first: usize, second: usize },
    #[error(
        "the two boundaries meet degenerately near {near} even after the perturbation; move one polygon by a \
         small amount"
    )]
    Degenerate { near: DVec2 },
}

/// The Boolean `op` of polygons `a` and `b`, each a set of closed contours
/// (last vertex joined to the first) under the parity rule; the result's
/// contours have the interior on their left.
pub fn boolean<C: AsRef<[DVec2]>>(a: &[C], b: &[C], op: Operation) -> Result<Vec<Vec<DVec2>>, BooleanError> {
    let a = oriented(a, 'A')?;
    let b_given = oriented(b, 'B')?;
    let scale = a.iter().chain(&b_given).flatten().fold(1.0f64, |m, p| m.max(p.abs().max_element()));
    let shift = DVec2::new(1.0, std::f64::consts::SQRT_2) * (scale * 2f64.powi(-32));
    let b: Vec<Vec<DVec2>> = b_given.iter().map(|c| c.iter().map(|p| *p + shift).collect()).collect();

    let mut graph = Graph::default();
    let edges_a = graph.add_polygon(&a, DVec2::ZERO);
    let edges_b = graph.add_polygon(&b, shift);
    let (splits_a, splits_b) = graph.split(&edges_a, &edges_b)?;

    // (complement A, complement B): the operands of one intersection.
    let (ca, cb) = match op {
        Operation::Intersection => (false, false),
        Operation::Union => (true, true),
        Operation::Difference => (false, true),
    };
    let mut kept = Vec::new();
    graph.keep(&edges_a, &splits_a, ca, &b, cb, &mut kept);
    graph.keep(&edges_b, &splits_b, cb, &a, ca, &mut kept);
    let mut contours = graph.walk(&kept)?;
    if op == Operation::Union {
        contours.iter_mut().for_each(|c| c.reverse());
    }
    Ok(contours)
}

/// Parity point-in-polygon.
pub fn contains<C: AsRef<[DVec2]>>(polygon: &[C], p: DVec2) -> bool {
    let mut inside = false;
    for c in polygon {
        let c = c.as_ref();
        for i in 0..c.len() {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            if (a.y <= p.y) != (b.y <= p.y) && a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) > p.x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The contours checked and oriented by nesting: counter-clockwise when
/// inside an even number of the others.
fn oriented<C: AsRef<[DVec2]>>(polygon: &[C], name: char) -> Result<Vec<Vec<DVec2>>, BooleanError> {
    let bad = |contour, reason| Err(BooleanError::BadContour { polygon: name, contour, reason });
    let contours: Vec<Vec<DVec2>> = polygon.iter().map(|c| c.as_ref().to_vec()).collect();
    for (i, c) in contours.iter().enumerate() {
        if c.len() < 3 {
            return bad(i, "fewer than three vertices");
        }
        if !c.iter().all(|p| p.is_finite()) {
            return bad(i, "a non-finite coordinate");
        }
        if area(c) == 0.0 {
            return bad(i, "zero area");
        }
    }
    let edges: Vec<(usize, DVec2, DVec2)> = contours
        .iter()
        .enumerate()
        .flat_map(|(i, c)| (0..c.len()).map(move |k| (i, c[k], c[(k + 1) % c.len()])))
        .collect();
    for (n, e) in edges.iter().enumerate() {
        for f in &edges[n + 1..] {
            if let Crossing::Proper(..) = crossing(e.1, e.2, f.1, f.2) {
                return Err(BooleanError::SelfCrossing { polygon: name, first: e.0, second: f.0 });
            }
        }
    }
    Ok(contours
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let depth = contours.iter().enumerate().filter(|&(j, d)| j != i && contains(&[d], c[0])).count();
            let mut c = c.clone();
            if (area(&c) > 0.0) != (depth % 2 == 0) {
                c.reverse();
            }
            c
        })
        .collect())
}

enum Crossing {
    None,
    /// Parameters along the first and the second segment, both in (0, 1).
    Proper(f64, f64),
    Degenerate,
}

fn crossing(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> Crossing {
    let (da, db) = (a1 - a0, b1 - b0);
    let (d1, d2) = (db.perp_dot(a0 - b0), db.perp_dot(a1 - b0));
    let (d3, d4) = (da.perp_dot(b0 - a0), da.perp_dot(b1 - a0));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        Crossing::Proper(d1 / (d1 - d2), d3 / (d3 - d4))
    } else if d1 * d2 <= 0.0 && d3 * d4 <= 0.0 {
        Crossing::Degenerate
    } else {
        Crossing::None
    }
}

/// Vertices of both boundaries and their crossings: where each is (the
/// moved geometry) and what is output.
#[derive(Default)]
struct Graph {
    at: Vec<DVec2>,
    output: Vec<DVec2>,
}

/// An edge between two vertex indices.
type Edge = (usize, usize);

/// Per edge, the crossing vertices in order along it.
type Splits = Vec<Vec<usize>>;

impl Graph {
    fn vertex(&mut self, at: DVec2, output: DVec2) -> usize {
        self.at.push(at);
        self.output.push(output);
        self.at.len() - 1
    }

    /// Add a polygon's vertices (output at `at − shift`); its edges.
    fn add_polygon(&mut self, polygon: &[Vec<DVec2>], shift: DVec2) -> Vec<Edge> {
        let mut edges = Vec::new();
        for c in polygon {
            let first = self.at.len();
            for p in c {
                self.vertex(*p, *p - shift);
            }
            edges.extend((0..c.len()).map(|k| (first + k, first + (k + 1) % c.len())));
        }
        edges
    }

    /// Every crossing of an edge of `a` with one of `b`, as a new vertex;
    /// per edge, its crossings in order along it.
    fn split(&mut self, a: &[Edge], b: &[Edge]) -> Result<(Splits, Splits), BooleanError> {
        let mut on_a: Vec<Vec<(f64, usize)>> = vec![Vec::new(); a.len()];
        let mut on_b: Vec<Vec<(f64, usize)>> = vec![Vec::new(); b.len()];
        for (i, &(a0, a1)) in a.iter().enumerate() {
            for (j, &(b0, b1)) in b.iter().enumerate() {
                let (p0, p1) = (self.at[a0], self.at[a1]);
                match crossing(p0, p1, self.at[b0], self.at[b1]) {
                    Crossing::None => {}
                    Crossing::Degenerate => return Err(BooleanError::Degenerate { near: p0 }),
                    Crossing::Proper(s, t) => {
                        let p = p0 + (p1 - p0) * s;
                        let v = self.vertex(p, p);
                        on_a[i].push((s, v));
                        on_b[j].push((t, v));
                    }
                }
            }
        }
        let sorted = |lists: Vec<Vec<(f64, usize)>>| {
            lists
                .into_iter()
                .map(|mut l| {
                    l.sort_by(|x, y| x.0.total_cmp(&y.0));
                    l.into_iter().map(|(_, v)| v).collect()
                })
                .collect()
        };
        Ok((sorted(on_a), sorted(on_b)))
    }

    /// Push the pieces of `edges` (split at `splits`) that run inside the
    /// other operand, each reversed when this operand is complemented.
    fn keep(
        &self,
        edges: &[Edge],
        splits: &[Vec<usize>],
        complement: bool,
        other: &[Vec<DVec2>],
        other_complement: bool,
        kept: &mut Vec<Edge>,
    ) {
        for (&(start, end), crossings) in edges.iter().zip(splits) {
            let mut points = vec![start];
            points.extend(crossings);
            points.push(end);
            for w in points.windows(2) {
                let mid = 0.5 * (self.at[w[0]] + self.at[w[1]]);
                if contains(other, mid) != other_complement {
                    kept.push(if complement { (w[1], w[0]) } else { (w[0], w[1]) });
                }
            }
        }
    }

    /// Follow the kept pieces into closed contours.
    fn walk(&self, kept: &[Edge]) -> Result<Vec<Vec<DVec2>>, BooleanError> {
        let mut leaving: Vec<Vec<usize>> = vec![Vec::new(); self.at.len()];
        for (e, &(from, _)) in kept.iter().enumerate() {
            leaving[from].push(e);
        }
        if let Some(v) = leaving.iter().position(|l| l.len() > 1) {
            return Err(BooleanError::Degenerate { near: self.output[v] });
        }
        let mut visited = vec![false; kept.len()];
        let mut contours = Vec::new();
        for first in 0..kept.len() {
            if visited[first] {
                continue;
            }
            let mut contour = Vec::new();
            let mut e = first;
            loop {
                visited[e] = true;
                let (from, to) = kept[e];
                contour.push(self.output[from]);
                if to == kept[first].0 {
                    break;
                }
                match leaving[to].first() {
                    Some(&next) if !visited[next] => e = next,
                    _ => return Err(BooleanError::Degenerate { near: self.output[to] }),
                }
            }
            contours.push(contour);
        }
        Ok(contours)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_random::Lcg;
    use Operation::*;

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<DVec2> {
        vec![DVec2::new(x0, y0), DVec2::new(x1, y0), DVec2::new(x1, y1), DVec2::new(x0, y1)]
    }

    fn total_area(polygon: &[Vec<DVec2>]) -> f64 {
        polygon.iter().map(|c| area(c)).sum()
    }

    /// The winding number of the contours about `p`.
    fn winding(polygon: &[Vec<DVec2>], p: DVec2) -> i32 {
        let mut w = 0;
        for c in polygon {
            for i in 0..c.len() {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                let side = (b - a).perp_dot(p - a);
                if a.y <= p.y && b.y > p.y && side > 0.0 {
                    w += 1;
                } else if a.y > p.y && b.y <= p.y && side < 0.0 {
                    w -= 1;
                }
            }
        }
        w
    }

    fn check_area(a: &[Vec<DVec2>], b: &[Vec<DVec2>], op: Operation, want: f64, contours: usize) {
        let got = boolean(a, b, op).unwrap();
        assert!((total_area(&got) - want).abs() < 1e-6, "{op:?}: area {} want {want}", total_area(&got));
        assert_eq!(got.len(), contours, "{op:?}: {got:?}");
    }

    #[test]
    fn overlapping_squares() {
        let (a, b) = ([rect(0.0, 0.0, 2.0, 2.0)], [rect(1.0, 1.0, 3.0, 3.0)]);
        check_area(&a, &b, Intersection, 1.0, 1);
        check_area(&a, &b, Union, 7.0, 1);
        check_area(&a, &b, Difference, 3.0, 1);
        check_area(&b, &a, Difference, 3.0, 1);
        // Given clockwise, the same.
        let cw = [rect(1.0, 1.0, 3.0, 3.0).into_iter().rev().collect::<Vec<_>>()];
        check_area(&a, &cw, Union, 7.0, 1);
    }

    #[test]
    fn a_square_with_a_hole_minus_another() {
        // [0,4]² less [1,3]²: area 12. B = [2,5] × [−1,5] covers its right
        // half: A ∩ B = [2,4]×[0,4] less [2,3]×[1,3] = 8 − 2.
        let a = [rect(0.0, 0.0, 4.0, 4.0), rect(1.0, 1.0, 3.0, 3.0)];
        let b = [rect(2.0, -1.0, 5.0, 5.0)];
        check_area(&a, &b, Intersection, 6.0, 1);
        check_area(&a, &b, Difference, 6.0, 1);
        check_area(&a, &b, Union, 12.0 + 18.0 - 6.0, 2);
        // A hole cut by a smaller square inside it: the hole grows.
        let c = [rect(0.5, 0.5, 2.0, 2.0)];
        check_area(&a, &c, Difference, 12.0 - (2.25 - 1.0), 2);
    }

    #[test]
    fn disjoint_and_nested() {
        let (a, far) = ([rect(0.0, 0.0, 1.0, 1.0)], [rect(2.0, 0.0, 3.0, 1.0)]);
        check_area(&a, &far, Intersection, 0.0, 0);
        check_area(&a, &far, Union, 2.0, 2);
        check_area(&a, &far, Difference, 1.0, 1);
        let (big, small) = ([rect(0.0, 0.0, 4.0, 4.0)], [rect(1.0, 1.0, 2.0, 2.0)]);
        check_area(&big, &small, Intersection, 1.0, 1);
        check_area(&big, &small, Union, 16.0, 1);
        check_area(&big, &small, Difference, 15.0, 2);
        check_area(&small, &big, Difference, 0.0, 0);
        // The hole of A − B is clockwise: winding 0 inside it.
        let d = boolean(&big, &small, Difference).unwrap();
        assert_eq!(winding(&d, DVec2::splat(1.5)), 0);
        assert_eq!(winding(&d, DVec2::splat(3.0)), 1);
    }

    #[test]
    fn shared_edges_and_vertices_are_resolved_by_the_perturbation() {
        // Sharing an edge, and overlapping collinear edges.
        let a = [rect(0.0, 0.0, 1.0, 1.0)];
        for (b, inter) in
            [(rect(1.0, 0.0, 2.0, 1.0), 0.0), (rect(0.5, 0.0, 1.5, 1.0), 0.5), (rect(0.0, 0.0, 1.0, 1.0), 1.0)]
        {
            let b = [b];
            let ab = area(&b[0]);
            for (op, want) in [(Intersection, inter), (Union, 1.0 + ab - inter), (Difference, 1.0 - inter)] {
                let got = total_area(&boolean(&a, &b, op).unwrap());
                assert!((got - want).abs() < 1e-8, "{op:?} {b:?}: {got} want {want}");
            }
        }
        // A vertex of B on an edge of A (a triangle's apex touching).
        let tri = [vec![DVec2::new(0.5, 1.0), DVec2::new(1.0, 2.0), DVec2::new(0.0, 2.0)]];
        let got = total_area(&boolean(&a, &tri, Union).unwrap());
        assert!((got - 1.5).abs() < 1e-8);
    }

    #[test]
    fn stars() {
        // Two five-pointed stars (ten vertices each), one turned by 36°:
        // their union is a ten-pointed star.
        let star = |turn: f64| -> Vec<DVec2> {
            (0..10)
                .map(|k| {
                    let r = if k % 2 == 0 { 1.0 } else { 0.4 };
                    DVec2::from_angle(std::f64::consts::FRAC_PI_2 + turn + k as f64 * std::f64::consts::PI / 5.0) * r
                })
                .collect()
        };
        let (a, b) = ([star(0.0)], [star(std::f64::consts::PI / 5.0)]);
        let inter = total_area(&boolean(&a, &b, Intersection).unwrap());
        // The intersection is the decagon of the inner vertices' circle
        // cut by the star edges: check it against inclusion–exclusion.
        let union = boolean(&a, &b, Union).unwrap();
        assert_eq!(union.len(), 1);
        assert_eq!(union[0].len(), 20, "ten tips and ten notches");
        assert!((total_area(&union) - (2.0 * area(&a[0]) - inter)).abs() < 1e-9);
        let diff = boolean(&a, &b, Difference).unwrap();
        assert_eq!(diff.len(), 5, "A − B: five tips");
        assert!((total_area(&diff) - (area(&a[0]) - inter)).abs() < 1e-9);
    }

    /// A random star-shaped contour about `centre` with radii in
    /// [r0, r0 + dr], and sometimes a hole inside its kernel.
    fn random_polygon(rng: &mut Lcg) -> Vec<Vec<DVec2>> {
        let centre = DVec2::new(rng.unit() * 2.0, rng.unit() * 2.0);
        let n = 3 + rng.below(10) as usize;
        let outer: Vec<DVec2> = (0..n)
            .map(|k| {
                let angle = (k as f64 + 0.7 * rng.unit()) * std::f64::consts::TAU / n as f64;
                centre + DVec2::from_angle(angle) * (1.0 + 1.5 * rng.unit())
            })
            .collect();
        let mut polygon = vec![outer];
        if n >= 5 && rng.below(2) == 0 {
            // Inside the disc of radius 1 · cos(π·1.7/n) ⊂ the kernel.
            let r = 0.6 * (std::f64::consts::PI * 1.7 / n as f64).cos();
            let m = 3 + rng.below(4) as usize;
            let hole =
                (0..m).map(|k| centre + DVec2::from_angle(k as f64 * std::f64::consts::TAU / m as f64) * r).collect();
            polygon.push(hole);
        }
        polygon
    }

    #[test]
    fn random_polygons_satisfy_inclusion_exclusion_and_point_membership() {
        let mut rng = Lcg(20);
        let (mut points, mut overlapping) = (0, 0);
        for case in 0..200 {
            let (a, b) = (random_polygon(&mut rng), random_polygon(&mut rng));
            let (area_a, area_b) = (total_area(&oriented(&a, 'A').unwrap()), total_area(&oriented(&b, 'B').unwrap()));
            let results: Vec<(Operation, Vec<Vec<DVec2>>)> =
                [Union, Intersection, Difference].map(|op| (op, boolean(&a, &b, op).unwrap())).into();
            let inter = total_area(&results[1].1);
            overlapping += usize::from(inter > 1e-3 && inter < area_a.min(area_b) - 1e-3);
            assert!((total_area(&results[0].1) - (area_a + area_b - inter)).abs() < 1e-8, "case {case}: union area");
            assert!((total_area(&results[2].1) - (area_a - inter)).abs() < 1e-8, "case {case}: difference area");
            for _ in 0..200 {
                let p = DVec2::new(rng.unit() * 6.0 - 2.0, rng.unit() * 6.0 - 2.0);
                let (in_a, in_b) = (contains(&a, p), contains(&b, p));
                for (op, result) in &results {
                    let want = match op {
                        Union => in_a || in_b,
                        Intersection => in_a && in_b,
                        Difference => in_a && !in_b,
                    };
                    assert_eq!(winding(result, p), i32::from(want), "case {case}: {op:?} at {p}");
                }
                points += 1;
            }
        }
        assert_eq!(points, 200 * 200);
        assert!(overlapping > 100, "only {overlapping} cases where the boundaries cross");
    }

    #[test]
    fn bad_input_is_refused_with_the_contour_named() {
        let a = [rect(0.0, 0.0, 1.0, 1.0)];
        let two = [vec![DVec2::ZERO, DVec2::ONE]];
        assert!(matches!(boolean(&a, &two, Union), Err(BooleanError::BadContour { polygon: 'B', contour: 0, .. })));
        let nan = [vec![DVec2::ZERO, DVec2::X, DVec2::new(f64::NAN, 1.0)]];
        assert!(matches!(boolean(&nan, &a, Union), Err(BooleanError::BadContour { polygon: 'A', .. })));
        let bow_tie = [vec![DVec2::ZERO, DVec2::new(2.0, 2.0), DVec2::new(2.0, 0.0), DVec2::new(0.0, 1.0)]];
        let err = boolean(&a, &bow_tie, Intersection).unwrap_err();
        assert!(matches!(err, BooleanError::SelfCrossing { polygon: 'B', .. }), "{err}");
        assert!(err.to_string().contains("polygon B"));
    }
}
