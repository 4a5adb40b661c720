//! The oracle of bump mapping (lecture section 56): the *truly displaced*
//! surface p̂(u, v) = p(u, v) + h d(q(u, v)) n(u, v) of the teapot's
//! Bézier patches, tessellated finely in f64 and ray cast like any mesh
//! (`raycast.rs`), so that a bump-mapped render (which moves no geometry)
//! can be compared with the surface it imitates.
//!
//! It shares no code with the GPU path: d is the analytic function the
//! built-in texture samples (`scene::bump::dimples_height`, not the
//! texture), q is built from the UV map's offset, rotation and scale
//! (`texture::mapped_uv`), and the displaced normal is p̂_v × p̂_u from
//! central differences of p̂ in (u, v) (the second-order term the lecture
//! drops, h d Dn, included). The patches, their points and normals come from
//! `scene::teapot` (the geometry both render; the oracle checks the
//! shading, not the tessellation).

use super::raycast::{pinhole_ray, Hit};
use super::texture::mapped_uv;
use crate::geom::bezier::{de_casteljau, patch_partials, patch_point, Net};
use crate::scene::teapot::{normal, patches, y_up};
use crate::scene::{Mesh, Scene, UvMap};
use glam::{DMat3, DMat4, DVec2, DVec3};
use rayon::prelude::*;

/// A displacement: height h in metres per unit of d, the map q from the
/// patch's (u, v) to d's coordinates, and d itself.
pub struct Displacement<'a> {
    pub height: f64,
    pub map: UvMap,
    pub d: &'a (dyn Fn(DVec2) -> f64 + Sync),
}

/// The parameter step of the central differences.
const STEP: f64 = 1e-5;

/// The displaced world point of `net` at (u, v), under `transform`
/// (object to world).
fn displaced(net: &Net, (u, v): (f64, f64), transform: &DMat4, disp: &Displacement) -> DVec3 {
    let p = transform.transform_point3(y_up(patch_point(net, u, v, de_casteljau)));
    let n = (DMat3::from_mat4(*transform).inverse().transpose() * y_up(normal(net, u, v))).normalize();
    let uv = DVec2::new(u, v);
    p + n * disp.height * (disp.d)(mapped_uv(&disp.map, uv, uv))
}

/// The unit outward normal of the displaced surface at (u, v): p̂_v × p̂_u
/// (the teapot's order) from central differences, one-sided at the domain's
/// edges.
fn displaced_normal(net: &Net, (u, v): (f64, f64), transform: &DMat4, disp: &Displacement) -> DVec3 {
    let at = |u: f64, v: f64| displaced(net, (u, v), transform, disp);
    let partial = |u: f64, v: f64| {
        let (u0, u1) = ((u - STEP).max(0.0), (u + STEP).min(1.0));
        let (v0, v1) = ((v - STEP).max(0.0), (v + STEP).min(1.0));
        let pu = (at(u1, v) - at(u0, v)) / (u1 - u0);
        let pv = (at(u, v1) - at(u, v0)) / (v1 - v0);
        pv.cross(pu)
    };
    // Where the patch's own partials vanish (a collapsed edge: the lid's
    // knob, the bottom's centre), a small step inside, as the teapot's normals.
    let (pu, pv) = patch_partials(net, u, v);
    if pv.cross(pu).length() > 1e-9 {
        return partial(u, v).normalize();
    }
    let inside = |x: f64| x + (0.5 - x) * 1e-3;
    partial(inside(u), inside(v)).normalize()
}

/// The teapot under `transform`, displaced by `disp`, with `density` ×
/// `density` quads per patch, in world space (two triangles a quad,
/// counter-clockwise from outside, as `teapot::teapot`, whose slivers along
/// collapsed patch edges it leaves out too), with the displaced surface's
/// own normals at the vertices.
pub fn displaced_teapot(density: u32, transform: glam::Mat4, disp: &Displacement) -> Mesh {
    let n = density.max(1) as usize;
    let transform = transform.as_dmat4();
    let nets = patches();
    let quads: Vec<Vec<[DVec3; 3]>> = nets
        .par_iter()
        .map(|net| {
            let (u, v) = (|i: usize| i as f64 / n as f64, |j: usize| j as f64 / n as f64);
            (0..=n)
                .flat_map(|i| (0..=n).map(move |j| (u(i), v(j))))
                .map(|uv| {
                    let plain = patch_point(net, uv.0, uv.1, de_casteljau);
                    [displaced(net, uv, &transform, disp), displaced_normal(net, uv, &transform, disp), plain]
                })
                .collect()
        })
        .collect();
    let mut mesh = Mesh::default();
    for grid in &quads {
        let at = |i: usize, j: usize| grid[i * (n + 1) + j];
        for i in 0..n {
            for j in 0..n {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                for tri in [[a, d, c], [a, c, b]] {
                    let area = (tri[1][2] - tri[0][2]).cross(tri[2][2] - tri[0][2]).length();
                    if area > 1e-12 {
                        mesh.positions.extend(tri.iter().map(|v| v[0].as_vec3()));
                        mesh.normals.extend(tri.iter().map(|v| v[1].as_vec3()));
                    }
                }
            }
        }
    }
    mesh
}

/// Per pixel (rows from the top), the interpolated shading normal of the
/// nearest surface of `scene` on the viewer's side, None where the ray
/// meets nothing: the normal AOV's oracle.
pub fn normals(scene: &Scene, width: u32, height: u32) -> Vec<Option<DVec3>> {
    let bvh = super::bvh::Bvh::new(scene);
    (0..width * height)
        .into_par_iter()
        .map(|i| {
            let (o, d) = pinhole_ray(&scene.camera, width, height, i % width, i / width);
            bvh.trace(o, d, &|_: &Hit| true).map(|h| h.normal())
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_displacement_gives_the_teapot_back_and_a_constant_one_offsets_it_with_its_normals() {
        let flat = Displacement { height: 0.0, map: UvMap::IDENTITY, d: &|_| 1.0 };
        let mesh = displaced_teapot(4, glam::Mat4::IDENTITY, &flat);
        let teapot = crate::scene::teapot::teapot(4, 1.0);
        assert_eq!(mesh.positions.len(), teapot.positions.len());
        let worst =
            |a: &[glam::Vec3], b: &[glam::Vec3]| a.iter().zip(b).map(|(x, y)| x.distance(*y)).fold(0.0, f32::max);
        assert!(worst(&mesh.positions, &teapot.positions) < 1e-5);
        assert!(worst(&mesh.normals, &teapot.normals) < 2e-3, "{}", worst(&mesh.normals, &teapot.normals));
        // A constant d moves every point by h along its normal (h below
        // the smallest radius of curvature, the body's bottom corner, else
        // the offset surface folds there)...
        let shifted = Displacement { height: 0.01, ..flat };
        let mesh = displaced_teapot(4, glam::Mat4::IDENTITY, &shifted);
        for ((p, q), n) in mesh.positions.iter().zip(&teapot.positions).zip(&teapot.normals) {
            assert!((*p - (*q + *n * 0.01)).length() < 1e-5);
        }
        // ...and keeps its normals: an offset surface is parallel.
        assert!(worst(&mesh.normals, &teapot.normals) < 2e-3, "{}", worst(&mesh.normals, &teapot.normals));
    }
}
