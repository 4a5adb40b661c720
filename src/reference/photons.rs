//! Photon mapping on the CPU in f64 (lecture section 57), the oracle of
//! `raytrace::photons`: photons shot by the same distribution with its
//! own code and random numbers (splitmix64, not the shader's PCG), and
//! the caustic irradiance estimated from them.
//!
//! - A photon picks its light with probability ∝ the light's mean power
//!   (the GPU splits N into shares instead: the same flux in
//!   expectation), and carries that light's power / (N × probability).
//!   Powers: point 4πI (a cosine lobe πI), spot 2πI ∫ falloff dμ by a
//!   midpoint quadrature of the smoothstep (the GPU uses its closed form),
//!   directional E·πR² over the disc of the scene's bounding sphere.
//! - Directions: the uniform sphere; the cosine lobe by √u; the spot's
//!   cone uniform in cos θ, kept with the falloff's probability; a
//!   directional light's disc by √u in radius.
//! - Tracing: `whitted::Whitted::meet` (the reference's BVH and spheres);
//!   glass by Russian roulette on `whitted::fresnel`, refraction by
//!   `whitted::refracted` (Snell's law along the tangent), the tint on
//!   entering; a mirror kept with probability its mean reflectance; stored
//!   at the first diffuse surface after a specular bounce (the caustic
//!   map), with at most 8 specular bounces.
//! - Estimates: [`Estimator::irradiance`], ΣΦ/(πr²) over photons within r
//!   whose normal is within 25° of n (cells of edge r in a hash map, not
//!   the GPU's grid); [`density_on_plane`], ΣΦ/A over the cells of a grid
//!   on a horizontal plane (no kernel: a histogram of many more photons).
//!
//! Oracle for this file: the tests below (the spot's power against its
//! closed form; the uniform sphere's mean direction).

use super::whitted::{fresnel, refracted, Whitted};
use crate::scene::{LightKind, Optics, Scene};
use crate::settings::Technique;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::collections::HashMap;
use std::f64::consts::PI;

/// The most specular bounces before a photon is dropped.
const MAX_BOUNCES: u32 = 8;
/// cos 25°: the normals a photon and a query point may part by.
const NORMAL_COS: f64 = 0.9;

/// A stored photon: where, the surface normal on its side, its flux (W).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Photon {
    pub p: DVec3,
    pub n: DVec3,
    pub power: DVec3,
}

/// A shot: the photons stored and the lights' total power.
#[derive(Debug, Clone, PartialEq)]
pub struct Shot {
    pub photons: Vec<Photon>,
    pub emitted: DVec3,
}

/// splitmix64 (Steele et al.), one stream a photon.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    }
}

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The unit vector at cosine `mu` from unit `axis`, azimuth `phi`
/// (Frisvad's basis).
fn around(axis: DVec3, mu: f64, phi: f64) -> DVec3 {
    let (t, b) = if axis.z < -0.999_999 {
        (DVec3::new(0.0, -1.0, 0.0), DVec3::new(-1.0, 0.0, 0.0))
    } else {
        let a = 1.0 / (1.0 + axis.z);
        let c = -axis.x * axis.y * a;
        (DVec3::new(1.0 - axis.x * axis.x * a, c, -axis.x), DVec3::new(c, 1.0 - axis.y * axis.y * a, -axis.y))
    };
    let s = (1.0 - mu * mu).max(0.0).sqrt();
    (axis * mu + (t * phi.cos() + b * phi.sin()) * s).normalize()
}

/// The directional lights' disc: the scene's bounding-box centre and half diagonal.
fn disc(scene: &Scene) -> (DVec3, f64) {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for p in scene.objects.iter().flat_map(|o| o.world_positions()) {
        lo = lo.min(p.as_dvec3());
        hi = hi.max(p.as_dvec3());
    }
    if lo.x > hi.x {
        return (DVec3::ZERO, 1.0);
    }
    ((lo + hi) * 0.5, 0.5 * lo.distance(hi))
}

