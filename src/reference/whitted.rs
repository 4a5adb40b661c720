//! The Whitted ray tracer on the CPU, in f64 (lecture sections 45, 47, 57,
//! 59): the oracle of `raytrace::whitted` and its shader, following the
//! same ray tree with its own code: the reference's BVH (`bvh.rs`, every
//! triangle two-sided, as the GPU's BVH hits them) and Möller–Trumbore,
//! spheres by the quadratic in its general form, the exact Fresnel
//! reflectance written from η₂/η₁ (not from F₀), Snell's law by its
//! tangent, not GLSL's `refract`.
//!
//! - Primary rays: `raycast::pinhole_ray` through each pixel's centre.
//! - The ray tree, depth-first on an explicit stack of (ray, weight,
//!   depth): the primary ray has weight 1; a hit adds weight × its local
//!   radiance; a mirror of reflectance c shades (1 − c) of its BRDF's
//!   radiance and pushes the reflected ray with weight × c; glass pushes
//!   the reflected ray with weight × F and the refracted one with weight ×
//!   (1 − F) × tint (tint on entering only), F the exact Fresnel
//!   reflectance of section 45 at the incidence angle, 1 beyond the
//!   critical angle (total internal reflection: no refracted ray). A child
//!   is pushed only below `depth` and when its weight reaches the pruning
//!   threshold in some channel.
//! - Local radiance: emission + the ambient term + Σ over the lights of
//!   ρ(l, v) E (the material's lighting model, `brdf.rs`; E as
//!   `raycast::irradiance`), each light only where a shadow ray reaches it
//!   (when shadow rays are on). The BRDF's base colour at a triangle is
//!   `raycast::base_color`'s: the material's × its base-colour texture
//!   (`texture::sample`: level 0, the magnification filter, sRGB-decoded)
//!   × the interpolated vertex colour; the other texture slots are refused
//!   by the plan (`settings/raytrace.rs`). Every surface blocks shadow rays, glass
//!   too (Whitted's: light is not refracted toward a light).
//! - CSG solids (`Scene::csg`) by the point-membership caster and Bézier
//!   surfaces, with `true_surfaces`, as a fine tessellation (`solids.rs`,
//!   each saying why it shares nothing with the GPU's interval lists and
//!   subdivision); the nearest of triangles, spheres and solids is met.
//! - The environment (`Scene::environment`): a primary ray that meets
//!   nothing adds the background (`Environment::background_f64`), a
//!   reflected or refracted one the environment's radiance
//!   (`radiance_f64`), and the local radiance adds the environment's
//!   reflected radiance, unshadowed, by the exact integral of
//!   `environment_integral.rs` (the raster reference's term: its own
//!   quadrature, not the GPU's split sum). Without one, a ray that meets
//!   nothing adds nothing.
//! - Secondary and shadow rays start `offset` off the surface along its
//!   geometric normal, to the side they leave on.
//!
//! Oracle: the tests below (a slab's reflected and transmitted weights sum
//! to 1; the critical angle) and tests/raytrace.rs, which compares the GPU
//! tracer's images with this one's.

use super::brdf::{ambient, brdf};
use super::bvh::Bvh;
use super::environment_integral::EnvironmentIntegral;
use super::raycast::{irradiance, pinhole_ray, shading_normal, surface, toward, Hit, ReferenceImage};
use crate::scene::{LightKind, Material, Optics, Scene};
use crate::settings::plan::RayTree;
use crate::settings::Technique;
use glam::{DVec3, DVec4};
use rayon::prelude::*;

/// A ray whose weight is below this in every channel is not traced: the
/// issue's 1/256 (the display's least step for a radiance of 1), the
/// reference's own copy of the GPU tracer's `ray_tree::PRUNE_WEIGHT`
/// (a test beside that constant holds them equal, so the oracle imports
/// nothing of the tracer).
pub(crate) const PRUNE: f64 = 1.0 / 256.0;

/// The exact Fresnel reflectance of unpolarised light (section 45) for
/// the relative index η = η₂/η₁ at incidence cosine c > 0: ½ (g − c)²/(g +
/// c)² (1 + (c(g + c) − 1)²/(c(g − c) + 1)²), g = √(η² + c² − 1); 1 where
/// g² < 0 (total internal reflection).
pub fn fresnel(eta: f64, c: f64) -> f64 {
    let g2 = eta * eta + c * c - 1.0;
    if g2 < 0.0 {
        return 1.0;
    }
    let g = g2.sqrt();
    let q = (g - c) / (g + c);
    let ratio = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    0.5 * q * q * (1.0 + ratio * ratio)
}

