//! Appel's quantitative invisibility (lecture section 38): the QI of a
//! point is the number of hiding faces in front of it (front faces, and
//! the backs of double-sided ones); it changes only where the drawn edge
//! passes behind a contour edge, an edge whose hiding faces do not cancel
//! in the image (a silhouette, or the boundary of a front face: the sum
//! over its hiding faces of ±1, + for a face running along the edge's
//! direction, turned so that it is positive), and then by that sum.
//!
//! Each drawn edge is split at the image-space crossings with the contour
//! edges that pass in front of it (only those binned in the image-space
//! grid cells along it are tested, `grid.rs`) (NDC depths compared at the crossing;
//! contours sharing a vertex with it are left to the vertex rule below;
//! a contour's own parameter is taken half-open, [0, 1), so a line through
//! the vertex between two edges of one contour chain, oriented head to
//! tail by their front faces, crosses it once), and where it passes
//! through a hiding face (surfaces that intersect, as the teapot's spout
//! and body do: the QI changes there with no contour in sight;
//! `Occluders::piercings`). The QI of one vertex per connected component
//! of the drawn edges is counted afresh (`occluders.rs`) and propagated:
//! along an edge by the ± at each crossing, and through a vertex v by
//!   QI(start of e at v) = QI(v) + the faces at v that hide e's start,
//! a face at v hiding it when e leaves v inside the face's image wedge and
//! behind its plane (seen from the viewer). This is where silhouettes meet
//! and where cusps are: the faces around the vertex decide it, not the
//! crossings. The propagated value is the one drawn. Errors would
//! propagate, so the start of every edge is also counted afresh (inside
//! its first piece) as a cross-check, [`Stats::disagreements`]; only where
//! propagation provably failed on an edge (a negative QI along it or at
//! its far end, or its far end already reached with another value) and
//! the fresh count differs does the fresh count re-seed it and what is
//! propagated from it, [`Stats::reseeds`]. A vertex still reached twice
//! with two values counts in [`Stats::loop_mismatches`].
//!
//! On the teapot and the Cornell box the propagation alone agrees with
//! every fresh count and with the ray casts of tests/hidden_lines.rs
//! (100%). Before the piercings were followed it did not: the spout's
//! silhouette came out of the body unseen and 61 edge starts disagreed
//! (94.6% of the ray-cast samples agreed, against 99.85% when the fresh
//! count overrode the propagation at every edge).
//!
//! Oracle: the tests of `mod.rs` (a cube's nine visible edges) and the ray
//! casts of tests/hidden_lines.rs.

use super::edges::Surface;
use super::grid::Grid;
use super::occluders::{Occluders, DEPTH_EPSILON};
use super::view::Facing;
use glam::{DVec2, DVec3};
use std::collections::VecDeque;

/// Relative tolerance of the image-space wedge and plane-side tests.
const TOLERANCE: f64 = 1e-9;

/// Where in the first piece of an edge its start is counted afresh: not
/// the middle, which in a symmetric view (a cube seen orthographically)
/// can lie exactly on the image of another edge, where a count is moot.
const CHECK_AT: f64 = 0.381_966;

/// A piece of a drawn edge: from `s[0]` to `s[1]` (fractions of its image
/// from `v[0]` to `v[1]`) with its quantitative invisibility.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub s: [f64; 2],
    pub qi: u32,
}

/// How the propagation went.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Connected components of the drawn edges (one seed each).
    pub components: usize,
    pub edges: usize,
    /// Contour edges (silhouettes and the boundaries of front faces).
    pub contours: usize,
    /// Crossings of a drawn edge behind a contour edge.
    pub crossings: usize,
    /// Places where a drawn edge passes through a hiding face (surfaces
    /// that intersect).
    pub piercings: usize,
    /// Edge starts where the propagated QI and a fresh count differed
    /// (a cross-check: the propagated value is drawn unless it failed).
    pub disagreements: usize,
    /// Edges re-seeded by the fresh count where propagation provably
    /// failed (a negative QI, or a vertex reached with another value).
    pub reseeds: usize,
    /// Vertices reached twice with two values (after any re-seed).
    pub loop_mismatches: usize,
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Appel: {} drawn edges in {} components, {} contour edges, {} crossings, {} piercings; a fresh count \
             disagreed with the propagation at {} edge starts, {} edges were re-seeded where it failed, {} vertices \
             were reached with two values",
            self.edges,
            self.components,
            self.contours,
            self.crossings,
            self.piercings,
            self.disagreements,
            self.reseeds,
            self.loop_mismatches
        )
    }
}

