//! The exact reflected radiance of a distant environment,
//! ∫ ρ(l, v) L(l) ⟨n,l⟩ dω over the hemisphere, unshadowed, in f64 (lecture
//! sections 44 and 48–50): what the reference renderer shades with and the
//! oracle of the GPU's split sum. It shares no code with
//! `render/environment/`. Test: the furnace, a linear radiance and a
//! uniform disc against their closed forms (below).

use super::brdf::{brdf_parts, Surface};
use super::color::luminance;
use super::ibl::{gltf_alpha, half_vector_grid};
use crate::scene::lighting::{Model, MIN_ROUGHNESS};
use glam::DVec3;
use std::f64::consts::PI;

/// The reflected radiance of an environment, split as ambient occlusion
/// needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflected {
    pub diffuse: DVec3,
    pub specular: DVec3,
}

impl Reflected {
    pub fn total(&self) -> DVec3 {
        self.diffuse + self.specular
    }
}

/// One cell of the sphere at one level: ∫ L dω over it, and
/// ∫ lum(L) d dω (its normalised direction is the cell's centroid).
#[derive(Debug, Clone, Copy, Default)]
struct Cell {
    power: DVec3,
    moment: DVec3,
    centroid: DVec3,
}

/// Levels of (θ, φ) cells, 32 × 16 at the top, each 4 × 4 finer.
const LEVELS: usize = 3;
const TOP: (usize, usize) = (32, 16);
/// Samples a side in each finest cell.
const SUPERSAMPLE: usize = 4;
/// A cell is split when its angular size exceeds KAPPA times the scale on
/// which the integrand varies at its centroid.
const KAPPA: f64 = 0.1;
/// The narrow lobes' `half_vector_grid`.
const LOBE_GRID: (usize, usize) = (128, 128);

/// The exact (to about 10⁻³) reflected radiance of a distant
/// environment: ∫ ρ(l, v) L(l) ⟨n,l⟩ dω over the hemisphere, unshadowed.
/// The sphere is cut into three levels of (θ, φ) cells (32 × 16 to
/// 512 × 256, the finest 0.7°, each with its integrated radiance from
/// 4 × 4 samples and its radiance-weighted centroid); a pixel sums
/// ρ⟨n,l⟩ at the centroids times the cells' power, splitting a cell into
/// its 16 children where it is larger than KAPPA times the scale the
/// BRDF varies on there (1 rad for the diffuse part; 2√(α² + θ_h²) in l
/// about the specular lobe). Lobes too narrow for the finest cells are
/// integrated instead over the half vector on a grid adapted to the lobe
/// (`half_vector_grid`, 128 × 128), the radiance read from `env` itself. Its error, measured in the tests: see
/// `the_environment_integral_meets_closed_forms`.
pub struct EnvironmentIntegral<'a> {
    env: Box<dyn Fn(DVec3) -> DVec3 + Send + Sync + 'a>,
    levels: Vec<Vec<Cell>>,
}

/// Level `k`'s size in cells.
fn level_size(k: usize) -> (usize, usize) {
    (TOP.0 << (2 * k), TOP.1 << (2 * k))
}

