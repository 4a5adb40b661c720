//! The hemicube (lecture section 51.5): five faces of a box over an
//! element's plane, seen from its collocation point: the top face z = C
//! over [−1, 1]², `resolution` pixels a side, and four sides x = ±1,
//! y = ±1 over z ∈ [0, C], `resolution` × `resolution / 2` pixels. Each
//! pixel's weight is the area of its double projection (onto the unit
//! hemisphere, then onto its base disc): Lambert's formula for the pixel's
//! rectangle, exact, so that the weights of all pixels sum to π. The
//! lecture's point estimates at the pixel centres, C² ΔA / (x² + y² + C²)²
//! on top and z ΔA / (1 + y² + z²)² on a side, are kept to compare.
//!
//! The lecture takes C ≈ 1.543, the height that makes the weights most
//! alike (least sum of squared deviations from their mean);
//! `optimal_height` finds it again by golden-section search, and the test
//! says what it finds.
//!
//! Oracle: the tests below (the weights sum to π; the point estimates
//! approach the exact ones as pixels shrink; the optimal height), and the
//! form factors of `reference/form_factors.rs` built on these weights
//! against closed forms.

use glam::{DMat3, DVec3};

/// The lecture's choice of height.
pub const LECTURE_HEIGHT: f64 = 1.543;
/// Top-face pixels a side by default (the lecture's 36).
pub const DEFAULT_RESOLUTION: u32 = 36;

/// A hemicube of a given resolution and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hemicube {
    /// Pixels a side of the top face (even); the sides have half as many rows.
    pub resolution: u32,
    /// The top face's height C.
    pub height: f64,
}

/// One pixel: its face (0 top, then +x, −x, +y, −y), its centre's
/// direction in the hemicube's frame (z along the normal), and its weight.
#[derive(Debug, Clone, Copy)]
pub struct Pixel {
    pub face: usize,
    pub centre: DVec3,
    pub weight: f64,
    /// The lecture's point estimate of the weight.
    pub point_weight: f64,
}

/// π F of the planar polygon `corners` (seen from the origin, with normal
/// z): Lambert's formula ½ Σ γₖ (z · uₖ), γₖ the angle edge k subtends and
/// uₖ the unit normal of the plane through the origin and edge k.
pub fn projected_area(corners: &[DVec3]) -> f64 {
    let mut sum = 0.0;
    for k in 0..corners.len() {
        let (a, b) = (corners[k], corners[(k + 1) % corners.len()]);
        let c = a.cross(b);
        let gamma = c.length().atan2(a.dot(b));
        if c.length() > 0.0 {
            sum += gamma * c.z / c.length();
        }
    }
    (sum / 2.0).abs()
}

impl Hemicube {
    pub fn new(resolution: u32) -> Hemicube {
        Hemicube { resolution, height: LECTURE_HEIGHT }
    }

    /// Rows of a side face.
    pub fn side_rows(&self) -> u32 {
        self.resolution / 2
    }

    /// The face's frame: the face's centre direction, and the directions of
    /// its pixel columns (u) and rows (v), such that a face point is
    /// centre + s u + t v with s ∈ [−1, 1] and t over the face's extent.
    fn face_point(&self, face: usize, s: f64, t: f64) -> DVec3 {
        let c = self.height;
        match face {
            0 => DVec3::new(s, t, c),
            1 => DVec3::new(1.0, s, t),
            2 => DVec3::new(-1.0, -s, t),
            3 => DVec3::new(-s, 1.0, t),
            _ => DVec3::new(s, -1.0, t),
        }
    }

