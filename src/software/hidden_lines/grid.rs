//! An image-space grid of cells over the frame, binning the hiding faces
//! (`occluders.rs`) and the contour edges (`appel.rs`) by their bounding
//! boxes, so that a point or a drawn edge meets only what lies in its
//! cells. Points off the frame are clamped into its border cells, so
//! everything is binned and found wherever it lies.
//!
//! Oracle: the tests below, `occluders.rs`'s brute-force count, and
//! tests/hidden_lines.rs (the teapot's and the Cornell box's ray casts).

use glam::DVec2;

/// Cells per side.
const GRID: usize = 64;

/// The cell along one axis of a coordinate, clamped into the grid.
fn index(v: f64, cell: f64) -> usize {
    let c = (v / cell).floor();
    if c.is_nan() {
        0
    } else {
        c.clamp(0.0, (GRID - 1) as f64) as usize
    }
}

/// Items binned by image-space bounding box.
pub struct Grid {
    cells: Vec<Vec<u32>>,
    cell: DVec2,
}

impl Grid {
    /// An empty grid over a `width` × `height` frame.
    pub fn new((width, height): (u32, u32)) -> Grid {
        let cell = DVec2::new(width as f64, height as f64) / GRID as f64;
        Grid { cells: vec![Vec::new(); GRID * GRID], cell }
    }

    /// The cell of a point, clamped into the grid.
    fn at(&self, p: DVec2) -> [usize; 2] {
        [index(p.x, self.cell.x), index(p.y, self.cell.y)]
    }

    /// Bin item `i` in every cell its bounding box of `points` touches.
    pub fn insert(&mut self, i: u32, points: &[DVec2]) {
        let lo = points.iter().fold(DVec2::MAX, |m, p| m.min(*p));
        let hi = points.iter().fold(DVec2::MIN, |m, p| m.max(*p));
        let ([x0, y0], [x1, y1]) = (self.at(lo), self.at(hi));
        for y in y0..=y1 {
            for x in x0..=x1 {
                self.cells[y * GRID + x].push(i);
            }
        }
    }

    /// The items binned in the cell of `p`.
    pub fn at_point(&self, p: DVec2) -> &[u32] {
        let [x, y] = self.at(p);
        &self.cells[y * GRID + x]
    }

    /// The items binned in the cells the segment from `a` to `b` passes
    /// through (and one cell either side of it along each row, for the
    /// rounding of where it enters and leaves the row), each once, sorted.
    /// Any item whose box holds a point of the segment is among them.
    pub fn along(&self, a: DVec2, b: DVec2) -> Vec<u32> {
        let (row0, row1) = (self.at(a)[1].min(self.at(b)[1]), self.at(a)[1].max(self.at(b)[1]));
        let mut out = Vec::new();
        for row in row0..=row1 {
            // The row's band of y, open-ended at the grid's edges as the
            // clamping of `at` makes it.
            let lo = if row == 0 { f64::NEG_INFINITY } else { row as f64 * self.cell.y };
            let hi = if row == GRID - 1 { f64::INFINITY } else { (row + 1) as f64 * self.cell.y };
            let (t0, t1) = if a.y == b.y {
                (0.0, 1.0)
            } else {
                let (u, v) = ((lo - a.y) / (b.y - a.y), (hi - a.y) / (b.y - a.y));
                (u.min(v).max(0.0), u.max(v).min(1.0))
            };
            let (xa, xb) = (a.x + t0 * (b.x - a.x), a.x + t1 * (b.x - a.x));
            let (c0, c1) = (index(xa.min(xb), self.cell.x), index(xa.max(xb), self.cell.x));
            for x in c0.saturating_sub(1)..=(c1 + 1).min(GRID - 1) {
                out.extend_from_slice(&self.cells[row * GRID + x]);
            }
        }
        out.sort_unstable();
        out.dedup();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every box that holds a point of a segment is found along it.
    #[test]
    fn along_a_segment_finds_every_box_it_passes_through() {
        let mut rng = crate::test_random::Lcg(11);
        let mut point = || DVec2::new(rng.unit() * 140.0 - 20.0, rng.unit() * 120.0 - 10.0);
        let mut grid = Grid::new((100, 100));
        let boxes: Vec<[DVec2; 2]> = (0..400)
            .map(|_| {
                let c = point();
                let d = DVec2::new(0.3, 0.2) * (c.x - 60.0).abs().min(8.0);
                [c - d, c + d]
            })
            .collect();
        for (i, b) in boxes.iter().enumerate() {
            grid.insert(i as u32, b);
        }
        let mut found = 0;
        for _ in 0..300 {
            let (a, b) = (point(), point());
            let near = grid.along(a, b);
            for (i, [lo, hi]) in boxes.iter().enumerate() {
                let meets =
                    (0..=200).map(|k| a.lerp(b, k as f64 / 200.0)).any(|p| p.cmpge(*lo).all() && p.cmple(*hi).all());
                if meets {
                    assert!(near.binary_search(&(i as u32)).is_ok(), "box {i} {lo} {hi} on {a} → {b}");
                    found += 1;
                }
            }
        }
        assert!(found > 100, "{found} boxes met");
    }
}
