//! The camera's primary rays for the compute ray tracers (whitted.comp,
//! pathtrace.comp; lecture section 57's eye rays, section 63's "or from
//! the camera"): one through each pixel's centre, as affine maps of the
//! image point, from the camera's view volume, not its matrices.
//!
//! Oracle: the CPU references cast `reference::raycast::pinhole_ray`
//! through the same points, and tests/raytrace.rs and tests/pathtrace.rs
//! compare the images pixel for pixel.

use crate::scene::{Camera, Projection};
use glam::DVec3;

/// The camera's rays as affine maps of the image point (x, y) in pixels
/// from the top left: origin o₀ + x oₓ + y o_y, direction (unnormalised)
/// d₀ + x dₓ + y d_y, from the view volume's window [l, r] × [b, t] at the
/// near distance n (perspective: from the eye through it; parallel: along
/// the viewing direction through it, sheared for an oblique one).
pub fn camera_rays(camera: &Camera, width: u32, height: u32) -> [DVec3; 6] {
    let forward = camera.direction.as_dvec3().normalize();
    let right = forward.cross(camera.up.as_dvec3()).normalize();
    let up = right.cross(forward);
    let projection = camera.projection(width, height);
    let f = projection.volume();
    // The window point at (x, y): corner + x across + y down.
    let corner = right * f.l + up * f.t;
    let (across, down) = (right * ((f.r - f.l) / width as f64), -up * ((f.t - f.b) / height as f64));
    let eye = camera.position.as_dvec3();
    match projection {
        Projection::Perspective(_) => [eye, DVec3::ZERO, DVec3::ZERO, forward * f.n + corner, across, down],
        Projection::Orthographic(_) => [eye + corner, across, down, forward, DVec3::ZERO, DVec3::ZERO],
        Projection::Oblique { shear: [sx, sy], anchor, .. } => {
            let slant = right * sx + up * sy;
            [eye + corner + slant * anchor, across, down, forward - slant, DVec3::ZERO, DVec3::ZERO]
        }
    }
}

/// The push constants' first six vec4s: the camera's rays at `width` ×
/// `height` (o₀, oₓ, o_y, d₀, dₓ, d_y), each with one of `w` as its w.
pub fn ray_constants(camera: &Camera, (width, height): (u32, u32), w: [f32; 6]) -> Vec<u8> {
    let rays = camera_rays(camera, width, height);
    (rays.iter().zip(w)).flat_map(|(v, w)| crate::vk::bytes::of_f32(&v.as_vec3().extend(w).to_array())).collect()
}
