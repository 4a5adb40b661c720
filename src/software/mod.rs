//! The lecture's CPU pipeline as a render path (DESIGN.md, Layout:
//! `src/software/`): what a GPU hides, written out so it can be held
//! against Vulkan's output pixel by pixel. Rasterisation and the
//! visibility algorithms of sections 17, 21, 37 and 39, and hidden-line
//! drawings by Appel's quantitative invisibility (section 38), on top of
//! `geom`'s 2D algorithms (sections 11–20).

pub mod clip;
pub mod raster;
