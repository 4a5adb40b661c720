//! Compute-shader ray tracing (lecture sections 57–63). The shared piece
//! is a two-level BVH over triangles (a BLAS per mesh, a TLAS over the
//! instances) built on the CPU by binned SAH (`sah.rs`, `bvh.rs`, and
//! `scene_bvh.rs` for a scene's objects), flattened for the GPU and
//! traversed by shaders/raytrace/bvh.glsl (any hit for shadow rays, closest
//! hit for the tracers), with its CPU twin and traversal statistics
//! (`traverse.rs`) and a GPU query harness (`query.rs`:
//! shaders/raytrace/query.comp through the frame graph). Its first user is
//! the radiosity bake's shadowed L_e (`radiosity::emission`).
//!
//! CSG solids by interval lists (section 61) are in `csg/`, Bézier
//! patches hit by subdivision and Newton (section 60) in `bezier/`; both
//! tracers meet them (`trace_scene.rs` uploads them, `meet_probe.rs`
//! checks what the shaders meet).
//!
//! The BVH itself uses only `glam` and the scene model; `query.rs` runs it
//! on the GPU. The Whitted tracer (`whitted/`, `--path raytrace`) is a
//! compute pass of the frame graph over the scene's triangles and analytic
//! spheres; `ray_tree.rs` holds its limits. The progressive path tracer
//! (`pathtrace/`, `--path pathtrace`) is another, accumulating over
//! frames; both cast the primary rays of `camera.rs` into the scene's
//! buffers of `trace_scene.rs`. The Whitted tracer's caustic photon map
//! (section 57: shot, gridded and gathered in compute) is `photons/`.

pub mod bezier;
pub mod bvh;
pub mod camera;
pub mod csg;
pub mod meet_probe;
pub mod pathtrace;
pub mod photons;
pub mod query;
pub mod ray_tree;
pub mod sah;
pub mod scene_bvh;
pub mod slabs;
pub mod trace_scene;
pub mod traverse;
pub mod whitted;
