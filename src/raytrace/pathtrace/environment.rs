//! The environment as the path tracer lights with it (the distant light of
//! lecture sections 48–50, met by the rendering equation of section 44):
//! its equirectangular image (`Environment::equirect`, halved as the IBL
//! precompute halves it past `MAX_UPLOAD_SIDE`) in a storage buffer, and
//! a 2D piecewise-constant distribution over its texels for next-event
//! estimation, built here on the CPU: texel (x, y) is drawn with
//! probability ∝ luminance × sin θ_y (θ_y its row's centre), by a marginal
//! CDF over the rows and a conditional CDF within each row; a direction
//! drawn uniformly in the texel's (u, v) rectangle then has solid-angle
//! pdf p(x, y) · W · H / (2π² sin θ). The shader
//! (shaders/raytrace/environment_light.glsl) draws from it, evaluates the
//! pdf of any direction from the same CDF differences (so the pdf it
//! weights by is the one it samples with), and reads the radiance by
//! bilinear interpolation between texel centres, wrapping in u and clamped
//! in v, as `EquirectImage::sample` does for the CPU reference.
//!
//! Why the image itself and not the IBL's radiance cube: the path tracer
//! is the project's ground truth, so it reads the source at its own
//! resolution up to `MAX_UPLOAD_SIDE` (past it, halved as the IBL's upload
//! is, so that the buffer stays within the storage-buffer range: an 8K
//! HDR would be 512 MiB of RGBA32F, past lavapipe's 128 MiB), the way
//! `Environment::radiance_f64` (its oracle's) does, and the
//! distribution's texels are the radiance's texels (one fetch gives both);
//! the cube is a resampling of it at a quarter of its width. Only images
//! within the side are tested against the reference (the studio image,
//! 512 × 256).
//!
//! Buffers: `texels` (RGBA32F a texel: rgb the radiance before the
//! intensity, a the conditional CDF up to and including it), `rows` (a
//! header of three vec4, then the marginal CDF a row): the intensity (0:
//! no environment) and the rotation's cosine and sine; the background's
//! radiance, w 1 to show the environment instead; the image's width and
//! height. A scene without an environment gets one black texel.
//!
//! Oracle: the tests below (the CDFs against the texels' weights) and
//! tests/raytrace_environment.rs (the white furnace; the sky and an image
//! against `reference::pathtrace`, which adds the environment on escape
//! only; MIS against escape-only).

use crate::render::environment::{within_side, MAX_UPLOAD_SIDE};
use crate::scene::environment::{Environment, EquirectImage};
use glam::{DVec3, Vec4};

/// Rec. 709 luminance, the weight the distribution draws texels by.
fn luminance(c: DVec3) -> f64 {
    c.dot(DVec3::new(0.2126, 0.7152, 0.0722))
}

/// The path tracer's environment, ready for upload.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentLight {
    /// A texel: rgb the radiance, a the conditional CDF.
    pub texels: Vec<Vec4>,
    /// The header's 12 floats, then the marginal CDF.
    pub rows: Vec<f32>,
}

impl EnvironmentLight {
    /// The light of `environment` (None: black, intensity 0).
    pub fn new(environment: Option<&Environment>) -> EnvironmentLight {
        let Some(env) = environment else {
            let header = [[0.0; 4], [0.0; 4], [1.0, 1.0, 0.0, 0.0]];
            return EnvironmentLight { texels: vec![Vec4::ZERO], rows: [header.concat(), vec![1.0]].concat() };
        };
        let image = env.equirect();
        let image = within_side(&image, MAX_UPLOAD_SIDE);
        let (texels, marginal) = distribution(&image);
        let angle = env.rotation_deg.to_radians();
        let background = env.background.map_or([0.0, 0.0, 0.0, 1.0], |b| b.extend(0.0).to_array());
        let header = [
            [env.intensity, angle.cos(), angle.sin(), 0.0],
            background,
            [image.width as f32, image.height as f32, 0.0, 0.0],
        ];
        EnvironmentLight { texels, rows: [header.concat(), marginal].concat() }
    }
}

