//! Compute-shader ray tracing (lecture sections 57–62). So far the shared
//! piece: a BVH over triangles built on the CPU and flattened for the GPU
//! (`bvh.rs`), traversed by shaders/raytrace/bvh.glsl (any hit for shadow
//! rays, closest hit for the tracers to come). Its first user is the
//! radiosity bake's shadowed L_e (`radiosity::emission`).
//!
//! `bvh.rs` uses only `glam`: no Vulkan, no scene; callers upload its
//! bytes. The Whitted tracer (`whitted/`, `--path raytrace`) is a compute
//! pass of the frame graph over the scene's triangles and analytic
//! spheres; `ray_tree.rs` holds its limits. The progressive path tracer
//! (`pathtrace/`, `--path pathtrace`) is another, accumulating over
//! frames; both cast the primary rays of `camera.rs` into the scene's
//! buffers of `trace_scene.rs`.

pub mod bvh;
pub mod camera;
pub mod pathtrace;
pub mod ray_tree;
pub mod trace_scene;
pub mod whitted;