impl<'a> EnvironmentIntegral<'a> {
    /// Cells of `env` (unit world direction → radiance).
    /// `env` may be borrowed (`&f`) or owned (a `move` closure: the
    /// integral then lives as long as its owner wants, built once).
    pub fn new(env: impl Fn(DVec3) -> DVec3 + Send + Sync + 'a) -> EnvironmentIntegral<'a> {
        use rayon::prelude::*;
        let (w, h) = level_size(LEVELS - 1);
        let s = SUPERSAMPLE;
        let (dtheta, dphi) = (PI / (h * s) as f64, 2.0 * PI / (w * s) as f64);
        let finest: Vec<Cell> = (0..w * h)
            .into_par_iter()
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let mut cell = Cell::default();
                for (a, b) in (0..s * s).map(|k| (k % s, k / s)) {
                    let theta = (y * s + b) as f64 * dtheta + dtheta / 2.0;
                    let phi = (x * s + a) as f64 * dphi + dphi / 2.0;
                    let d = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                    let dw = theta.sin() * dtheta * dphi;
                    let l = env(d) * dw;
                    cell.power += l;
                    cell.moment += d * luminance(l).max(0.0);
                }
                cell
            })
            .collect();
        let mut levels = vec![finest];
        for k in (0..LEVELS - 1).rev() {
            let (w, h) = level_size(k);
            let below = &levels[0];
            let parent: Vec<Cell> = (0..w * h)
                .map(|i| {
                    let (x, y) = (i % w, i / w);
                    let mut cell = Cell::default();
                    for (a, b) in (0..16).map(|c| (c % 4, c / 4)) {
                        let child = below[(4 * y + b) * (4 * w) + 4 * x + a];
                        cell.power += child.power;
                        cell.moment += child.moment;
                    }
                    cell
                })
                .collect();
            levels.insert(0, parent);
        }
        for (k, level) in levels.iter_mut().enumerate() {
            let (w, h) = level_size(k);
            for (i, cell) in level.iter_mut().enumerate() {
                let (x, y) = (i % w, i / w);
                // The geometric centre where the cell is black.
                let theta = (y as f64 + 0.5) * PI / h as f64;
                let phi = (x as f64 + 0.5) * 2.0 * PI / w as f64;
                let centre = DVec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
                cell.centroid = cell.moment.try_normalize().unwrap_or(centre);
            }
        }
        EnvironmentIntegral { env: Box::new(env), levels }
    }

    /// The radiance `s` reflects toward the unit `v`.
    pub fn reflect(&self, s: &Surface, v: DVec3) -> Reflected {
        let lobe = lobe_width(s);
        let finest = PI / level_size(LEVELS - 1).1 as f64;
        // On a lobe grid where the finest cells are too coarse for the lobe.
        let narrow = lobe.is_some_and(|a| finest > KAPPA * 2.0 * a);
        let scale = |l: DVec3| -> f64 {
            match lobe {
                Some(a) if !narrow => {
                    let h = (l + v).normalize();
                    let theta_h = h.dot(s.n).clamp(-1.0, 1.0).acos();
                    (2.0 * (a * a + theta_h * theta_h).sqrt()).min(1.0)
                }
                _ => 1.0,
            }
        };
        let mut out = Reflected { diffuse: DVec3::ZERO, specular: DVec3::ZERO };
        let (w, h) = level_size(0);
        for i in 0..w * h {
            self.visit(0, i % w, i / w, s, v, &scale, &mut out);
        }
        if narrow {
            out.specular = self.narrow_lobe(s, v, lobe.expect("narrow lobes have a width"));
        }
        out
    }

    #[allow(clippy::too_many_arguments)]
    fn visit(
        &self,
        k: usize,
        x: usize,
        y: usize,
        s: &Surface,
        v: DVec3,
        scale: &dyn Fn(DVec3) -> f64,
        out: &mut Reflected,
    ) {
        let (w, h) = level_size(k);
        let cell = &self.levels[k][y * w + x];
        let size = PI / h as f64;
        // Wholly below the horizon (every point is within 1.5 cell sizes
        // of the centroid).
        if cell.centroid.dot(s.n) < -(1.5 * size).min(PI / 2.0).sin() || cell.power == DVec3::ZERO {
            return;
        }
        if k + 1 < LEVELS && size > KAPPA * scale(cell.centroid) {
            for (a, b) in (0..16).map(|c| (c % 4, c / 4)) {
                self.visit(k + 1, 4 * x + a, 4 * y + b, s, v, scale, out);
            }
            return;
        }
        let l = cell.centroid;
        let (d, sp) = brdf_parts(s, l, v);
        let cos = s.n.dot(l).max(0.0);
        out.diffuse += d * cell.power * cos;
        out.specular += sp * cell.power * cos;
    }

    /// The specular part of a narrow lobe, ∫ ρ_s L ⟨n,l⟩ dω over the half
    /// vector (dω_l = 4⟨v,h⟩ dω_h) on a `half_vector_grid` of width
    /// `alpha` about n.
    fn narrow_lobe(&self, s: &Surface, v: DVec3, alpha: f64) -> DVec3 {
        let t = super::brdf::fallback_tangent(s.n);
        let b = s.n.cross(t);
        let mut sum = DVec3::ZERO;
        half_vector_grid(alpha, LOBE_GRID, 2.0 * PI, &mut |hl, dw| {
            let h = t * hl.x + b * hl.y + s.n * hl.z;
            let vh = v.dot(h);
            let l = h * (2.0 * vh) - v;
            if l.dot(s.n) > 0.0 && vh > 0.0 {
                sum += brdf_parts(s, l, v).1 * (self.env)(l) * (l.dot(s.n) * 4.0 * vh * dw);
            }
        });
        sum
    }
}

