//! Bézier curves and tensor-product patches (lecture sections 22 and 26):
//! evaluation by de Casteljau's algorithm (with the first derivative from
//! its last two points) and by the lecture's Horner scheme, subdivision at
//! t, degree elevation, and the partial derivatives of a patch from its
//! difference nets. The curve functions take any `Point` (Cartesian DVec3,
//! homogeneous DVec4 for rational curves, or f64).
//!
//! Oracle: the tests check de Casteljau against Horner and against the
//! Bernstein sum, the derivative against the hodograph and central
//! differences, subdivision and elevation by re-evaluating (1e-12), and the
//! partials against central differences.

use glam::DVec3;
use std::ops::{Add, Mul, Sub};

/// A control point: anything closed under affine combinations.
pub trait Point: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}
impl<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>> Point for T {}

/// One de Casteljau step on every pair: (1 - t) p_i + t p_{i+1}.
fn lerp_step<P: Point>(p: &mut Vec<P>, t: f64) {
    for i in 0..p.len() - 1 {
        p[i] = p[i] * (1.0 - t) + p[i + 1] * t;
    }
    p.pop();
}

/// de Casteljau: repeated linear interpolation, O(n²).
pub fn de_casteljau<P: Point>(points: &[P], t: f64) -> P {
    let mut p = points.to_vec();
    while p.len() > 1 {
        lerp_step(&mut p, t);
    }
    p[0]
}

/// p(t) and p'(t) = n (p_1^(n-1) - p_0^(n-1)), from the same scheme.
pub fn point_and_derivative<P: Point>(points: &[P], t: f64) -> (P, P) {
    let n = points.len() - 1;
    if n == 0 {
        return (points[0], points[0] * 0.0);
    }
    let mut p = points.to_vec();
    while p.len() > 2 {
        lerp_step(&mut p, t);
    }
    (p[0] * (1.0 - t) + p[1] * t, (p[1] - p[0]) * n as f64)
}

/// Subdivision at t (the lecture's in-place scheme): the left arc
/// p_0^(0), p_0^(1), .., p_0^(n) and the right arc p_0^(n), p_1^(n-1), ..,
/// p_n^(0), each a Bézier curve over [0, 1] of the same degree.
pub fn subdivide<P: Point>(points: &[P], t: f64) -> (Vec<P>, Vec<P>) {
    let mut p = points.to_vec();
    let mut left = vec![p[0]];
    let mut right = vec![p[p.len() - 1]];
    while p.len() > 1 {
        lerp_step(&mut p, t);
        left.push(p[0]);
        right.push(p[p.len() - 1]);
    }
    right.reverse();
    (left, right)
}

/// Degree elevation: the same curve with n + 2 points,
/// p̂_i = i/(n+1) p_{i-1} + (n+1-i)/(n+1) p_i.
pub fn elevate<P: Point>(points: &[P]) -> Vec<P> {
    let n1 = points.len() as f64;
    let last = points.len() - 1;
    let mut out = vec![points[0]];
    for i in 1..=last {
        let a = i as f64 / n1;
        out.push(points[i - 1] * a + points[i] * (1.0 - a));
    }
    out.push(points[last]);
    out
}

/// The lecture's Horner scheme in the Bernstein basis, O(n):
/// p = s p + C(n, i) t^i p_i with s = 1 - t, binomials updated as
/// C(n, i+1) = C(n, i) (n - i) / (i + 1).
pub fn horner<P: Point>(points: &[P], t: f64) -> P {
    let n = points.len() - 1;
    let s = 1.0 - t;
    let mut p = points[0];
    let mut d = t;
    let mut b = n as f64;
    for (i, q) in points.iter().enumerate().skip(1) {
        p = p * s + *q * (b * d);
        d *= t;
        b = b * (n - i) as f64 / (i + 1) as f64;
    }
    p
}

/// Derivative control points: n (p_{i+1} - p_i).
pub fn hodograph<P: Point>(points: &[P]) -> Vec<P> {
    let n = (points.len() - 1) as f64;
    points.windows(2).map(|w| (w[1] - w[0]) * n).collect()
}

/// A bicubic patch's 4x4 control net, `net[i][j]` with i along u.
pub type Net = [[DVec3; 4]; 4];

