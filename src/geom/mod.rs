//! CPU geometry algorithms of the lecture, pure functions, no Vulkan.

pub mod bezier;
pub mod shadow_casters;
