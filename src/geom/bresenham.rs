//! Bresenham's line rasterisation in every octant, integers only (lecture
//! section 11): one pixel per step along the major axis, the minor one
//! stepped when the decision value c = 2Δx·b − Δx (b the error of the
//! naive algorithm) turns positive. The lecture's loop stops before the
//! last pixel, which suits polylines (each vertex drawn once); `Last`
//! chooses. A tie (the ideal line exactly half-way between two pixels)
//! stays on the first one's row, so a line and its reverse can differ
//! there.
//!
//! Oracle: the tests below: the lecture's worked line (0,0)→(5,2), and
//! against the brute-force definition, the pixel nearest the ideal line in
//! every column (row) of the major axis, for lines in all eight octants.

use glam::IVec2;

/// Whether the line's last pixel is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Last {
    /// Both end pixels: a lone segment.
    Drawn,
    /// All but the end pixel, as the lecture's general loop: polylines.
    Skipped,
}

/// Plot the pixels of the segment from `p0` to `p1`.
pub fn line(p0: IVec2, p1: IVec2, last: Last, mut plot: impl FnMut(IVec2)) {
    let d = p1 - p0;
    let step = d.signum();
    let (dx, dy) = (d.x.abs(), d.y.abs());
    // Stepping x by g (or y by h, roles swapped), with c = −Δmajor.
    let (major, minor, d_major, d_minor) = if dx >= dy {
        (IVec2::new(step.x, 0), IVec2::new(0, step.y), dx, dy)
    } else {
        (IVec2::new(0, step.y), IVec2::new(step.x, 0), dy, dx)
    };
    let mut p = p0;
    let mut c = -d_major;
    for _ in 0..d_major {
        plot(p);
        c += 2 * d_minor;
        if c > 0 {
            p += minor;
            c -= 2 * d_major;
        }
        p += major;
    }
    if last == Last::Drawn {
        plot(p1);
    }
}

/// The pixels of `line`, in order.
pub fn pixels(p0: IVec2, p1: IVec2, last: Last) -> Vec<IVec2> {
    let mut out = Vec::new();
    line(p0, p1, last, |p| out.push(p));
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn the_lectures_worked_line() {
        let got = pixels(IVec2::new(0, 0), IVec2::new(5, 2), Last::Drawn);
        let want = [(0, 0), (1, 0), (2, 1), (3, 1), (4, 2), (5, 2)].map(|(x, y)| IVec2::new(x, y));
        assert_eq!(got, want);
        assert_eq!(pixels(IVec2::new(0, 0), IVec2::new(5, 2), Last::Skipped), want[..5]);
    }

    /// In every column of the major axis, the pixel nearest the ideal
    /// line (a tie may go either way), and nothing else.
    #[test]
    fn every_octant_draws_the_pixel_nearest_the_ideal_line() {
        let mut rng = crate::test_random::Lcg(11);
        let mut lines = 0;
        for _ in 0..400 {
            let p0 = IVec2::new(rng.below(41) as i32 - 20, rng.below(41) as i32 - 20);
            let p1 = IVec2::new(rng.below(41) as i32 - 20, rng.below(41) as i32 - 20);
            let got = pixels(p0, p1, Last::Drawn);
            let d = (p1 - p0).as_dvec2();
            let x_major = d.x.abs() >= d.y.abs();
            let steps = d.x.abs().max(d.y.abs()) as usize;
            assert_eq!(got.len(), steps + 1, "{p0} → {p1}: one pixel a step");
            for (i, p) in got.iter().enumerate() {
                // The ideal point in this pixel's column: along the major
                // axis exactly i steps from p0.
                let f = if steps == 0 { 0.0 } else { i as f64 / steps as f64 };
                let ideal = p0.as_dvec2() + d * f;
                let ideal = if x_major {
                    DVec2::new(p0.x as f64 + i as f64 * d.x.signum(), ideal.y)
                } else {
                    DVec2::new(ideal.x, p0.y as f64 + i as f64 * d.y.signum())
                };
                let (along, across, ideal_across) = if x_major { (p.x, p.y, ideal.y) } else { (p.y, p.x, ideal.x) };
                let want_along = if x_major { ideal.x } else { ideal.y };
                assert_eq!(along as f64, want_along, "{p0} → {p1}: pixel {i} off its column");
                assert!(
                    (across as f64 - ideal_across).abs() <= 0.5 + 1e-12,
                    "{p0} → {p1}: pixel {p} is not the nearest"
                );
            }
            lines += 1;
        }
        assert_eq!(lines, 400);
    }
}