    /// Every pixel, face by face, row by row.
    pub fn pixels(&self) -> Vec<Pixel> {
        let (n, rows, c) = (self.resolution, self.side_rows(), self.height);
        let mut out = Vec::with_capacity((n * n + 4 * n * rows) as usize);
        for face in 0..5 {
            let (cols, rows, t0, t1) = if face == 0 { (n, n, -1.0, 1.0) } else { (n, rows, 0.0, c) };
            let (ds, dt) = (2.0 / cols as f64, (t1 - t0) / rows as f64);
            for j in 0..rows {
                for i in 0..cols {
                    let (s0, tt0) = (-1.0 + i as f64 * ds, t0 + j as f64 * dt);
                    let corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
                        .map(|(a, b)| self.face_point(face, s0 + a * ds, tt0 + b * dt));
                    let centre = self.face_point(face, s0 + ds / 2.0, tt0 + dt / 2.0);
                    let r2 = centre.length_squared();
                    let point_weight =
                        if face == 0 { c * c * ds * dt / (r2 * r2) } else { centre.z * ds * dt / (r2 * r2) };
                    out.push(Pixel { face, centre, weight: projected_area(&corners), point_weight });
                }
            }
        }
        out
    }
}

/// A frame with `n` as its z axis (for turning hemicube directions into
/// the world).
pub fn frame(n: DVec3) -> DMat3 {
    let t = if n.x.abs() < 0.9 { DVec3::X } else { DVec3::Y };
    let u = t.cross(n).normalize();
    DMat3::from_cols(u, n.cross(u), n)
}

/// The height C that minimises the sum of squared deviations of the exact
/// pixel weights from their mean, by golden-section search on [0.5, 3].
pub fn optimal_height(resolution: u32) -> f64 {
    let spread = |c: f64| {
        let w: Vec<f64> = Hemicube { resolution, height: c }.pixels().iter().map(|p| p.weight).collect();
        let mean = w.iter().sum::<f64>() / w.len() as f64;
        w.iter().map(|x| (x - mean).powi(2)).sum::<f64>()
    };
    let phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (0.5, 3.0);
    for _ in 0..60 {
        let (x1, x2) = (b - phi * (b - a), a + phi * (b - a));
        if spread(x1) < spread(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    (a + b) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_exact_weights_sum_to_pi_and_the_point_weights_approach_them() {
        let mut errors = Vec::new();
        for resolution in [8, 36, 72] {
            let h = Hemicube::new(resolution);
            let pixels = h.pixels();
            assert_eq!(pixels.len() as u32, resolution * resolution + 4 * resolution * h.side_rows());
            let exact: f64 = pixels.iter().map(|p| p.weight).sum();
            let point: f64 = pixels.iter().map(|p| p.point_weight).sum();
            let worst = pixels.iter().map(|p| (p.point_weight / p.weight - 1.0).abs()).fold(0.0, f64::max);
            println!("{resolution}: exact weights sum to π + {:.1e}; point weights to {point:.6}, worst pixel {worst:.2e} off", exact - PI);
            assert!((exact - PI).abs() < 1e-9, "{exact}");
            errors.push((point - PI).abs());
        }
        // The midpoint rule's error falls with the square of the pixel size.
        assert!(errors[1] < errors[0] / 10.0 && errors[2] < errors[1] / 3.0, "{errors:?}");
        // The lecture's 36: 3888 pixels, as its reduction counts them.
        assert_eq!(Hemicube::new(36).pixels().len(), 3888);
    }

    #[test]
    fn the_most_even_height_is_near_the_lectures() {
        let c = optimal_height(DEFAULT_RESOLUTION);
        println!(
            "the height that evens the weights of a 36-pixel hemicube: C = {c:.4} (the lecture: {LECTURE_HEIGHT})"
        );
        assert!((c - LECTURE_HEIGHT).abs() < 0.05, "C = {c}");
    }

    #[test]
    fn a_frame_takes_z_to_the_normal() {
        for n in [DVec3::Z, DVec3::X, DVec3::new(0.3, -0.5, 0.8).normalize()] {
            let f = frame(n);
            assert!((f * DVec3::Z - n).length() < 1e-12);
            assert!((f.determinant() - 1.0).abs() < 1e-12);
        }
    }
}
