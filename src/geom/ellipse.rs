//! The midpoint ellipse on a virtual raster, integers only (lecture section
//! 14): the axis-aligned ellipse with semi-axes a (along x) and b (along y)
//! is the circle of radius r = ab on a raster whose steps are b in x and a in
//! y, physical pixel (X, Y) = (x/b, y/a). With the digest's corrections: the
//! decision value is c = f(x, y) = (x + b)² + (y − a)² − r², the next column
//! steps down iff |f(x, y)| < |f(x, y + a)| (not y + b), that is
//! 2c + (2y − a)a > 0, and x increases. Increments: f(x + b, y) = f + (2x + 3b)b,
//! f(x, y − a) = f + (3a − 2y)a.
//!
//! On the virtual raster |f| is a²b²·|X²/a² + Y²/b² − 1|, so each column's
//! pixel is the one of the two candidates with the smaller residual of the
//! ellipse's implicit equation (a tie stays on the row, as in Bresenham).
//! That is the sense of "nearest" here; it is not always the rounded ideal
//! Y = b√(1 − X²/a²): the two differ exactly where the ideal Y² lies in
//! [y² − y + ¼, y² − y + ½) (the test counts those columns).
//!
//! The x-stepping loop runs from (0, b) while b²X ≤ a²Y (the tangent slope is
//! at most 1 in pixels: the digest's switch, not the slide's "x ≤ y"); the
//! second loop is the same with the roles of the axes swapped, from (a, 0)
//! while a²Y < b²X (strict, so that no pixel is drawn by both). The other
//! three quadrants are mirror images, and a pixel on an axis is plotted
//! once. A zero semi-axis gives the segment between the other two vertices,
//! drawn by Bresenham.
//!
//! Addition to the lecture: on a thin ellipse the two runs' last pixels need
//! not be neighbours (a = 4, b = 1: the x-stepping run ends at (2, 1), the
//! other is the single pixel (4, 0), and column 3's nearest pixel (3, 0) is
//! in neither region), so the gap is closed by the Bresenham segment between
//! them, ends excluded; its pixels lie strictly between the runs along its
//! major axis, so none is drawn twice.
//!
//! Oracle: the tests below: against the brute-force definition (in the
//! x-stepping region each column's pixel minimises the implicit residual over
//! all rows, in the y-stepping region each row's over all columns) for all
//! 1 ≤ a, b ≤ 40, plus the bridge; a = b is the midpoint circle; no
//! duplicate, 4-fold symmetry, and one 8-connected curve.

use super::bresenham::{self, Last};
use glam::IVec2;

/// Plot the quadrant X, Y ≥ 0 of the ellipse with semi-axes `a` (x) and `b`
/// (y) about the origin, both non-zero: first the x-stepping run from (0, b),
/// then the y-stepping run from (a, 0).
pub fn quadrant(a: u16, b: u16, mut plot: impl FnMut(IVec2)) {
    let mut x_end = IVec2::ZERO;
    run(a, b, false, |x, y| {
        x_end = IVec2::new(x, y);
        plot(x_end);
    });
    let mut y_end = IVec2::ZERO;
    run(b, a, true, |y, x| {
        y_end = IVec2::new(x, y);
        plot(y_end);
    });
    // The bridge between the two runs' last pixels (empty unless the
    // ellipse is thin), both ends excluded.
    bresenham::line(x_end, y_end, Last::Skipped, |p| {
        if p != x_end {
            plot(p);
        }
    });
}

/// The lecture's loop on the virtual raster for semi-axes `a` along the
/// stepped axis and `b` along the other, while b²X ≤ a²Y (`strict`: <).
fn run(a: u16, b: u16, strict: bool, mut plot: impl FnMut(i32, i32)) {
    let (a, b) = (i128::from(a), i128::from(b));
    let r = a * b;
    let (mut x, mut y) = (0, r);
    let mut c = b * b + (y - a) * (y - a) - r * r;
    while if strict { b * x < a * y } else { b * x <= a * y } {
        plot((x / b) as i32, (y / a) as i32);
        if 2 * c + (2 * y - a) * a > 0 {
            c += (3 * a - 2 * y) * a;
            y -= a;
        }
        c += (2 * x + 3 * b) * b;
        x += b;
    }
}

/// Plot the ellipse with semi-axes `a` (along x) and `b` (along y) about
/// `centre`, every pixel once.
pub fn ellipse(centre: IVec2, a: u16, b: u16, mut plot: impl FnMut(IVec2)) {
    if a == 0 || b == 0 {
        let half = IVec2::new(i32::from(a), i32::from(b));
        bresenham::line(centre - half, centre + half, Last::Drawn, plot);
        return;
    }
    quadrant(a, b, |p| {
        let (x, y) = (p.x, p.y);
        let mirrors: &[(i32, i32)] = match (x, y) {
            (0, _) => &[(0, y), (0, -y)],
            (_, 0) => &[(x, 0), (-x, 0)],
            _ => &[(x, y), (-x, y), (x, -y), (-x, -y)],
        };
        for &q in mirrors {
            plot(centre + IVec2::from(q));
        }
    });
}

