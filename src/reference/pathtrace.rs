//! A converged path tracer on the CPU, in f64: the ground truth of the
//! radiosity bake (issue 17; it solves the rendering equation (6) of
//! lecture section 51.1 for Lambertian surfaces, eq. (7), by Monte Carlo
//! instead of the lecture's discretisation). It shares nothing with the
//! bake but the scene; intersection is `bvh.rs`, the reference's own.
//!
//! - Materials (read at a hit by `path_vertex.rs`): Lambertian, the diffuse colour c = base colour × texture ×
//!   vertex colour × (1 − metallic) at the hit (ρ = c/π); a material of
//!   another lighting model has its BRDF (`brdf.rs`, at the face normal,
//!   untextured but for the base colour), sampled by the same cosine-
//!   weighted bounces (unbiased, noisier for sharp lobes). Emission is the material's (emissive texture included), from
//!   the front face only. The normal is the hit triangle's own (its plane's,
//!   toward the side the ray came from), as the bake's elements take it.
//! - Back faces of single-sided materials absorb (a path that meets one
//!   ends), as the hemicube gives a back face's pixels to nobody; the BVH
//!   is built with every triangle two-sided so that they stop the path
//!   instead of letting it through.
//! - Emitters: next-event estimation, one shadow ray a vertex to a point
//!   sampled uniformly by area over all emissive triangles, and emission
//!   met by a bounce, the two combined by multiple importance sampling
//!   (the balance heuristic, Veach): NEE alone has unbounded variance near
//!   an emitter's edges (1/r²), which the bounce's weight takes over. The
//!   camera ray's hit shows its own emission in full. An emissive texture
//!   is not sampled: the material's radiance stands for the triangle's.
//! - An environment (`radiance_f64`: the analytic sky itself, an image
//!   bilinearly): an escaping camera ray shows its background; each vertex
//!   draws a direction toward it by importance with a shadow ray
//!   (`environment_sampling.rs`, whose tests check it against
//!   `escapes_only`), an escaping bounce gathers it, the two combined by
//!   the balance heuristic (escapes alone, the sun 0.6% of the sphere,
//!   leave a 64-spp image mean several per cent noisy).
//! - Point, spot and directional lights: a shadow ray each per vertex,
//!   unless the scene's point lights stand for its emitters (the Cornell
//!   box: then they are ignored and its emissive quad is the only light).
//!   Every triangle blocks them, whatever its `casts_shadows` says.
//! - CSG solids (`Scene::csg`) by `solids.rs`'s point-membership caster,
//!   shaded like any surface at their own normal (base colour, no
//!   textures); their emission is met by bounces only (NEE samples the
//!   emissive triangles), in full. They block shadow rays too.
//! - Paths: cosine-weighted bounces (throughput × c, or × f π), Russian roulette from
//!   the fourth vertex on (survival max(throughput), at most 0.95), at most
//!   `MAX_VERTICES` vertices.
//! - Pixels: one camera ray through each pixel's centre (`raycast::
//!   pinhole_ray`), as the rasteriser samples it, so that a comparison
//!   with a GPU render is at the same surface points; its hit is found once
//!   and every sample of the pixel continues from it. Rayon over pixels;
//!   each pixel's random numbers (PCG32) are seeded from the seed and the
//!   pixel index, so an image is the same whatever the thread count.
//!
//! A pixel's samples are split into `REPLICAS` independent estimates; its
//! value is their mean and its standard error comes from their spread,
//! valid for both `Sampling`s (independent numbers, or the first vertex's
//! drawn from a randomly shifted low-discrepancy sequence, which the
//! ground truth uses). Each pixel also records the surface its centre
//! sees, for masks.
//!
//! Oracle: the tests below (a closed furnace box of albedo a and emission
//! e gives e / (1 − a) everywhere; the image mean's error falls as
//! 1/√spp and matches the standard error the tracer reports), and
//! tests/radiosity_truth.rs, which compares the bake's render with its
//! ground truth.

