//! The distant light around a scene (lecture sections 48–50: image-based
//! lighting): radiance from every direction, as an equirectangular HDR
//! image, a constant (the white furnace) or a built-in analytic sky and
//! ground; with an intensity and a rotation about y.
//!
//! This module describes the environment, turns every source into the one
//! equirectangular image the GPU uploads (`Environment::equirect`), and
//! evaluates the source itself in f64 (`Environment::radiance_f64`, the
//! reference renderer's ground truth); `load.rs` reads and checks image
//! files, `sky.rs` is the analytic sky. The GPU turns the image into cube
//! maps and tables in `render/environment/`, and `reference/ibl.rs`
//! integrates the f64 radiance. Tests: the conventions below (image centre
//! −z, top row +y, the rotation's sense) in this file's tests; the bad
//! files of tests/corpus/environments/ in tests/environments.rs.

mod load;
mod sky;

pub use load::{EnvironmentError, MAX_SIDE, MAX_TEXELS};
pub use sky::{sky_radiance, SKY_HEIGHT, SKY_WIDTH};

use glam::{DMat3, DVec2, DVec3, Mat3, Vec3};
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

/// An equirectangular radiance image: linear RGB, rows top (+y) to
/// bottom (−y). A unit direction d (before the rotation) is at
/// u = ½ + atan2(d.x, −d.z)/(2π), v = acos(d.y)/π, so the image's centre
/// is straight ahead of a camera looking along −z.
#[derive(Debug, Clone, PartialEq)]
pub struct EquirectImage {
    /// The file it came from, for messages.
    pub name: String,
    pub width: u32,
    pub height: u32,
    /// width × height texels, row-major, finite and non-negative.
    pub texels: Vec<[f32; 3]>,
}

/// Where the environment's radiance comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Radiance {
    /// The built-in analytic sky and ground.
    Sky,
    /// The same radiance from every direction.
    Uniform(Vec3),
    Image(Arc<EquirectImage>),
}

/// How the diffuse environment term is computed (the lecture's two ways).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DiffuseMethod {
    /// Section 48: the golden-angle quadrature into an irradiance cube.
    #[default]
    Quadrature,
    /// Section 49: the 9-polynomial fit, 27 floats.
    Polynomial,
}

impl DiffuseMethod {
    pub fn parse(name: &str) -> Option<DiffuseMethod> {
        match name {
            "quadrature" => Some(DiffuseMethod::Quadrature),
            "polynomial" => Some(DiffuseMethod::Polynomial),
            _ => None,
        }
    }

    pub const NAMES: &'static str = "quadrature, polynomial";
}

#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    pub radiance: Radiance,
    /// Multiplies the radiance.
    pub intensity: f32,
    /// Rotation of the environment about +y, degrees (counter-clockwise
    /// seen from above).
    pub rotation_deg: f32,
    pub diffuse: DiffuseMethod,
    /// What the background shows where no surface is: None, the
    /// environment itself; else this radiance.
    pub background: Option<Vec3>,
}

impl Default for Environment {
    /// The built-in sky, unrotated, at intensity 1.
    fn default() -> Self {
        Environment {
            radiance: Radiance::Sky,
            intensity: 1.0,
            rotation_deg: 0.0,
            diffuse: DiffuseMethod::default(),
            background: None,
        }
    }
}

/// The image coordinates (u, v) ∈ [0, 1]² of the unit direction `d` in
/// the source's frame: u = ½ + atan2(d.x, −d.z)/(2π), v = acos(d.y)/π.
pub fn equirect_uv(d: DVec3) -> DVec2 {
    DVec2::new(0.5 + d.x.atan2(-d.z) / (2.0 * PI), d.y.clamp(-1.0, 1.0).acos() / PI)
}

/// The unit direction at image coordinates (u, v): `equirect_uv`'s inverse.
pub fn equirect_direction(uv: DVec2) -> DVec3 {
    let (phi, theta) = ((uv.x - 0.5) * 2.0 * PI, uv.y * PI);
    DVec3::new(theta.sin() * phi.sin(), theta.cos(), -theta.sin() * phi.cos())
}

impl EquirectImage {
    /// `width` × `height` texels, each the mean of `f` over a
    /// `supersample` × `supersample` grid of directions inside it (a box
    /// filter in (u, v)).
    pub fn from_fn(
        name: &str,
        (width, height): (u32, u32),
        supersample: u32,
        f: impl Fn(DVec3) -> DVec3 + Sync,
    ) -> EquirectImage {
        use rayon::prelude::*;
        let n = supersample.max(1);
        let texels = (0..width * height)
            .into_par_iter()
            .map(|i| {
                let (x, y) = (i % width, i / width);
                let mut sum = DVec3::ZERO;
                for (a, b) in (0..n * n).map(|k| (k % n, k / n)) {
                    let u = (x as f64 + (a as f64 + 0.5) / n as f64) / width as f64;
                    let v = (y as f64 + (b as f64 + 0.5) / n as f64) / height as f64;
                    sum += f(equirect_direction(DVec2::new(u, v)));
                }
                (sum / (n * n) as f64).as_vec3().to_array()
            })
            .collect();
        EquirectImage { name: name.into(), width, height, texels }
    }

