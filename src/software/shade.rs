//! Shading the visible fragments with the forward path's lighting through
//! the f64 BRDFs: each fragment becomes a `reference::raycast::Hit` (its
//! triangle, barycentric weights and the ray from the eye through the
//! point, as the ray caster builds its hits) and `reference::raycast::shade`
//! lights it (flat, Phong or Gouraud; textures at level 0; ambient; the
//! environment's exact integral; emission). When the technique has shadows,
//! which lights reach a point is decided by shadow rays
//! (`reference::shadow::lit`): exact hard shadows, which the GPU's shadow
//! volumes reproduce and its shadow maps approximate. Blended fragments are
//! composited over the opaque result in the GPU's order
//! (`src·α + dst·(1 − α)`), lit by every light as on the GPU.
//!
//! Oracle: tests/software.rs (radiance against the Vulkan forward path).

use super::visibility::Fragment;
use crate::reference::environment_integral::EnvironmentIntegral;
use crate::reference::raycast::{self, Hit, WorldTriangle};
use crate::reference::shadow::{self, Occluders};
use crate::scene::{AlphaMode, Light, Scene};
use crate::settings::Shading;
use glam::{DVec3, DVec4};

/// What shading a frame needs besides the fragments.
pub struct Lighting<'a> {
    pub scene: &'a Scene,
    pub triangles: &'a [WorldTriangle],
    pub shading: Shading,
    /// The camera's centre of projection, homogeneous (w = 0: parallel).
    pub eye: DVec4,
    /// The position of the camera the frame is seen by, from which shadow
    /// rays scale their start offset (as the reference's ray caster does
    /// from its camera).
    pub viewer: DVec3,
    pub occluders: Option<&'a Occluders>,
    pub environment: Option<&'a EnvironmentIntegral<'a>>,
}

impl Lighting<'_> {
    /// The hit a fragment is: the ray from the eye through its point.
    pub fn hit(&self, f: &Fragment) -> Hit {
        let triangle = self.triangles[f.triangle];
        let point = triangle.v[0] * f.bary.x + triangle.v[1] * f.bary.y + triangle.v[2] * f.bary.z;
        let (t, dir) = if self.eye.w != 0.0 {
            let d = point - self.eye.truncate() / self.eye.w;
            (d.length(), d.normalize())
        } else {
            let d = -self.eye.truncate().normalize();
            (d.dot(point), d)
        };
        Hit { t, object: triangle.object, triangle, u: f.bary.y, v: f.bary.z, front: f.front, dir }
    }

    /// Whether a masked material keeps this sample (alpha ≥ its cutoff).
    pub fn keep(&self, triangle: usize, bary: DVec3) -> bool {
        let t = &self.triangles[triangle];
        match self.scene.objects[t.object].material.alpha_mode {
            AlphaMode::Mask { cutoff } => {
                let f = Fragment { triangle, front: true, z: 0.0, bary };
                raycast::base_color(self.scene, &self.hit(&f)).w >= cutoff as f64
            }
            _ => true,
        }
    }

    /// Radiance of a pixel: its opaque fragment (else `background`) with
    /// its blended layers, farthest first, composited over it.
    pub fn radiance(&self, opaque: Option<&Fragment>, layers: &[Fragment], background: DVec3) -> DVec3 {
        let reaches =
            |l: &Light, p: DVec3| !l.casts_shadows || self.occluders.is_none_or(|o| shadow::lit(o, l, p, self.viewer));
        let lit = (None, self.environment);
        let mut l =
            opaque.map_or(background, |f| raycast::shade((self.scene, self.shading), &self.hit(f), &reaches, lit).0);
        for f in layers {
            let (c, a) = raycast::shade((self.scene, self.shading), &self.hit(f), &|_, _| true, lit);
            l = c * a + l * (1.0 - a);
        }
        l
    }
}