use super::bvh::Bvh;
pub use super::color::luminance;
use super::environment_sampling::EnvironmentSampler;
pub use super::path_vertex::Seen;
use super::path_vertex::Vertex;
use super::raycast::{irradiance, pinhole_ray, toward};
use crate::scene::{LightKind, Scene};
use glam::DVec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Independent estimates a pixel's samples are split into: the spread of
/// their means gives the standard error, whatever the sampling.
const REPLICAS: u32 = 8;
/// Roberts' R₅ sequence: the powers 1/φ₅ᵏ of the root φ₅ of x⁶ = x + 1.
const R5: [f64; 5] = {
    const PHI: f64 = 1.134_724_138_401_519_5;
    [
        1.0 / PHI,
        1.0 / (PHI * PHI),
        1.0 / (PHI * PHI * PHI),
        1.0 / (PHI * PHI * PHI * PHI),
        1.0 / (PHI * PHI * PHI * PHI * PHI),
    ]
};

/// How the first vertex's five numbers (the emitter sample and the bounce)
/// are drawn; later vertices draw independent numbers either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// Independent uniform numbers: the error of a mean falls as 1/√spp.
    Independent,
    /// Within each replica, the R₅ low-discrepancy sequence shifted by a
    /// random vector (Cranley–Patterson: each sample is still uniform, so
    /// the estimate is unbiased), which spreads a pixel's emitter samples
    /// and bounces evenly: faster than 1/√spp.
    Stratified,
}

/// The most vertices of a path (Russian roulette ends nearly all before).
pub const MAX_VERTICES: usize = 64;
/// Russian roulette starts at this vertex (0 is the camera ray's hit).
const ROULETTE_FROM: usize = 3;

/// The PCG32 generator (O'Neill's XSH RR), seeded by SplitMix64.
struct Pcg {
    state: u64,
}

impl Pcg {
    fn new(seed: u64, stream: u64) -> Pcg {
        let mut z = seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        Pcg { state: z ^ (z >> 31) }
    }

    fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        xorshifted.rotate_right((old >> 59) as u32)
    }

    /// Uniform in [0, 1), 53 bits.
    fn unit(&mut self) -> f64 {
        let bits = (u64::from(self.next_u32()) << 21) ^ u64::from(self.next_u32() >> 11);
        bits as f64 / (1u64 << 53) as f64
    }
}

/// An emissive triangle: corners, unit normal (its front), area, radiance.
struct Emitter {
    v: [DVec3; 3],
    normal: DVec3,
    area: f64,
    radiance: DVec3,
}

/// A path-traced image.
pub struct Traced {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel.
    pub samples: u32,
    /// Per pixel (row 0 at the top): the mean radiance.
    pub radiance: Vec<DVec3>,
    /// Per pixel: the standard error of the mean, per channel.
    pub error: Vec<DVec3>,
    /// Per pixel: the surface its centre sees.
    pub seen: Vec<Option<Seen>>,
}

/// A scene prepared for tracing.
pub struct PathTracer<'a> {
    scene: &'a Scene,
    bvh: Bvh,
    emitters: Vec<Emitter>,
    /// Cumulative emitter areas.
    cdf: Vec<f64>,
    /// How far a ray's origin is moved off its surface, and the least
    /// distance a hit may have (relative to the scene's size).
    epsilon: f64,
    /// The environment's importance sampler (None: no environment, or
    /// escapes alone).
    environment: Option<EnvironmentSampler>,
}

/// The balance heuristic's weight of a sample drawn with (solid-angle) pdf
/// `mine` where another strategy has pdf `other`.
fn balance(mine: f64, other: f64) -> f64 {
    mine / (mine + other)
}

