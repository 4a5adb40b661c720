//! Polygon scan fill with an active-edge table and the pixel-ownership rule
//! (lecture section 16), for any polygon given as closed contours (simple or
//! self-intersecting, with holes or several pieces) under the parity rule,
//! with float vertices (integer ones converted exactly).
//!
//! Convention: y up, pixel (x, y) has its centre at the integer point
//! (x, y), as Bresenham's endpoints. Each contour is closed (its last vertex
//! joins its first); orientation does not matter under parity.
//!
//! The algorithm, as the slides: edges from consecutive vertices, the
//! closing one included, horizontal ones dropped; each oriented upwards and
//! half-open, covering the scan lines y_first ≤ y < y_second; edges sorted by
//! their first scan line; per scan line the active edges' crossings are
//! sorted and each pair fills the pixels x_L ≤ x < x_R. Each crossing is
//! evaluated directly, x₀ + (y − y₀)(x₁ − x₀)/(y₁ − y₀), rather than by
//! adding the slope per line, so that a centre exactly on an edge is judged
//! exactly for integer or dyadic vertices.
//!
//! The ownership this gives: a pixel belongs iff the point (x + ε, y + δ),
//! δ ≪ ε both infinitesimal, is inside: a centre on the boundary belongs iff
//! the points just to its right are interior, and on a horizontal edge
//! running to its right iff the points just above are. That is the digest's
//! "left/bottom-inclusive" rule in this y-up frame; the slide's wording
//! ("the region immediately below") is the same rule read in a y-down raster
//! frame, where it is top-left. Polygons sharing edges therefore colour
//! every pixel once.
//!
//! Vertices must be finite: every scan line between them is visited, so a
//! caller clips to its raster first.
//!
//! Oracle: the tests below: every pixel centre filled iff the perturbed
//! point is inside by a brute-force parity count with an exact orientation
//! predicate (random polygons with integer, dyadic and arbitrary vertices,
//! several contours, self-intersections); a triangulated polygon's triangles
//! filled one by one cover each of its pixels exactly once.

use glam::{DVec2, IVec2};
use std::ops::Range;

/// A non-horizontal edge oriented upwards, on the scan lines `lines`.
struct Edge {
    lo: DVec2,
    hi: DVec2,
    lines: Range<i32>,
}

impl Edge {
    fn x_at(&self, y: f64) -> f64 {
        self.lo.x + ((y - self.lo.y) * (self.hi.x - self.lo.x)) / (self.hi.y - self.lo.y)
    }
}

/// The contours' non-horizontal edges covering at least one scan line,
/// sorted by their first.
fn edge_table<C: AsRef<[DVec2]>>(contours: &[C]) -> Vec<Edge> {
    let mut edges = Vec::new();
    for contour in contours {
        let c = contour.as_ref();
        for i in 0..c.len() {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            if a.y == b.y {
                continue;
            }
            let (lo, hi) = if a.y < b.y { (a, b) } else { (b, a) };
            let lines = lo.y.ceil() as i32..hi.y.ceil() as i32;
            if !lines.is_empty() {
                edges.push(Edge { lo, hi, lines });
            }
        }
    }
    edges.sort_by_key(|e| e.lines.start);
    edges
}

/// Call `span(y, x_L..x_R)` for every non-empty run of filled pixels, scan
/// lines upwards, runs left to right.
pub fn spans<C: AsRef<[DVec2]>>(contours: &[C], mut span: impl FnMut(i32, Range<i32>)) {
    let edges = edge_table(contours);
    let Some(bottom) = edges.first().map(|e| e.lines.start) else { return };
    let top = edges.iter().map(|e| e.lines.end).max().unwrap_or(bottom);
    let mut next = 0;
    let mut active: Vec<&Edge> = Vec::new();
    let mut xs = Vec::new();
    for y in bottom..top {
        active.retain(|e| e.lines.end > y);
        while next < edges.len() && edges[next].lines.start == y {
            active.push(&edges[next]);
            next += 1;
        }
        xs.clear();
        xs.extend(active.iter().map(|e| e.x_at(f64::from(y))));
        xs.sort_by(f64::total_cmp);
        for pair in xs.chunks_exact(2) {
            let run = pair[0].ceil() as i32..pair[1].ceil() as i32;
            if !run.is_empty() {
                span(y, run);
            }
        }
    }
}