/// What the propagation works on.
pub struct Input<'a> {
    pub surface: &'a Surface,
    /// Each vertex's pixel position and NDC depth.
    pub projected: &'a [DVec3],
    pub facings: &'a [Facing],
    /// The edges to draw (indices into `surface.edges`).
    pub drawn: &'a [usize],
    /// The hiding faces, for fresh counts.
    pub occluders: &'a Occluders,
    /// The frame, pixels.
    pub size: (u32, u32),
}

/// +1 for a face that hides from its front, -1 from its back, 0 for one that hides nothing.
pub fn hiding_side(facing: Facing, double_sided: bool) -> i32 {
    match facing {
        Facing::Front => 1,
        Facing::Back if double_sided => -1,
        _ => 0,
    }
}

/// A contour edge, turned so that its cover is positive: the hiding
/// faces lie on the negative side of `from` → `to` in the image.
struct Contour {
    v: [u32; 2],
    cover: i32,
}

fn contours(input: &Input, side: &[i32]) -> Vec<Contour> {
    let mut out = Vec::new();
    for e in &input.surface.edges {
        let cover: i32 = e.faces.iter().map(|&(f, forward)| side[f as usize] * if forward { 1 } else { -1 }).sum();
        match cover.signum() {
            1 => out.push(Contour { v: e.v, cover }),
            -1 => out.push(Contour { v: [e.v[1], e.v[0]], cover: -cover }),
            _ => {}
        }
    }
    out
}

/// The contour edges binned by their images (`grid.rs`).
fn contour_grid(input: &Input, contours: &[Contour]) -> Grid {
    let mut grid = Grid::new(input.size);
    for (i, c) in contours.iter().enumerate() {
        grid.insert(i as u32, &c.v.map(|v| input.projected[v as usize].truncate()));
    }
    grid
}

