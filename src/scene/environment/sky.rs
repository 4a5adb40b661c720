//! The built-in daylight: an analytic sky and ground (`sky_radiance`),
//! the default environment. A blue gradient from the zenith to a pale
//! horizon, a sun disc (bright but finite, its edge softened over 1°)
//! with a halo, 35° up and behind a camera that looks along −z, and a
//! brownish-grey ground below a horizon blended over ±1°. Every piece
//! is continuous, so the raster the GPU gets (`image`, box-filtered)
//! and the analytic function the reference integrates differ only by
//! the raster's resolution. A white Lambert surface facing up reflects
//! about 1.3–1.6 (RGB; the tests below print it).

use super::EquirectImage;
use glam::DVec3;
use std::sync::{Arc, OnceLock};

/// The sky's raster, texels.
pub const SKY_WIDTH: u32 = 512;
pub const SKY_HEIGHT: u32 = 256;

const ZENITH: DVec3 = DVec3::new(0.30, 0.45, 0.80);
const HORIZON: DVec3 = DVec3::new(0.85, 0.90, 1.00);
const GROUND: DVec3 = DVec3::new(0.26, 0.22, 0.17);
const SUN: DVec3 = DVec3::new(800.0, 760.0, 690.0);
const HALO: DVec3 = DVec3::new(3.0, 2.6, 2.0);
const SUN_ELEVATION_DEG: f64 = 35.0;
/// From +z toward +x.
const SUN_AZIMUTH_DEG: f64 = 40.0;
const SUN_RADIUS_DEG: f64 = 2.5;

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The unit direction toward the sun's centre.
pub fn sun_direction() -> DVec3 {
    let (el, az) = (SUN_ELEVATION_DEG.to_radians(), SUN_AZIMUTH_DEG.to_radians());
    DVec3::new(az.sin() * el.cos(), el.sin(), az.cos() * el.cos())
}

/// The sky-and-ground radiance arriving from the unit direction `d`
/// (the source's frame, +y up), linear RGB.
pub fn sky_radiance(d: DVec3) -> DVec3 {
    let up = d.y;
    let sky = ZENITH.lerp(HORIZON, (1.0 - up.max(0.0)).powi(3));
    let ground = GROUND * (0.75 + 0.25 * (1.0 + up.min(0.0)));
    let above = smoothstep(-1f64.to_radians().sin(), 1f64.to_radians().sin(), up);
    let angle = d.dot(sun_direction()).clamp(-1.0, 1.0).acos().to_degrees();
    let disc = 1.0 - smoothstep(SUN_RADIUS_DEG - 0.5, SUN_RADIUS_DEG + 0.5, angle);
    let halo = (-angle / 8.0).exp();
    ground.lerp(sky + HALO * halo, above) + SUN * disc
}

/// The sky rasterised, SKY_WIDTH × SKY_HEIGHT, each texel the mean of
/// 4 × 4 samples; made once.
pub(super) fn image() -> Arc<EquirectImage> {
    static IMAGE: OnceLock<Arc<EquirectImage>> = OnceLock::new();
    IMAGE.get_or_init(|| Arc::new(EquirectImage::from_fn("sky", (SKY_WIDTH, SKY_HEIGHT), 4, sky_radiance))).clone()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// ∫ L(d) ⟨d, n⟩⁺ dω by a fine (θ, φ) midpoint rule.
    fn irradiance(n: DVec3, f: impl Fn(DVec3) -> DVec3) -> DVec3 {
        let (nt, np) = (720, 1440);
        let mut sum = DVec3::ZERO;
        for i in 0..nt {
            let theta = (i as f64 + 0.5) / nt as f64 * PI;
            for j in 0..np {
                let phi = (j as f64 + 0.5) / np as f64 * 2.0 * PI;
                let d = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                sum += f(d) * d.dot(n).max(0.0) * theta.sin();
            }
        }
        sum * (PI / nt as f64) * (2.0 * PI / np as f64)
    }

    #[test]
    fn a_white_lambert_surface_facing_up_reflects_about_one_and_a_half() {
        let up = irradiance(DVec3::Y, sky_radiance) / PI;
        let down = irradiance(DVec3::NEG_Y, sky_radiance) / PI;
        let sun_facing = irradiance(sun_direction(), sky_radiance) / PI;
        println!(
            "white Lambert under the sky: facing up {up:.3}, facing the sun {sun_facing:.3}, facing down {down:.3}"
        );
        assert!((1.0..3.0).contains(&up.y), "facing up: {up}");
        assert!(down.max_element() < 0.5 && down.min_element() > 0.05, "facing down: {down}");
        // Finite everywhere, the sun the brightest, the ground the dimmest.
        let peak = sky_radiance(sun_direction());
        assert!(peak.is_finite() && peak.max_element() < 1000.0 && peak.min_element() > SUN.min_element());
        assert!(sky_radiance(DVec3::NEG_Y).max_element() < 0.3);
        assert!(sky_radiance(DVec3::Y).z > sky_radiance(DVec3::Y).x, "the zenith is blue");
    }

    #[test]
    fn the_raster_keeps_the_analytic_sky_s_energy() {
        let image = image();
        let raster = |d: DVec3| image.sample(super::super::equirect_uv(d));
        for n in [DVec3::Y, sun_direction(), DVec3::X, DVec3::NEG_Y] {
            let (a, b) = (irradiance(n, sky_radiance), irradiance(n, raster));
            let error = ((a - b).abs() / a).max_element();
            println!(
                "irradiance facing {n:.2}: analytic {a:.4}, from the raster {b:.4}, relative difference {error:.1e}"
            );
            assert!(error < 5e-3, "{n}: {a} vs {b}");
        }
    }
}
