//! The view a drawing is made for (lecture sections 5, 7, 37): the scene
//! camera's world-to-clip matrix (perspective, orthographic or oblique, as
//! `Camera::view_proj_f64` builds it), its centre of projection, and what
//! the hidden-line pass asks of them: image positions in pixels (y down,
//! as the SVG and the PNG draw them) with the Vulkan NDC depth, which is
//! affine in image space along any projected segment or triangle (so it
//! interpolates linearly in pixels), and each face's facing by the
//! back-face test of section 37 generalised to the centre of projection
//! (a point for a perspective, a direction for a parallel projection).
//!
//! Faces edge-on to the viewer (|cos| of the angle between the normal and
//! the line of sight below [`EDGE_ON`]) are their own class: they cover no
//! area of the image, so they hide nothing, and an edge between one and a
//! front face is a silhouette (the front face's outline ends there).
//!
//! Oracle: the tests of `mod.rs` (a cube's nine visible edges from a
//! general view, perspective and orthographic), and tests/hidden_lines.rs.

use crate::scene::Camera;
use glam::{DMat4, DVec3, DVec4};

/// |cos| between a face's normal and the line of sight below which it is edge-on.
pub const EDGE_ON: f64 = 1e-9;

/// How a face is seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Facing {
    Front,
    Back,
    EdgeOn,
}

/// A camera's view for a `width` × `height` image.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// World to Vulkan clip space.
    pub view_proj: DMat4,
    /// The centre of projection, homogeneous: (eye, 1) or (toward the viewer, 0).
    pub eye: DVec4,
    pub width: u32,
    pub height: u32,
}

impl View {
    pub fn new(camera: &Camera, (width, height): (u32, u32)) -> View {
        let view_proj = camera.view_proj_f64(width, height);
        let eye = Camera::centre_of_projection(view_proj, camera.direction.as_dvec3());
        View { view_proj, eye, width, height }
    }

    /// Clip-space w of `p` (positive in front of a perspective eye; 1 for parallel projections).
    pub fn w(&self, p: DVec3) -> f64 {
        self.view_proj.row(3).dot(p.extend(1.0))
    }

    /// `p`'s pixel position (x right, y down, the frame's corner at 0, 0)
    /// and its Vulkan NDC depth (0 at the near plane, 1 at the far one).
    pub fn project(&self, p: DVec3) -> DVec3 {
        let c = self.view_proj * p.extend(1.0);
        DVec3::new((c.x / c.w + 1.0) * 0.5 * self.width as f64, (c.y / c.w + 1.0) * 0.5 * self.height as f64, c.z / c.w)
    }

    /// The view volume's near and far planes in world space, as clip
    /// space's z >= 0 and z <= w (each k keeps k · (p, 1) >= 0).
    pub fn depth_planes(&self) -> [DVec4; 2] {
        let (z, w) = (self.view_proj.row(2), self.view_proj.row(3));
        [z, w - z]
    }

    /// From `p` toward the viewer (not normalised): the eye minus `p`, or
    /// the parallel projection's direction.
    pub fn toward_viewer(&self, p: DVec3) -> DVec3 {
        self.eye.truncate() - p * self.eye.w
    }

    /// The facing of a face with unit normal `normal` through `p`.
    pub fn facing(&self, p: DVec3, normal: DVec3) -> Facing {
        let t = self.toward_viewer(p);
        let c = normal.dot(t);
        if c.abs() <= EDGE_ON * t.length() {
            Facing::EdgeOn
        } else if c > 0.0 {
            Facing::Front
        } else {
            Facing::Back
        }
    }

    /// The world point at image-space fraction `s` from `a` to `b` (a
    /// perspective-correct interpolation: 1/w is affine in the image).
    pub fn world_at(&self, a: DVec3, b: DVec3, s: f64) -> DVec3 {
        let (ia, ib) = (1.0 / self.w(a), 1.0 / self.w(b));
        let u = s * ib / ((1.0 - s) * ia + s * ib);
        a + (b - a) * u
    }
}