/// The pixels of `ellipse`.
pub fn pixels(centre: IVec2, a: u16, b: u16) -> Vec<IVec2> {
    let mut out = Vec::new();
    ellipse(centre, a, b, |p| out.push(p));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    /// |b²X² + a²Y² − a²b²|: the implicit residual, exact in integers.
    fn residual(a: i64, b: i64, x: i64, y: i64) -> i64 {
        (b * b * x * x + a * a * y * y - a * a * b * b).abs()
    }

    /// The brute-force definition: the row minimising the residual in
    /// column `x` (all rows tried), and whether another row ties with it.
    fn nearest_row(a: i64, b: i64, x: i64) -> (i64, bool) {
        let best = (0..=b + 1).min_by_key(|&y| residual(a, b, x, y)).unwrap();
        let tie = (0..=b + 1).any(|y| y != best && residual(a, b, x, y) == residual(a, b, x, best));
        (best, tie)
    }

    #[test]
    fn each_pixel_is_nearest_in_its_column_or_row_by_the_brute_force_definition() {
        let (mut ties, mut not_rounded, mut columns, mut bridges) = (0, 0, 0, 0);
        for a in 1..=40i64 {
            for b in 1..=40i64 {
                let mut got = Vec::new();
                quadrant(a as u16, b as u16, |p| got.push((p.x as i64, p.y as i64)));
                let mut want = HashSet::new();
                let mut tied = HashSet::new();
                // The x-stepping region: columns whose nearest pixel has
                // tangent slope at most 1.
                for x in 0..=a {
                    let (y, tie) = nearest_row(a, b, x);
                    if b * b * x <= a * a * y {
                        want.insert((x, y));
                        if tie {
                            tied.insert(x);
                        }
                        columns += 1;
                        let ideal = (b as f64) * (1.0 - (x * x) as f64 / (a * a) as f64).sqrt();
                        if ideal.round() as i64 != y {
                            // Only where the ideal Y² is in [y² − y + ¼, y² − y + ½)
                            // of the row above the chosen one.
                            let (y2, up) = (ideal * ideal, (y + 1) as f64);
                            assert!(
                                y2 >= up * up - up + 0.25 - 1e-9 && y2 < up * up - up + 0.5 + 1e-9,
                                "a = {a}, b = {b}, x = {x}: row {y}, ideal {ideal}"
                            );
                            not_rounded += 1;
                        }
                    }
                }
                // The y-stepping region, by the same definition transposed.
                for y in 0..=b {
                    let (x, tie) = nearest_row(b, a, y);
                    if a * a * y < b * b * x {
                        want.insert((x, y));
                        if tie {
                            tied.insert(-1 - y);
                        }
                    }
                }
                // The bridge between the regions' last pixels.
                let x_end = want.iter().filter(|p| b * b * p.0 <= a * a * p.1).max_by_key(|p| p.0).copied().unwrap();
                let y_end = want.iter().filter(|p| a * a * p.1 < b * b * p.0).max_by_key(|p| p.1).copied().unwrap();
                let ends = [x_end, y_end].map(|(x, y)| IVec2::new(x as i32, y as i32));
                let bridge = bresenham::pixels(ends[0], ends[1], Last::Skipped);
                bridges += usize::from(bridge.len() > 1);
                want.extend(bridge[1..].iter().map(|p| (p.x as i64, p.y as i64)));
                let got_set: HashSet<(i64, i64)> = got.iter().copied().collect();
                assert_eq!(got_set.len(), got.len(), "a = {a}, b = {b}: a pixel drawn twice");
                ties += tied.len();
                if tied.is_empty() {
                    assert_eq!(got_set, want, "a = {a}, b = {b}");
                } else {
                    // A tie may go either way: same count, and every other
                    // column (row) as the definition says.
                    assert_eq!(got_set.len(), want.len(), "a = {a}, b = {b}");
                    for &(x, y) in want.difference(&got_set) {
                        assert!(tied.contains(&x) || tied.contains(&(-1 - y)), "a = {a}, b = {b}: ({x}, {y}) missing");
                    }
                }
            }
        }
        println!(
            "ellipse, 1 <= a, b <= 40: {columns} x-stepping columns, {not_rounded} differ from the rounded \
             ideal (the residual criterion), {ties} residual ties, {bridges} ellipses bridged between the runs"
        );
    }

    #[test]
    fn equal_semi_axes_give_the_midpoint_circle() {
        for r in 0..=50u16 {
            let mut e = pixels(IVec2::ZERO, r, r);
            let mut c = super::super::circle::pixels(IVec2::ZERO, r);
            e.sort_by_key(|p| (p.x, p.y));
            c.sort_by_key(|p| (p.x, p.y));
            assert_eq!(e, c, "r = {r}");
        }
    }

    #[test]
    fn the_full_ellipse_is_fourfold_symmetric_connected_and_without_duplicates() {
        let centre = IVec2::new(-4, 9);
        for a in 0..=30u16 {
            for b in 0..=30u16 {
                let got = pixels(centre, a, b);
                let set: HashSet<IVec2> = got.iter().map(|&p| p - centre).collect();
                assert_eq!(set.len(), got.len(), "a = {a}, b = {b}: a pixel drawn twice");
                for &p in &set {
                    for m in [IVec2::new(-p.x, p.y), IVec2::new(p.x, -p.y)] {
                        assert!(set.contains(&m), "a = {a}, b = {b}: not symmetric");
                    }
                }
                // One 8-connected piece (a thin ellipse's tips are spikes
                // one pixel wide, so "connected" rather than "two neighbours").
                let mut seen = HashSet::from([IVec2::new(i32::from(a), 0)]);
                let mut stack = vec![IVec2::new(i32::from(a), 0)];
                while let Some(p) = stack.pop() {
                    for q in set.iter().filter(|&&q| (q - p).abs().max_element() == 1) {
                        if seen.insert(*q) {
                            stack.push(*q);
                        }
                    }
                }
                assert_eq!(seen.len(), set.len(), "a = {a}, b = {b}: not connected");
                // The vertices are on it.
                for v in [IVec2::new(i32::from(a), 0), IVec2::new(0, i32::from(b))] {
                    assert!(set.contains(&v) && set.contains(&-v), "a = {a}, b = {b}: vertex {v} missing");
                }
            }
        }
    }
}
