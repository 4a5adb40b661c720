//! A vertex of `pathtrace.rs`'s paths (lecture section 51.1's rendering
//! equation, sampled one vertex at a time): what a ray met (a triangle through
//! the reference's BVH, or a CSG solid), with the material at the hit
//! read the reference's own way: the Lambertian diffuse colour c = base
//! colour × texture × vertex colour × (1 − metallic), the BRDF of another
//! model (`brdf.rs`, at the face normal), the front face's emission.
//!
//! Oracle: pathtrace.rs's tests (the closed furnace box) and the
//! comparisons that use the path tracer as ground truth.

use crate::reference::raycast::{base_color, Hit};
use crate::scene::lighting::Model;
use crate::scene::Scene;
use glam::DVec3;

/// What a pixel's centre sees: the object (objects.len() + k: CSG solid
/// k) and the hit surface's geometric normal (toward the camera).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seen {
    pub object: usize,
    pub normal: DVec3,
}

/// A path's vertex: what a ray met, wherever it was.
pub(super) struct Vertex {
    pub(super) t: f64,
    pub(super) x: DVec3,
    /// The geometric normal, toward the side the ray came from.
    pub(super) n: DVec3,
    /// Met from the front (the triangle's winding; the solid entered).
    pub(super) front: bool,
    pub(super) double_sided: bool,
    /// Lambertian's diffuse colour c, and the BRDF of another model.
    pub(super) c: DVec3,
    pub(super) glossy: Option<crate::reference::brdf::Surface>,
    /// The emitted radiance toward the ray (front only).
    pub(super) emitted: DVec3,
    /// Whether NEE samples it (an emissive triangle).
    pub(super) sampled: bool,
    pub(super) seen: Seen,
}

impl Vertex {
    pub(super) fn of_hit(scene: &Scene, hit: &Hit) -> Vertex {
        let tri = &hit.triangle;
        let face = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]).normalize();
        let n = if face.dot(hit.dir) < 0.0 { face } else { -face };
        let m = &scene.objects[hit.object].material;
        Vertex {
            t: hit.t,
            x: tri.v[0] + (tri.v[1] - tri.v[0]) * hit.u + (tri.v[2] - tri.v[0]) * hit.v,
            n,
            front: hit.front,
            double_sided: m.double_sided,
            c: diffuse(scene, hit),
            glossy: glossy(scene, hit, n),
            emitted: emitted(scene, hit),
            sampled: true,
            seen: Seen { object: hit.object, normal: n },
        }
    }

    /// Solid `h` of `scene`'s CSG solids (seen as object objects.len() + its index).
    pub(super) fn of_solid(scene: &Scene, h: &crate::reference::solids::SolidHit) -> Vertex {
        let m = &h.material;
        let base = m.base_color().as_dvec4().truncate();
        let lambertian = matches!(m.lighting.model, Model::Lambert | Model::Hemispherical);
        let surface = || crate::reference::raycast::surface(m, base, glam::DVec4::ONE, h.n, DVec3::ZERO);
        Vertex {
            t: h.t,
            x: h.p,
            n: h.n,
            front: h.entering,
            double_sided: m.double_sided,
            c: base * (1.0 - m.metallic as f64),
            glossy: (!lambertian).then(surface),
            emitted: if h.entering { m.emission.as_dvec3() } else { DVec3::ZERO },
            sampled: false,
            seen: Seen { object: scene.objects.len() + h.solid, normal: h.n },
        }
    }
}

/// The diffuse colour at a hit.
fn diffuse(scene: &Scene, hit: &Hit) -> DVec3 {
    let m = &scene.objects[hit.object].material;
    let metallic = m.metallic as f64
        * m.metallic_roughness_texture.map_or(1.0, |t| {
            let uv = hit.uv(&m.uv_map(crate::scene::Slot::MetallicRoughness));
            crate::reference::texture::sample(&scene.textures[t], uv, false).z
        });
    base_color(scene, hit).truncate() * (1.0 - metallic)
}

/// The BRDF of a hit's material when it is not Lambertian (None: c/π),
/// at normal `n`, of the textured base colour (as the GPU path tracer's).
fn glossy(scene: &Scene, hit: &Hit, n: DVec3) -> Option<crate::reference::brdf::Surface> {
    let m = &scene.objects[hit.object].material;
    let lambertian = matches!(m.lighting.model, Model::Lambert | Model::Hemispherical);
    (!lambertian).then(|| {
        crate::reference::raycast::surface(m, base_color(scene, hit).truncate(), glam::DVec4::ONE, n, DVec3::ZERO)
    })
}

/// The emitted radiance at a hit (front faces only; the material's, as
/// the emitter samples take it).
fn emitted(scene: &Scene, hit: &Hit) -> DVec3 {
    if hit.front {
        scene.objects[hit.object].material.emission.as_dvec3()
    } else {
        DVec3::ZERO
    }
}
