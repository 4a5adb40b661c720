//! The lavapipe test harness: every GPU test gets a context with the
//! validation layer and synchronization validation on, and fails on any
//! validation warning or error, including the layer's report of objects
//! left alive when the device is destroyed. No device is a failure that
//! says what to install, never a skip.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::Arc;
use umbra::vk::{Context, ContextOptions, ValidationCounts};

pub fn gpu() -> Arc<Context> {
    match Context::new(&ContextOptions { validation: true, ..Default::default() }) {
        Ok(ctx) => ctx,
        Err(e) => panic!(
            "no Vulkan device with validation for the GPU tests: {e}\n\
             install the prerequisites: apt-get install mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers"
        ),
    }
}

/// Destroy the context (it must be the last reference) and return the
/// validation counts, which then include the objects-left-alive report.
pub fn finish(ctx: Arc<Context>) -> Arc<ValidationCounts> {
    let counts = ctx.validation().expect("test contexts have validation on");
    assert_eq!(Arc::strong_count(&ctx), 1, "something still holds the context: objects would outlive the device");
    drop(ctx);
    counts
}

/// Run `f` on a validated context and fail on any validation message.
pub fn with_gpu<R>(f: impl FnOnce(&Arc<Context>) -> R) -> R {
    let ctx = gpu();
    let r = f(&ctx);
    let counts = finish(ctx);
    assert_eq!(counts.total(), 0, "{} (see the `validation:` lines above)", counts.summary());
    r
}

/// target/test-output/, for actual and difference images on a mismatch.
pub fn output_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target").join("test-output");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden").join(name)
}

fn rgb(rgba: &[u8]) -> Vec<u8> {
    rgba.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// Mean FLIP error between two RGBA8 sRGB images; writes the FLIP error
/// map (magma) to `diff` when given.
pub fn flip_mean(reference: &[u8], test: &[u8], width: u32, height: u32, diff: Option<&std::path::Path>) -> f32 {
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    let err = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    if let Some(path) = diff {
        let map = err.apply_color_lut(&nv_flip::magma_lut());
        image::save_buffer(path, &map.to_vec(), width, height, image::ExtendedColorType::Rgb8).unwrap();
    }
    nv_flip::FlipPool::from_image(&err).mean()
}

pub fn read_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display())).to_rgba8();
    (img.width(), img.height(), img.into_raw())
}

pub fn write_png(path: &std::path::Path, width: u32, height: u32, rgba: &[u8]) {
    image::save_buffer(path, rgba, width, height, image::ExtendedColorType::Rgba8).unwrap();
}
