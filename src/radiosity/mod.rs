//! The lecture's radiosity method (section 51, slides 283–328): the scene's
//! triangles are gathered into charts and packed into a lightmap whose
//! texels are the elements (`atlas.rs`, `elements.rs`), form factors come
//! from hemicubes, and a Neumann series solves the Lambertian balance.
//!
//! The CPU preprocessing (charts, packing, elements and their collocation
//! points, macroelements), the hemicube's geometry and weights, the rows of
//! G (`form_factors.rs`, assembled on the GPU into `matrix.rs`), L_e
//! (`emission.rs`) and the solve (`solve.rs`) on the GPU, and the bake that runs them in turn (`bake.rs`); each module
//! says which oracle checks it.

pub mod atlas;
pub mod bake;
mod bytes;
mod compute;
pub mod elements;
pub mod emission;
pub mod form_factors;
pub mod hemicube;
pub mod macroelements;
pub mod matrix;
mod prefix_sum;
pub mod solve;

/// What the bake refuses, naming the scene and the fix.
#[derive(Debug, thiserror::Error)]
pub enum BakeError {
    #[error("scene `{scene}`: {message}")]
    Scene { scene: String, message: String },
    #[error("{0}")]
    Options(String),
    #[error(transparent)]
    Vulkan(#[from] crate::vk::Error),
}
