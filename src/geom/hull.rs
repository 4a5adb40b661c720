//! Planar convex hulls by Graham's scan (Andrew's monotone-chain form) and
//! the minimum-area bounding
//! rectangle of a convex polygon (lecture section 51.3: a chart's projected
//! vertices, then the rotation that fits them in the smallest rectangle).
//! The rectangle has a side along one of the hull's edges (Freeman and
//! Shapira), so each edge direction is tried: O(h²) for h hull vertices,
//! which chart hulls keep small (rotating calipers would make it O(h)).
//! Oracle: the tests below (every point inside the hull, hull vertices
//! convex; the rectangle against a brute-force search over angles).

use glam::DVec2;

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// The convex hull, counter-clockwise, without collinear vertices, by
/// Andrew's monotone chain (Graham's scan over points sorted by x then y
/// instead of by angle: the lexicographic order is total, where an angle
/// order from floating-point cross products is not for nearly collinear
/// points). Fewer than three distinct points give those points.
pub fn graham(points: &[DVec2]) -> Vec<DVec2> {
    let mut pts: Vec<DVec2> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<DVec2> = Vec::with_capacity(2 * pts.len());
    // The lower chain left to right, then the upper chain right to left.
    for pass in [pts.clone(), pts.iter().rev().copied().collect()] {
        let start = hull.len();
        for p in pass {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop(); // the chain's last point starts the next one
    }
    hull
}

/// A rectangle of the plane: the rotation `angle` (radians) takes its
/// sides to the axes; then it spans `min`..`min + size` with size.x ≥ size.y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rectangle {
    pub angle: f64,
    pub min: DVec2,
    pub size: DVec2,
}

impl Rectangle {
    /// A point in the rectangle's own frame (rotated by `angle`).
    pub fn to_frame(&self, p: DVec2) -> DVec2 {
        DVec2::from_angle(self.angle).rotate(p) - self.min
    }
}

/// The smallest-area rectangle holding the convex polygon `hull`
/// (counter-clockwise), turned so that width ≥ height.
pub fn min_area_rectangle(hull: &[DVec2]) -> Rectangle {
    let fit = |angle: f64| {
        let r = DVec2::from_angle(angle);
        let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
        for &p in hull {
            let q = r.rotate(p);
            lo = lo.min(q);
            hi = hi.max(q);
        }
        Rectangle { angle, min: lo, size: hi - lo }
    };
    let mut best = fit(0.0);
    for i in 0..hull.len() {
        let e = hull[(i + 1) % hull.len()] - hull[i];
        if e.length_squared() == 0.0 {
            continue;
        }
        // Turn the edge onto the x axis.
        let r = fit(-e.y.atan2(e.x));
        if r.size.x * r.size.y < best.size.x * best.size.y {
            best = r;
        }
    }
    if best.size.x < best.size.y {
        // A quarter turn more swaps the sides.
        best = fit(best.angle + std::f64::consts::FRAC_PI_2);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_points(random: &mut crate::test_random::Lcg, n: usize) -> Vec<DVec2> {
        (0..n).map(|_| DVec2::new(random.unit() * 3.0 - 1.0, random.unit() * 2.0 + 0.5)).collect()
    }

    #[test]
    fn the_hull_is_convex_and_holds_every_point() {
        let mut seed = crate::test_random::Lcg(5);
        for n in [3, 4, 10, 100] {
            let pts = random_points(&mut seed, n);
            let hull = graham(&pts);
            for i in 0..hull.len() {
                let (a, b, c) = (hull[i], hull[(i + 1) % hull.len()], hull[(i + 2) % hull.len()]);
                assert!(cross(a, b, c) > 0.0, "a reflex or collinear vertex");
                for &p in &pts {
                    assert!(cross(a, b, p) >= -1e-12, "{p} outside");
                }
            }
        }
        // A square with points on its sides and inside: its four corners.
        let mut square: Vec<DVec2> =
            [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.5, 0.0), (0.5, 0.5), (0.0, 0.5)]
                .map(|(x, y)| DVec2::new(x, y))
                .to_vec();
        square.push(square[0]);
        assert_eq!(graham(&square).len(), 4);
    }

    #[test]
    fn the_rectangle_is_the_smallest_over_all_angles_and_wider_than_tall() {
        let mut seed = crate::test_random::Lcg(11);
        for _ in 0..20 {
            let hull = graham(&random_points(&mut seed, 12));
            let r = min_area_rectangle(&hull);
            assert!(r.size.x >= r.size.y);
            for &p in &hull {
                let q = r.to_frame(p);
                assert!(q.x >= -1e-9 && q.y >= -1e-9 && q.x <= r.size.x + 1e-9 && q.y <= r.size.y + 1e-9);
            }
            let brute = (0..3600)
                .map(|k| {
                    let rot = DVec2::from_angle(k as f64 / 3600.0 * std::f64::consts::PI);
                    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
                    for &p in &hull {
                        lo = lo.min(rot.rotate(p));
                        hi = hi.max(rot.rotate(p));
                    }
                    (hi - lo).x * (hi - lo).y
                })
                .fold(f64::INFINITY, f64::min);
            assert!(r.size.x * r.size.y <= brute * (1.0 + 1e-9), "{} > {brute}", r.size.x * r.size.y);
        }
        // A thin diagonal strip fits a thin rectangle along it.
        let strip = graham(&[DVec2::ZERO, DVec2::new(4.0, 4.0), DVec2::new(4.1, 3.9), DVec2::new(0.1, -0.1)]);
        let r = min_area_rectangle(&strip);
        assert!((r.size.x - 32f64.sqrt()).abs() < 1e-9 && r.size.y < 0.15, "{r:?}");
    }
}
