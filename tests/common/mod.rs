//! The lavapipe test harness: every GPU test gets a context with the
//! validation layer and synchronization validation on, and fails on any
//! validation warning or error, including the layer's report of objects
//! left alive when the device is destroyed. No device is a failure that
//! says what to install, never a skip.
#![allow(dead_code)]

pub mod quads;
pub mod textured;

use std::path::PathBuf;
use std::sync::Arc;
use umbra::scene::Scene;
use umbra::settings::{FramePlan, Settings};
use umbra::vk::{Context, ContextOptions, ValidationCounts};

/// Held while a test creates or destroys its device: the tests of one
/// binary run on parallel threads, and creating or destroying Vulkan
/// devices concurrently is where drivers race (a test binary of three
/// GPU tests died once of SIGSEGV on lavapipe 22.3 in a CI run, not
/// reproduced in 70 runs since).
static DEVICE_LIFETIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

pub fn gpu() -> Arc<Context> {
    let _one_at_a_time = DEVICE_LIFETIME.lock().unwrap_or_else(|e| e.into_inner());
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
    let _one_at_a_time = DEVICE_LIFETIME.lock().unwrap_or_else(|e| e.into_inner());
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

/// An empty target/test-output/NAME/ for a test's files.
pub fn fresh_dir(name: &str) -> PathBuf {
    let dir = output_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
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

/// The FLIP error of each pixel between two RGBA8 sRGB images (rows top
/// to bottom): for means over a subset of pixels (edges, a region).
pub fn flip_map(reference: &[u8], test: &[u8], width: u32, height: u32) -> Vec<f32> {
    let r = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(reference));
    let t = nv_flip::FlipImageRgb8::with_data(width, height, &rgb(test));
    nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE).to_vec()
}

pub fn read_png(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let img = image::open(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display())).to_rgba8();
    (img.width(), img.height(), img.into_raw())
}

pub fn write_png(path: &std::path::Path, width: u32, height: u32, rgba: &[u8]) {
    image::save_buffer(path, rgba, width, height, image::ExtendedColorType::Rgba8).unwrap();
}

/// Mean FLIP allowed between a GPU render and its reference. The two
/// sample the same pixel centres, so they differ only where an edge passes
/// within floating-point noise of a centre (rasterisation rules against the
/// ray test) and by one 8-bit level where f32 and f64 round differently:
/// measured 0.00001 (Cornell) and 0.00005 (teapot) on lavapipe; the tests
/// print it. A 10% exposure error measures 0.088 on the Cornell box. The
/// threshold sits between, about 100x from each.
pub const FLIP_THRESHOLD: f32 = 0.001;

/// Settings of the given size, every other one the default.
pub fn sized(width: u32, height: u32) -> Settings {
    let mut s = Settings::default();
    s.size.code((width, height));
    s
}

/// `settings` changed by `f` (for one-line variations).
pub fn with(mut settings: Settings, f: impl FnOnce(&mut Settings)) -> Settings {
    f(&mut settings);
    settings
}

/// The plan of `settings` for `scene`; a refusal fails the test.
pub fn plan(scene: &Scene, settings: &Settings) -> FramePlan {
    settings.plan(scene).unwrap_or_else(|e| panic!("{e}"))
}

/// A renderer of `scene` as `settings` plan it, on `ctx`.
pub fn renderer(ctx: &Arc<Context>, scene: Scene, settings: &Settings) -> (umbra::render::Renderer, FramePlan) {
    let plan = plan(&scene, settings);
    let renderer = umbra::render::Renderer::new(ctx, scene, &plan.technique, None).unwrap_or_else(|e| panic!("{e}"));
    (renderer, plan)
}

/// The CPU reference's image of `scene` as `settings` plan it.
pub fn reference(scene: &Scene, settings: &Settings) -> umbra::reference::raycast::ReferenceImage {
    let plan = plan(scene, settings);
    umbra::reference::raycast::render(scene, &plan.technique, plan.frame.width, plan.frame.height)
}

/// The CPU reference's display image of `scene`; with `UMBRA_BLESS=1`
/// it is also written as golden `name` (only ever from the reference).
/// Fails unless the golden file is that image (to one 8-bit level).
pub fn golden_is_reference(name: &str, scene: &Scene, settings: &Settings) {
    let options = plan(scene, settings).frame;
    let reference = reference(scene, settings).display(options.exposure as f64);
    golden_is(name, (options.width, options.height), &reference);
}

/// Golden `name`'s pixels, which must be `reference`'s (a reference's
/// display image, `width` × `height`) to one 8-bit level; with
/// `UMBRA_BLESS=1` it is written from `reference` first.
pub fn golden_is(name: &str, (width, height): (u32, u32), reference: &[u8]) -> Vec<u8> {
    let path = golden(name);
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        write_png(&path, width, height, reference);
    }
    let (w, h, stored) = read_png(&path);
    assert_eq!((w, h), (width, height), "{name}");
    let max = stored.iter().zip(reference).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(max <= 1, "tests/golden/{name} is not the reference's image (max difference {max} levels): rebless it");
    stored
}

