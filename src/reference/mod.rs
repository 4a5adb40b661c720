//! CPU oracles the tests trust. They share data with the renderer (the
//! scene) but no code path: rays come from the pinhole model, not from the
//! projection matrices; shading and colour are re-implemented in f64.

pub mod brdf;
pub mod bump;
pub mod bvh;
pub mod color;
pub mod csg;
mod direct_shading;
pub mod environment_integral;
pub mod environment_sampling;
pub mod form_factors;
pub mod glow;
pub mod ibl;
pub mod lightmap;
mod path_vertex;
pub mod pathtrace;
pub mod photons;
pub mod raycast;
pub mod shadow;
pub mod solids;
pub mod texture;
pub mod whitted;
