//! The case tables of marching cubes and marching tetrahedra: for each of
//! the 256 inside/outside patterns of a cell's corners, its triangles,
//! each vertex an edge code `corner · 8 + kind`: the edge from cube
//! corner `corner` (bit 0: +x, bit 1: +y, bit 2: +z) along
//! `KIND_STEPS[kind]`. Triangles are counter-clockwise seen from outside.
//!
//! Both tables are built here from their rules rather than typed in:
//! - Marching cubes (section 67): the surface meets each face of the cube
//!   in segments joining the face's sign changes. On an ambiguous face (a
//!   saddle: diagonal corners alike, four sign changes) the rule is fixed:
//!   **the inside corners are kept apart** (each inside corner's arc is
//!   closed on its own; the outside corners are joined across the face).
//!   The rule depends only on the face's four samples, so the two cells
//!   sharing a face draw the same segments on it and no crack opens. The
//!   segments chain into loops around the cube, and each loop is filled by
//!   a fan. (The lecture's 128-entry table "negates if the MSB is set";
//!   that complement symmetry would swap which corners are kept apart, so
//!   the table here has all 256 cases.)
//! - Marching tetrahedra (section 68): each cube splits into the six Kuhn
//!   tetrahedra {0, e_σ1, e_σ1 + e_σ2, 1}, the same in every cell, so the
//!   face diagonals (all from a face's lowest corner) match across
//!   neighbours; each tetrahedron gives 0, 1 or 2 triangles.
//!
//! Oracle: the tests below (table sizes and per-face consistency) and the
//! closed-mesh tests of `march.rs`.

use super::Method;
use std::sync::OnceLock;

/// The most triangles a cell makes: 6 tetrahedra × 2.
pub const MAX_TRIANGLES: usize = 12;

/// Each edge kind's step from its corner: the axes, the face diagonals
/// xy, yz, xz, and the body diagonal.
pub const KIND_STEPS: [[usize; 3]; 7] = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0, 1, 1], [1, 0, 1], [1, 1, 1]];

/// The edge code from corner `lo` to corner `hi`, where `hi`'s bits
/// contain `lo`'s.
fn code(lo: u8, hi: u8) -> u8 {
    let kind = match hi ^ lo {
        1 => 0,
        2 => 1,
        4 => 2,
        3 => 3,
        6 => 4,
        5 => 5,
        7 => 6,
        d => unreachable!("corners {lo} and {hi} differ by {d}"),
    };
    lo * 8 + kind
}

fn edge(a: u8, b: u8) -> u8 {
    code(a & b, a | b)
}

/// Cube corner `c`'s position in the unit cube.
fn corner(c: u8) -> [f64; 3] {
    [c & 1, (c >> 1) & 1, (c >> 2) & 1].map(f64::from)
}

/// One method's triangles for every case (bit c set: corner c inside).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseTable {
    pub cases: Vec<Vec<[u8; 3]>>,
}

/// u32s per case in [`CaseTable::words`]: the count, then the codes.
pub const ROW: usize = 1 + 3 * MAX_TRIANGLES;

impl CaseTable {
    /// The table as the compute shaders read it: per case, its triangle
    /// count and `3 · MAX_TRIANGLES` codes (unused ones zero).
    pub fn words(&self) -> Vec<u32> {
        let mut out = vec![0u32; 256 * ROW];
        for (case, tris) in self.cases.iter().enumerate() {
            out[case * ROW] = tris.len() as u32;
            for (k, &c) in tris.iter().flatten().enumerate() {
                out[case * ROW + 1 + k] = u32::from(c);
            }
        }
        out
    }
}

/// The table of `method`, built once.
pub fn table(method: Method) -> &'static CaseTable {
    static CUBES: OnceLock<CaseTable> = OnceLock::new();
    static TETRAHEDRA: OnceLock<CaseTable> = OnceLock::new();
    match method {
        Method::Cubes => CUBES.get_or_init(|| CaseTable { cases: (0..=255).map(cube_case).collect() }),
        Method::Tetrahedra => TETRAHEDRA.get_or_init(|| CaseTable { cases: (0..=255).map(tetrahedra_case).collect() }),
    }
}

/// The cube's six faces, each as its four corners counter-clockwise seen
/// from outside.
fn faces() -> [[u8; 4]; 6] {
    std::array::from_fn(|f| {
        let (a, side) = (f / 2, (f % 2) as u8);
        let (b, c) = ((a + 1) % 3, (a + 2) % 3);
        let mut q = [(0, 0), (1, 0), (1, 1), (0, 1)].map(|(u, v): (u8, u8)| side << a | u << b | v << c);
        if side == 0 {
            q.reverse();
        }
        q
    })
}

/// The segments `case` draws on `face`, each from a sign change where the
/// walk (counter-clockwise from outside) leaves the inside to the one
/// where it entered: the inside is on the segment's left.
fn face_segments(case: u8, face: [u8; 4]) -> Vec<(u8, u8)> {
    let inside = |c: u8| case >> c & 1 == 1;
    let changes: Vec<(u8, bool)> = (0..4)
        .map(|k| (face[k], face[(k + 1) % 4]))
        .filter(|&(a, b)| inside(a) != inside(b))
        .map(|(a, b)| (edge(a, b), inside(b)))
        .collect();
    let n = changes.len();
    (0..n).filter(|&k| changes[k].1).map(|k| (changes[(k + 1) % n].0, changes[k].0)).collect()
}

