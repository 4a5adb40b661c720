//! The pipeline cache through lavapipe, validation on: a context saves the
//! driver's data to its directory (atomically: no temporary file is left),
//! the next context loads it back and hands it to the driver, and the
//! pipelines built on it draw the same image; a file another device wrote
//! is not handed to the driver. (The refusals themselves are unit-tested
//! in src/vk/pipeline_cache.rs; the warning on stderr in tests/cli.rs.)

mod common;

use std::path::Path;
use std::sync::Arc;
use umbra::scene::Scene;
use umbra::vk::pipeline_cache::{check, envelope, DeviceKey};
use umbra::vk::{Context, ContextOptions};

fn context(dir: &Path) -> Arc<Context> {
    let options = ContextOptions { validation: true, pipeline_cache: Some(dir.into()), ..Default::default() };
    Context::new(&options).unwrap_or_else(|e| panic!("{e}"))
}

/// Render a small Cornell box on `ctx` (its pipelines go through the cache).
fn render(ctx: &Arc<Context>) -> Vec<u8> {
    let (renderer, plan) = common::renderer(ctx, Scene::builtin("cornell").unwrap(), &common::sized(64, 64));
    renderer.render(&plan.frame).unwrap().ldr
}

fn finish(ctx: Arc<Context>) {
    let counts = common::finish(ctx);
    assert_eq!(counts.total(), 0, "{}", counts.summary());
}

fn files(dir: &Path) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect()
}

#[test]
fn the_cache_round_trips_through_its_file_and_a_foreign_one_is_not_loaded() {
    let dir = common::fresh_dir("pipeline-cache-round-trip");
    let cold = context(&dir);
    let key = DeviceKey::of(&cold.instance, cold.physical);
    let path = dir.join(key.file_name());
    assert_eq!(cold.pipeline_cache_file(), (Some(path.as_path()), 0), "no file: a cold start");
    let first = render(&cold);
    assert!(cold.save_pipeline_cache().unwrap(), "the first save writes the file");
    assert!(!cold.save_pipeline_cache().unwrap(), "nothing changed: nothing is written");
    finish(cold);
    assert_eq!(files(&dir), vec![path.clone()], "one file, no temporary left");
    let file = std::fs::read(&path).unwrap();
    let data = check(&file, &key).expect("the file written is whole and this device's").to_vec();
    println!("pipeline cache: {} bytes of driver data", data.len());

    let warm = context(&dir);
    assert_eq!(warm.pipeline_cache_file(), (Some(path.as_path()), data.len()), "the file was handed to the driver");
    assert!(render(&warm) == first, "pipelines from the warm cache draw the same image");
    finish(warm);

    // The same data under another vendor's header (and a checksum to match).
    let mut foreign = data.clone();
    foreign[8..12].copy_from_slice(&(key.vendor_id ^ 1).to_le_bytes());
    std::fs::write(&path, envelope(&foreign)).unwrap();
    let refused = context(&dir);
    assert_eq!(refused.pipeline_cache_file().1, 0, "a foreign file is not handed to the driver");
    finish(refused);
    let rewritten = std::fs::read(&path).unwrap();
    assert!(check(&rewritten, &key).is_ok(), "and it is replaced by this device's at the next save");
}
