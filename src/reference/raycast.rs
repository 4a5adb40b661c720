//! A CPU ray caster: primary visibility by ray-triangle tests (Möller–
//! Trumbore, lecture section 58) through a BVH (`bvh.rs`; `trace` here is
//! the brute-force loop it is checked against) and direct shading in f64
//! (`direct_shading.rs`) with the lighting models of `brdf.rs`,
//! the oracle of the forward pass, materials, textures (`texture.rs`),
//! alpha masks and blending included. Rays come from the pinhole camera's
//! physical film (focal length, film height, the image aspect), not from the
//! projection matrices the GPU path uses. Back faces are hit only for
//! double-sided materials, as the renderer culls them otherwise. A scene's
//! environment lights every hit by the exact f64 integral of `ibl.rs` and
//! shows behind the scene (the furnace test below). Supersampled
//! (`render_supersampled`, issue 16 item 4), n × n rays a pixel averaged
//! by a box filter: the oracle of MSAA's resolved frames (tests/msaa.rs),
//! checked below against an n-times larger render box-averaged.

pub use super::direct_shading::{base_color, irradiance, kept, mapped_normal, shade, surface, toward};
use super::environment_integral::EnvironmentIntegral;
use super::lightmap::Lightmap;
use crate::scene::{AlphaMode, Camera, Light, Projection, Scene, UvMap};
use crate::settings::{Shadows, Technique};
use glam::{DVec2, DVec3, DVec4};
use rayon::prelude::*;

/// A world-space triangle with its interpolated attributes, as the vertex
/// shader hands them to the rasteriser: unit normals (inverse-transpose
/// transformed), tangents transformed by the model matrix, UVs, colours.
#[derive(Debug, Clone, Copy)]
pub struct WorldTriangle {
    pub v: [DVec3; 3],
    pub n: [DVec3; 3],
    pub uv: [DVec2; 3],
    /// TEXCOORD_1.
    pub uv1: [DVec2; 3],
    pub tangent: [DVec4; 3],
    pub color: [DVec4; 3],
    pub object: usize,
    /// Its index among the object's mesh triangles.
    pub index: usize,
    pub double_sided: bool,
}

/// Every object's triangles in world space.
pub fn world_triangles(scene: &Scene) -> Vec<WorldTriangle> {
    let mut out = Vec::new();
    for (object, o) in scene.objects.iter().enumerate() {
        let world = o.world_mesh();
        for t in 0..world.triangle_count() {
            let at = |k: usize| 3 * t + k;
            out.push(WorldTriangle {
                v: [0, 1, 2].map(|k| world.positions[at(k)].as_dvec3()),
                n: [0, 1, 2].map(|k| world.normals[at(k)].as_dvec3()),
                uv: [0, 1, 2].map(|k| world.uvs.get(at(k)).map_or(DVec2::ZERO, |u| u.as_dvec2())),
                uv1: [0, 1, 2].map(|k| world.uvs1.get(at(k)).map_or(DVec2::ZERO, |u| u.as_dvec2())),
                tangent: [0, 1, 2].map(|k| world.tangents.get(at(k)).map_or(DVec4::ZERO, |t| t.as_dvec4())),
                color: [0, 1, 2].map(|k| world.colors.get(at(k)).map_or(DVec4::ONE, |c| c.as_dvec4())),
                object,
                index: t,
                double_sided: o.material.double_sided,
            });
        }
    }
    out
}

/// A hit: distance, the triangle, barycentric weights (u, v) of its second
/// and third vertex, and whether its front face was hit.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    pub t: f64,
    pub object: usize,
    pub triangle: WorldTriangle,
    pub u: f64,
    pub v: f64,
    pub front: bool,
    /// The unit direction of the ray that found it.
    pub dir: DVec3,
}

impl Hit {
    pub(super) fn lerp<T: std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T> + Copy>(&self, a: [T; 3]) -> T {
        a[0] * (1.0 - self.u - self.v) + a[1] * self.u + a[2] * self.v
    }

