//! The f64 oracle of glow's blur (lecture section 53): the image convolved
//! with the two-dimensional pixel-integrated Gaussian F_σ(x, y) = N_σ(x)
//! N_σ(y) integrated over each pixel, as one two-dimensional sum over the
//! (2d + 1)² taps (not the GPU's two separable passes), zero outside the
//! image; and the source depth propagated as its minimum over the same
//! square. The pixel integrals come from Simpson's rule on the Gaussian
//! itself, not from erf, so nothing is shared with
//! `render/post/glow_blur.rs`. Used by tests/glow.rs (an impulse, a disc, a
//! source at the frame's edge).

/// ∫_{i−½}^{i+½} N_σ(x) dx by composite Simpson's rule (64 intervals: the
/// error is far below f32's).
pub fn pixel_integral(sigma: f64, i: i64) -> f64 {
    let gauss = |x: f64| (-x * x / (2.0 * sigma * sigma)).exp() / (sigma * (2.0 * std::f64::consts::PI).sqrt());
    let (a, n) = (i as f64 - 0.5, 64);
    let h = 1.0 / n as f64;
    let inner: f64 = (1..n).map(|k| gauss(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 }).sum();
    (gauss(a) + inner + gauss(a + 1.0)) * h / 3.0
}

/// A source image: `size` pixels of (linear RGB, source depth; 1 where
/// none), rows top to bottom.
pub struct Sources {
    pub size: (usize, usize),
    pub pixels: Vec<([f64; 3], f64)>,
}

/// The glow of `sources` on the frame inside it at `offset` of `size`
/// (the sources' image is the frame and a margin): per frame pixel, the
/// blurred RGB over taps i, j in −d..=d and the least depth among them.
pub fn glow(sources: &Sources, sigma: f64, d: i64, offset: (i64, i64), size: (usize, usize)) -> Vec<([f64; 3], f64)> {
    let g: Vec<f64> = (-d..=d).map(|i| pixel_integral(sigma, i)).collect();
    let (sw, sh) = (sources.size.0 as i64, sources.size.1 as i64);
    let mut out = Vec::with_capacity(size.0 * size.1);
    for y in 0..size.1 as i64 {
        for x in 0..size.0 as i64 {
            let (mut rgb, mut depth) = ([0.0; 3], 1.0f64);
            for j in -d..=d {
                for i in -d..=d {
                    let (sx, sy) = (x + offset.0 - i, y + offset.1 - j);
                    if sx < 0 || sy < 0 || sx >= sw || sy >= sh {
                        continue;
                    }
                    let (c, z) = sources.pixels[(sy * sw + sx) as usize];
                    let w = g[(i + d) as usize] * g[(j + d) as usize];
                    for k in 0..3 {
                        rgb[k] += w * c[k];
                    }
                    depth = depth.min(z);
                }
            }
            out.push((rgb, depth));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    /// The pixel integrals tile the line: over ±10σ they sum to 1.
    #[test]
    fn pixel_integrals_sum_to_one() {
        for sigma in [0.5, 2.0, 7.0] {
            let d = (10.0 * sigma) as i64;
            let sum: f64 = (-d..=d).map(|i| super::pixel_integral(sigma, i)).sum();
            eprintln!("σ {sigma}: Σ over ±10σ = {sum:.12}");
            assert!((sum - 1.0).abs() < 1e-9, "{sum}");
        }
    }
}
