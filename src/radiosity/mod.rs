//! The lecture's radiosity method (section 51, slides 283–328): the scene's
//! triangles are gathered into charts and packed into a lightmap whose
//! texels are the elements (`atlas.rs`, `elements.rs`), form factors come
//! from hemicubes, and a Neumann series solves the Lambertian balance.
//!
//! On the CPU: charts and packing (`atlas.rs`), the hemicube's geometry and
//! weights (`hemicube.rs`), and each element's reflectance and emission,
//! textures included. On the GPU, as frame-graph passes: the elements and
//! their collocation points (`coverage.rs`; `elements.rs` is its CPU
//! twin and oracle), the macroelements (`macroelements.rs`), the rows of G
//! assembled into CSR (`form_factors.rs`, `matrix.rs`), L_e
//! (`emission.rs`), the solve and the lightmap (`solve.rs`); `bake.rs`
//! runs them in turn. Each module says which oracle checks it.

pub mod atlas;
pub mod bake;
pub mod blocks;
pub mod coverage;
pub mod elements;
pub mod emission;
pub mod form_factors;
pub mod hemicube;
pub mod macroelements;
pub mod matrix;
pub mod packets;
pub mod prefix_sum;
pub mod solve;
pub mod stitch;

/// What the bake refuses, naming the scene and the fix.
#[derive(Debug, thiserror::Error)]
pub enum BakeError {
    #[error("scene `{scene}`: {message}")]
    Scene { scene: String, message: String },
    #[error("{0}")]
    Options(String),
    /// A lightmap file that cannot be read or written.
    #[error("{path}: {message}")]
    File { path: String, message: String },
    #[error(transparent)]
    Vulkan(#[from] crate::vk::Error),
}