impl<'a> PathTracer<'a> {
    pub fn new(scene: &'a Scene) -> PathTracer<'a> {
        let mut two_sided = scene.clone();
        for o in &mut two_sided.objects {
            o.material.double_sided = true;
        }
        let bvh = Bvh::new(&two_sided);
        let mut emitters = Vec::new();
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for o in &scene.objects {
            let p: Vec<DVec3> = o.world_positions().map(|p| p.as_dvec3()).collect();
            for t in p.chunks_exact(3) {
                (lo, hi) = (t.iter().fold(lo, |l, &q| l.min(q)), t.iter().fold(hi, |h, &q| h.max(q)));
                let cross = (t[1] - t[0]).cross(t[2] - t[0]);
                let area = cross.length() / 2.0;
                // Emissive textures are not sampled by NEE: the material's
                // radiance stands for the triangle's.
                if o.material.emission != glam::Vec3::ZERO && area > 0.0 {
                    let radiance = o.material.emission.as_dvec3();
                    emitters.push(Emitter { v: [t[0], t[1], t[2]], normal: cross / (2.0 * area), area, radiance });
                }
            }
        }
        let cdf = emitters
            .iter()
            .scan(0.0, |sum, e| {
                *sum += e.area;
                Some(*sum)
            })
            .collect();
        let size = if lo.x <= hi.x { (hi - lo).length().max(1e-3) } else { 1.0 };
        let environment = scene.environment.as_ref().and_then(EnvironmentSampler::new);
        PathTracer { scene, bvh, emitters, cdf, epsilon: 1e-9 * size, environment }
    }

    /// The same tracer meeting the environment by escaping bounces alone.
    pub fn escapes_only(self) -> PathTracer<'a> {
        PathTracer { environment: None, ..self }
    }

    /// The nearest triangle or solid along a ray from `origin` (already
    /// off its surface), beyond `t_min`.
    fn meet(&self, origin: DVec3, dir: DVec3, t_min: f64) -> Option<Vertex> {
        let triangle = self.bvh.trace(origin, dir, &|h| h.t > t_min);
        let limit = triangle.as_ref().map_or(f64::INFINITY, |h| h.t);
        match super::solids::nearest_solid(self.scene, origin, dir, t_min, limit) {
            Some(h) => Some(Vertex::of_solid(self.scene, &h)),
            None => triangle.map(|h| Vertex::of_hit(self.scene, &h)),
        }
    }

    /// The nearest hit along a ray from `origin` (already off its surface).
    fn trace(&self, origin: DVec3, dir: DVec3) -> Option<Vertex> {
        self.meet(origin, dir, self.epsilon)
    }

    /// Whether nothing lies between `from` and the point `distance` along `dir`.
    fn clear(&self, from: DVec3, dir: DVec3, distance: f64) -> bool {
        self.trace(from, dir).is_none_or(|h| h.t >= distance * (1.0 - 1e-9) - self.epsilon)
    }

    /// Radiance reaching a hit's point directly from one emitter sample and
    /// one environment sample (by the two triples) and every light, each
    /// times the BRDF `f` toward it, at the point `x` with normal `n`.
    fn direct(
        &self,
        (x, n): (DVec3, DVec3),
        f: &dyn Fn(DVec3) -> DVec3,
        [[pick, u, v], drawn]: [[f64; 3]; 2],
    ) -> DVec3 {
        let mut sum = DVec3::ZERO;
        let origin = x + n * (100.0 * self.epsilon);
        if let (Some(sampler), Some(env)) = (&self.environment, &self.scene.environment) {
            let (w, pdf) = sampler.sample(drawn);
            let cos_x = n.dot(w);
            if cos_x > 0.0 && pdf > 0.0 && self.clear(origin, w, f64::INFINITY) {
                sum += f(w) * env.radiance_f64(w) * (cos_x / pdf * balance(pdf, cos_x / PI));
            }
        }
        if let Some(&total) = self.cdf.last() {
            let pick = pick * total;
            let k = self.cdf.partition_point(|&s| s <= pick).min(self.emitters.len() - 1);
            let e = &self.emitters[k];
            let (mut u, mut v) = (u, v);
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let y = e.v[0] + (e.v[1] - e.v[0]) * u + (e.v[2] - e.v[0]) * v;
            let d = y - origin;
            let r2 = d.length_squared();
            let r = r2.sqrt();
            let w = d / r;
            let (cos_x, cos_y) = (n.dot(w), -e.normal.dot(w));
            if cos_x > 0.0 && cos_y > 0.0 && self.clear(origin, w, r) {
                // pdf = 1 / total area; MIS against the bounce's pdf.
                let weight = balance(r2 / (cos_y * total), cos_x / PI);
                sum += f(w) * e.radiance * cos_x * cos_y / r2 * total * weight;
            }
        }
        if !self.scene.lights_stand_for_emitters {
            for l in &self.scene.lights {
                let e = irradiance(l, x, n);
                if e == DVec3::ZERO {
                    continue;
                }
                let w = toward(l, x);
                let distance = match l.kind {
                    LightKind::Directional { .. } => f64::INFINITY,
                    _ => (l.position.as_dvec3() - origin).length(),
                };
                if self.clear(origin, w, distance) {
                    sum += f(w) * e;
                }
            }
        }
        sum
    }

