//! The floating-horizon plot of a height field z = f(x, y) (lecture section
//! 12): the grid lines of the surface in an axonometric view, hidden parts
//! removed without a depth buffer, drawn front to back against two integer
//! horizons per screen column.
//!
//! Screen: pixel (ξ, η), η pointing down, 0 ≤ ξ < width and 0 ≤ η < height
//! (pixels off the screen are neither drawn nor update a horizon). The lower horizon hb[ξ] starts at −1 and only
//! grows, the upper ht[ξ] at height + 1 and only shrinks; a pixel with
//! ht ≤ η ≤ hb is hidden, one with η < ht is above (drawn against the upper
//! horizon), one with η > hb below. With the lecture's self-occlusion fix in
//! its exact form, the grid is drawn in pairs of segments sharing an
//! endpoint (the images of an xz and a yz grid line): both are tested and
//! drawn against the horizons as they were, then both update them. Each
//! segment is rasterised by Bresenham between its rounded end points.
//!
//! Order: the grid's rows y = y₀, y₁, … are drawn in that order (front to
//! back), within a row by increasing x; pair (i, j) is the two segments that
//! end at grid point (i, j): along row j from x_(i−1), and from row j − 1
//! at x_i (drawn together, neither hides the other where they meet). So the
//! map must put later rows, and within a row larger x, no nearer the viewer:
//! a view from the y_min side (and the x_min side, or square on to x).
//!
//! Output: the visible pixels (with the side of the horizon they were above
//! or below) and the visible pieces of each segment as screen-space
//! segments (f64): a run of consecutive visible pixels along a segment's
//! Bresenham line is the piece of the ideal segment between those pixels'
//! steps.
//!
//! Oracle: the tests below: against a brute-force per-column check (a pixel
//! of pair k is visible iff it lies above every pixel, or below every pixel,
//! that the pairs before k put in its column) on three functions and two
//! views; a plane shows every grid pixel; a ridge hides exactly the floor
//! rows whose image lies below its crest.

use super::bresenham::{self, Last};
use glam::{DVec2, DVec3, DVec4, IVec2};

/// ξ = ⟨xi.xyz, (x, y, z)⟩ + xi.w, η likewise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axonometric {
    pub xi: DVec4,
    pub eta: DVec4,
}

impl Axonometric {
    /// The map sending the box's corner `min` to `q000` and the corners one
    /// edge away along x, y, z to `q100`, `q010`, `q001` (the digest's
    /// general solution; the box must have non-zero extent).
    pub fn from_box(min: DVec3, max: DVec3, q000: DVec2, q100: DVec2, q010: DVec2, q001: DVec2) -> Axonometric {
        let e = max - min;
        let (a, b, c) = ((q100 - q000) / e.x, (q010 - q000) / e.y, (q001 - q000) / e.z);
        let d = q000 - a * min.x - b * min.y - c * min.z;
        Axonometric { xi: DVec4::new(a.x, b.x, c.x, d.x), eta: DVec4::new(a.y, b.y, c.y, d.y) }
    }

    pub fn apply(&self, p: DVec3) -> DVec2 {
        DVec2::new(self.xi.truncate().dot(p) + self.xi.w, self.eta.truncate().dot(p) + self.eta.w)
    }
}

/// The sampled surface: `nx` × `ny` points over [x0, x1] × [y0, y1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub nx: usize,
    pub ny: usize,
}

/// Which horizon a visible pixel was drawn against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Above the upper horizon (η < ht).
    Above,
    /// Below the lower horizon (η > hb).
    Below,
}

/// The visible part of the plot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Plot {
    pub pixels: Vec<(IVec2, Side)>,
    pub segments: Vec<[DVec2; 2]>,
}

/// Plot `f` over `grid` through `map` on a `width` × `height` screen.
pub fn plot(f: impl Fn(f64, f64) -> f64, grid: &Grid, map: &Axonometric, width: u32, height: u32) -> Plot {
    let at = |i: usize, j: usize| {
        let lerp = |(lo, hi): (f64, f64), k: usize, n: usize| lo + (hi - lo) * k as f64 / (n.max(2) - 1) as f64;
        let (x, y) = (lerp(grid.x, i, grid.nx), lerp(grid.y, j, grid.ny));
        map.apply(DVec3::new(x, y, f(x, y)))
    };
    let mut horizons = Horizons::new(width, height);
    let mut out = Plot::default();
    for j in 0..grid.ny {
        for i in 0..grid.nx {
            let mut pair = Vec::new();
            if i > 0 {
                pair.push([at(i - 1, j), at(i, j)]);
            }
            if j > 0 {
                pair.push([at(i, j - 1), at(i, j)]);
            }
            horizons.draw_pair(&pair, &mut out);
        }
    }
    out
}

struct Horizons {
    top: Vec<i32>,
    bottom: Vec<i32>,
    height: i32,
}

impl Horizons {
    fn new(width: u32, height: u32) -> Horizons {
        let w = width as usize;
        let height = height as i32;
        Horizons { top: vec![height + 1; w], bottom: vec![-1; w], height }
    }

