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
//! Each element's hemicube may be turned about its normal by a
//! pseudo-random angle, a hash of the element's index (`turned`, the
//! default; `element_frame`): with one orientation for every element, the
//! pixel grid's aliasing of G is the same for neighbouring elements and
//! shows as bands along rows and columns of texels; turned, it is noise
//! from texel to texel, which the lightmap's bilinear filter averages.
//! The ray-cast rows of `reference::form_factors` turn the same way.
//!
//! Oracle: the tests below (the weights sum to π; the point estimates
//! approach the exact ones as pixels shrink; the optimal height), and the
//! form factors of `reference/form_factors.rs` built on these weights
//! against closed forms.

use glam::{DMat3, DVec3};

/// The lecture's choice of height.
pub const LECTURE_HEIGHT: f64 = 1.543;
/// Top-face pixels a side by default: 48, not the lecture's 36, which left
/// the Cornell box's render 2.2% from its path-traced truth over interior
/// pixels where 48 with macroelements of 2 texels leaves 1.75%
/// (tests/radiosity_truth.rs).
pub const DEFAULT_RESOLUTION: u32 = 48;

/// A hemicube of a given resolution and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hemicube {
    /// Pixels a side of the top face (even); the sides have half as many rows.
    pub resolution: u32,
    /// The top face's height C.
    pub height: f64,
    /// Whether each element's hemicube is turned about its normal by its
    /// own angle (`element_frame`).
    pub turned: bool,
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
        Hemicube { resolution, height: LECTURE_HEIGHT, turned: true }
    }

    /// The hemicube frame of element `index` with normal `n`: `frame(n)`,
    /// turned about n by `turn(index)` when the cube is `turned`.
    pub fn element_frame(&self, n: DVec3, index: usize) -> DMat3 {
        if self.turned {
            frame(n) * DMat3::from_rotation_z(turn(index))
        } else {
            frame(n)
        }
    }

    /// Rows of a side face.
    pub fn side_rows(&self) -> u32 {
        self.resolution / 2
    }

    /// The point of face `face` at (s, t): s ∈ [−1, 1] across the face, t
    /// over [−1, 1] on the top face and [0, C] up a side.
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

/// One face as the GPU renders it: a camera at the collocation point
/// looking along `forward` with `up`, the window [l, r] × [b, t] it sees at
/// unit distance (the face's extent), its pixels, and its first row in the
/// element's tile (the top face, then +x, −x, +y, −y, stacked).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceView {
    pub forward: DVec3,
    pub up: DVec3,
    pub window: [f64; 4],
    pub cols: u32,
    pub rows: u32,
    pub tile_row: u32,
}

impl FaceView {
    /// The view's right vector (look_to_rh's x axis).
    pub fn right(&self) -> DVec3 {
        self.forward.cross(self.up).normalize()
    }
}

impl Hemicube {
    /// An element's tile: `resolution` wide, the top face and four sides tall.
    pub fn tile_size(&self) -> (u32, u32) {
        (self.resolution, self.resolution + 4 * self.side_rows())
    }

    /// The five faces as cameras (in the hemicube's frame, z the normal).
    pub fn face_views(&self) -> [FaceView; 5] {
        let (n, rows) = (self.resolution, self.side_rows());
        let axes = [
            (DVec3::Z, DVec3::Y),
            (DVec3::X, DVec3::Z),
            (-DVec3::X, DVec3::Z),
            (DVec3::Y, DVec3::Z),
            (-DVec3::Y, DVec3::Z),
        ];
        std::array::from_fn(|face| {
            let (forward, up) = axes[face];
            let right = forward.cross(up);
            // The window is the face's corners seen at unit distance.
            let (t0, t1) = if face == 0 { (-1.0, 1.0) } else { (0.0, self.height) };
            let corners = [(-1.0, t0), (1.0, t0), (1.0, t1), (-1.0, t1)].map(|(s, t)| self.face_point(face, s, t));
            let (mut lo, mut hi) = (glam::DVec2::splat(f64::INFINITY), glam::DVec2::splat(f64::NEG_INFINITY));
            for c in corners {
                let q = glam::DVec2::new(right.dot(c), up.dot(c)) / forward.dot(c);
                lo = lo.min(q);
                hi = hi.max(q);
            }
            let (cols, face_rows) = if face == 0 { (n, n) } else { (n, rows) };
            let tile_row = if face == 0 { 0 } else { n + (face as u32 - 1) * rows };
            FaceView { forward, up, window: [lo.x, hi.x, lo.y, hi.y], cols, rows: face_rows, tile_row }
        })
    }