    /// One sample of the radiance leaving `hit` back along its ray; the
    /// first vertex's emitter sample and bounce from `first` (uniform in
    /// [0, 1)⁵), the rest from `rng`.
    fn sample(&self, hit: &Vertex, first: [f64; 5], rng: &mut Pcg, dir: DVec3) -> DVec3 {
        let scene = self.scene;
        let mut l = DVec3::ZERO;
        let mut throughput = DVec3::ONE;
        let mut hit = hit;
        let mut next;
        let mut dir = dir;
        for vertex in 0..MAX_VERTICES {
            if !hit.front && !hit.double_sided {
                break;
            }
            if vertex == 0 {
                l += hit.emitted;
            }
            let (c, n, x) = (hit.c, hit.n, hit.x);
            // Lambertian: c/π; another model: its BRDF at the face normal,
            // toward the path's previous vertex.
            let glossy = hit.glossy.as_ref();
            let f = |l: DVec3| glossy.map_or(c / PI, |s| super::brdf::brdf(s, l, -dir));
            let mut numbers = |k: usize| if vertex == 0 { first[k] } else { rng.unit() };
            let emitter = [numbers(0), numbers(1), numbers(2)];
            l += throughput * self.direct((x, n), &f, [emitter, [rng.unit(), rng.unit(), rng.unit()]]);
            // Cosine-weighted: f cos / pdf = f π (c for Lambert).
            let (u1, u2) = if vertex == 0 { (first[3], first[4]) } else { (rng.unit(), rng.unit()) };
            let (s, t) = n.any_orthonormal_pair();
            let (r, phi) = (u1.sqrt(), 2.0 * PI * u2);
            let w = (s * (r * phi.cos()) + t * (r * phi.sin()) + n * (1.0 - u1).sqrt()).normalize();
            throughput *= if glossy.is_some() { f(w) * PI } else { c };
            if vertex >= ROULETTE_FROM {
                let survive = throughput.max_element().min(0.95);
                if rng.unit() >= survive {
                    break;
                }
                throughput /= survive;
            }
            if throughput == DVec3::ZERO {
                break;
            }
            match self.trace(x + n * (100.0 * self.epsilon), w) {
                Some(h) => {
                    if h.emitted != DVec3::ZERO {
                        // What NEE would have sampled here: MIS's other
                        // half (a solid's emission is the bounce's alone).
                        let total = self.cdf.last().copied().unwrap_or(f64::INFINITY);
                        let cos_y = h.n.dot(-w);
                        let weight = if h.sampled { balance(n.dot(w) / PI, h.t * h.t / (cos_y * total)) } else { 1.0 };
                        l += throughput * h.emitted * weight;
                    }
                    next = h;
                    hit = &next;
                    dir = w;
                }
                None => {
                    if let Some(env) = &scene.environment {
                        let weight = self.environment.as_ref().map_or(1.0, |s| balance(n.dot(w) / PI, s.pdf(w)));
                        l += throughput * env.radiance_f64(w) * weight;
                    }
                    break;
                }
            }
        }
        l
    }

