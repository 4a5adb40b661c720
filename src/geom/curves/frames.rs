//! Rotation-minimising frames along a sampled curve by the double
//! reflection method (Wang, Jüttler, Zheng and Liu, ACM TOG 27(1), 2008):
//! the frame at x_i is reflected in the plane bisecting x_i x_(i+1), then in
//! the plane that takes the reflected tangent to t_(i+1). The result has no
//! twist about the tangent beyond the curve's own (fourth-order accurate).
//! The tube sweeps its circle in these frames (section 29's general sweep
//! with directors r, s and the tangent).
//!
//! Oracle: the tests (orthonormal frames; on a plane curve the frame that
//! starts along the plane's normal stays on it; on a helix the frame's
//! turning about the tangent matches the analytic rotation-minimising
//! frame, whose angle to the Frenet normal is -τ s).

use glam::DVec3;

/// Reference vectors r_i (unit, perpendicular to the unit tangents t_i),
/// starting from `r0` (made perpendicular to t_0).
pub fn rotation_minimising(points: &[DVec3], tangents: &[DVec3], r0: DVec3) -> Vec<DVec3> {
    let mut r = vec![(r0 - tangents[0] * r0.dot(tangents[0])).normalize()];
    for i in 0..points.len() - 1 {
        let ri = r[i];
        let v1 = points[i + 1] - points[i];
        let c1 = v1.dot(v1);
        if c1 == 0.0 {
            r.push(ri);
            continue;
        }
        let rl = ri - v1 * (2.0 / c1 * v1.dot(ri));
        let tl = tangents[i] - v1 * (2.0 / c1 * v1.dot(tangents[i]));
        let v2 = tangents[i + 1] - tl;
        let c2 = v2.dot(v2);
        let next = if c2 == 0.0 { rl } else { rl - v2 * (2.0 / c2 * v2.dot(rl)) };
        // Re-orthogonalise against rounding.
        let t = tangents[i + 1];
        r.push((next - t * next.dot(t)).normalize());
    }
    r
}

/// Any unit vector perpendicular to `t`.
pub fn perpendicular(t: DVec3) -> DVec3 {
    let a = if t.x.abs() < 0.6 { DVec3::X } else { DVec3::Y };
    t.cross(a).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_curve_keeps_the_plane_normal_and_frames_are_orthonormal() {
        let n = 200;
        let (p, t): (Vec<DVec3>, Vec<DVec3>) = (0..=n)
            .map(|i| {
                let a = i as f64 / n as f64 * 5.0;
                (DVec3::new(a.cos() * (1.0 + a), a.sin() * (1.0 + a), 0.0), {
                    let d = DVec3::new(a.cos() - (1.0 + a) * a.sin(), a.sin() + (1.0 + a) * a.cos(), 0.0);
                    d.normalize()
                })
            })
            .unzip();
        let r = rotation_minimising(&p, &t, DVec3::Z);
        for (ri, ti) in r.iter().zip(&t) {
            assert!((ri.length() - 1.0).abs() < 1e-12 && ri.dot(*ti).abs() < 1e-12);
            assert!((*ri - DVec3::Z).length() < 1e-12);
        }
    }

    #[test]
    fn on_a_helix_the_frame_turns_as_the_analytic_rotation_minimising_frame() {
        // x = (a cos s/c, a sin s/c, b s/c), c = √(a² + b²), arc length s;
        // torsion τ = b / c²; the RMF's angle to the Frenet normal is -τ s.
        let (a, b) = (1.0f64, 0.5f64);
        let c = (a * a + b * b).sqrt();
        let n = 400;
        let len = 12.0;
        let frenet_normal = |s: f64| DVec3::new(-(s / c).cos(), -(s / c).sin(), 0.0);
        let (p, t): (Vec<DVec3>, Vec<DVec3>) = (0..=n)
            .map(|i| {
                let s = len * i as f64 / n as f64;
                let (sn, cs) = (s / c).sin_cos();
                (DVec3::new(a * cs, a * sn, b * s / c), DVec3::new(-a * sn / c, a * cs / c, b / c))
            })
            .unzip();
        let r = rotation_minimising(&p, &t, frenet_normal(0.0));
        let tau = b / (c * c);
        let mut worst = 0.0f64;
        for (i, ri) in r.iter().enumerate() {
            let s = len * i as f64 / n as f64;
            let nf = frenet_normal(s);
            let bf = t[i].cross(nf);
            let angle = ri.dot(bf).atan2(ri.dot(nf));
            let pi = std::f64::consts::PI;
            worst = worst.max(((angle + tau * s + pi).rem_euclid(2.0 * pi) - pi).abs());
        }
        println!("helix RMF: worst angle error {worst:.2e} rad over {n} steps");
        assert!(worst < 1e-6);
    }
}
