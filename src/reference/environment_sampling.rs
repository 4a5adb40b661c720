//! Directions toward a distant environment drawn by importance, for the
//! reference path tracer's next-event estimation (`pathtrace.rs`; the
//! distant light of lecture sections 48–50 in the rendering equation of
//! section 44), in f64 and in its own frame: the sphere of world
//! directions cut into `CELLS` (θ, φ) cells (θ from +y, φ from +x toward
//! +z, as `environment_integral.rs` cuts it, not the equirectangular
//! image's texels), each weighted by its solid angle times the mean
//! luminance of the radiance at 2 × 2 points inside it (read by
//! `Environment::radiance_f64`, so rotation and intensity are in it). A
//! cell is drawn by a CDF over all cells, the direction uniformly by area
//! inside it (uniform in cos θ and φ), so its solid-angle pdf is the
//! cell's probability over its solid angle, bounded at the poles.
//!
//! It shares no code with the GPU's distribution (`raytrace/pathtrace/
//! environment.rs`, over the image's texels). Oracle: the tests below
//! (the pdf integrates to 1 and is the sampling's) and `pathtrace.rs`'s
//! test that next-event estimation and escapes alone agree.

use super::color::luminance;
use crate::scene::environment::Environment;
use glam::DVec3;
use std::f64::consts::PI;

/// Cells in φ and in θ.
const CELLS: (usize, usize) = (512, 256);

/// The environment's cells and their CDF.
pub struct EnvironmentSampler {
    /// The cells' probabilities summed up to and including each, row-major
    /// (θ rows, φ columns); ends at 1.
    cdf: Vec<f64>,
}

/// The unit direction at polar angle θ (from +y) and azimuth φ.
fn direction(theta: f64, phi: f64) -> DVec3 {
    DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin())
}

/// Cell (column, row)'s solid angle.
fn solid_angle(row: usize) -> f64 {
    let (w, h) = CELLS;
    let (t0, t1) = (row as f64 * PI / h as f64, (row + 1) as f64 * PI / h as f64);
    (t0.cos() - t1.cos()) * 2.0 * PI / w as f64
}