/// The specular lobe's width in tan θ_h (α for GGX, m for Beckmann, the
/// Gaussian width of a power ⟨·⟩^e), the narrower across scratches; None
/// for models without one.
fn lobe_width(s: &Surface) -> Option<f64> {
    let across = |a: f64| a * s.anisotropy.clamp(1e-3, 1.0);
    let min = MIN_ROUGHNESS as f64;
    match s.model {
        Model::Lambert | Model::Hemispherical | Model::OrenNayar => None,
        Model::MetallicRoughness => Some(gltf_alpha(s.roughness)),
        Model::CookTorrance => Some(across(s.roughness.max(min)).max(min)),
        Model::Phong => Some((1.0 / s.exponent.max(1e-3)).sqrt()),
        Model::BlinnPhong => Some((1.0 / s.exponent.max(1e-3)).sqrt()),
        Model::AnisotropicBlinnPhong => Some(across((1.0 / s.exponent.max(1e-3)).sqrt())),
    }
}

/// `EnvironmentIntegral::new(env).reflect(s, v)`, summed: for one point;
/// a renderer builds the integral once.
pub fn reflected_environment(env: &(dyn Fn(DVec3) -> DVec3 + Sync), s: &Surface, v: DVec3) -> DVec3 {
    EnvironmentIntegral::new(env).reflect(s, v).total()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::ibl::ggx_scale_bias;
    use crate::reference::ibl::tests::metal;

    #[test]
    fn the_environment_integral_meets_closed_forms() {
        let lambert = Surface { model: Model::Lambert, metallic: 0.0, base: DVec3::ONE, ..metal(1.0, DVec3::ONE) };
        let n = DVec3::new(0.3, 0.8, -0.2).normalize();
        let tilted = |s: Surface| Surface { n, t: super::super::brdf::fallback_tangent(n), ..s };
        let v = (n * 2.0 + DVec3::new(0.5, -0.2, 0.4)).normalize();
        let report = |label: &str, got: f64, want: f64| {
            let e = (got / want - 1.0).abs();
            println!("environment integral, {label}: {got:.5} vs {want:.5}, relative error {e:.1e}");
            e
        };
        // The white furnace: Lambert reflects its albedo; a white metal its
        // directional albedo A + B.
        let one = |_: DVec3| DVec3::ONE;
        let furnace = EnvironmentIntegral::new(one);
        let mut worst = report("furnace, Lambert", furnace.reflect(&tilted(lambert), v).total().x, 1.0);
        for roughness in [0.05, 0.2, 0.5, 1.0] {
            let s = tilted(metal(roughness, DVec3::ONE));
            let (a, b) = ggx_scale_bias(n.dot(v), roughness);
            let e =
                report(&format!("furnace, metal of roughness {roughness}"), furnace.reflect(&s, v).total().x, a + b);
            worst = worst.max(e);
        }
        // A linear radiance 1 + ⟨a, l⟩: Lambert reflects 1 + (2/3)⟨a, n⟩.
        let a = DVec3::new(0.3, 0.5, -0.4);
        let linear = move |l: DVec3| DVec3::splat(1.0 + a.dot(l));
        let got = EnvironmentIntegral::new(linear).reflect(&tilted(lambert), v).total().x;
        worst = worst.max(report("linear radiance, Lambert", got, 1.0 + 2.0 / 3.0 * a.dot(n)));
        // A uniform disc of radius r about c: E = π S sin²r ⟨c, n⟩.
        let (c, r) = (DVec3::new(0.5, 0.7, 0.1).normalize(), 5f64.to_radians());
        let disc = move |l: DVec3| if l.dot(c) >= r.cos() { DVec3::splat(100.0) } else { DVec3::ZERO };
        let got = EnvironmentIntegral::new(disc).reflect(&tilted(lambert), v).total().x;
        worst = worst.max(report("a 5° disc, Lambert", got, 100.0 * r.sin().powi(2) * c.dot(n)));
        assert!(worst < 5e-4, "worst relative error {worst}");
    }
}
