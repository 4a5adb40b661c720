//! The midpoint circle, integers only (lecture section 13): one octant,
//! 0 ≤ x ≤ y, from (0, r), with the decision value
//! c = f(x, y) = (x + 1)² + (y − 1)² − r², starting at c = 2(1 − r); after
//! drawing (x, y) the next column steps down when |f(x, y)| < |f(x, y + 1)|,
//! which is 2c > 1 − 2y. The increments: c += 1 − 2y (y already decreased)
//! on a step down, then c += 2x + 1 (x already increased). The other seven
//! octants are mirror images, and a pixel where two octants meet (on an axis,
//! or on the diagonal x = y) is plotted once.
//!
//! Oracle: the tests below: the digest's worked octants for r = 5 and
//! r = 10; for r in 1..=60 every octant pixel is the rounded ideal
//! √(r² − x²) (no ties can occur: r² − x² is an integer, and a tie would
//! need it to equal (y − ½)²); the full circle has no duplicate and is
//! symmetric under the eight mirror maps.
//!
//! The radius is a `u16`, so c (about r²) stays well inside an `i64`.

use glam::IVec2;

/// Plot the octant 0 ≤ x ≤ y of the circle of radius `r` about the origin,
/// x increasing.
pub fn octant(r: u16, mut plot: impl FnMut(IVec2)) {
    let (mut x, mut y) = (0i64, i64::from(r));
    let mut c = 2 * (1 - y);
    while x <= y {
        plot(IVec2::new(x as i32, y as i32));
        if 2 * c > 1 - 2 * y {
            y -= 1;
            c += 1 - 2 * y;
        }
        x += 1;
        c += 2 * x + 1;
    }
}

/// Plot the circle of radius `r` about `centre`, every pixel once.
pub fn circle(centre: IVec2, r: u16, mut plot: impl FnMut(IVec2)) {
    if r == 0 {
        plot(centre);
        return;
    }
    octant(r, |p| {
        let (x, y) = (p.x, p.y);
        if x == 0 {
            // On the axes: (0, ±y) and (±y, 0).
            for q in [(0, y), (0, -y), (y, 0), (-y, 0)] {
                plot(centre + IVec2::from(q));
            }
        } else if x == y {
            // On the diagonals.
            for q in [(x, x), (-x, x), (x, -x), (-x, -x)] {
                plot(centre + IVec2::from(q));
            }
        } else {
            for q in [(x, y), (-x, y), (x, -y), (-x, -y), (y, x), (-y, x), (y, -x), (-y, -x)] {
                plot(centre + IVec2::from(q));
            }
        }
    });
}

/// The pixels of `circle`.
pub fn pixels(centre: IVec2, r: u16) -> Vec<IVec2> {
    let mut out = Vec::new();
    circle(centre, r, |p| out.push(p));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    fn octant_pixels(r: u16) -> Vec<(i32, i32)> {
        let mut out = Vec::new();
        octant(r, |p| out.push((p.x, p.y)));
        out
    }

    #[test]
    fn the_digests_worked_octants() {
        assert_eq!(octant_pixels(5), [(0, 5), (1, 5), (2, 5), (3, 4)]);
        assert_eq!(octant_pixels(10), [(0, 10), (1, 10), (2, 10), (3, 10), (4, 9), (5, 9), (6, 8), (7, 7)]);
    }

    #[test]
    fn every_octant_pixel_is_the_rounded_ideal() {
        let mut ties = 0;
        for r in 1..=60u16 {
            let got = octant_pixels(r);
            let r = r as f64;
            // Every column 0 ≤ x ≤ r/√2 (where the ideal octant ends) once.
            let last = got.last().unwrap().0;
            assert!((last as f64) <= r / 2f64.sqrt() + 0.5, "r = {r}: octant runs past the diagonal");
            for (i, &(x, y)) in got.iter().enumerate() {
                assert_eq!(x, i as i32, "r = {r}: one pixel per column");
                let ideal = (r * r - (x * x) as f64).sqrt();
                if (ideal - ideal.floor() - 0.5).abs() < 1e-9 {
                    ties += 1;
                }
                assert_eq!(y, ideal.round() as i32, "r = {r}, x = {x}: ideal {ideal}");
            }
            // The octant reaches the diagonal: the next column's ideal
            // pixel would lie below it.
            let next = (last + 1) as f64;
            assert!((r * r - next * next).max(0.0).sqrt().round() < next, "r = {r}: octant stops early");
        }
        println!("circle ties (ideal exactly half-way between two rows), r = 1..=60: {ties}");
        assert_eq!(ties, 0);
    }

    #[test]
    fn the_full_circle_is_eightfold_symmetric_without_duplicates() {
        let centre = IVec2::new(3, -7);
        for r in 0..=60u16 {
            let got = pixels(centre, r);
            let set: HashSet<IVec2> = got.iter().map(|&p| p - centre).collect();
            assert_eq!(set.len(), got.len(), "r = {r}: a pixel drawn twice");
            let mirrors: [fn(IVec2) -> IVec2; 8] = [
                |p| p,
                |p| IVec2::new(-p.x, p.y),
                |p| IVec2::new(p.x, -p.y),
                |p| -p,
                |p| IVec2::new(p.y, p.x),
                |p| IVec2::new(-p.y, p.x),
                |p| IVec2::new(p.y, -p.x),
                |p| IVec2::new(-p.y, -p.x),
            ];
            for m in mirrors {
                assert!(set.iter().all(|&p| set.contains(&m(p))), "r = {r}: not symmetric");
            }
            // 8-connected: every pixel has a neighbour (r > 0), and the
            // count is 8 per octant pixel less the shared ones.
            if r > 0 {
                for &p in &set {
                    let neighbours = set.iter().filter(|&&q| q != p && (q - p).abs().max_element() == 1).count();
                    assert!(neighbours >= 2, "r = {r}: {p} is not on a closed curve");
                }
            }
        }
    }
}