/// The refracted unit direction of unit `d` through a surface of unit
/// normal `n` facing it (⟨n, d⟩ < 0), from index η₁ into η₂ (`eta` = η₁/η₂),
/// by Snell's law η₁ sin θ₁ = η₂ sin θ₂ along the tangent; None beyond the
/// critical angle.
pub fn refracted(d: DVec3, n: DVec3, eta: f64) -> Option<DVec3> {
    let cos1 = -n.dot(d);
    let tangent = d + n * cos1; // sin θ₁ along the unit tangent
    let sin2 = tangent * eta;
    let s2 = sin2.length_squared();
    (s2 <= 1.0).then(|| (sin2 - n * (1.0 - s2).sqrt()).normalize())
}

/// What a ray meets: the point, the shading normal and the geometric one
/// (both toward the ray's side), whether it came from outside (the front
/// face, the sphere's or solid's outside), the material, and its base
/// colour there (a triangle's × its base-colour texture × its vertex
/// colour, `raycast::base_color`; a sphere's or solid's the material's).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Meeting {
    pub(crate) t: f64,
    pub(crate) p: DVec3,
    pub(crate) n: DVec3,
    pub(crate) geometric: DVec3,
    pub(crate) outside: bool,
    pub(crate) material: Material,
    pub(crate) base: DVec3,
}

/// The reference tracer over one scene.
pub struct Whitted<'a> {
    scene: &'a Scene,
    technique: &'a Technique,
    tree: RayTree,
    /// Triangles of every object but the analytic spheres, two-sided.
    bvh: Bvh,
    spheres: Vec<(usize, DVec3, f64)>,
    pub(crate) offset: f64,
    /// The least weight a child ray is traced with.
    pub prune: f64,
    /// The scene's environment, integrated once.
    environment: Option<EnvironmentIntegral<'a>>,
}

