//! The lecture's radiosity method (section 51, slides 283–328): the scene's
//! triangles are gathered into charts and packed into a lightmap whose
//! texels are the elements (`atlas.rs`, `elements.rs`), form factors come
//! from hemicubes, and a Neumann series solves the Lambertian balance.
//!
//! Built so far: the CPU preprocessing (charts, packing, elements and their
//! collocation points, macroelements) and the hemicube's geometry and
//! weights; each module says which oracle checks it.

pub mod atlas;
pub mod elements;
pub mod hemicube;

/// What the bake refuses, naming the scene and the fix.
#[derive(Debug, thiserror::Error)]
pub enum BakeError {
    #[error("scene `{scene}`: {message}")]
    Scene { scene: String, message: String },
}