/// A light's emitted power (W, RGB), over a disc of radius `r` if directional.
pub fn light_power(light: &crate::scene::Light, r: f64) -> DVec3 {
    let i = light.intensity.as_dvec3();
    match light.kind {
        LightKind::Point { lobe_axis: None } => i * 4.0 * PI,
        LightKind::Point { lobe_axis: Some(_) } => i * PI,
        LightKind::Spot { inner, outer, .. } => {
            let (ci, co) = ((inner as f64).cos(), (outer as f64).cos());
            const STEPS: usize = 4096;
            let h = (1.0 - co) / STEPS as f64;
            let integral: f64 = (0..STEPS).map(|k| smoothstep(co, ci, co + (k as f64 + 0.5) * h) * h).sum();
            i * 2.0 * PI * integral
        }
        LightKind::Directional { .. } => i * PI * r * r,
    }
}

/// Photon `k`'s origin and direction from `light`.
fn emit(light: &crate::scene::Light, (centre, r): (DVec3, f64), rng: &mut Rng) -> (DVec3, DVec3) {
    let phi = 2.0 * PI * rng.next();
    let o = light.position.as_dvec3();
    match light.kind {
        LightKind::Point { lobe_axis: None } => (o, around(DVec3::Z, 1.0 - 2.0 * rng.next(), phi)),
        LightKind::Point { lobe_axis: Some(a) } => (o, around(a.as_dvec3().normalize(), rng.next().sqrt(), phi)),
        LightKind::Spot { direction, inner, outer } => {
            let (ci, co) = ((inner as f64).cos(), (outer as f64).cos());
            let mu = loop {
                let mu = co + (1.0 - co) * rng.next();
                if rng.next() < smoothstep(co, ci, mu) {
                    break mu;
                }
            };
            (o, around(direction.as_dvec3().normalize(), mu, phi))
        }
        LightKind::Directional { direction } => {
            let d = direction.as_dvec3().normalize();
            let s = r * rng.next().sqrt();
            (centre - d * (2.0 * r) + around(d, 0.0, phi) * s, d)
        }
    }
}

/// Follow one photon from (o, d) with flux `power`: where it is stored.
fn follow(tracer: &Whitted, (mut o, mut d): (DVec3, DVec3), mut power: DVec3, rng: &mut Rng) -> Option<Photon> {
    let mut specular = false;
    for _ in 0..=MAX_BOUNCES {
        let m = tracer.meet(o, d)?;
        let reflected = d - m.n * (2.0 * d.dot(m.n));
        match m.material.optics {
            Optics::Glass { ior, tint } => {
                let (from, into) = if m.outside { (1.0, ior as f64) } else { (ior as f64, 1.0) };
                let through = refracted(d, m.n, from / into);
                let f = through.map_or(1.0, |_| fresnel(into / from, -m.n.dot(d)));
                match through.filter(|_| rng.next() >= f) {
                    Some(t) => {
                        d = t;
                        if m.outside {
                            power *= tint.as_dvec3();
                        }
                    }
                    None => d = reflected,
                }
            }
            Optics::Mirror { reflectance } => {
                let c = reflectance.as_dvec3();
                let keep = c.element_sum() / 3.0;
                if rng.next() >= keep {
                    return None;
                }
                power *= c / keep;
                d = reflected;
            }
            Optics::Opaque => return specular.then_some(Photon { p: m.p, n: m.n, power }),
        }
        specular = true;
        o = m.p + m.geometric * (tracer.offset * m.geometric.dot(d).signum());
    }
    None
}