    /// The column of an on-screen pixel.
    fn column(&self, p: IVec2) -> Option<usize> {
        let on_screen = (0..self.height).contains(&p.y);
        usize::try_from(p.x).ok().filter(|&c| c < self.top.len() && on_screen)
    }

    /// The side a pixel is visible on, or None.
    fn test(&self, p: IVec2) -> Option<Side> {
        let c = self.column(p)?;
        if p.y < self.top[c] {
            Some(Side::Above)
        } else if p.y > self.bottom[c] {
            Some(Side::Below)
        } else {
            None
        }
    }

    /// Test and draw both segments against the horizons as they are, then
    /// let both update them.
    fn draw_pair(&mut self, pair: &[[DVec2; 2]], out: &mut Plot) {
        let rasters: Vec<Vec<IVec2>> =
            pair.iter().map(|s| bresenham::pixels(round(s[0]), round(s[1]), Last::Drawn)).collect();
        // The pixels drawn by this pair, so that the shared end point is
        // output once.
        let mut drawn: Vec<IVec2> = Vec::new();
        for (s, pixels) in pair.iter().zip(&rasters) {
            let steps = (pixels.len() - 1).max(1) as f64;
            let mut run: Option<(usize, usize)> = None;
            for (k, &p) in pixels.iter().enumerate() {
                match self.test(p) {
                    Some(side) => {
                        if !drawn.contains(&p) {
                            drawn.push(p);
                            out.pixels.push((p, side));
                        }
                        run = Some((run.map_or(k, |r| r.0), k));
                    }
                    None => {
                        if let Some((a, b)) = run.take() {
                            out.segments.push(piece(s, a, b, steps));
                        }
                    }
                }
            }
            if let Some((a, b)) = run {
                out.segments.push(piece(s, a, b, steps));
            }
        }
        for &p in rasters.iter().flatten() {
            if let Some(c) = self.column(p) {
                self.top[c] = self.top[c].min(p.y);
                self.bottom[c] = self.bottom[c].max(p.y);
            }
        }
    }
}

fn round(p: DVec2) -> IVec2 {
    p.round().as_ivec2()
}