    /// Every pixel's weight in tile order (row by row, rows from the top as
    /// the GPU stores them), from the faces' cameras: Lambert's formula for
    /// the pixel's rectangle on the window.
    pub fn tile_weights(&self) -> Vec<f32> {
        let (w, h) = self.tile_size();
        let mut out = vec![0.0f32; (w * h) as usize];
        for f in self.face_views() {
            let [l, r, b, t] = f.window;
            let right = f.right();
            for row in 0..f.rows {
                for col in 0..f.cols {
                    // Vulkan's rows run down: row 0 is the window's top.
                    let corner = |c: f64, rr: f64| {
                        let x = l + (r - l) * c / f.cols as f64;
                        let y = t - (t - b) * rr / f.rows as f64;
                        f.forward + right * x + f.up * y
                    };
                    let (c, rr) = (col as f64, row as f64);
                    let quad = [corner(c, rr), corner(c + 1.0, rr), corner(c + 1.0, rr + 1.0), corner(c, rr + 1.0)];
                    out[((f.tile_row + row) * w + col) as usize] = projected_area(&quad) as f32;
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

/// Element `index`'s angle about its normal, in [0, π/2) (a quarter turn
/// maps the hemicube onto itself): SplitMix64 of the index.
pub fn turn(index: usize) -> f64 {
    let mut z = (index as u64).wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 * std::f64::consts::FRAC_PI_2
}

/// The height C that minimises the sum of squared deviations of the exact
/// pixel weights from their mean, by golden-section search on [0.5, 3].
pub fn optimal_height(resolution: u32) -> f64 {
    let spread = |c: f64| {
        let w: Vec<f64> = Hemicube { resolution, height: c, turned: false }.pixels().iter().map(|p| p.weight).collect();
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
    fn the_faces_cameras_see_the_faces_and_their_weights_are_the_pixels() {
        let h = Hemicube::new(12);
        let tile: f64 = h.tile_weights().iter().map(|&w| w as f64).sum();
        assert!((tile - PI).abs() < 1e-5, "{tile}");
        // Face by face, the same weights as `pixels` (another derivation).
        let views = h.face_views();
        let pixels = h.pixels();
        let (w, _) = h.tile_size();
        for (face, v) in views.iter().enumerate() {
            let from_pixels: f64 = pixels.iter().filter(|p| p.face == face).map(|p| p.weight).sum();
            let weights = h.tile_weights();
            let from_tile: f64 = (0..v.rows * v.cols)
                .map(|k| weights[((v.tile_row + k / v.cols) * w + k % v.cols) as usize] as f64)
                .sum();
            assert!((from_pixels - from_tile).abs() < 1e-5, "face {face}: {from_pixels} vs {from_tile}");
        }
        // The top face at unit distance spans ±1/C.
        let c = h.height;
        assert!((views[0].window[1] - 1.0 / c).abs() < 1e-12 && (views[1].window[3] - c).abs() < 1e-12);
    }

    #[test]
    fn turned_frames_keep_the_normal_and_differ_from_element_to_element() {
        let n = DVec3::new(0.3, -0.5, 0.8).normalize();
        let (turned, fixed) = (Hemicube::new(8), Hemicube { turned: false, ..Hemicube::new(8) });
        let angles: Vec<f64> = (0..64).map(turn).collect();
        for (i, &a) in angles.iter().enumerate() {
            let f = turned.element_frame(n, i);
            assert!((f * DVec3::Z - n).length() < 1e-12 && (f.determinant() - 1.0).abs() < 1e-12);
            assert!((0.0..std::f64::consts::FRAC_PI_2).contains(&a));
            // The frame's x axis is frame(n)'s turned by the angle.
            let x = frame(n) * DVec3::new(a.cos(), a.sin(), 0.0);
            assert!((f * DVec3::X - x).length() < 1e-12);
            assert_eq!(fixed.element_frame(n, i), frame(n));
        }
        // Spread over the quarter turn: every eighth of it holds some.
        assert!((0..8).all(|k| angles.iter().any(|a| (a / std::f64::consts::FRAC_PI_2 * 8.0) as usize == k)));
        assert_eq!(turn(5), turn(5));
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
