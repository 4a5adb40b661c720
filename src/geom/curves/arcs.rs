//! Rational circular arcs (lecture section 32): the arc of angle 2φ is the
//! rational quadratic Bézier curve with p_0 = (cos φ, -sin φ),
//! p_1 = (1/cos φ, 0), p_2 = (cos φ, sin φ) (times the radius, about the
//! centre) and weights 1, cos φ, 1; a full circle is three arcs of
//! φ = 60° (w_1 = 1/2) joined as one clamped NURBS with double knots at
//! 1/3 and 2/3.
//!
//! The speed (derived here, checked by the tests): with s = 2t - 1 the
//! arc's point makes the angle θ with tan(θ/2) = s tan(φ/2). Indeed the
//! homogeneous curve is a = (1-t)² p_0 + 2t(1-t) cos φ p_1 + t² p_2,
//! w = (1-t)² + 2t(1-t) cos φ + t²; its x-coordinate is
//! cos φ ((1-t)² + t²) + 2t(1-t), its y-coordinate sin φ (t² - (1-t)²), and
//! x / w, y / w equal (1 - τ²)/(1 + τ²), 2τ/(1 + τ²) for τ = s tan(φ/2)
//! (substitute and simplify with cos φ = (1 - T²)/(1 + T²), T = tan(φ/2)).
//! So dθ/dt = 4T / (1 + s²T²) and the speed is
//! |p'(t)| = 4 r tan(φ/2) / (1 + s² tan²(φ/2)): 2 r sin φ at the ends
//! (= 2 w_1 |p_1 - p_0| / w_0, the rational end derivative) and
//! 4 r tan(φ/2) in the middle, a ratio 2 / (1 + cos φ) (4/3 for the
//! circle's 60°). The circle's three arcs each run over a third of [0, 1],
//! so its speed is three times the arc's.
//!
//! Oracle: the tests check |p(t)| = r to 1e-12 and the speed by the
//! quotient rule against the formula above.

use super::bspline::BSpline;
use super::nurbs::Nurbs;
use glam::{DVec3, DVec4};

/// The homogeneous control points of the arc from angle -φ to φ about the
/// origin in the xy plane, radius r.
pub fn arc(phi: f64, r: f64) -> [DVec4; 3] {
    let (s, c) = phi.sin_cos();
    [DVec4::new(r * c, -r * s, 0.0, 1.0), DVec4::new(r, 0.0, 0.0, c), DVec4::new(r * c, r * s, 0.0, 1.0)]
}

/// Rotate a homogeneous point about z by `angle` and move it by `centre`
/// (in the plane z = centre.z), keeping its weight.
fn place(p: DVec4, angle: f64, centre: DVec3) -> DVec4 {
    let (s, c) = angle.sin_cos();
    let q = DVec3::new(c * p.x - s * p.y, s * p.x + c * p.y, p.z) + centre * p.w;
    q.extend(p.w)
}

/// The circle of radius r about `centre` in the plane z = centre.z,
/// counter-clockwise from (r, 0), as three 120° arcs over t in [0, 1].
pub fn circle(centre: DVec3, r: f64) -> Nurbs {
    let a = arc(std::f64::consts::FRAC_PI_3, r);
    let mut points = Vec::new();
    for k in 0..3 {
        let turn = (2 * k + 1) as f64 * std::f64::consts::FRAC_PI_3;
        let start = if k == 0 { 0 } else { 1 };
        points.extend(a[start..].iter().map(|p| place(*p, turn, centre)));
    }
    let third = 1.0 / 3.0;
    let knots = vec![0.0, 0.0, 0.0, third, third, 2.0 * third, 2.0 * third, 1.0, 1.0, 1.0];
    Nurbs::from_homogeneous(BSpline::new(2, knots, points).expect("the circle's net is valid"))
}