    /// A tiny image of one radiance everywhere.
    pub fn uniform(radiance: Vec3) -> EquirectImage {
        EquirectImage { name: "uniform".into(), width: 4, height: 2, texels: vec![radiance.to_array(); 8] }
    }

    /// Texel (x, y), row 0 at the top.
    pub fn texel(&self, x: u32, y: u32) -> DVec3 {
        Vec3::from_array(self.texels[(y * self.width + x) as usize]).as_dvec3()
    }

    /// Bilinear interpolation in f64 between texel centres, at
    /// ((x + ½)/width, (y + ½)/height): wrapping in u, clamped in v.
    pub fn sample(&self, uv: DVec2) -> DVec3 {
        let (w, h) = (self.width as f64, self.height as f64);
        let x = uv.x * w - 0.5;
        let y = (uv.y * h - 0.5).clamp(0.0, h - 1.0);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let i0 = x0.rem_euclid(w) as u32;
        let i1 = (i0 + 1) % self.width;
        let j0 = y0 as u32;
        let j1 = (j0 + 1).min(self.height - 1);
        let row = |j| self.texel(i0, j).lerp(self.texel(i1, j), fx);
        row(j0).lerp(row(j1), fy)
    }
}

impl Radiance {
    /// A source as scene files and `--env` write it: `sky`,
    /// `uniform:R,G,B` or the path of a Radiance .hdr or OpenEXR .exr
    /// image, relative to `base` (read and checked here).
    pub fn parse(spec: &str, base: &Path) -> Result<Radiance, EnvironmentError> {
        let spec = spec.trim();
        if spec == "sky" {
            return Ok(Radiance::Sky);
        }
        if let Some(rgb) = spec.strip_prefix("uniform:") {
            let values: Option<Vec<f32>> = rgb.split(',').map(|x| x.trim().parse().ok()).collect();
            return match values.as_deref() {
                Some(&[r, g, b]) if [r, g, b].iter().all(|x| x.is_finite() && *x >= 0.0) => {
                    Ok(Radiance::Uniform(Vec3::new(r, g, b)))
                }
                _ => Err(EnvironmentError::Spec {
                    spec: spec.into(),
                    message: "uniform needs three finite, non-negative numbers: uniform:R,G,B, e.g. uniform:1,1,1"
                        .into(),
                }),
            };
        }
        let lower = spec.to_ascii_lowercase();
        if !(lower.ends_with(".hdr") || lower.ends_with(".exr")) {
            return Err(EnvironmentError::Spec {
                spec: spec.into(),
                message: "write sky, uniform:R,G,B or the path of a Radiance .hdr or OpenEXR .exr image".into(),
            });
        }
        Ok(Radiance::Image(Arc::new(EquirectImage::load(&base.join(spec))?)))
    }
}

impl Environment {
    /// The given source, unrotated, at intensity 1, diffuse by quadrature,
    /// the background the environment itself.
    pub fn new(radiance: Radiance) -> Environment {
        Environment { radiance, ..Default::default() }
    }

    /// The rotation that takes the source's directions to the world's:
    /// `rotation_deg` about +y, counter-clockwise seen from above (glam's
    /// right-handed `from_rotation_y`, which turns +x toward −z).
    pub fn world_from_source(&self) -> Mat3 {
        Mat3::from_rotation_y(self.rotation_deg.to_radians())
    }

    /// A world direction in the source's frame (the rotation undone).
    pub fn to_source(&self, d: DVec3) -> DVec3 {
        DMat3::from_rotation_y(-(self.rotation_deg as f64).to_radians()) * d
    }

    /// Where the unit world direction `d` is in `equirect()`'s image.
    pub fn direction_to_image(&self, d: DVec3) -> DVec2 {
        equirect_uv(self.to_source(d))
    }

    /// The image the GPU uploads, whatever the source: the file's image; a
    /// uniform radiance as a tiny image; the sky rasterised at
    /// SKY_WIDTH × SKY_HEIGHT (computed once). Neither the intensity nor
    /// the rotation is in it.
    pub fn equirect(&self) -> Arc<EquirectImage> {
        match &self.radiance {
            Radiance::Image(image) => image.clone(),
            Radiance::Uniform(c) => Arc::new(EquirectImage::uniform(*c)),
            Radiance::Sky => sky::image(),
        }
    }

    /// The radiance arriving from the unit world direction `d`, in f64,
    /// from the source itself (the analytic sky evaluated analytically, an
    /// image bilinearly), rotated and times the intensity: the reference
    /// renderer's ground truth.
    pub fn radiance_f64(&self, d: DVec3) -> DVec3 {
        let s = self.to_source(d);
        let l = match &self.radiance {
            Radiance::Sky => sky_radiance(s),
            Radiance::Uniform(c) => c.as_dvec3(),
            Radiance::Image(image) => image.sample(equirect_uv(s)),
        };
        l * self.intensity as f64
    }

