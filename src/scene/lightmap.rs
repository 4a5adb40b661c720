//! A baked lightmap as a scene carries it into a render (lecture section
//! 51.6): the radiosity bake makes it (`radiosity::bake::baked_input`), the
//! renderer shades with it (`render/lightmap.rs`). Plain data.

use glam::Vec2;

/// A lightmap to render with: its texels (RGB irradiance, A = 1 where
/// defined) and, per object of the scene and per vertex of its mesh, the
/// vertex's lightmap position in texels.
#[derive(Debug, Clone, PartialEq)]
pub struct Baked {
    pub width: u32,
    pub height: u32,
    pub texels: Vec<[f32; 4]>,
    pub positions: Vec<Vec<Vec2>>,
}
