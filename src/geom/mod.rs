//! CPU geometry algorithms of the lecture, pure functions, no Vulkan.

pub mod bezier;
pub mod bresenham;
pub mod circle;
pub mod conjugate_arc;
pub mod curves;
pub mod effd;
pub mod ellipse;
pub mod ffd;
pub mod floating_horizon;
pub mod hull;
pub mod implicit;
pub mod line_clip;
pub mod octahedral;
pub mod packing;
pub mod patches;
pub mod polygon;
pub mod scan_fill;
pub mod shadow_casters;
pub mod subdivision;
pub mod sweep;
pub mod trimesh;
pub mod union_find;
pub mod weiler_atherton;