/// `count` photons shot into `scene` (a ray tracer's `technique`), the
/// stream of photon k seeded by (`seed`, k).
pub fn shoot(scene: &Scene, technique: &Technique, count: usize, seed: u64) -> Shot {
    let tracer = Whitted::new(scene, technique);
    let disc = disc(scene);
    let powers: Vec<DVec3> = scene.lights.iter().map(|l| light_power(l, disc.1)).collect();
    let emitted: DVec3 = powers.iter().sum();
    let total: f64 = powers.iter().map(|p| p.element_sum()).sum();
    let photons = (0..count)
        .into_par_iter()
        .filter_map(|k| {
            let mut rng = Rng(seed.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ (k as u64).wrapping_mul(0x9e37_79b9));
            let mut pick = rng.next() * total;
            let light = (powers.iter()).position(|p| {
                pick -= p.element_sum();
                pick < 0.0
            });
            let light = light.unwrap_or(powers.len().checked_sub(1)?);
            let chance = powers[light].element_sum() / total;
            let ray = emit(&scene.lights[light], disc, &mut rng);
            follow(&tracer, ray, powers[light] / (count as f64 * chance), &mut rng)
        })
        .collect();
    Shot { photons, emitted }
}

/// The kernel estimate E ≈ ΣΦ/(πr²) over a shot's photons.
pub struct Estimator<'a> {
    photons: &'a [Photon],
    r: f64,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

impl<'a> Estimator<'a> {
    pub fn new(photons: &'a [Photon], r: f64) -> Estimator<'a> {
        let mut cells: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
        for (i, p) in photons.iter().enumerate() {
            cells.entry((p.p / r).floor().as_i64vec3().to_array()).or_default().push(i);
        }
        Estimator { photons, r, cells }
    }

    /// E at x (unit normal n): the photons within r whose normal agrees.
    pub fn irradiance(&self, x: DVec3, n: DVec3) -> DVec3 {
        let c = (x / self.r).floor().as_i64vec3();
        let mut sum = DVec3::ZERO;
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let key = [c.x + dx, c.y + dy, c.z + dz];
                    for &i in self.cells.get(&key).map_or(&[][..], |v| &v[..]) {
                        let p = &self.photons[i];
                        if p.p.distance_squared(x) <= self.r * self.r && p.n.dot(n) >= NORMAL_COS {
                            sum += p.power;
                        }
                    }
                }
            }
        }
        sum / (PI * self.r * self.r)
    }
}

/// The irradiance ΣΦ/A over the `cells` × `cells` grid on the plane y =
/// `y` between `lo` and `hi` (x, z), from the photons within `eps` of the
/// plane on its upper side, row-major in z then x.
pub fn density_on_plane(photons: &[Photon], y: f64, (lo, hi): (DVec2, DVec2), cells: usize, eps: f64) -> Vec<DVec3> {
    let mut grid = vec![DVec3::ZERO; cells * cells];
    let size = (hi - lo) / cells as f64;
    let area = size.x * size.y;
    for p in photons.iter().filter(|p| (p.p.y - y).abs() < eps && p.n.y >= NORMAL_COS) {
        let at = (DVec2::new(p.p.x, p.p.z) - lo) / size;
        if at.x >= 0.0 && at.y >= 0.0 && (at.x as usize) < cells && (at.y as usize) < cells {
            grid[at.y as usize * cells + at.x as usize] += p.power / area;
        }
    }
    grid
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spots_power_is_its_closed_form_and_the_sphere_is_uniform() {
        let light = crate::scene::Light {
            position: glam::Vec3::ZERO,
            intensity: glam::Vec3::ONE,
            kind: LightKind::Spot { direction: glam::Vec3::NEG_Y, inner: 0.2, outer: 0.5 },
            casts_shadows: true,
            attenuation: crate::scene::INVERSE_SQUARE,
            glow: false,
        };
        let (ci, co) = (0.2f64.cos(), 0.5f64.cos());
        let exact = 2.0 * PI * (0.5 * (ci - co) + 1.0 - ci);
        let p = light_power(&light, 1.0).x;
        eprintln!("spot power: quadrature {p:.9}, closed form {exact:.9}");
        assert!((p - exact).abs() < 1e-6 * exact);
        let mut rng = Rng(7);
        let mean: DVec3 = (0..20000).map(|_| around(DVec3::Z, 1.0 - 2.0 * rng.next(), 2.0 * PI * rng.next())).sum();
        let mean = mean / 20000.0;
        eprintln!("uniform sphere: mean direction {mean:.4}");
        assert!(mean.length() < 0.03, "{mean}");
    }
}
