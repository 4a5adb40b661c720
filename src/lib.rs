//! umbra: a Vulkan renderer on raw `ash`, built around an explicit frame
//! graph, companion to the lecture in `../shared/seed/` (DESIGN.md is the
//! house plan).
//!
//! Rooms talk downward: [`render`] uses [`graph`], [`scene`] and [`vk`];
//! [`graph`] uses [`vk`]; [`scene`] and [`reference`] use neither.

pub mod demo;
pub mod geom;
pub mod graph;
pub mod radiosity;
pub mod reference;
pub mod render;
pub mod scene;
pub mod vk;

#[cfg(test)]
mod test_random;
