//! Vulkan plumbing on raw `ash`; knows nothing of scenes or passes.
//!
//! - [`context`]: instance, validation and messenger, device choice, queue,
//!   allocator, timeline-semaphore submission
//! - [`bytes`]: little-endian bytes of f32s, u32s and RGB vectors, and back
//! - [`memory`]: RAII buffers and images over gpu-allocator, staging uploads,
//!   host readback
//! - [`commands`]: command pools and one-shot recording
//! - [`pipeline`]: shader modules, descriptor-set and pipeline layouts built
//!   from the build-time reflection, graphics pipelines, samplers
//! - [`pipeline_cache`]: the pipeline cache on disk, checked before use
//! - [`timestamps`]: timestamp query pools
//! - [`swapchain`]: the window's swapchain, acquire and present
//! - [`debug`]: the validation messenger and its counts
//! - [`counters`]: objects created and allocations made, per context
//! - [`reflect`]: the shader reflection build.rs generates
//! - [`glsl`]: the GLSL compile, include rules, naga validation and
//!   reflection, shared with build.rs
//! - [`hot_reload`]: shader files watched, recompiled and checked against
//!   the build-time reflection; the per-context SPIR-V overrides

pub mod adapter;
pub mod bytes;
pub mod commands;
pub mod context;
pub mod counters;
pub mod debug;
pub mod descriptors;
pub mod glsl;
pub mod hot_reload;
pub mod memory;
pub mod pipeline;
pub mod pipeline_cache;
pub mod reflect;
pub mod swapchain;
pub mod timestamps;

pub use adapter::DeviceInfo;
pub use ash::vk as raw;
pub use context::{Context, ContextOptions};
pub use counters::Counts;
pub use debug::ValidationCounts;
pub use memory::{Buffer, Image, ImageDesc, Memory};

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("{0}. Install a Vulkan driver: on Debian, `apt-get install mesa-vulkan-drivers libvulkan1` (lavapipe runs on the CPU)")]
    NoDriver(String),
    #[error("the Vulkan validation layer VK_LAYER_KHRONOS_validation (with VK_EXT_debug_utils) is not installed: on Debian, `apt-get install vulkan-validationlayers`")]
    NoValidationLayer,
    #[error("{0}")]
    Unsupported(String),
    #[error("{call} failed: {result}")]
    Vk { call: &'static str, result: ash::vk::Result },
    #[error("GPU memory allocation failed: {0}")]
    Alloc(#[from] gpu_allocator::AllocationError),
    #[error("{0}")]
    Mismatch(String),
    #[error("cannot write the pipeline cache {path}: {message}")]
    PipelineCache { path: String, message: String },
}

impl Error {
    /// `map_err` adapter naming the Vulkan call that failed.
    pub fn vk(call: &'static str) -> impl Fn(ash::vk::Result) -> Error {
        move |result| Error::Vk { call, result }
    }
}
