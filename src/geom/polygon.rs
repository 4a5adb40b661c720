//! Sutherland–Hodgman clipping of a polygon by a convex one, with the area
//! and centroid of the result (lecture section 51.3: a texel's square
//! clipped by a triangle's image in the lightmap gives the element's weight
//! and, through the centroid, its collocation point). Oracle: the tests
//! below (areas of known overlaps, and a Monte Carlo estimate).

use glam::DVec2;

/// `subject` clipped by the convex, counter-clockwise `clipper`.
pub fn clip(subject: &[DVec2], clipper: &[DVec2]) -> Vec<DVec2> {
    let mut out = subject.to_vec();
    for i in 0..clipper.len() {
        if out.is_empty() {
            break;
        }
        let (a, b) = (clipper[i], clipper[(i + 1) % clipper.len()]);
        let inside = |p: DVec2| (b - a).perp_dot(p - a) >= 0.0;
        let input = std::mem::take(&mut out);
        for j in 0..input.len() {
            let (p, q) = (input[j], input[(j + 1) % input.len()]);
            let crossing = || {
                let (dp, dq) = ((b - a).perp_dot(p - a), (b - a).perp_dot(q - a));
                p + (q - p) * (dp / (dp - dq))
            };
            match (inside(p), inside(q)) {
                (true, true) => out.push(q),
                (true, false) => out.push(crossing()),
                (false, true) => {
                    out.push(crossing());
                    out.push(q);
                }
                (false, false) => {}
            }
        }
    }
    out
}

/// The corners (min, max) of the points' axis-aligned bounding box.
pub fn bounds(points: &[DVec2]) -> (DVec2, DVec2) {
    let start = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    points.iter().fold(start, |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Signed area (positive counter-clockwise).
pub fn area(polygon: &[DVec2]) -> f64 {
    (0..polygon.len()).map(|i| polygon[i].perp_dot(polygon[(i + 1) % polygon.len()])).sum::<f64>() / 2.0
}

/// The centroid of a polygon of non-zero area.
pub fn centroid(polygon: &[DVec2]) -> DVec2 {
    let a = area(polygon);
    let sum: DVec2 = (0..polygon.len())
        .map(|i| {
            let (p, q) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            (p + q) * p.perp_dot(q)
        })
        .sum();
    sum / (6.0 * a)
}

/// The square [x, x + 1] × [y, y + 1], counter-clockwise.
pub fn texel(x: f64, y: f64) -> [DVec2; 4] {
    [DVec2::new(x, y), DVec2::new(x + 1.0, y), DVec2::new(x + 1.0, y + 1.0), DVec2::new(x, y + 1.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_clipped_by_triangles_has_the_overlap_area_and_centroid() {
        let square = texel(0.0, 0.0);
        // The lower-left half.
        let half = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 0.0), DVec2::new(0.0, 1.0)];
        let c = clip(&square, &half);
        assert!((area(&c) - 0.5).abs() < 1e-12);
        assert!((centroid(&c) - DVec2::splat(1.0 / 3.0)).length() < 1e-12);
        // A big triangle holds it: all of it.
        let big = [DVec2::new(-5.0, -5.0), DVec2::new(10.0, -5.0), DVec2::new(-5.0, 10.0)];
        assert!((area(&clip(&square, &big)) - 1.0).abs() < 1e-12);
        // A triangle elsewhere: nothing.
        let away = [DVec2::new(3.0, 3.0), DVec2::new(4.0, 3.0), DVec2::new(3.0, 4.0)];
        assert!(clip(&square, &away).len() < 3 || area(&clip(&square, &away)).abs() < 1e-12);
    }

    #[test]
    fn clipped_areas_match_a_monte_carlo_count() {
        let mut random = crate::test_random::Lcg(17);
        let mut next = || random.unit();
        for _ in 0..20 {
            let mut tri = [0; 3].map(|_| DVec2::new(next() * 2.0 - 0.5, next() * 2.0 - 0.5));
            if area(&tri) < 0.0 {
                tri.swap(1, 2);
            }
            let exact = area(&clip(&texel(0.0, 0.0), &tri));
            let inside = |p: DVec2| (0..3).all(|i| (tri[(i + 1) % 3] - tri[i]).perp_dot(p - tri[i]) >= 0.0);
            let n = 200;
            let hits = (0..n * n)
                .filter(|k| inside(DVec2::new((k % n) as f64 + 0.5, (k / n) as f64 + 0.5) / n as f64))
                .count();
            assert!((exact - hits as f64 / (n * n) as f64).abs() < 0.01, "{exact} vs {}", hits as f64 / (n * n) as f64);
        }
    }
}
