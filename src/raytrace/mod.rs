//! Compute-shader ray tracing (lecture sections 57–62). So far the shared
//! piece: a BVH over triangles built on the CPU and flattened for the GPU
//! (`bvh.rs`), traversed by shaders/raytrace/bvh.glsl (any hit for shadow
//! rays, closest hit for the tracers to come). Its first user is the
//! radiosity bake's shadowed L_e (`radiosity::emission`).
//!
//! CSG solids by interval lists (section 61) are in `csg/`, Bézier
//! patches hit by subdivision and Newton (section 60) in `bezier/`.
//!
//! It uses only `glam`: no Vulkan, no scene; callers upload its bytes.

pub mod bezier;
pub mod bvh;
pub mod csg;
pub mod slabs;