impl<'a> Whitted<'a> {
    /// `technique` must be a ray tracer's (its `ray_tree`).
    pub fn new(scene: &'a Scene, technique: &'a Technique) -> Whitted<'a> {
        let tree = technique.ray_tree().expect("a ray tracer's technique");
        let mut two_sided = if tree.true_surfaces { super::solids::with_fine_patches(scene) } else { scene.clone() };
        for o in &mut two_sided.objects {
            o.material.double_sided = true;
        }
        let spheres: Vec<_> = (scene.objects.iter().enumerate())
            .filter_map(|(i, o)| o.analytic_sphere().map(|(c, r)| (i, c, r)))
            .collect();
        for &(i, ..) in &spheres {
            two_sided.objects[i].mesh = std::sync::Arc::new(crate::scene::Mesh::default());
        }
        let offset = crate::scene::framing::scene_bounds(scene)
            .map_or(0.0, |b| 1e-4 * b.aabb.lo.as_dvec3().distance(b.aabb.hi.as_dvec3()));
        let environment = scene.environment.as_ref().map(|e| EnvironmentIntegral::new(move |d| e.radiance_f64(d)));
        Whitted { scene, technique, tree, bvh: Bvh::new(&two_sided), spheres, offset, prune: PRUNE, environment }
    }

    /// The nearest sphere hit at t > 0: (t, sphere).
    fn sphere_hit(&self, o: DVec3, d: DVec3) -> Option<(f64, usize)> {
        let mut best: Option<(f64, usize)> = None;
        for (k, &(_, c, r)) in self.spheres.iter().enumerate() {
            // a t² + b t + c = 0 with a = |d|², b = 2⟨d, o − c⟩.
            let oc = o - c;
            let (qa, qb, qc) = (d.length_squared(), 2.0 * d.dot(oc), oc.length_squared() - r * r);
            let disc = qb * qb - 4.0 * qa * qc;
            if disc < 0.0 {
                continue;
            }
            let root = disc.sqrt();
            let q = -0.5 * (qb + qb.signum() * root);
            let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (q / qa, qc / q) };
            let (near, far) = (t0.min(t1), t0.max(t1));
            let t = if near > 0.0 { near } else { far };
            if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, k));
            }
        }
        best
    }

    /// What the ray (o, d) meets first (also `reference::photons`' tracer).
    pub(crate) fn meet(&self, o: DVec3, d: DVec3) -> Option<Meeting> {
        let near = self.meet_mesh(o, d);
        let solid = super::solids::nearest_solid(self.scene, o, d, 0.0, near.map_or(f64::INFINITY, |m| m.t));
        match solid {
            Some(h) => {
                let base = h.material.albedo.as_dvec3();
                Some(Meeting {
                    t: h.t,
                    p: h.p,
                    n: h.n,
                    geometric: h.n,
                    outside: h.entering,
                    material: h.material,
                    base,
                })
            }
            None => near,
        }
    }

    /// The nearest triangle or sphere.
    fn meet_mesh(&self, o: DVec3, d: DVec3) -> Option<Meeting> {
        let triangle = self.bvh.trace(o, d, &|_| true);
        let sphere = self.sphere_hit(o, d);
        match (triangle, sphere) {
            (Some(h), s) if s.is_none_or(|(t, _)| h.t < t) => Some(self.on_triangle(&h)),
            (_, Some((t, k))) => {
                let (object, c, r) = self.spheres[k];
                let p = o + d * t;
                let out = (p - c) / r;
                let outside = out.dot(d) < 0.0;
                let n = if outside { out } else { -out };
                let material = self.scene.objects[object].material;
                Some(Meeting { t, p, n, geometric: n, outside, material, base: material.albedo.as_dvec3() })
            }
            _ => None,
        }
    }

    fn on_triangle(&self, h: &Hit) -> Meeting {
        let tri = &h.triangle;
        let side = if h.front { 1.0 } else { -1.0 };
        let face = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]).normalize() * side;
        let n = shading_normal(tri.n, h.u, h.v) * side;
        let p = tri.v[0] * (1.0 - h.u - h.v) + tri.v[1] * h.u + tri.v[2] * h.v;
        let material = self.scene.objects[h.object].material;
        let base = super::raycast::base_color(self.scene, h).truncate();
        Meeting { t: h.t, p, n, geometric: face, outside: h.front, material, base }
    }

    /// Whether a shadow ray from `p` (geometric normal `g`) reaches `light`.
    fn reaches(&self, light: &crate::scene::Light, p: DVec3, g: DVec3) -> bool {
        if !self.tree.shadow_rays {
            return true;
        }
        let l = toward(light, p);
        let o = p + g * self.offset * g.dot(l).signum();
        let t_max = match light.kind {
            LightKind::Directional { .. } => f64::INFINITY,
            _ => light.position.as_dvec3().distance(o),
        };
        self.meet(o, l).is_none_or(|m| m.t >= t_max)
    }

    /// Emission, ambient and the lights' direct light at a meeting seen
    /// along `d`.
    fn local(&self, m: &Meeting, d: DVec3) -> DVec3 {
        let material = &m.material;
        let mut s = surface(material, m.base, DVec4::ONE, m.n, DVec3::ZERO);
        s.model = self.technique.lighting_of(&material.lighting).model;
        let v = -d;
        let sky = self.scene.sky_and_ground();
        let mut l = material.emission.as_dvec3() + ambient(&s, v, self.scene.ambient.as_dvec3(), &sky, 1.0);
        if let Some(integral) = &self.environment {
            l += integral.reflect(&s, v).total();
        }
        for light in &self.scene.lights {
            if self.reaches(light, m.p, m.geometric) {
                l += brdf(&s, toward(light, m.p), v) * irradiance(light, m.p, m.n);
            }
        }
        l
    }

    /// The radiance along the ray (o, d), its tree searched depth-first.
    pub fn radiance(&self, o: DVec3, d: DVec3) -> DVec3 {
        let mut stack = vec![(o, d, DVec3::ONE, 1u32)];
        let mut sum = DVec3::ZERO;
        while let Some((o, d, w, depth)) = stack.pop() {
            let Some(m) = self.meet(o, d) else {
                if let Some(env) = &self.scene.environment {
                    sum += w * if depth == 1 { env.background_f64(d) } else { env.radiance_f64(d) };
                }
                continue;
            };
            let mut push = |dir: DVec3, weight: DVec3| {
                if depth < self.tree.depth && weight.max_element() >= self.prune {
                    let start = m.p + m.geometric * (self.offset * m.geometric.dot(dir).signum());
                    stack.push((start, dir, weight, depth + 1));
                }
            };
            let mirrored = d - m.n * (2.0 * m.n.dot(d));
            match m.material.optics {
                Optics::Opaque => sum += w * self.local(&m, d),
                Optics::Mirror { reflectance } => {
                    let c = reflectance.as_dvec3();
                    sum += w * (DVec3::ONE - c) * self.local(&m, d);
                    push(mirrored, w * c);
                }
                Optics::Glass { ior, tint } => {
                    let (from, into) = if m.outside { (1.0, ior as f64) } else { (ior as f64, 1.0) };
                    let f = fresnel(into / from, (-m.n.dot(d)).max(0.0));
                    let tint = if m.outside { tint.as_dvec3() } else { DVec3::ONE };
                    push(mirrored, w * f);
                    if let Some(t) = refracted(d, m.n, from / into) {
                        push(t, w * (1.0 - f) * tint);
                    }
                }
            }
        }
        sum
    }

    /// The image, one ray a pixel.
    pub fn render(&self, width: u32, height: u32) -> ReferenceImage {
        let camera = &self.scene.camera;
        let radiance = (0..width * height)
            .into_par_iter()
            .map(|i| {
                let (o, d) = pinhole_ray(camera, width, height, i % width, i / width);
                self.radiance(o, d)
            })
            .collect();
        ReferenceImage { width, height, radiance, object: Vec::new(), mixed: Vec::new(), gamut: self.technique.gamut }
    }
}

