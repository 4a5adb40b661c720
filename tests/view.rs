//! `umbra view` under Xvfb on lavapipe, validation on: the scripted mode
//! presses every setting key, drags, zooms, takes a screenshot and resizes
//! the window (and minimises it) while it runs; it must exit 0 with zero
//! validation messages. Resident memory must stay flat over 1,000 frames;
//! the 10,000-frame soak is `#[ignore]`d (one to two minutes):
//! `cargo test --test view -- --ignored --nocapture`.

mod common;

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};

/// An Xvfb server on a free display, killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    /// Start Xvfb on a display it picks itself (`-displayfd`), so tests
    /// running at once never share or race for one.
    fn start() -> Xvfb {
        let mut child = Command::new("Xvfb")
            .args(["-displayfd", "1", "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start Xvfb ({e}): apt-get install xvfb"));
        let mut line = String::new();
        let stdout = child.stdout.take().expect("piped");
        std::io::BufRead::read_line(&mut std::io::BufReader::new(stdout), &mut line).expect("Xvfb reports its display");
        let n: u32 = line.trim().parse().unwrap_or_else(|_| panic!("Xvfb did not report a display: {line:?}"));
        Xvfb { child, display: format!(":{n}") }
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn view(dir: &Path, x: &Xvfb, frames: u32, validation: bool) -> Output {
    view_with(dir, x, frames, validation, true)
}

fn view_with(dir: &Path, x: &Xvfb, frames: u32, validation: bool, script: bool) -> Output {
    let frames = frames.to_string();
    let mut args = vec!["view", "--frames", &frames, "--size", "320x240"];
    if script {
        args.push("--script");
    }
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        // glibc: one arena, a fixed mmap threshold, so freed memory shows.
        .env("MALLOC_ARENA_MAX", "1")
        .env("MALLOC_MMAP_THRESHOLD_", "65536")
        .args(&args)
        .current_dir(dir)
        .env("DISPLAY", &x.display)
        .env("UMBRA_VALIDATION", if validation { "1" } else { "0" })
        .env("UMBRA_PIPELINE_CACHE", "off")
        .output()
        .expect("umbra runs")
}

fn check(o: &Output, validation: bool) -> String {
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "umbra view failed:\n{out}\n{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("validation:")).collect();
    let expected = if validation { vec!["validation: 0 warnings, 0 errors"] } else { vec![] };
    assert_eq!(lines, expected, "stderr:\n{err}");
    out
}

/// The "resident memory:" figures: after the first frame, half-way, at exit.
fn resident(out: &str) -> (u64, u64, u64) {
    let kib: Vec<u64> = out
        .lines()
        .find(|l| l.starts_with("resident memory:"))
        .expect("an RSS line")
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    (kib[0], kib[1], kib[2])
}

#[test]
fn the_viewer_cycles_every_setting_and_survives_resizes_with_zero_validation_messages() {
    let x = Xvfb::start();
    let dir = common::fresh_dir("view");
    let out = check(&view(&dir, &x, 300, true), true);
    for expected in [
        "setting: view = depth",
        "setting: view = final",
        "setting: exposure = 2.500",
        "setting: exposure = 2.000",
        "setting: camera = Fly",
        "setting: camera = Orbit",
        "setting: camera reset",
        "pass averages over the last frames",
        "screenshot: wrote umbra-view-00150.png",
        "screenshot: wrote umbra-view-00150.exr",
        "script: minimise",
        "script: restore",
        "frames: 300,",
    ] {
        assert!(out.contains(expected), "no `{expected}` in:\n{out}");
    }
    let resizes = out.lines().filter(|l| l.starts_with("window: resized to")).count();
    assert!(resizes >= 5, "only {resizes} resizes reached the window:\n{out}");
    // The screenshot has the size the window had then (160x120 in the script).
    let (w, h, _) = common::read_png(&dir.join("umbra-view-00150.png"));
    assert_eq!((w, h), (160, 120));
}

#[test]
fn resident_memory_stays_flat_over_a_thousand_frames() {
    // The quick form of the soak below, in every `cargo test`: a per-frame
    // leak (a driver recompiling each frame, say) shows within 500 frames.
    // No script, so both samples are taken at the same window size.
    let x = Xvfb::start();
    let dir = common::fresh_dir("view-rss");
    let out = check(&view_with(&dir, &x, 1000, false, false), false);
    let (start, half, end) = resident(&out);
    println!("RSS {start} KiB after the first frame, {half} KiB at frame 500, {end} KiB at frame 1000");
    assert!(end < half + half / 100, "resident memory grew from {half} KiB to {end} KiB over the second half");
}

#[test]
#[ignore = "soak: twice 10,000 frames, one to two minutes"]
fn soak_ten_thousand_frames_with_resizes() {
    let x = Xvfb::start();
    let dir = common::fresh_dir("view-soak");
    // With validation: not one message in 10,000 frames and ~580 swapchain
    // recreations.
    let out = check(&view(&dir, &x, 10_000, true), true);
    let (start, half, end) = resident(&out);
    let stats = out.lines().filter(|l| l.starts_with("frame")).collect::<Vec<_>>().join("\n");
    println!(
        "with validation:\n{stats}\nRSS {start} KiB after the first frame, {half} KiB at frame 5000, {end} KiB at exit"
    );
    // Without the layer (which keeps its own per-submission history), the
    // second half may not grow by more than 1%. The runs fix glibc's arena
    // count and mmap threshold (see `view`), so lavapipe's freed swapchain
    // images are returned instead of fragmenting per-thread heaps.
    let out = check(&view(&dir, &x, 10_000, false), false);
    let (start, half, end) = resident(&out);
    let stats = out.lines().filter(|l| l.starts_with("frame")).collect::<Vec<_>>().join("\n");
    println!("without validation:\n{stats}\nRSS {start} KiB after the first frame, {half} KiB at frame 5000, {end} KiB at exit");
    assert!(end < half + half / 100, "resident memory grew from {half} KiB to {end} KiB over the second half");
}
