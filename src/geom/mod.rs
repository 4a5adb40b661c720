//! CPU geometry algorithms of the lecture, pure functions, no Vulkan.

pub mod bezier;
pub mod octahedral;
pub mod shadow_casters;
