pub mod vk;
pub mod graph;