    /// What a pixel whose ray leaves the scene along `d` shows: the
    /// environment, or the scene's background colour.
    pub fn background_f64(&self, d: DVec3) -> DVec3 {
        self.background.map_or_else(|| self.radiance_f64(d), |b| b.as_dvec3())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 4×2 image whose texels are numbered, to see where directions land.
    fn numbered() -> EquirectImage {
        let texels = (0..8).map(|i| [i as f32, 0.0, 0.0]).collect();
        EquirectImage { name: "numbered".into(), width: 4, height: 2, texels }
    }

    #[test]
    fn the_image_centre_is_minus_z_the_top_row_plus_y_and_u_grows_toward_plus_x() {
        let close = |a: DVec2, b: DVec2| (a - b).length() < 1e-12;
        assert!(close(equirect_uv(DVec3::NEG_Z), DVec2::new(0.5, 0.5)));
        assert!(close(equirect_uv(DVec3::X), DVec2::new(0.75, 0.5)));
        assert!(close(equirect_uv(DVec3::NEG_X), DVec2::new(0.25, 0.5)));
        assert_eq!(equirect_uv(DVec3::Y).y, 0.0);
        assert_eq!(equirect_uv(DVec3::NEG_Y).y, 1.0);
        // +z is the seam, u = 0 ≡ 1.
        assert!((equirect_uv(DVec3::new(1e-9, 0.0, 1.0)).x - 1.0).abs() < 1e-6);
        for d in [DVec3::new(0.3, -0.5, 0.2), DVec3::new(-0.7, 0.1, -0.4), DVec3::new(0.0, 0.9, 0.1)] {
            let d = d.normalize();
            assert!((equirect_direction(equirect_uv(d)) - d).length() < 1e-12, "{d}");
        }
        // Texel rows: the top row is the upper hemisphere.
        let image = numbered();
        assert_eq!(image.sample(equirect_uv(DVec3::new(0.0, 1.0, -1e-3).normalize())).x, 1.5);
        assert_eq!(image.sample(DVec2::new(0.625, 0.25)).x, 2.0);
        assert_eq!(image.sample(DVec2::new(0.625, 0.75)).x, 6.0);
    }

    #[test]
    fn bilinear_sampling_wraps_in_u_and_clamps_in_v() {
        let image = numbered();
        // Half-way between the last column (3) and the first (0) of row 0.
        assert!((image.sample(DVec2::new(0.0, 0.25)).x - 1.5).abs() < 1e-12);
        assert!((image.sample(DVec2::new(1.0, 0.25)).x - 1.5).abs() < 1e-12);
        // Above the first row's centres, the first row.
        assert!((image.sample(DVec2::new(0.375, 0.0)).x - 1.0).abs() < 1e-12);
        // Half-way between rows 0 and 1.
        assert!((image.sample(DVec2::new(0.375, 0.5)).x - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_rotation_turns_the_environment_counter_clockwise_seen_from_above() {
        // A source feature at −z (the image centre), turned by 90°: seen
        // from above (+y, with −z up the page and +x to the right) it
        // moves from the top of the page to the left, to −x.
        let env = Environment { rotation_deg: 90.0, ..Environment::new(Radiance::Sky) };
        let moved = env.world_from_source().as_dmat3() * DVec3::NEG_Z;
        assert!((moved - DVec3::NEG_X).length() < 1e-6, "{moved}");
        assert!((env.to_source(DVec3::NEG_X) - DVec3::NEG_Z).length() < 1e-12);
        assert!((env.direction_to_image(DVec3::NEG_X) - DVec2::new(0.5, 0.5)).length() < 1e-12);
        let image =
            Environment { rotation_deg: 90.0, intensity: 2.0, ..Environment::new(Radiance::Image(numbered().into())) };
        // World −x now shows the source's centre column boundary (texels 1, 2 of row 0 and 5, 6 of row 1).
        assert!((image.radiance_f64(DVec3::NEG_X).x - 2.0 * 3.5).abs() < 1e-12);
    }

    #[test]
    fn every_source_gives_an_image_and_the_uniform_one_is_its_radiance() {
        let c = Vec3::new(0.5, 1.0, 2.0);
        let env = Environment { intensity: 3.0, rotation_deg: 30.0, ..Environment::new(Radiance::Uniform(c)) };
        assert!(env.equirect().texels.iter().all(|t| *t == c.to_array()));
        assert!((env.radiance_f64(DVec3::new(0.3, 0.4, 0.5).normalize()) - 3.0 * c.as_dvec3()).length() < 1e-12);
        let sky = Environment::default().equirect();
        assert_eq!((sky.width, sky.height), (SKY_WIDTH, SKY_HEIGHT));
        let background = Environment { background: Some(Vec3::ONE), ..env };
        assert_eq!(background.background_f64(DVec3::Y), DVec3::ONE);
    }
}