/// The half circle of radius r from angle -90° to 90° about `centre`, as
/// two quarter arcs (φ = 45°, w_1 = √2/2) over [0, 1]: the meridian of a
/// sphere.
pub fn half_circle(centre: DVec3, r: f64) -> Nurbs {
    let a = arc(std::f64::consts::FRAC_PI_4, r);
    let mut points: Vec<DVec4> = a.iter().map(|p| place(*p, -std::f64::consts::FRAC_PI_4, centre)).collect();
    points.extend(a[1..].iter().map(|p| place(*p, std::f64::consts::FRAC_PI_4, centre)));
    let knots = vec![0.0, 0.0, 0.0, 0.5, 0.5, 1.0, 1.0, 1.0];
    Nurbs::from_homogeneous(BSpline::new(2, knots, points).expect("the half circle's net is valid"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derived speed of one arc of half-angle φ at t in [0, 1].
    fn speed(phi: f64, r: f64, t: f64) -> f64 {
        let (s, tan) = (2.0 * t - 1.0, (phi / 2.0).tan());
        4.0 * r * tan / (1.0 + s * s * tan * tan)
    }

    #[test]
    fn a_single_arc_lies_on_the_circle_at_the_derived_speed() {
        let mut worst = (0.0f64, 0.0f64);
        for phi_deg in [10.0, 45.0, 60.0, 80.0f64] {
            let phi = phi_deg.to_radians();
            let a = arc(phi, 2.0);
            let c = Nurbs::from_homogeneous(BSpline::clamped_uniform(2, a.to_vec()).unwrap());
            for k in 0..=64 {
                let t = k as f64 / 64.0;
                let (p, d) = c.point_and_derivative(t);
                worst.0 = worst.0.max((p.length() - 2.0).abs());
                worst.1 = worst.1.max((d.length() - speed(phi, 2.0, t)).abs() / speed(phi, 2.0, t));
                assert!(p.y.atan2(p.x).abs() <= phi + 1e-12);
            }
            let (_, d0) = c.point_and_derivative(0.0);
            assert!((d0.length() - 4.0 * phi.sin()).abs() < 1e-12, "2 r sin φ at the start");
        }
        println!("single arcs: worst radius error {:.1e}, worst relative speed error {:.1e}", worst.0, worst.1);
        assert!(worst.0 < 1e-12 && worst.1 < 1e-12);
    }

    #[test]
    fn the_three_arc_circle_has_radius_r_and_the_predicted_speed() {
        let centre = DVec3::new(0.5, -1.0, 0.25);
        let (r, phi) = (1.5, std::f64::consts::FRAC_PI_3);
        let c = circle(centre, r);
        let mut worst = (0.0f64, 0.0f64);
        let mut last_angle = -1.0;
        for k in 0..=300 {
            let t = k as f64 / 300.0;
            let (p, d) = c.point_and_derivative(t);
            worst.0 = worst.0.max(((p - centre).length() - r).abs());
            let local = (t * 3.0).fract();
            let local = if t == 1.0 { 1.0 } else { local };
            let expected = 3.0 * speed(phi, r, local);
            worst.1 = worst.1.max((d.length() - expected).abs() / expected);
            assert!((p.z - centre.z).abs() < 1e-15);
            let q = p - centre;
            let angle = q.y.atan2(q.x).rem_euclid(std::f64::consts::TAU);
            assert!(k == 300 || angle >= last_angle - 1e-12, "counter-clockwise");
            last_angle = angle;
        }
        println!(
            "circle from 3 arcs: worst |p - c| - r {:.1e}, worst relative speed error {:.1e}; speed at an arc's end {:.6} and middle {:.6} (ratio 4/3)",
            worst.0,
            worst.1,
            c.point_and_derivative(0.0).1.length(),
            c.point_and_derivative(1.0 / 6.0).1.length()
        );
        assert!(worst.0 < 1e-12 && worst.1 < 1e-12);
        let h = half_circle(centre, r);
        for k in 0..=50 {
            let p = h.point(k as f64 / 50.0) - centre;
            assert!((p.length() - r).abs() < 1e-12 && p.x >= -1e-12);
        }
        assert!((h.point(0.0) - centre - DVec3::new(0.0, -r, 0.0)).length() < 1e-12);
    }
}
