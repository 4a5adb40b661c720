//! A CPU ray caster: primary visibility by ray-triangle tests (Möller–
//! Trumbore, lecture section 58) through a BVH (`bvh.rs`; `trace` here is
//! the brute-force loop it is checked against) and direct Lambert shading in f64,
//! the oracle of the forward pass. Rays come from the pinhole camera's
//! physical film (focal length, film height, the image aspect), not from the
//! projection matrices the GPU path uses. Back faces are not hit, as the
//! renderer culls them.

use crate::scene::{Camera, Light, LightKind, Scene};
use glam::DVec3;
use std::f64::consts::PI;

/// The nearest front-facing hit along a ray.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    pub t: f64,
    pub object: usize,
    pub point: DVec3,
    /// The shading normal: the vertex normals interpolated at the hit.
    pub normal: DVec3,
}

/// The ray through the centre of pixel (x, y) (row 0 at the top): origin
/// and unit direction (parallel rays for an orthographic camera).
pub fn pinhole_ray(camera: &Camera, width: u32, height: u32, x: u32, y: u32) -> (DVec3, DVec3) {
    let forward = camera.direction.as_dvec3().normalize();
    let right = forward.cross(camera.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    // Film coordinates in [-1, 1] across the image.
    let sx = (x as f64 + 0.5) / width as f64 * 2.0 - 1.0;
    let sy = 1.0 - (y as f64 + 0.5) / height as f64 * 2.0;
    let aspect = width as f64 / height as f64;
    if let Some(half_h) = camera.orthographic {
        // Parallel rays from the view box's face through the camera plane.
        let origin = camera.position.as_dvec3() + right * sx * half_h * aspect + up * sy * half_h;
        return (origin, forward);
    }
    let half_h = camera.film_height / 2.0;
    let dir = (forward * camera.focal_length + right * sx * half_h * aspect + up * sy * half_h).normalize();
    (camera.position.as_dvec3(), dir)
}

/// Möller–Trumbore: distance along the ray to triangle (a, b, c) and the
/// barycentric weights (u, v) of b and c at the hit, for front faces
/// (counter-clockwise towards the ray's origin) only.
pub fn intersect(origin: DVec3, dir: DVec3, a: DVec3, b: DVec3, c: DVec3) -> Option<(f64, f64, f64)> {
    let e1 = b - a;
    let e2 = c - a;
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det <= 1e-18 {
        return None; // back-facing or parallel
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) / det;
    (t > 0.0).then_some((t, u, v))
}

/// The shading normal at barycentric (u, v): the vertex normals
/// interpolated, as the rasteriser interpolates them, and normalised.
pub fn shading_normal(normals: [DVec3; 3], u: f64, v: f64) -> DVec3 {
    (normals[0] * (1.0 - u - v) + normals[1] * u + normals[2] * v).normalize()
}

pub fn trace(scene: &Scene, origin: DVec3, dir: DVec3) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for (object, o) in scene.objects.iter().enumerate() {
        let world = o.world_mesh();
        for (tri, ns) in world.positions.chunks_exact(3).zip(world.normals.chunks_exact(3)) {
            let [a, b, c] = [tri[0].as_dvec3(), tri[1].as_dvec3(), tri[2].as_dvec3()];
            if let Some((t, u, v)) = intersect(origin, dir, a, b, c) {
                if best.is_none_or(|h| t < h.t) {
                    let normal = shading_normal([ns[0].as_dvec3(), ns[1].as_dvec3(), ns[2].as_dvec3()], u, v);
                    best = Some(Hit { t, object, point: origin + dir * t, normal });
                }
            }
        }
    }
    best
}

fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Irradiance at `p` with normal `n` from one light (no visibility term).
pub fn irradiance(light: &Light, p: DVec3, n: DVec3) -> DVec3 {
    let intensity = light.intensity.as_dvec3();
    if let LightKind::Directional { direction } = light.kind {
        return intensity * n.dot(-direction.as_dvec3().normalize()).max(0.0);
    }
    let d = light.position.as_dvec3() - p;
    let r2 = d.length_squared();
    let dir = d / r2.sqrt();
    let cos_surface = n.dot(dir).max(0.0);
    let lobe = match light.kind {
        LightKind::Point { lobe_axis: None } => 1.0,
        LightKind::Point { lobe_axis: Some(a) } => (-dir).dot(a.as_dvec3().normalize()).max(0.0),
        LightKind::Spot { direction, inner, outer } => {
            let along = (-dir).dot(direction.as_dvec3().normalize());
            smoothstep((outer as f64).cos(), (inner as f64).cos(), along)
        }
        LightKind::Directional { .. } => unreachable!("handled above"),
    };
    intensity * lobe * cos_surface / r2
}