/// p(u, v) by curves: each row in v, then the results in u.
pub fn patch_point(net: &Net, u: f64, v: f64, eval: fn(&[DVec3], f64) -> DVec3) -> DVec3 {
    let rows: Vec<DVec3> = net.iter().map(|row| eval(row, v)).collect();
    eval(&rows, u)
}

/// The partials (p_u, p_v) at (u, v), by de Casteljau on the difference nets.
pub fn patch_partials(net: &Net, u: f64, v: f64) -> (DVec3, DVec3) {
    let rows: Vec<DVec3> = net.iter().map(|row| de_casteljau(row, v)).collect();
    let pu = de_casteljau(&hodograph(&rows), u);
    let columns: Vec<DVec3> = (0..4).map(|j| de_casteljau(&[net[0][j], net[1][j], net[2][j], net[3][j]], u)).collect();
    let pv = de_casteljau(&hodograph(&columns), v);
    (pu, pv)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bernstein(points: &[DVec3], t: f64) -> DVec3 {
        let n = points.len() - 1;
        let mut binom = 1.0;
        let mut sum = DVec3::ZERO;
        for (i, p) in points.iter().enumerate() {
            sum += *p * binom * t.powi(i as i32) * (1.0 - t).powi((n - i) as i32);
            binom = binom * (n - i) as f64 / (i + 1) as f64;
        }
        sum
    }

    fn curve() -> Vec<DVec3> {
        vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 2.0, -1.0),
            DVec3::new(3.0, -1.0, 0.5),
            DVec3::new(4.0, 1.0, 2.0),
            DVec3::new(5.5, 0.0, -0.5),
        ]
    }

    #[test]
    fn de_casteljau_horner_and_the_bernstein_sum_agree() {
        let c = curve();
        for k in 0..=20 {
            let t = k as f64 / 20.0;
            let a = de_casteljau(&c, t);
            assert!((a - horner(&c, t)).length() < 1e-12, "t = {t}");
            assert!((a - bernstein(&c, t)).length() < 1e-12, "t = {t}");
        }
        assert_eq!(de_casteljau(&c, 0.0), c[0]);
        assert!((de_casteljau(&c, 1.0) - c[4]).length() < 1e-12);
    }

    #[test]
    fn the_derivative_subdivision_and_elevation_keep_the_curve() {
        let c = curve();
        let mut worst = [0.0f64; 4];
        for k in 0..=40 {
            let t = k as f64 / 40.0;
            let (p, d) = point_and_derivative(&c, t);
            worst[0] = worst[0].max((p - bernstein(&c, t)).length());
            worst[1] = worst[1].max((d - bernstein(&hodograph(&c), t)).length());
            let (left, right) = subdivide(&c, 0.3);
            let q = if t <= 0.3 { de_casteljau(&left, t / 0.3) } else { de_casteljau(&right, (t - 0.3) / 0.7) };
            worst[2] = worst[2].max((q - p).length());
            let e = elevate(&elevate(&c));
            assert_eq!(e.len(), c.len() + 2);
            worst[3] = worst[3].max((de_casteljau(&e, t) - p).length());
        }
        println!("point, derivative, subdivision, elevation: worst differences {worst:?}");
        assert!(worst.iter().all(|&w| w < 1e-12), "{worst:?}");
        let h = 1e-6;
        let central = (de_casteljau(&c, 0.4 + h) - de_casteljau(&c, 0.4 - h)) / (2.0 * h);
        assert!((point_and_derivative(&c, 0.4).1 - central).length() < 1e-6);
    }

    #[test]
    fn patch_partials_match_central_differences() {
        let mut net = [[DVec3::ZERO; 4]; 4];
        for (i, row) in net.iter_mut().enumerate() {
            for (j, p) in row.iter_mut().enumerate() {
                *p = DVec3::new(i as f64, j as f64, ((i * 3 + j * 5) % 7) as f64 * 0.3);
            }
        }
        let (u, v, h) = (0.37, 0.61, 1e-6);
        let (pu, pv) = patch_partials(&net, u, v);
        let du = (patch_point(&net, u + h, v, de_casteljau) - patch_point(&net, u - h, v, de_casteljau)) / (2.0 * h);
        let dv = (patch_point(&net, u, v + h, de_casteljau) - patch_point(&net, u, v - h, de_casteljau)) / (2.0 * h);
        assert!((pu - du).length() < 1e-6 && (pv - dv).length() < 1e-6);
    }
}
