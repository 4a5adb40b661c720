//! The draws' constants: the push constants of shaders/common/draw.glsl,
//! as every geometry pass (depth, shadow maps, forward, G-buffer) reads
//! them. (The lights' block is `scene::light_block`.)

use crate::settings::Shading;
use crate::vk::bytes::{of_f32, of_u32};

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