/// Outgoing radiance at a hit: L = Le + rho La + sum over lights of
/// rho / pi * E (no shadows, as the forward pass).
pub fn shade(scene: &Scene, hit: &Hit) -> DVec3 {
    let m = scene.objects[hit.object].material;
    let rho = m.albedo.as_dvec3();
    let direct: DVec3 = scene.lights.iter().map(|l| irradiance(l, hit.point, hit.normal)).sum();
    m.emission.as_dvec3() + rho * scene.ambient.as_dvec3() + rho / PI * direct
}

/// A rendered reference: per pixel, the radiance and the object seen.
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    pub radiance: Vec<DVec3>,
    pub object: Vec<Option<usize>>,
}

impl ReferenceImage {
    /// Display sRGB, RGBA8, as the tonemap pass writes it.
    pub fn display(&self, exposure: f64) -> Vec<u8> {
        self.radiance
            .iter()
            .flat_map(|l| {
                let c = |x: f64| super::color::display_u8(x, exposure);
                [c(l.x), c(l.y), c(l.z), 255]
            })
            .collect()
    }
}

/// Render through the BVH (`trace` is its brute-force oracle).
pub fn render(scene: &Scene, width: u32, height: u32) -> ReferenceImage {
    let bvh = super::bvh::Bvh::new(scene);
    let forward = scene.camera.direction.as_dvec3().normalize();
    let mut radiance = Vec::with_capacity((width * height) as usize);
    let mut object = Vec::with_capacity((width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            let (o, d) = pinhole_ray(&scene.camera, width, height, x, y);
            let hit = bvh.trace(o, d).filter(|h| h.t * d.dot(forward) < scene.camera.far).map(|h| Hit {
                t: h.t,
                object: h.object,
                point: o + d * h.t,
                normal: h.normal,
            });
            radiance.push(hit.map_or(DVec3::ZERO, |h| shade(scene, &h)));
            object.push(hit.map(|h| h.object));
        }
    }
    ReferenceImage { width, height, radiance, object }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ray_hits_a_front_face_at_the_right_distance_and_misses_its_back() {
        let (a, b, c) = (DVec3::new(-1.0, -1.0, -5.0), DVec3::new(1.0, -1.0, -5.0), DVec3::new(0.0, 1.0, -5.0));
        let (t, _, _) = intersect(DVec3::ZERO, DVec3::NEG_Z, a, b, c).unwrap();
        assert!((t - 5.0).abs() < 1e-12);
        assert!(intersect(DVec3::ZERO, DVec3::NEG_Z, a, c, b).is_none(), "back face");
        assert!(intersect(DVec3::new(5.0, 0.0, 0.0), DVec3::NEG_Z, a, b, c).is_none(), "outside");
    }

    #[test]
    fn a_lambertian_surface_under_a_point_light_follows_the_inverse_square_law() {
        use crate::scene::{Material, Mesh, Object};
        let mut mesh = Mesh::default();
        let s = 10.0;
        mesh.push_quad(
            [
                glam::Vec3::new(-s, 0.0, -s),
                glam::Vec3::new(s, 0.0, -s),
                glam::Vec3::new(s, 0.0, s),
                glam::Vec3::new(-s, 0.0, s),
            ],
            glam::Vec3::Y,
        );
        let mut scene = crate::scene::cornell::cornell_box();
        let material = Material::lambert(glam::Vec3::splat(0.5), glam::Vec3::ZERO);
        scene.objects = vec![Object::new("plane", mesh, material)];
        scene.ambient = glam::Vec3::ZERO;
        scene.lights = vec![Light {
            position: glam::Vec3::new(0.0, 2.0, 0.0),
            intensity: glam::Vec3::ONE,
            kind: LightKind::Point { lobe_axis: None },
        }];
        let hit = trace(&scene, DVec3::new(0.0, 1.0, 0.0), DVec3::NEG_Y).unwrap();
        // E = I / d^2 = 1/4; L = rho / pi * E.
        assert!((shade(&scene, &hit).x - 0.5 / PI / 4.0).abs() < 1e-12);
    }
}