    /// The image seen by the scene's camera at `width` × `height`, about
    /// `spp` samples a pixel (`Traced::samples` says how many: a whole
    /// number of replicas), from `seed`, the first vertex's numbers drawn
    /// as `sampling` says.
    pub fn render(&self, width: u32, height: u32, spp: u32, seed: u64, sampling: Sampling) -> Traced {
        let scene = self.scene;
        let replicas = REPLICAS.min(spp);
        let per_replica = spp.checked_div(replicas).unwrap_or(0);
        let pixels: Vec<(DVec3, DVec3, Option<Seen>)> = (0..width * height)
            .into_par_iter()
            .map(|i| {
                let (o, d) = pinhole_ray(&scene.camera, width, height, i % width, i / width);
                let Some(hit) = self.meet(o, d, 0.0) else {
                    let background = scene.environment.as_ref().map_or(DVec3::ZERO, |e| e.background_f64(d));
                    return (background, DVec3::ZERO, None);
                };
                let seen = hit.seen;
                let mut rng = Pcg::new(seed, u64::from(i));
                let means: Vec<DVec3> = (0..replicas)
                    .map(|_| {
                        let shift: [f64; 5] = std::array::from_fn(|_| rng.unit());
                        let sum: DVec3 = (0..per_replica)
                            .map(|j| {
                                let first = match sampling {
                                    Sampling::Independent => std::array::from_fn(|_| rng.unit()),
                                    Sampling::Stratified => {
                                        std::array::from_fn(|k| (shift[k] + f64::from(j + 1) * R5[k]).fract())
                                    }
                                };
                                self.sample(&hit, first, &mut rng, d)
                            })
                            .sum();
                        sum / f64::from(per_replica)
                    })
                    .collect();
                if means.is_empty() {
                    return (DVec3::ZERO, DVec3::ZERO, Some(seen));
                }
                let r = means.len() as f64;
                let mean = means.iter().sum::<DVec3>() / r;
                let spread: DVec3 = means.iter().map(|&m| (m - mean) * (m - mean)).sum();
                let error = if means.len() > 1 { (spread / (r * (r - 1.0))).map(f64::sqrt) } else { DVec3::ZERO };
                (mean, error, Some(seen))
            })
            .collect();
        Traced {
            width,
            height,
            samples: replicas * per_replica,
            radiance: pixels.iter().map(|p| p.0).collect(),
            error: pixels.iter().map(|p| p.1).collect(),
            seen: pixels.iter().map(|p| p.2).collect(),
        }
    }
}

impl Traced {
    /// The image's mean luminance and the standard error of that mean.
    pub fn mean_luminance(&self) -> (f64, f64) {
        self.mean_luminance_where(|_| true)
    }

