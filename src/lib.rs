//! umbra: a Vulkan renderer on raw `ash`, built around an explicit frame
//! graph, companion to the lecture in `../shared/seed/` (DESIGN.md is the
//! house plan).
//!
//! Rooms talk downward: [`render`] uses [`settings`], [`graph`], [`scene`]
//! and [`vk`]; [`settings`] (the render settings and the frame plan they
//! validate into) uses [`scene`] (and [`vk`]'s device limits); [`graph`] uses [`vk`]; [`scene`] and
//! [`reference`] use neither `graph` nor `render`; [`software`] (the
//! lecture's CPU pipeline as a render path) uses [`geom`], [`scene`],
//! [`settings`] and [`reference`]'s f64 shading, never `vk`; [`raytrace`]
//! (the BVH and its ray queries, flattened for the GPU's shaders) uses only
//! `glam`, and [`radiosity`] builds its shadow rays' BVH with it.

pub mod demo;
pub mod files;
pub mod geom;
pub mod graph;
pub mod progress;
pub mod radiosity;
pub mod raytrace;
pub mod reference;
pub mod render;
pub mod scene;
pub mod settings;
pub mod software;
pub mod vk;

#[doc(hidden)]
pub mod test_random;