/// Plot every pixel the polygon owns.
pub fn fill<C: AsRef<[DVec2]>>(contours: &[C], mut plot: impl FnMut(IVec2)) {
    spans(contours, |y, run| run.for_each(|x| plot(IVec2::new(x, y))));
}

/// The pixels of `fill`.
pub fn pixels<C: AsRef<[DVec2]>>(contours: &[C]) -> Vec<IVec2> {
    let mut out = Vec::new();
    fill(contours, |p| out.push(p));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_random::Lcg;
    use std::collections::{HashMap, HashSet};

    /// The brute-force ownership test: parity of the boundary crossings
    /// right of (x + ε, y + δ), δ ≪ ε. An edge spans the line y + δ iff
    /// exactly one end has y_end ≤ y; its crossing lies right of the point
    /// iff the centre is strictly left of the upward edge (exact for small
    /// dyadic coordinates: the products are exact).
    fn owns(contours: &[Vec<DVec2>], p: DVec2) -> bool {
        let mut inside = false;
        for c in contours {
            for i in 0..c.len() {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                if (a.y <= p.y) != (b.y <= p.y) {
                    let (lo, hi) = if a.y < b.y { (a, b) } else { (b, a) };
                    if (hi - lo).perp_dot(p - lo) > 0.0 {
                        inside = !inside;
                    }
                }
            }
        }
        inside
    }

    fn check_against_brute_force(contours: &[Vec<DVec2>], what: &str) {
        let got = pixels(contours);
        let set: HashSet<IVec2> = got.iter().copied().collect();
        assert_eq!(set.len(), got.len(), "{what}: a pixel filled twice");
        let (lo, hi) = contours
            .iter()
            .flatten()
            .fold((DVec2::INFINITY, DVec2::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        for y in lo.y.floor() as i32 - 1..=hi.y.ceil() as i32 + 1 {
            for x in lo.x.floor() as i32 - 1..=hi.x.ceil() as i32 + 1 {
                let p = IVec2::new(x, y);
                assert_eq!(set.contains(&p), owns(contours, p.as_dvec2()), "{what}: pixel {p}");
            }
        }
    }

    fn random_polygon(rng: &mut Lcg, kind: u32) -> Vec<Vec<DVec2>> {
        let contours = 1 + rng.below(3);
        (0..contours)
            .map(|_| {
                let n = 3 + rng.below(6);
                (0..n)
                    .map(|_| {
                        let mut coord = || match kind {
                            0 => rng.below(13) as f64 - 2.0,
                            1 => rng.below(97) as f64 / 8.0 - 2.0,
                            _ => rng.unit() * 12.0 - 2.0,
                        };
                        DVec2::new(coord(), coord())
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_square_is_left_and_bottom_inclusive() {
        let square = [DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(4.0, 4.0), DVec2::new(0.0, 4.0)];
        let got: HashSet<IVec2> = pixels(&[square]).into_iter().collect();
        let want: HashSet<IVec2> = (0..4).flat_map(|y| (0..4).map(move |x| IVec2::new(x, y))).collect();
        assert_eq!(got, want);
        // With a hole [1, 3]²: its left and bottom edges are the hole's,
        // so the hole takes 1 ≤ x, y < 3.
        let hole = square.map(|p| p * 0.5 + DVec2::ONE);
        let got: HashSet<IVec2> = pixels(&[square, hole]).into_iter().collect();
        let want: HashSet<IVec2> =
            want.into_iter().filter(|p| !(1..3).contains(&p.x) || !(1..3).contains(&p.y)).collect();
        assert_eq!(got, want);
    }

    #[test]
    fn every_pixel_is_filled_iff_it_is_owned() {
        let mut rng = Lcg(16);
        for case in 0..600 {
            let kind = case % 3;
            let polygon = random_polygon(&mut rng, kind);
            check_against_brute_force(&polygon, &format!("case {case} (kind {kind}) {polygon:?}"));
        }
    }

    /// A jittered grid of quads, each split along a random diagonal, with
    /// one cell cut out as a hole: the triangles filled one by one cover
    /// each pixel of the outline-and-hole polygon exactly once.
    #[test]
    fn a_triangulated_polygon_covers_each_pixel_exactly_once() {
        let mut rng = Lcg(17);
        for case in 0..40 {
            let (w, h) = (3 + rng.below(3) as usize, 2 + rng.below(3) as usize);
            // Multiples of ¼ in [−¾, ¾] on cells of side 4: the quads stay
            // convex, and many vertices land on pixel centres.
            let mut jitter = || (rng.below(7) as f64 - 3.0) / 4.0;
            let grid: Vec<Vec<DVec2>> = (0..=h)
                .map(|j| (0..=w).map(|i| DVec2::new(4.0 * i as f64 + jitter(), 4.0 * j as f64 + jitter())).collect())
                .collect();
            let hole_cell = (1, 1);
            let mut count: HashMap<IVec2, u32> = HashMap::new();
            for j in 0..h {
                for i in 0..w {
                    if (i, j) == hole_cell {
                        continue;
                    }
                    let [a, b, c, d] = [grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]];
                    let triangles = if rng.below(2) == 0 { [[a, b, c], [a, c, d]] } else { [[a, b, d], [b, c, d]] };
                    for t in triangles {
                        fill(&[t], |p| *count.entry(p).or_default() += 1);
                    }
                }
            }
            let mut outline: Vec<DVec2> = (0..w).map(|i| grid[0][i]).collect();
            outline.extend((0..h).map(|j| grid[j][w]));
            outline.extend((1..=w).rev().map(|i| grid[h][i]));
            outline.extend((1..=h).rev().map(|j| grid[j][0]));
            let (i, j) = hole_cell;
            let hole = vec![grid[j][i], grid[j][i + 1], grid[j + 1][i + 1], grid[j + 1][i]];
            let polygon = vec![outline, hole];
            let want: HashSet<IVec2> = pixels(&polygon).into_iter().collect();
            assert!(count.values().all(|&n| n == 1), "case {case}: a pixel filled twice across a shared edge");
            assert_eq!(count.keys().copied().collect::<HashSet<_>>(), want, "case {case}: a pixel missed");
            check_against_brute_force(&polygon, &format!("grid case {case}"));
        }
    }

    /// A star-shaped polygon fanned from its centre: the same, with
    /// arbitrary float vertices and a vertex shared by every triangle.
    #[test]
    fn a_fan_covers_each_pixel_exactly_once() {
        let mut rng = Lcg(18);
        for case in 0..100 {
            let n = 4 + rng.below(12) as usize; // every sector under half a turn
            let centre = DVec2::new(rng.below(5) as f64, rng.below(5) as f64);
            let star: Vec<DVec2> = (0..n)
                .map(|k| {
                    let angle = (k as f64 + 0.8 * rng.unit()) * std::f64::consts::TAU / n as f64;
                    centre + DVec2::from_angle(angle) * (2.0 + 10.0 * rng.unit())
                })
                .collect();
            let mut count: HashMap<IVec2, u32> = HashMap::new();
            for k in 0..n {
                fill(&[[centre, star[k], star[(k + 1) % n]]], |p| *count.entry(p).or_default() += 1);
            }
            assert!(count.values().all(|&c| c == 1), "case {case}: a pixel filled twice");
            let want: HashSet<IVec2> = pixels(&[star]).into_iter().collect();
            assert_eq!(count.keys().copied().collect::<HashSet<_>>(), want, "case {case}: a pixel missed");
        }
    }
}