    /// The mean luminance of the pixels `keep` keeps (by index), and the
    /// standard error of that mean.
    pub fn mean_luminance_where(&self, keep: impl Fn(usize) -> bool) -> (f64, f64) {
        let kept: Vec<usize> = (0..self.radiance.len()).filter(|&i| keep(i)).collect();
        let n = kept.len().max(1) as f64;
        let mean = kept.iter().map(|&i| luminance(self.radiance[i])).sum::<f64>() / n;
        // The pixels are independent: their errors add in quadrature
        // (each channel's error is bounded into the luminance's linearly).
        let variance: f64 = kept.iter().map(|&i| luminance(self.error[i]).powi(2)).sum();
        (mean, variance.sqrt() / n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Material, Mesh, Object};
    use glam::Vec3;

    /// A closed cube of side 1 around the origin, every face albedo `a`
    /// and emission `e`, seen from its centre.
    fn furnace(a: f32, e: f32) -> Scene {
        let mut mesh = Mesh::default();
        let h = 0.5;
        let c = |x: f32, y: f32, z: f32| Vec3::new(x, y, z) * h;
        let faces = [
            [c(-1., -1., -1.), c(1., -1., -1.), c(1., -1., 1.), c(-1., -1., 1.)],
            [c(-1., 1., -1.), c(1., 1., -1.), c(1., 1., 1.), c(-1., 1., 1.)],
            [c(-1., -1., -1.), c(-1., 1., -1.), c(-1., 1., 1.), c(-1., -1., 1.)],
            [c(1., -1., -1.), c(1., 1., -1.), c(1., 1., 1.), c(1., -1., 1.)],
            [c(-1., -1., -1.), c(1., -1., -1.), c(1., 1., -1.), c(-1., 1., -1.)],
            [c(-1., -1., 1.), c(1., -1., 1.), c(1., 1., 1.), c(-1., 1., 1.)],
        ];
        for q in faces {
            // Each face toward the centre.
            mesh.push_quad(q, Vec3::ZERO);
        }
        let mut scene = Scene::empty("furnace", crate::scene::cornell::cornell_box().camera);
        scene.camera.position = Vec3::new(0.0, 0.0, 0.3);
        scene.camera.direction = Vec3::NEG_Z;
        scene.camera.near = 0.001;
        scene.objects = vec![Object::new("box", mesh, Material::lambert(Vec3::splat(a), Vec3::splat(e)))];
        scene
    }

    #[test]
    fn a_closed_furnace_box_shows_its_emission_over_one_minus_its_albedo() {
        for (a, e) in [(0.5, 1.0), (0.8, 0.25)] {
            let scene = furnace(a, e);
            let image = PathTracer::new(&scene).render(12, 12, 256, 7, Sampling::Independent);
            let expect = f64::from(e) / (1.0 - f64::from(a));
            let (mean, error) = image.mean_luminance();
            // Per pixel: the median deviation against the median standard
            // error (NEE's 1/r² near the box's edges gives heavy tails, so
            // medians, not the worst pixel).
            let median = |mut v: Vec<f64>| {
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let deviation = median(image.radiance.iter().map(|l| (luminance(*l) - expect).abs()).collect());
            let reported = median(image.error.iter().map(|e| luminance(*e)).collect());
            println!(
                "furnace a = {a}, e = {e}: expected {expect:.4}, image mean {mean:.4} ± {error:.4}; per pixel: median deviation {deviation:.4}, median standard error {reported:.4}"
            );
            assert!(image.seen.iter().all(Option::is_some), "the camera sees out of the box");
            // The mean within four standard errors, the pixels as noisy as
            // they say (a normal deviate's median |z| is 0.67).
            assert!((mean - expect).abs() < 4.0 * error + 1e-9 && error < 0.01 * expect, "{mean} ± {error}");
            assert!(deviation < 2.0 * reported, "{deviation} against {reported}");
        }
    }

    /// The error of the image's mean against a long run falls as 1/√spp,
    /// and the standard error the tracer reports is the one measured.
    #[test]
    fn the_image_mean_converges_as_one_over_the_root_of_the_samples() {
        let scene = crate::scene::cornell::cornell_box();
        let tracer = PathTracer::new(&scene);
        let (w, h) = (8, 8);
        let truth = tracer.render(w, h, 1024, 1, Sampling::Stratified).mean_luminance().0;
        let mut spread = Vec::new();
        for spp in [4u32, 16, 64] {
            let runs: Vec<(f64, f64)> =
                (0..16).map(|k| tracer.render(w, h, spp, 100 + k, Sampling::Independent).mean_luminance()).collect();
            let rms = (runs.iter().map(|(m, _)| (m - truth).powi(2)).sum::<f64>() / runs.len() as f64).sqrt();
            let reported = (runs.iter().map(|(_, e)| e * e).sum::<f64>() / runs.len() as f64).sqrt();
            println!("{spp} spp: rms error of the mean {rms:.5}, reported standard error {reported:.5}");
            // 16 runs estimate the rms to about ±18% (1σ).
            assert!((rms / reported - 1.0).abs() < 0.5, "{spp} spp: measured {rms}, reported {reported}");
            spread.push(rms);
        }
        // 4× the samples halves the error: over 16×, a factor of 4 (±50%).
        let ratio = spread[0] / spread[2];
        println!("error at 4 spp over error at 64 spp: {ratio:.2} (1/√spp: 4)");
        assert!((2.0..8.0).contains(&ratio), "{ratio}");
    }

    /// The stratified sampling estimates the same image as the independent
    /// one (unbiased), and with no more noise.
    #[test]
    fn stratified_sampling_agrees_with_independent_sampling_and_is_no_noisier() {
        let scene = crate::scene::cornell::cornell_box();
        let tracer = PathTracer::new(&scene);
        let (si, ei) = tracer.render(8, 8, 1024, 3, Sampling::Independent).mean_luminance();
        let (ss, es) = tracer.render(8, 8, 1024, 4, Sampling::Stratified).mean_luminance();
        println!("image mean: independent {si:.5} ± {ei:.5}, stratified {ss:.5} ± {es:.5}");
        assert!((si - ss).abs() < 4.0 * (ei * ei + es * es).sqrt(), "{si} vs {ss}");
        assert!(es <= ei, "{es} > {ei}");
    }
}
