//! Lane-Riesenfeld subdivision (lecture section 25) of a uniform B-spline
//! of degree n with integer knots 0..N: double every point, then n
//! averaging steps d_i = (d_(i-1) + d_i) / 2, each dropping the term that
//! vanishes on the domain [n, N-n]. The m points of level l become 2m - n
//! points of the same curve over the knots n/2 + k/2 (k = 0..2m) in the
//! level's halved units, so that the domain stays [n, N-n].
//!
//! Oracle: the tests check one level against de Boor on the halved knots
//! (1e-12, the curve is unchanged), the derived masks of the digest for
//! n = 1 and n = 3, and the convergence of the polygon to the curve (the
//! distance of each point from the curve at its Greville abscissa, printed
//! per level, falling by about 4 per level: O(h²)).

use crate::geom::bezier::Point;

/// One level: doubling, then `degree` averaging steps.
pub fn refine<P: Point>(points: &[P], degree: usize) -> Vec<P> {
    let mut d: Vec<P> = points.iter().flat_map(|p| [*p, *p]).collect();
    for _ in 0..degree {
        d = d.windows(2).map(|w| (w[0] + w[1]) * 0.5).collect();
    }
    d
}

/// The knots of the refined curve with `points_after` points after
/// `levels` levels, in the original units: spacing h = 2^-levels, starting
/// at n (1 - h), so that the domain is the original [n, N-n].
pub fn knots(degree: usize, points_after: usize, levels: u32) -> Vec<f64> {
    let h = 0.5f64.powi(levels as i32);
    let start = degree as f64 * (1.0 - h);
    (0..points_after + degree + 1).map(|k| start + k as f64 * h).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::bspline::BSpline;
    use glam::DVec3;

    fn control() -> Vec<DVec3> {
        (0..8).map(|i| DVec3::new(i as f64, ((i * 7) % 5) as f64 * 0.6, ((i * 3) % 4) as f64 * 0.4)).collect()
    }

    fn uniform(degree: usize, points: Vec<DVec3>) -> BSpline<DVec3> {
        let n = points.len() + degree + 1;
        BSpline::new(degree, (0..n).map(|k| k as f64).collect(), points).unwrap()
    }

    #[test]
    fn one_level_is_the_same_curve_over_the_halved_knots() {
        for degree in 1..=4 {
            let s = uniform(degree, control());
            let mut d = control();
            for level in 1..=3u32 {
                d = refine(&d, degree);
                let r = BSpline::new(degree, knots(degree, d.len(), level), d.clone()).unwrap();
                assert_eq!(r.domain(), s.domain());
                let (a, b) = s.domain();
                let worst = (0..=100)
                    .map(|k| a + (b - a) * k as f64 / 100.0)
                    .map(|t| (r.point(t) - s.point(t)).length())
                    .fold(0.0, f64::max);
                assert!(worst < 1e-12, "degree {degree}, level {level}: {worst}");
            }
        }
    }

    #[test]
    fn the_masks_are_the_derived_ones() {
        let c = control();
        let d1 = refine(&c, 1);
        assert_eq!((d1[0], d1[1]), (c[0], (c[0] + c[1]) * 0.5));
        let d3 = refine(&c, 3);
        // d3[2i - 1] = (c_(i-1) + 6 c_i + c_(i+1)) / 8, d3[2i] = (c_i + c_(i+1)) / 2.
        for i in 1..c.len() - 1 {
            assert!((d3[2 * i - 1] - (c[i - 1] + c[i] * 6.0 + c[i + 1]) / 8.0).length() < 1e-15);
            assert!((d3[2 * i] - (c[i] + c[i + 1]) * 0.5).length() < 1e-15);
        }
    }

    #[test]
    fn the_polygon_converges_to_the_curve_at_second_order() {
        let degree = 3;
        let s = uniform(degree, control());
        let (a, b) = s.domain();
        let mut d = control();
        let mut errors = Vec::new();
        println!("Lane-Riesenfeld, cubic: level, points, max |d_i - s(greville_i)|, ratio");
        for level in 1..=6u32 {
            d = refine(&d, degree);
            let u = knots(degree, d.len(), level);
            let e = (0..d.len())
                .map(|i| (i, u[i + 1..=i + degree].iter().sum::<f64>() / degree as f64))
                .filter(|&(_, g)| a <= g && g <= b)
                .map(|(i, g)| (d[i] - s.point(g)).length())
                .fold(0.0, f64::max);
            let ratio = errors.last().map_or(f64::NAN, |p: &f64| p / e);
            println!("{level:5} {:6} {e:12.3e} {ratio:6.2}", d.len());
            errors.push(e);
        }
        for w in errors.windows(2) {
            let r = w[0] / w[1];
            assert!((3.5..4.5).contains(&r), "ratio {r}");
        }
    }
}
