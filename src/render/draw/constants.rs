//! The draws' constants: the push constants of shaders/common/draw.glsl
//! and the `Lights` uniform block of shaders/common/lights.glsl, std140,
//! as every shading pass (forward, G-buffer, deferred lighting, the
//! radiosity bake's emission) reads them.

use crate::scene::{LightKind, Scene, MAX_LIGHTS};
use crate::settings::Shading;
use crate::vk::bytes::{of_f32, of_u32};

/// std140 size of one `Light` and of the block's header.
const LIGHT_STRIDE: usize = 80;
const LIGHTS_HEADER: usize = 64;

/// The push constants of shaders/common/draw.glsl.
#[derive(Debug, Clone, Copy)]
pub struct DrawConstants {
    pub view_proj: glam::Mat4,
    /// The centre of projection, homogeneous (`Camera::centre_of_projection`).
    pub eye: glam::Vec4,
    /// The pass's lights: `first..first + count`.
    pub lights: (usize, usize),
    /// Whether to add emission and ambient.
    pub base: bool,
    /// The shadow maps' filter radius.
    pub pcf_radius: u32,
    /// The farthest eye depth drawn.
    pub depth_limit: f32,
    pub shading: Shading,
    /// Shade with the lightmap instead of the ambient.
    pub baked: bool,
}

/// Where `frame.z`, the model code, lies in the bytes.
const MODEL_CODE_OFFSET: usize = 64 + 16 + 8;

/// `push` with the model code of the batch's material.
pub fn with_model_code(push: &[u8], code: u32) -> Vec<u8> {
    let mut bytes = push.to_vec();
    bytes[MODEL_CODE_OFFSET..MODEL_CODE_OFFSET + 4].copy_from_slice(&(code as f32).to_le_bytes());
    bytes
}

impl DrawConstants {
    pub fn bytes(&self) -> Vec<u8> {
        let mut bytes = of_f32(&self.view_proj.to_cols_array());
        let (first, count) = self.lights;
        let words = [first as u32, count as u32, u32::from(self.base), self.pcf_radius];
        bytes.extend(of_u32(&words));
        // SHADING_* in shaders/forward/lambert.vert.
        let method = match self.shading {
            Shading::Phong => 0.0,
            Shading::Gouraud => 1.0,
            Shading::Flat => 2.0,
        };
        // z: the model code, patched per batch (`with_model_code`).
        bytes.extend(of_f32(&[self.depth_limit, method, 0.0, f32::from(u8::from(self.baked))]));
        bytes.extend(of_f32(&self.eye.to_array()));
        bytes
    }
}

/// The `Lights` uniform block of shaders/common/lights.glsl, std140 (the
/// plan holds a scene to MAX_LIGHTS).
pub fn lights_block(scene: &Scene) -> Vec<u8> {
    let mut words: Vec<f32> = vec![0.0; (LIGHTS_HEADER + MAX_LIGHTS * LIGHT_STRIDE) / 4];
    let hemisphere = scene.sky_and_ground();
    for (i, v) in [scene.ambient, hemisphere.sky, hemisphere.ground, hemisphere.zenith].iter().enumerate() {
        words[4 * i..4 * i + 3].copy_from_slice(&v.to_array());
    }
    let mut bytes = of_f32(&words);
    for (i, l) in scene.lights.iter().enumerate() {
        // Kinds as LIGHT_POINT, LIGHT_SPOT, LIGHT_DIRECTIONAL in lights.glsl.
        let (kind, axis, lobe, cone) = match l.kind {
            LightKind::Point { lobe_axis: Some(a) } => (0.0, a.normalize(), 1.0, [0.0, 0.0]),
            LightKind::Point { lobe_axis: None } => (0.0, glam::Vec3::ZERO, 0.0, [0.0, 0.0]),
            LightKind::Spot { direction, inner, outer } => {
                (1.0, direction.normalize(), 0.0, [inner.cos(), outer.cos()])
            }
            LightKind::Directional { direction } => (2.0, direction.normalize(), 0.0, [0.0, 0.0]),
        };
        let light = [
            l.position.x,
            l.position.y,
            l.position.z,
            kind, //
            l.intensity.x,
            l.intensity.y,
            l.intensity.z,
            0.0, //
            axis.x,
            axis.y,
            axis.z,
            lobe, //
            cone[0],
            cone[1],
            0.0,
            0.0, //
            l.attenuation.x,
            l.attenuation.y,
            l.attenuation.z,
            0.0,
        ];
        let at = LIGHTS_HEADER + i * LIGHT_STRIDE;
        bytes[at..at + LIGHT_STRIDE].copy_from_slice(&of_f32(&light));
    }
    bytes
}