    /// The coordinates a texture slot with UV map `map` reads here.
    pub fn uv(&self, map: &UvMap) -> DVec2 {
        super::texture::mapped_uv(map, self.lerp(self.triangle.uv), self.lerp(self.triangle.uv1))
    }

    pub fn color(&self) -> DVec4 {
        self.lerp(self.triangle.color)
    }

    /// The shading normal before normal mapping: the vertex normals
    /// interpolated and normalised, toward the side that was hit.
    pub fn normal(&self) -> DVec3 {
        let n = shading_normal(self.triangle.n, self.u, self.v);
        if self.front {
            n
        } else {
            -n
        }
    }
}

/// Möller–Trumbore against one triangle; back faces only when two-sided.
pub fn hit_triangle(origin: DVec3, dir: DVec3, tri: &WorldTriangle) -> Option<Hit> {
    let [a, b, c] = tri.v;
    let front = intersect(origin, dir, a, b, c).map(|(t, u, v)| (t, u, v, true));
    let back = || tri.double_sided.then(|| intersect(origin, dir, a, c, b).map(|(t, v, u)| (t, u, v, false))).flatten();
    front.or_else(back).map(|(t, u, v, front)| Hit { t, object: tri.object, triangle: *tri, u, v, front, dir })
}

/// The ray through the centre of pixel (x, y) (row 0 at the top): origin
/// and unit direction. The pixel's centre is placed on the view volume's
/// window [l, r] x [b, t] (on the near plane: the ray from the eye through
/// it; for an orthographic camera, the parallel ray through it from the
/// camera's plane; for an oblique one, the ray that keeps its image fixed
/// as depth d grows: x + k d cos β constant), from the frustum's and the
/// shear's numbers, not from the matrices.
pub fn pinhole_ray(camera: &Camera, width: u32, height: u32, x: u32, y: u32) -> (DVec3, DVec3) {
    pinhole_ray_at(camera, width, height, DVec2::new(x as f64 + 0.5, y as f64 + 0.5))
}