fn cube_case(case: u8) -> Vec<[u8; 3]> {
    let segments: Vec<(u8, u8)> = faces().iter().flat_map(|&f| face_segments(case, f)).collect();
    let next = |from: u8| segments.iter().find(|s| s.0 == from).map(|s| s.1).expect("every segment continues");
    let mut used = vec![false; segments.len()];
    let mut triangles = Vec::new();
    for s in 0..segments.len() {
        if used[s] {
            continue;
        }
        let mut ring = vec![segments[s].0];
        let mut at = segments[s].1;
        while at != ring[0] {
            ring.push(at);
            at = next(at);
        }
        for v in &ring {
            let k = segments.iter().position(|s| s.0 == *v).expect("on a segment");
            used[k] = true;
        }
        // The ring runs with the inside on its left seen from outside the
        // cube, which makes its fan face inward: reverse each triangle.
        triangles.extend((1..ring.len() - 1).map(|i| [ring[0], ring[i + 1], ring[i]]));
    }
    triangles
}

/// The six Kuhn tetrahedra, their corners in chain order.
fn tetrahedra() -> [[u8; 4]; 6] {
    let orders = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    orders.map(|[a, b, _]| [0, 1 << a, 1 << a | 1 << b, 7])
}

/// `tri`'s codes, turned to face from the corners `inside` to the others
/// (judged at the edges' midpoints).
fn facing_out(tri: [u8; 3], inside: &[u8], outside: &[u8]) -> [u8; 3] {
    let mid = |c: u8| {
        let (lo, step) = (corner(c / 8), KIND_STEPS[usize::from(c % 8)]);
        glam::DVec3::from_array(std::array::from_fn(|k| lo[k] + 0.5 * step[k] as f64))
    };
    let centroid =
        |cs: &[u8]| cs.iter().map(|&c| glam::DVec3::from_array(corner(c))).sum::<glam::DVec3>() / cs.len() as f64;
    let [a, b, c] = tri.map(mid);
    if (b - a).cross(c - a).dot(centroid(outside) - centroid(inside)) > 0.0 {
        tri
    } else {
        [tri[0], tri[2], tri[1]]
    }
}

fn tetrahedra_case(case: u8) -> Vec<[u8; 3]> {
    let mut triangles = Vec::new();
    for tet in tetrahedra() {
        let (inside, outside): (Vec<u8>, Vec<u8>) = tet.iter().partition(|&&c| case >> c & 1 == 1);
        let e = |a: u8, b: u8| code(a.min(b), a.max(b));
        let mut add = |t: [u8; 3]| triangles.push(facing_out(t, &inside, &outside));
        match (inside.as_slice(), outside.as_slice()) {
            ([i], [a, b, c]) | ([a, b, c], [i]) => add([e(*i, *a), e(*i, *b), e(*i, *c)]),
            ([a, b], [c, d]) => {
                let quad = [e(*a, *c), e(*a, *d), e(*b, *d), e(*b, *c)];
                add([quad[0], quad[1], quad[2]]);
                add([quad[0], quad[2], quad[3]]);
            }
            _ => {}
        }
    }
    triangles
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_fit_their_rows_and_are_empty_only_without_a_sign_change() {
        for method in [Method::Cubes, Method::Tetrahedra] {
            let t = table(method);
            let most = t.cases.iter().map(Vec::len).max().unwrap();
            println!("{method:?}: at most {most} triangles a cell");
            assert!(most <= MAX_TRIANGLES);
            for (case, tris) in t.cases.iter().enumerate() {
                assert_eq!(tris.is_empty(), case == 0 || case == 255, "{method:?} case {case}");
            }
        }
        // One inside corner: one triangle in a cube, one per tetrahedron
        // holding the corner in a split (all six hold corner 0).
        assert_eq!(table(Method::Cubes).cases[1].len(), 1);
        assert_eq!(table(Method::Tetrahedra).cases[1].len(), 6);
        assert_eq!(table(Method::Tetrahedra).cases[2].len(), 2, "corner +x is in two Kuhn tetrahedra");
    }

    /// The segments a case draws on a face depend on the face's corners
    /// alone, so a cell and its neighbour across the face (seen from the
    /// other side: reversed) agree, saddles included.
    #[test]
    fn a_saddle_face_is_split_the_same_from_both_sides() {
        let saddle = faces()[1]; // x = 1, corners 1, 3, 7, 5
        let case = 1 << saddle[0] | 1 << saddle[2];
        let segs = face_segments(case, saddle);
        assert_eq!(segs.len(), 2, "two separate inside corners");
        let mut back = saddle;
        back.reverse();
        let flipped = face_segments(case, back);
        let reversed: Vec<_> = segs.iter().map(|&(a, b)| (b, a)).collect();
        assert!(flipped.iter().all(|s| reversed.contains(s)) && flipped.len() == 2);
    }
}