/// The crossings of edge `v` behind contours: (fraction along it, change
/// of QI going from v[0] to v[1]). Only the contours binned in the cells
/// along its image can cross it.
fn crossings(input: &Input, v: [u32; 2], contours: &[Contour], grid: &Grid) -> Vec<(f64, i32)> {
    let p = |i: u32| input.projected[i as usize];
    let (a, b) = (p(v[0]), p(v[1]));
    let r = (b - a).truncate();
    let (lo, hi) = (a.truncate().min(b.truncate()), a.truncate().max(b.truncate()));
    let mut out = Vec::new();
    for c in grid.along(a.truncate(), b.truncate()).into_iter().map(|i| &contours[i as usize]) {
        if c.v.iter().any(|x| v.contains(x)) {
            continue;
        }
        let (c0, c1) = (p(c.v[0]), p(c.v[1]));
        if c0.x.max(c1.x) < lo.x || c0.x.min(c1.x) > hi.x || c0.y.max(c1.y) < lo.y || c0.y.min(c1.y) > hi.y {
            continue;
        }
        let q = (c1 - c0).truncate();
        let denom = r.perp_dot(q);
        if denom.abs() <= TOLERANCE * r.length() * q.length() {
            continue;
        }
        let d = (c0 - a).truncate();
        let (s, t) = (d.perp_dot(q) / denom, d.perp_dot(r) / denom);
        if !(s > 0.0 && s < 1.0 && (0.0..1.0).contains(&t)) {
            continue;
        }
        if c0.z + t * (c1.z - c0.z) >= a.z + s * (b.z - a.z) - DEPTH_EPSILON {
            continue; // the contour passes behind
        }
        // Going to the contour's positive side leaves its faces' cover.
        out.push((s, if q.perp_dot(r) > 0.0 { -c.cover } else { c.cover }));
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    out
}

/// How many hiding faces at vertex `v` hide the start of the edge from `v` to `u`.
fn at_vertex(input: &Input, side: &[i32], faces_at: &[Vec<u32>], v: u32, u: u32) -> i64 {
    let s = input.surface;
    let image = |i: u32| input.projected[i as usize].truncate();
    let d = image(u) - image(v);
    let along = s.positions[u as usize] - s.positions[v as usize];
    let mut n = 0;
    for &f in &faces_at[v as usize] {
        let face = &s.faces[f as usize];
        if face.v.contains(&u) {
            continue;
        }
        let others: Vec<u32> = face.v.iter().copied().filter(|&x| x != v).collect();
        let (d1, d2) = (image(others[0]) - image(v), image(others[1]) - image(v));
        let turn = d1.perp_dot(d2).signum();
        let inside = |x: DVec2, y: DVec2| turn * x.perp_dot(y) > TOLERANCE * x.length() * y.length();
        let behind = side[f as usize] as f64 * face.normal.dot(along) < -TOLERANCE * along.length();
        if turn != 0.0 && inside(d1, d) && inside(d, d2) && behind {
            n += 1;
        }
    }
    n
}

/// The runs of an edge from a start value `value` through its `cuts`
/// (fraction, change), and the value at its far end.
fn travel(mut value: i64, cuts: &[(f64, i32)]) -> (Vec<([f64; 2], i64)>, i64) {
    let mut travelled = Vec::with_capacity(cuts.len() + 1);
    let mut from = 0.0;
    for &(t, delta) in cuts {
        travelled.push(([from, t], value));
        value += delta as i64;
        from = t;
    }
    travelled.push(([from, 1.0], value));
    (travelled, value)
}

/// The pieces of every drawn edge (in the order of `input.drawn`), from
/// its `v[0]` to its `v[1]`.
pub fn quantitative_invisibility(input: &Input) -> (Vec<Vec<Piece>>, Stats) {
    let s = input.surface;
    let side: Vec<i32> = s.faces.iter().zip(input.facings).map(|(f, &x)| hiding_side(x, f.double_sided)).collect();
    let contours = contours(input, &side);
    let grid = contour_grid(input, &contours);
    let mut faces_at = vec![Vec::new(); s.positions.len()];
    for (f, face) in s.faces.iter().enumerate() {
        if side[f] != 0 {
            face.v.iter().for_each(|&v| faces_at[v as usize].push(f as u32));
        }
    }
    let mut edges_at = vec![Vec::new(); s.positions.len()];
    for (k, &e) in input.drawn.iter().enumerate() {
        s.edges[e].v.iter().for_each(|&v| edges_at[v as usize].push(k));
    }
    let mut stats = Stats { edges: input.drawn.len(), contours: contours.len(), ..Stats::default() };
    let mut pieces = vec![Vec::new(); input.drawn.len()];
    let mut done = vec![false; input.drawn.len()];
    let mut qi: Vec<Option<i64>> = vec![None; s.positions.len()];
    let mut queue = VecDeque::new();
    let p = |i: u32| input.projected[i as usize];
    for first in 0..input.drawn.len() {
        if done[first] {
            continue;
        }
        let seed = s.edges[input.drawn[first]].v[0];
        if qi[seed as usize].is_none() {
            qi[seed as usize] = Some(input.occluders.count(p(seed)) as i64);
            stats.components += 1;
        }
        queue.push_back(seed);
        while let Some(v) = queue.pop_front() {
            let at_v = qi[v as usize].expect("queued vertices have a value");
            for &k in &edges_at[v as usize] {
                if done[k] {
                    continue;
                }
                done[k] = true;
                let ends = s.edges[input.drawn[k]].v;
                let forward = ends[0] == v;
                let u = if forward { ends[1] } else { ends[0] };
                let mut cuts = crossings(input, ends, &contours, &grid);
                stats.crossings += cuts.len();
                let at_ends = |f: u32| s.faces[f as usize].v.iter().any(|x| ends.contains(x));
                let pierced = input.occluders.piercings(p(ends[0]), p(ends[1]), at_ends);
                stats.piercings += pierced.len();
                cuts.extend(pierced);
                cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
                // In the direction of travel, from v.
                if !forward {
                    cuts = cuts.iter().rev().map(|&(t, d)| (1.0 - t, -d)).collect();
                }
                let propagated = at_v + at_vertex(input, &side, &faces_at, v, u);
                let first_end = cuts.first().map_or(1.0, |c| c.0);
                let fresh = input.occluders.count(p(v).lerp(p(u), first_end * CHECK_AT)) as i64;
                stats.disagreements += usize::from(fresh != propagated);
                // The runs from a start value, and u's value by the faces at u.
                let run = |value: i64| {
                    let (travelled, end) = travel(value, &cuts);
                    (travelled, end - at_vertex(input, &side, &faces_at, u, v))
                };
                let known = qi[u as usize];
                let (mut travelled, mut at_u) = run(propagated);
                // Propagation provably failed: a negative QI, or u reached
                // with another value. The fresh count re-seeds from here.
                let failed = travelled.iter().any(|t| t.1 < 0) || at_u < 0 || known.is_some_and(|k| k != at_u);
                if failed && fresh != propagated {
                    stats.reseeds += 1;
                    (travelled, at_u) = run(fresh);
                }
                match known {
                    None => {
                        qi[u as usize] = Some(at_u);
                        queue.push_back(u);
                    }
                    Some(known) if known != at_u => stats.loop_mismatches += 1,
                    Some(_) => {}
                }
                let piece = |([a, b], q): ([f64; 2], i64)| Piece { s: [a, b], qi: q.max(0) as u32 };
                pieces[k] = if forward {
                    travelled.into_iter().map(piece).collect()
                } else {
                    travelled.into_iter().rev().map(|([a, b], q)| piece(([1.0 - b, 1.0 - a], q))).collect()
                };
            }
        }
    }
    (pieces, stats)
}
