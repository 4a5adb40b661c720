pub mod vk;
pub mod graph;
pub mod scene;
pub mod render;
pub mod reference;