/// The transmittance from the Fresnel amplitude coefficients t_s and t_p,
/// written apart from the reflectance `fresnel` (the energy checks' other
/// half): T = (η₂ cos θ₂)/(η₁ cos θ₁) (t_s² + t_p²)/2, 0 past the critical
/// angle.
pub fn transmittance(eta1: f64, eta2: f64, cos1: f64) -> f64 {
    let sin2 = eta1 / eta2 * (1.0 - cos1 * cos1).sqrt();
    if sin2 >= 1.0 {
        return 0.0;
    }
    let cos2 = (1.0 - sin2 * sin2).sqrt();
    let ts = 2.0 * eta1 * cos1 / (eta1 * cos1 + eta2 * cos2);
    let tp = 2.0 * eta1 * cos1 / (eta2 * cos1 + eta1 * cos2);
    eta2 * cos2 / (eta1 * cos1) * (ts * ts + tp * tp) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflectance_and_transmittance_sum_to_one_and_reflection_is_total_past_the_critical_angle() {
        for (from, into) in [(1.0f64, 1.5f64), (1.5, 1.0), (1.0, 2.4)] {
            let critical = if from > into { (into / from).asin() } else { std::f64::consts::FRAC_PI_2 };
            for deg in [0.0f64, 15.0, 30.0, 41.0, 45.0, 60.0, 80.0, 89.0] {
                let theta = f64::to_radians(deg);
                let (r, t) = (fresnel(into / from, theta.cos()), transmittance(from, into, theta.cos()));
                eprintln!("{from} -> {into} at {deg}°: R {r:.6} T {t:.6} R + T - 1 = {:.1e}", r + t - 1.0);
                assert!((r + t - 1.0).abs() < 1e-12, "{from} -> {into} at {deg}°");
                let d = DVec3::new(theta.sin(), -theta.cos(), 0.0);
                assert_eq!(refracted(d, DVec3::Y, from / into).is_none(), theta > critical);
                if theta > critical {
                    assert_eq!(r, 1.0);
                }
            }
        }
        // Normal incidence: F₀ = ((η₂ − η₁)/(η₂ + η₁))².
        assert!((fresnel(1.5, 1.0) - 0.04).abs() < 1e-12);
    }

    /// A ray into a glass slab: the weights of the rays leaving it, above
    /// and below, after every internal bounce (reflected by `fresnel`,
    /// transmitted by `transmittance`, not 1 − F), sum to 1 (no absorption),
    /// and Snell's law holds on the way out (the ray leaves parallel).
    #[test]
    fn a_slab_sends_back_and_through_all_it_is_given() {
        let ior = 1.5;
        for deg in [0.0f64, 20.0, 45.0, 70.0, 85.0] {
            let theta = deg.to_radians();
            // (direction, weight, inside); the slab is 0 < y < 1.
            let mut stack = vec![(DVec3::new(theta.sin(), -theta.cos(), 0.0), 1.0, false, 0)];
            let (mut up, mut down) = (0.0, 0.0);
            while let Some((d, w, inside, bounces)) = stack.pop() {
                let n = if d.y < 0.0 { DVec3::Y } else { -DVec3::Y };
                let (from, into) = if inside { (ior, 1.0) } else { (1.0, ior) };
                let f = fresnel(into / from, -n.dot(d));
                let reflected = d - n * 2.0 * n.dot(d);
                let through = refracted(d, n, from / into);
                if inside {
                    stack.push((reflected, w * f, true, bounces + 1));
                    let t = through.expect("a slab has no total internal reflection");
                    assert!((t - DVec3::new(theta.sin(), t.y, 0.0)).length() < 1e-12, "{t}");
                    let out = w * transmittance(ior, 1.0, -n.dot(d));
                    if t.y > 0.0 {
                        up += out;
                    } else {
                        down += out;
                    }
                } else {
                    up += w * f;
                    stack.push((through.unwrap(), w * transmittance(1.0, ior, -n.dot(d)), true, bounces));
                }
                stack.retain(|&(_, w, _, b)| w > 1e-18 && b < 200);
            }
            eprintln!("slab at {deg}°: reflected {up:.9} transmitted {down:.9} sum - 1 = {:.1e}", up + down - 1.0);
            assert!((up + down - 1.0).abs() < 1e-9, "{deg}°");
        }
    }
}