/// Each texel with its row's conditional CDF, and the marginal CDF over
/// the rows (each ending at exactly 1; a black row's CDF is uniform, and
/// it is never drawn).
fn distribution(image: &EquirectImage) -> (Vec<Vec4>, Vec<f32>) {
    let (w, h) = (image.width, image.height);
    let mut texels = Vec::with_capacity((w * h) as usize);
    let mut row_sums = Vec::with_capacity(h as usize);
    for y in 0..h {
        let sin = ((y as f64 + 0.5) / h as f64 * std::f64::consts::PI).sin();
        let weights: Vec<f64> = (0..w).map(|x| luminance(image.texel(x, y)).max(0.0) * sin).collect();
        let sum: f64 = weights.iter().sum();
        let mut running = 0.0;
        for (x, weight) in weights.iter().enumerate() {
            running += weight;
            let cdf = if x as u32 == w - 1 {
                1.0
            } else if sum > 0.0 {
                running / sum
            } else {
                (x + 1) as f64 / w as f64
            };
            texels.push(image.texel(x as u32, y).as_vec3().extend(cdf as f32));
        }
        row_sums.push(sum);
    }
    let total: f64 = row_sums.iter().sum();
    let mut running = 0.0;
    let marginal = (row_sums.iter().enumerate())
        .map(|(y, s)| {
            running += s;
            match (y as u32 == h - 1, total > 0.0) {
                (true, _) => 1.0,
                (false, true) => (running / total) as f32,
                (false, false) => (y + 1) as f32 / h as f32,
            }
        })
        .collect();
    (texels, marginal)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::environment::Radiance;
    use std::f64::consts::PI;

    /// A texel's probability from the CDFs, as the shader takes it.
    fn probability(light: &EnvironmentLight, w: usize, (x, y): (usize, usize)) -> f64 {
        let marginal = &light.rows[12..];
        let row = marginal[y] as f64 - if y > 0 { marginal[y - 1] as f64 } else { 0.0 };
        let cdf = |x: usize| light.texels[y * w + x].w as f64;
        row * (cdf(x) - if x > 0 { cdf(x - 1) } else { 0.0 })
    }

    #[test]
    fn the_cdfs_draw_each_texel_by_its_luminance_times_sin_theta() {
        let (w, h) = (8usize, 4usize);
        let texels = (0..w * h).map(|i| [(i % 5) as f32, (i % 3) as f32 * 0.5, 0.25]).collect();
        let image = EquirectImage { name: "test".into(), width: w as u32, height: h as u32, texels };
        let env = Environment { intensity: 2.0, rotation_deg: 90.0, ..Environment::new(Radiance::Image(image.into())) };
        let light = EnvironmentLight::new(Some(&env));
        let image = env.equirect();
        let weight =
            |x: usize, y: usize| luminance(image.texel(x as u32, y as u32)) * ((y as f64 + 0.5) / h as f64 * PI).sin();
        let total: f64 = (0..w * h).map(|i| weight(i % w, i / w)).sum();
        let mut worst = 0.0f64;
        for i in 0..w * h {
            let (x, y) = (i % w, i / w);
            worst = worst.max((probability(&light, w, (x, y)) - weight(x, y) / total).abs());
        }
        eprintln!("largest texel probability error: {worst:.2e}");
        assert!(worst < 1e-6, "{worst}");
        assert_eq!(&light.rows[..4], &[2.0, 90f32.to_radians().cos(), 1.0, 0.0]);
        assert_eq!(&light.rows[4..12], &[0.0, 0.0, 0.0, 1.0, w as f32, h as f32, 0.0, 0.0]);
        assert_eq!(light.rows.len(), 12 + h);
        assert!(light.texels.iter().skip(w - 1).step_by(w).all(|t| t.w == 1.0) && light.rows[12 + h - 1] == 1.0);
        // The radiance is the image's, before the intensity.
        assert_eq!(light.texels[9].truncate(), glam::Vec3::from_array(image.texels[9]));
    }

    #[test]
    fn a_uniform_environment_is_drawn_by_sin_theta_and_none_is_black() {
        let env =
            Environment { background: Some(glam::Vec3::ONE), ..Environment::new(Radiance::Uniform(glam::Vec3::ONE)) };
        let light = EnvironmentLight::new(Some(&env));
        // Two rows at θ = π/4 and 3π/4: half each.
        assert_eq!(&light.rows[12..], &[0.5, 1.0]);
        assert_eq!(&light.rows[4..8], &[1.0, 1.0, 1.0, 0.0]);
        let none = EnvironmentLight::new(None);
        assert_eq!((none.rows[0], none.texels.len()), (0.0, 1));
    }
}
