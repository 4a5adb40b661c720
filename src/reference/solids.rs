//! The scene's surfaces that are not triangle meshes, as the CPU
//! references (`whitted.rs`, `pathtrace.rs`) meet them, by their own code:
//! - CSG solids (`Scene::csg`) by `csg.rs`'s point-membership caster
//!   (every boundary crossing of a leaf is a candidate, kept where the
//!   tree's inside test flips), not the interval lists of `raytrace::csg`
//!   and csg.glsl that the tracers run;
//! - Bézier surfaces (`Object::patches`, the teapot) hit directly by the
//!   tracers with `true_surfaces` (section 60's subdivision and Newton,
//!   bezier.glsl) are met here as a fine tessellation of the same nets,
//!   `FINE_DENSITY` quads a patch side (`scene::teapot::tessellate`: de
//!   Casteljau points, the exact outward normal p_v × p_u at each vertex),
//!   through the reference's own BVH and Möller–Trumbore: a surface within
//!   the tessellation's chord error, found by no code the GPU runs (the
//!   raster paths draw the same tessellation at the object's density).
//!
//! Oracle of the GPU tracers in tests/raytrace_solids.rs; the caster
//! itself is checked against interval answers in tests/raytrace_prims.rs,
//! the tessellation against the patches in tests/raytrace_bezier.rs.

use crate::scene::{Material, Scene};
use glam::DVec3;
use std::sync::Arc;

/// Quads a patch side of the tessellation that stands for a Bézier surface.
pub const FINE_DENSITY: u32 = 40;

/// A CSG solid's surface point seen along a ray.
#[derive(Debug, Clone, Copy)]
pub struct SolidHit {
    pub t: f64,
    pub p: DVec3,
    /// The unit normal, toward the side the ray comes from.
    pub n: DVec3,
    /// Whether the ray enters the solid there.
    pub entering: bool,
    pub material: Material,
    /// Its index in `Scene::csg`.
    pub solid: usize,
}

/// The nearest CSG surface point of `scene` on o + t d (d unit), t_min < t < t_max.
pub fn nearest_solid(scene: &Scene, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<SolidHit> {
    let hits = scene.csg.iter().enumerate().filter_map(|(k, s)| super::csg::hit(&s.tree, o, d, t_min).map(|h| (k, h)));
    let (k, h) = hits.filter(|(_, h)| h.t < t_max).min_by(|a, b| a.1.t.total_cmp(&b.1.t))?;
    let n = if h.entering { h.normal } else { -h.normal };
    let material = scene.csg[k].materials[h.material as usize];
    Some(SolidHit { t: h.t, p: o + d * h.t, n, entering: h.entering, material, solid: k })
}

/// `scene` with every object that has Bézier patches drawn as their fine
/// tessellation (the same transform and material), for a reference of the
/// tracers' `true_surfaces`.
pub fn with_fine_patches(scene: &Scene) -> Scene {
    let mut fine = scene.clone();
    for o in fine.objects.iter_mut() {
        if let Some(nets) = &o.patches {
            o.mesh = Arc::new(crate::scene::teapot::tessellate(nets, FINE_DENSITY, 1.0));
        }
    }
    fine
}