/// `assets/NAME` loaded, with the settings it gives.
pub fn asset(name: &str) -> (Scene, Settings) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets").join(name);
    umbra::settings::file::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// Render `scene` as `settings` plan it, on a validated context.
pub fn render(scene: Scene, settings: &Settings) -> umbra::render::Frame {
    with_gpu(|ctx| {
        let (renderer, plan) = renderer(ctx, scene, settings);
        renderer.render(&plan.frame).unwrap()
    })
}

/// Mean FLIP of `frame` against golden `name`; on a mismatch writes the
/// actual and the FLIP map under target/test-output/ and fails.
pub fn assert_matches_golden(name: &str, frame: &umbra::render::Frame) -> f32 {
    let (w, h, stored) = read_png(&golden(name));
    assert_eq!((frame.width, frame.height), (w, h));
    assert_flip_below(name, &stored, frame, FLIP_THRESHOLD)
}

/// Mean FLIP of `frame` against golden `name`'s pixels `stored`; at
/// `bound` or more, writes the actual and the FLIP map under
/// target/test-output/ and fails.
pub fn assert_flip_below(name: &str, stored: &[u8], frame: &umbra::render::Frame, bound: f32) -> f32 {
    let (w, h) = (frame.width, frame.height);
    let mean = flip_mean(stored, &frame.ldr, w, h, None);
    println!("mean FLIP, GPU render vs golden {name}: {mean:.5} (threshold {bound})");
    if mean >= bound {
        let out = output_dir();
        write_png(&out.join(format!("{name}.actual.png")), w, h, &frame.ldr);
        flip_mean(stored, &frame.ldr, w, h, Some(&out.join(format!("{name}.flip.png"))));
        panic!("mean FLIP {mean} >= {bound}: see target/test-output/{name}.*.png");
    }
    mean
}

/// Mean FLIP of the GPU's render of `scene` against the CPU reference's,
/// rendered here (for views no golden image is kept for); fails at the
/// golden threshold.
pub fn assert_matches_reference(scene: &Scene, settings: &Settings, label: &str) -> f32 {
    let options = plan(scene, settings).frame;
    let reference = reference(scene, settings).display(options.exposure as f64);
    let frame = render(scene.clone(), settings);
    let mean = flip_mean(&reference, &frame.ldr, options.width, options.height, None);
    println!("mean FLIP, GPU render vs CPU reference, {label}: {mean:.5} (threshold {FLIP_THRESHOLD})");
    assert!(mean < FLIP_THRESHOLD, "{label}: mean FLIP {mean} >= {FLIP_THRESHOLD}");
    mean
}

/// The worst relative error of the GPU's linear radiance against the CPU
/// reference, over pixels whose four neighbours see the same object (away
/// from silhouettes); also how many pixels that was.
pub fn hdr_error(scene: &Scene, settings: &Settings) -> (f64, usize) {
    let settings = with(settings.clone(), |s| s.read_hdr = true);
    let options = plan(scene, &settings).frame;
    let frame = render(scene.clone(), &settings);
    let hdr = frame.hdr.unwrap();
    let reference = reference(scene, &settings);
    let (w, h) = (options.width as usize, options.height as usize);
    let mut compared = 0;
    let mut worst = 0.0f64;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            let same = [i - 1, i + 1, i - w, i + w].iter().all(|&j| reference.object[j] == reference.object[i]);
            if reference.object[i].is_none() || !same {
                continue;
            }
            for c in 0..3 {
                let cpu = reference.radiance[i][c];
                let gpu = hdr[4 * i + c] as f64;
                // A NaN or infinite pixel is the worst error there is.
                let e = if gpu.is_finite() { (gpu - cpu).abs() / cpu.max(1e-3) } else { f64::INFINITY };
                worst = worst.max(e);
            }
            compared += 1;
        }
    }
    (worst, compared)
}

/// Replay a corpus of malformed inputs (path, a substring its error must
/// contain): each must be refused, without a panic, by an error that
/// starts with its path.
pub fn assert_refused_by_name<T, E: std::fmt::Display>(
    cases: &[(PathBuf, String)],
    load: impl Fn(&std::path::Path) -> Result<T, E> + std::panic::RefUnwindSafe,
) {
    assert!(cases.len() >= 20, "the corpus has {} files", cases.len());
    for (path, expect) in cases {
        let shown = path.display().to_string();
        let err = match std::panic::catch_unwind(|| load(path).map(|_| ())) {
            Ok(Err(e)) => e.to_string(),
            Ok(Ok(())) => panic!("{shown} loaded"),
            Err(_) => panic!("{shown} panicked"),
        };
        assert!(err.starts_with(&shown), "the error does not name the file: {err}");
        assert!(err.contains(expect.as_str()), "{shown}: expected `{expect}` in:\n{err}");
    }
}