/// The ray through image point `at`, in pixels from the top left corner
/// (pixel (x, y)'s centre is (x + 0.5, y + 0.5)): `pinhole_ray`'s, at any
/// point of the film (the sub-samples of a supersampled render).
pub fn pinhole_ray_at(camera: &Camera, width: u32, height: u32, at: DVec2) -> (DVec3, DVec3) {
    let forward = camera.direction.as_dvec3().normalize();
    let right = forward.cross(camera.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let projection = camera.projection(width, height);
    let f = projection.volume();
    let across = f.l + (f.r - f.l) * at.x / width as f64;
    let down = f.t - (f.t - f.b) * at.y / height as f64;
    let on_window = right * across + up * down;
    // A parallel ray through the window's point at depth `anchor`.
    let parallel = |[sx, sy]: [f64; 2], anchor: f64| {
        let origin = camera.position.as_dvec3() + on_window + (right * sx + up * sy) * anchor;
        (origin, (forward - right * sx - up * sy).normalize())
    };
    match projection {
        Projection::Perspective(_) => (camera.position.as_dvec3(), (forward * f.n + on_window).normalize()),
        Projection::Orthographic(_) => parallel([0.0, 0.0], 0.0),
        Projection::Oblique { shear, anchor, .. } => parallel(shear, anchor),
    }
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

/// The nearest hit that `accept` takes, over every one of `triangles`
/// (from [`world_triangles`]; the BVH's oracle).
pub fn trace(triangles: &[WorldTriangle], origin: DVec3, dir: DVec3, accept: &dyn Fn(&Hit) -> bool) -> Option<Hit> {
    triangles
        .iter()
        .filter_map(|t| hit_triangle(origin, dir, t))
        .filter(|h| accept(h))
        .min_by(|a, b| a.t.total_cmp(&b.t))
}

/// A rendered reference: per pixel, the radiance and the object seen.
pub struct ReferenceImage {
    pub width: u32,
    pub height: u32,
    /// Linear radiance; supersampled, the box filter's mean over the
    /// pixel's sub-samples.
    pub radiance: Vec<DVec3>,
    /// The object seen (supersampled: at the sub-sample nearest the
    /// pixel's centre).
    pub object: Vec<Option<usize>>,
    /// Supersampled: whether the pixel's sub-samples see more than one
    /// object (or some see nothing): its edge pixels. Empty for one
    /// sample a pixel.
    pub mixed: Vec<bool>,
    /// How the display brings out-of-gamut colours in (the scene's).
    pub gamut: crate::scene::color::Gamut,
}

impl ReferenceImage {
    /// Display sRGB, RGBA8, as the tonemap pass writes it (after the
    /// desaturation, when the scene asks for it; negative channels clip).
    pub fn display(&self, exposure: f64) -> Vec<u8> {
        let s = match self.gamut {
            crate::scene::color::Gamut::Clip => 1.0,
            crate::scene::color::Gamut::Desaturate => super::color::desaturation_factor(&self.radiance),
        };
        self.radiance
            .iter()
            .flat_map(|l| {
                let l = if s < 1.0 { super::color::desaturate(*l, s) } else { *l };
                let c = |x: f64| super::color::display_u8(x, exposure);
                [c(l.x), c(l.y), c(l.z), 255]
            })
            .collect()
    }
}

/// Radiance along one ray: the nearest kept opaque or masked surface, lit
/// by the lights that reach it, with the blended surfaces in front of it
/// (lit by every light: they take no shadows, as on the GPU) composited
/// over it back to front (`src·α + dst·(1 − α)`, as the blend pass);
/// `any_blended` says whether the scene has blended surfaces at all. A ray
/// that meets nothing shows the environment's background (black without
/// one).
fn radiance(
    (scene, technique, lit): (&Scene, &Technique, (Option<&Lightmap>, Option<&EnvironmentIntegral>)),
    bvh: &super::bvh::Bvh,
    (o, d): (DVec3, DVec3),
    reaches: &dyn Fn(&Light, DVec3) -> bool,
    any_blended: bool,
) -> (DVec3, Option<usize>) {
    let blended = |h: &Hit| scene.objects[h.object].material.alpha_mode == AlphaMode::Blend;
    let forward = scene.camera.direction.as_dvec3().normalize();
    // Between the near and far planes, as the rasteriser clips (a hit in
    // front of the near plane is passed over, not in the way).
    let within = |h: &Hit| (scene.camera.near..scene.camera.far).contains(&(h.t * d.dot(forward)));
    let clip = &technique.clip_planes;
    let shaded = (scene, technique.shading());
    let opaque = bvh.trace(o, d, &|h| !blended(h) && kept(scene, clip, h) && within(h));
    let background = scene.environment.as_ref().map_or(DVec3::ZERO, |e| e.background_f64(d));
    let mut l = opaque.map_or(background, |h| shade(shaded, &h, reaches, lit).0);
    let mut seen = opaque.map(|h| h.object);
    if !any_blended {
        return (l, seen);
    }
    let t_max = opaque.map_or(f64::INFINITY, |h| h.t);
    let mut layers: Vec<Hit> = bvh
        .all_hits(o, d)
        .into_iter()
        .filter(|h| blended(h) && h.t < t_max && within(h) && kept(scene, clip, h))
        .collect();
    layers.sort_by(|a, b| b.t.total_cmp(&a.t));
    for h in layers {
        let (c, a) = shade(shaded, &h, &|_, _| true, lit);
        l = c * a + l * (1.0 - a);
        seen = Some(h.object);
    }
    (l, seen)
}

/// Render `scene` as `technique` draws it (its clip planes, shading,
/// lighting override and gamut) through the BVH (`trace` is its
/// brute-force oracle); when the technique has shadows, a shadow ray per
/// light decides which reach each point (`reference/shadow.rs`), whatever
/// technique the GPU uses.
pub fn render(scene: &Scene, technique: &Technique, width: u32, height: u32) -> ReferenceImage {
    render_baked(scene, technique, width, height, None)
}

/// `render`, shading with a baked lightmap where given.
pub fn render_baked(
    scene: &Scene,
    technique: &Technique,
    width: u32,
    height: u32,
    baked: Option<&Lightmap>,
) -> ReferenceImage {
    render_supersampled(scene, technique, (width, height), baked, 1)
}

/// `render_baked` supersampled: `n` × `n` rays a pixel on a regular grid
/// (sub-sample (i, j) through (x + (i + ½)/n, y + (j + ½)/n)), their
/// radiance averaged with equal weights (a box filter over linear
/// radiance: what an MSAA resolve averages before the tonemap, so the
/// display of this image is what an anti-aliased frame should approach).
/// `n = 1` is the plain render through pixel centres.
pub fn render_supersampled(
    scene: &Scene,
    technique: &Technique,
    (width, height): (u32, u32),
    baked: Option<&Lightmap>,
    n: u32,
) -> ReferenceImage {
    let mut overridden = scene.clone();
    for o in &mut overridden.objects {
        o.material.lighting = technique.lighting_of(&o.material.lighting);
    }
    let scene = &overridden;
    let bvh = super::bvh::Bvh::new(scene);
    let occluders =
        (technique.shadows() != Shadows::None).then(|| super::shadow::occluders(scene, &technique.clip_planes));
    let eye = scene.camera.position.as_dvec3();
    let reaches =
        |l: &Light, p: DVec3| !l.casts_shadows || occluders.as_ref().is_none_or(|o| super::shadow::lit(o, l, p, eye));
    let any_blended = scene.objects.iter().any(|o| o.material.alpha_mode == AlphaMode::Blend);
    let environment = scene.environment.as_ref().map(|e| move |d: DVec3| e.radiance_f64(d));
    let integral = environment.as_ref().map(EnvironmentIntegral::new);
    let n = n.max(1);
    let centre = (n / 2) * n + n / 2;
    let pixels: Vec<(DVec3, Option<usize>, bool)> = (0..width * height)
        .into_par_iter()
        .map(|i| {
            let corner = DVec2::new((i % width) as f64, (i / width) as f64);
            let samples: Vec<(DVec3, Option<usize>)> = (0..n * n)
                .map(|k| {
                    let at = corner + (DVec2::new((k % n) as f64, (k / n) as f64) + 0.5) / n as f64;
                    let ray = pinhole_ray_at(&scene.camera, width, height, at);
                    radiance((scene, technique, (baked, integral.as_ref())), &bvh, ray, &reaches, any_blended)
                })
                .collect();
            let mean = samples.iter().map(|s| s.0).sum::<DVec3>() / (n * n) as f64;
            let seen = samples[centre as usize].1;
            (mean, seen, samples.iter().any(|s| s.1 != samples[0].1))
        })
        .collect();
    let radiance_out = pixels.iter().map(|p| p.0).collect();
    let object = pixels.iter().map(|p| p.1).collect();
    let mixed = if n > 1 { pixels.iter().map(|p| p.2).collect() } else { Vec::new() };
    ReferenceImage { width, height, radiance: radiance_out, object, mixed, gamut: technique.gamut }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::LightKind;
    use crate::settings::Shading;
    use std::f64::consts::PI;

    #[test]
    fn a_supersampled_pixel_is_the_box_average_of_the_larger_render_and_marks_its_edges() {
        let scene = crate::scene::cornell::cornell_box();
        let technique = Technique::default();
        let (w, h, n) = (12u32, 12u32, 3u32);
        let fine = render(&scene, &technique, w * n, h * n);
        let coarse = render_supersampled(&scene, &technique, (w, h), None, n);
        for (i, l) in coarse.radiance.iter().enumerate() {
            let (x, y) = (i as u32 % w, i as u32 / w);
            let block: Vec<usize> = (0..n * n).map(|k| ((y * n + k / n) * w * n + x * n + k % n) as usize).collect();
            let mean = block.iter().map(|&j| fine.radiance[j]).sum::<DVec3>() / (n * n) as f64;
            assert!((*l - mean).length() < 1e-9 * (1.0 + mean.length()), "pixel ({x}, {y}): {l} vs {mean}");
            let mixed = block.iter().any(|&j| fine.object[j] != fine.object[block[0]]);
            assert_eq!(coarse.mixed[i], mixed, "pixel ({x}, {y})");
        }
        assert!(coarse.mixed.iter().any(|m| *m) && !coarse.mixed.iter().all(|m| *m));
        assert!(render(&scene, &technique, w, h).mixed.is_empty());
    }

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
            casts_shadows: true,
            attenuation: crate::scene::INVERSE_SQUARE,
            glow: false,
        }];
        let hit = trace(&world_triangles(&scene), DVec3::new(0.0, 1.0, 0.0), DVec3::NEG_Y, &|_| true).unwrap();
        // E = I / d^2 = 1/4; L = rho / pi * E.
        assert!((shade((&scene, Shading::Phong), &hit, &|_, _| true, (None, None)).0.x - 0.5 / PI / 4.0).abs() < 1e-12);
    }

    /// A sphere in the middle of the view under `environment`: its pixels'
    /// radiance, and the background's.
    fn sphere_under(
        material: crate::scene::Material,
        environment: crate::scene::environment::Environment,
    ) -> (Vec<DVec3>, Vec<DVec3>) {
        use crate::scene::{Object, Scene};
        let mut scene = Scene::empty("furnace", crate::scene::cornell::cornell_box().camera);
        scene.camera.position = glam::Vec3::new(0.0, 0.0, 3.0);
        scene.camera.direction = glam::Vec3::NEG_Z;
        scene.camera.up = glam::Vec3::Y;
        scene.objects = vec![Object::new("ball", crate::scene::primitives::sphere(0.5, 48), material)];
        scene.environment = Some(environment);
        let image = render(&scene, &Technique::default(), 48, 48);
        let (mut on, mut off) = (Vec::new(), Vec::new());
        for (l, o) in image.radiance.iter().zip(&image.object) {
            if o.is_some() {
                on.push(*l)
            } else {
                off.push(*l)
            }
        }
        (on, off)
    }

    /// The white furnace: inside uniform:1,1,1 a white Lambert sphere and a
    /// smooth white metal one (F₀ = 1, roughness at its floor) reflect 1 on
    /// every pixel, and the background is 1. The metal to 1%: its GGX
    /// directional albedo itself falls below 1 at the silhouette (measured
    /// 6.6·10⁻³ at the worst pixel).
    #[test]
    fn white_spheres_in_the_furnace_reflect_what_arrives() {
        use crate::scene::environment::{Environment, Radiance};
        use crate::scene::lighting::Model;
        use crate::scene::Material;
        let furnace = Environment::new(Radiance::Uniform(glam::Vec3::ONE));
        let white = Material::lambert(glam::Vec3::ONE, glam::Vec3::ZERO);
        let mut metal = white;
        (metal.metallic, metal.roughness, metal.lighting.model) = (1.0, 0.0, Model::MetallicRoughness);
        for (label, material, tolerance) in [("Lambert", white, 1e-3), ("smooth metal", metal, 1e-2)] {
            let (on, off) = sphere_under(material, furnace.clone());
            let worst = on.iter().map(|l| (*l - DVec3::ONE).abs().max_element()).fold(0.0, f64::max);
            println!("furnace, {label}: {} pixels, worst |L − 1| {worst:.1e}", on.len());
            assert!(on.len() > 300 && worst < tolerance, "{label}: {worst}");
            assert!(off.iter().all(|l| *l == DVec3::ONE));
        }
    }
}