/// The part of the ideal segment between Bresenham steps `a` and `b`.
fn piece(s: &[DVec2; 2], a: usize, b: usize, steps: f64) -> [DVec2; 2] {
    let at = |k: usize| s[0] + (s[1] - s[0]) * (k as f64 / steps);
    [at(a), at(b)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::{HashMap, HashSet};

    const W: u32 = 160;
    const H: u32 = 150;

    fn oblique() -> Axonometric {
        // The box [−1, 1]² × [−1, 1]: x runs right and up, y left and up.
        Axonometric::from_box(
            DVec3::splat(-1.0),
            DVec3::splat(1.0),
            DVec2::new(70.0, 100.0),
            DVec2::new(140.0, 80.0),
            DVec2::new(20.0, 70.0),
            DVec2::new(70.0, 40.0),
        )
    }

    fn frontal() -> Axonometric {
        // x across, y up the screen by 30, z up by 40.
        Axonometric { xi: DVec4::new(60.0, 0.0, 0.0, 80.0), eta: DVec4::new(0.0, -30.0, -40.0, 90.0) }
    }

    /// Each pair's pixels in order, as `plot` rasterises them.
    fn pairs(f: &dyn Fn(f64, f64) -> f64, grid: &Grid, map: &Axonometric) -> Vec<Vec<IVec2>> {
        let at = |i: usize, j: usize| {
            let x = grid.x.0 + (grid.x.1 - grid.x.0) * i as f64 / (grid.nx - 1) as f64;
            let y = grid.y.0 + (grid.y.1 - grid.y.0) * j as f64 / (grid.ny - 1) as f64;
            map.apply(DVec3::new(x, y, f(x, y))).round().as_ivec2()
        };
        let mut out = Vec::new();
        for j in 0..grid.ny {
            for i in 0..grid.nx {
                let mut pixels = Vec::new();
                if i > 0 {
                    pixels.extend(bresenham::pixels(at(i - 1, j), at(i, j), Last::Drawn));
                }
                if j > 0 {
                    pixels.extend(bresenham::pixels(at(i, j - 1), at(i, j), Last::Drawn));
                }
                out.push(pixels);
            }
        }
        out
    }

    /// The brute-force definition, column by column.
    fn brute_force(pairs: &[Vec<IVec2>]) -> Vec<(IVec2, Side)> {
        let mut out = Vec::new();
        let on_screen = |p: &IVec2| (0..W as i32).contains(&p.x) && (0..H as i32).contains(&p.y);
        for (k, pair) in pairs.iter().enumerate() {
            for (n, p) in pair.iter().enumerate() {
                if !on_screen(p) || pair[..n].contains(p) {
                    continue;
                }
                let earlier: Vec<i32> =
                    pairs[..k].iter().flatten().filter(|q| q.x == p.x && on_screen(q)).map(|q| q.y).collect();
                if earlier.iter().all(|&y| p.y < y) {
                    out.push((*p, Side::Above));
                } else if earlier.iter().all(|&y| p.y > y) {
                    out.push((*p, Side::Below));
                }
            }
        }
        out
    }

    #[test]
    fn visibility_matches_the_brute_force_per_column_definition() {
        type Surface<'a> = &'a dyn Fn(f64, f64) -> f64;
        let functions: [(&str, Surface); 3] = [
            ("waves", &|x, y| 0.5 * (3.0 * x).sin() * (2.0 * y).cos()),
            ("saddle", &|x, y| 0.7 * x * y),
            ("bump", &|x, y| (-4.0 * (x * x + y * y)).exp() - 0.3),
        ];
        let grid = Grid { x: (-1.0, 1.0), y: (-1.0, 1.0), nx: 13, ny: 11 };
        let mut sides: HashMap<Side, usize> = HashMap::new();
        for (name, f) in functions {
            for (view, map) in [("oblique", oblique()), ("frontal", frontal())] {
                let got = plot(f, &grid, &map, W, H);
                let want = brute_force(&pairs(f, &grid, &map));
                let first = got.pixels.iter().zip(&want).position(|(g, w)| g != w);
                assert!(
                    got.pixels.len() == want.len() && first.is_none(),
                    "{name}, {view}: {} pixels, want {}; first difference at {first:?}: {:?} / {:?}",
                    got.pixels.len(),
                    want.len(),
                    first.map(|k| got.pixels[k]),
                    first.map(|k| want[k])
                );
                let hidden = pairs(f, &grid, &map).iter().flatten().count() - want.len();
                assert!(hidden > 0 || name == "saddle", "{name}, {view}: nothing hidden, a weak case");
                for p in &got.pixels {
                    *sides.entry(p.1).or_default() += 1;
                }
            }
        }
        // Both kinds of visible pixel occur (the underside shows below).
        assert!(sides.len() == 2, "{sides:?}");
    }

    #[test]
    fn a_plane_shows_every_grid_pixel() {
        let plane = |x: f64, y: f64| 0.3 * x - 0.2 * y;
        let grid = Grid { x: (-1.0, 1.0), y: (-1.0, 1.0), nx: 9, ny: 9 };
        for map in [oblique(), frontal()] {
            let got = plot(plane, &grid, &map, W, H);
            let drawn: HashSet<IVec2> = got.pixels.iter().map(|p| p.0).collect();
            let all: HashSet<IVec2> = pairs(&plane, &grid, &map).into_iter().flatten().collect();
            let missing: Vec<&IVec2> = all.difference(&drawn).collect();
            assert!(missing.is_empty() && drawn.len() == all.len(), "{} missing: {missing:?}", missing.len());
            // Every x-direction segment comes out whole, in one piece.
            let whole = got.segments.iter().filter(|s| (s[1] - s[0]).length() > 0.0).count();
            assert!(whole >= (grid.nx - 1) * grid.ny);
        }
    }

    #[test]
    fn a_ridge_hides_the_floor_rows_below_its_crest() {
        // A ridge of height 0.5 at y = −0.5 on a flat floor. Frontal view:
        // a floor row at y is at η = 90 − 30y, the crest at
        // 90 − 30·(−0.5) − 40·0.5 = 85: rows with 90 − 30y > 85, that is
        // y < 1/6, are hidden; the rows beyond are visible.
        let ridge = |_x: f64, y: f64| 0.5 * (1.0 - (y + 0.5).abs() / 0.25).max(0.0);
        let grid = Grid { x: (-1.0, 1.0), y: (-1.0, 1.0), nx: 9, ny: 25 };
        let got = plot(ridge, &grid, &frontal(), W, H);
        let drawn: HashSet<IVec2> = got.pixels.iter().map(|p| p.0).collect();
        let mut rows: HashMap<&str, usize> = HashMap::new();
        for j in 0..grid.ny {
            let y = -1.0 + 2.0 * j as f64 / (grid.ny - 1) as f64;
            if y <= -0.25 {
                continue; // in front of or on the ridge
            }
            let eta = (90.0 - 30.0 * y).round() as i32;
            let row: Vec<IVec2> = (20..=140).map(|x| IVec2::new(x, eta)).collect();
            let shown = row.iter().filter(|p| drawn.contains(p)).count();
            let threshold = 1.0 / 6.0;
            if y < threshold - 1.0 / 30.0 {
                // Between the crest's pixel and the front: hidden, but for
                // the pixels of the yz lines crossing it.
                assert!(shown <= grid.nx, "row y = {y}: {shown} pixels shown behind the ridge");
                *rows.entry("hidden").or_default() += 1;
            } else if y > threshold + 1.0 / 30.0 {
                assert_eq!(shown, row.len(), "row y = {y}: not all shown");
                *rows.entry("visible").or_default() += 1;
            }
        }
        assert!(rows["hidden"] >= 4 && rows["visible"] >= 8, "{rows:?}");
    }
}