impl EnvironmentSampler {
    /// The sampler of `env`; None where it is black everywhere it is read.
    pub fn new(env: &Environment) -> Option<EnvironmentSampler> {
        use rayon::prelude::*;
        let (w, h) = CELLS;
        let weights: Vec<f64> = (0..w * h)
            .into_par_iter()
            .map(|i| {
                let (col, row) = (i % w, i / w);
                let mean: f64 = [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)]
                    .iter()
                    .map(|&(a, b)| {
                        let theta = (row as f64 + b) * PI / h as f64;
                        let phi = (col as f64 + a) * 2.0 * PI / w as f64;
                        luminance(env.radiance_f64(direction(theta, phi))).max(0.0)
                    })
                    .sum::<f64>()
                    / 4.0;
                mean * solid_angle(row)
            })
            .collect();
        let total: f64 = weights.iter().sum();
        if total <= 0.0 {
            return None;
        }
        let mut running = 0.0;
        let mut cdf: Vec<f64> = weights
            .iter()
            .map(|x| {
                running += x / total;
                running
            })
            .collect();
        *cdf.last_mut().expect("cells") = 1.0;
        Some(EnvironmentSampler { cdf })
    }

    fn probability(&self, cell: usize) -> f64 {
        self.cdf[cell] - if cell > 0 { self.cdf[cell - 1] } else { 0.0 }
    }

    /// A direction drawn from uniform numbers `[pick, a, b]`, and its
    /// solid-angle pdf.
    pub fn sample(&self, [pick, a, b]: [f64; 3]) -> (DVec3, f64) {
        let (w, h) = CELLS;
        let cell = self.cdf.partition_point(|&c| c <= pick).min(self.cdf.len() - 1);
        let (col, row) = (cell % w, cell / w);
        let (z0, z1) = ((row as f64 * PI / h as f64).cos(), ((row + 1) as f64 * PI / h as f64).cos());
        let z = z0 + (z1 - z0) * a;
        let phi = (col as f64 + b) * 2.0 * PI / w as f64;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let d = DVec3::new(r * phi.cos(), z, r * phi.sin());
        (d, self.probability(cell) / solid_angle(row))
    }

    /// The solid-angle pdf `sample` draws the unit direction `d` with.
    pub fn pdf(&self, d: DVec3) -> f64 {
        let (w, h) = CELLS;
        let theta = d.y.clamp(-1.0, 1.0).acos();
        let phi = d.z.atan2(d.x).rem_euclid(2.0 * PI);
        let row = ((theta / PI * h as f64) as usize).min(h - 1);
        let col = ((phi / (2.0 * PI) * w as f64) as usize).min(w - 1);
        self.probability(row * w + col) / solid_angle(row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::pathtrace::{PathTracer, Sampling};
    use crate::scene::environment::Radiance;
    use crate::scene::{Material, Mesh, Object, Scene};
    use glam::Vec3;

    #[test]
    fn the_pdf_integrates_to_one_and_is_the_one_sampled() {
        let env = Environment { rotation_deg: 70.0, ..Environment::new(Radiance::Sky) };
        let sampler = EnvironmentSampler::new(&env).expect("the sky is lit");
        // ∫ pdf dω by a (θ, φ) midpoint rule finer than the cells.
        let (nt, np) = (1024, 2048);
        let mut integral = 0.0;
        for i in 0..nt {
            let theta = (i as f64 + 0.5) / nt as f64 * PI;
            let dw = theta.sin() * (PI / nt as f64) * (2.0 * PI / np as f64);
            integral +=
                (0..np).map(|j| sampler.pdf(direction(theta, (j as f64 + 0.5) / np as f64 * 2.0 * PI))).sum::<f64>()
                    * dw;
        }
        // The sun (radiance about 800, 0.6% of the sphere) draws a large
        // share of the samples.
        let mut rng = 1u64;
        let mut unit = || {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (rng >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut near_sun, mut worst) = (0, 0.0f64);
        for _ in 0..2000 {
            let (d, pdf) = sampler.sample([unit(), unit(), unit()]);
            worst = worst.max((sampler.pdf(d) / pdf - 1.0).abs());
            near_sun += usize::from(luminance(env.radiance_f64(d)) > 100.0);
        }
        eprintln!("∫ pdf dω = {integral:.6}; {near_sun} of 2000 samples on the sun; pdf(sample) off by {worst:.1e}");
        assert!((integral - 1.0).abs() < 1e-5, "{integral}");
        assert!(worst < 1e-9, "{worst}");
        assert!(near_sun > 600, "{near_sun}");
    }

    /// Under an image environment (the studio's bright panels), a lone
    /// Lambertian floor sees nothing but the upper hemisphere, so each of
    /// its pixels is exactly ρ/π E(up), E from `environment_integral`'s
    /// quadrature (no sampling): next-event estimation of the environment
    /// (MIS with the escapes) and escapes alone both meet it within their
    /// own standard errors (a pdf that is not the one sampled, or MIS
    /// weights that do not sum to 1, would part them), NEE with less noise.
    #[test]
    fn environment_sampling_meets_the_floors_exact_radiance_and_is_less_noisy() {
        let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
        let radiance = Radiance::parse("environments/studio.hdr", &assets).unwrap();
        // A floor seen from above at an angle, half the image the
        // environment.
        let mut scene = Scene::empty("floor", crate::scene::cornell::cornell_box().camera);
        let floor = [Vec3::new(-1., 0., -1.), Vec3::new(1., 0., -1.), Vec3::new(1., 0., 1.), Vec3::new(-1., 0., 1.)];
        let mut mesh = Mesh::default();
        mesh.push_quad(floor, Vec3::new(0.0, 1.0, 0.0));
        scene.objects = vec![Object::new("floor", mesh, Material::lambert(Vec3::splat(0.6), Vec3::ZERO))];
        (scene.camera.position, scene.camera.direction) = (Vec3::new(0.0, 0.6, 1.2), Vec3::new(0.0, -0.3, -1.0));
        scene.environment = Some(Environment { rotation_deg: 40.0, intensity: 0.7, ..Environment::new(radiance) });
        let env = scene.environment.clone().expect("set above");
        let m = &scene.objects[0].material;
        let floor = crate::reference::raycast::surface(m, m.albedo.as_dvec3(), glam::DVec4::ONE, DVec3::Y, DVec3::X);
        let radiance = |d: DVec3| env.radiance_f64(d);
        let exact =
            luminance(crate::reference::environment_integral::reflected_environment(&radiance, &floor, DVec3::Y));
        let floor_mean = |t: crate::reference::pathtrace::Traced| {
            let on_floor = |i: usize| t.seen[i].is_some();
            let (mean, sigma) = t.mean_luminance_where(on_floor);
            (mean, sigma, (0..t.seen.len()).filter(|&i| on_floor(i)).count())
        };
        let (nee, en, pixels) = floor_mean(PathTracer::new(&scene).render(8, 8, 512, 5, Sampling::Independent));
        let (esc, ee, _) =
            floor_mean(PathTracer::new(&scene).escapes_only().render(8, 8, 512, 6, Sampling::Independent));
        println!(
            "studio floor, {pixels} pixels, 512 spp: exact {exact:.5}; environment NEE {nee:.5} ± {en:.5}, \
             escapes alone {esc:.5} ± {ee:.5}"
        );
        assert!(pixels >= 16, "{pixels} floor pixels");
        assert!((nee - exact).abs() < 4.0 * en, "NEE {nee} against {exact}");
        assert!((esc - exact).abs() < 4.0 * ee, "escapes {esc} against {exact}");
        assert!(en < 0.7 * ee && en < 0.01 * exact, "{en} against {ee}");
    }
}
