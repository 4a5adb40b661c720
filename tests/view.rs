//! `umbra view` under Xvfb on lavapipe, validation on: the scripted mode
//! presses every setting key, drags, zooms, takes a screenshot and resizes
//! the window (and minimises it) while it runs; it must exit 0 with zero
//! validation messages. The 10,000-frame soak is `#[ignore]`d (about two
//! minutes): `cargo test --release --test view -- --ignored --nocapture`.

mod common;

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// An Xvfb server on a free display, killed on drop.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Xvfb {
        for n in 90..140 {
            if Path::new(&format!("/tmp/.X{n}-lock")).exists() || Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() {
                continue;
            }
            let child = Command::new("Xvfb")
                .args([format!(":{n}").as_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
                .stdout(Stdio::null())
                .stderr(Stdio::null())
                .spawn()
                .unwrap_or_else(|e| panic!("cannot start Xvfb ({e}): apt-get install xvfb"));
            let mut x = Xvfb { child, display: format!(":{n}") };
            let start = Instant::now();
            while start.elapsed() < Duration::from_secs(10) {
                if Path::new(&format!("/tmp/.X11-unix/X{n}")).exists() {
                    return x;
                }
                if let Ok(Some(_)) = x.child.try_wait() {
                    break; // lost a race for this display; try the next
                }
                std::thread::sleep(Duration::from_millis(50));
            }
            let _ = x.child.kill();
        }
        panic!("no free X display for Xvfb in :90..:139");
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn fresh_dir(name: &str) -> std::path::PathBuf {
    let dir = common::output_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn view(dir: &Path, x: &Xvfb, frames: u32) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["view", "--frames", &frames.to_string(), "--script", "--size", "320x240"])
        .current_dir(dir)
        .env("DISPLAY", &x.display)
        .env("UMBRA_VALIDATION", "1")
        .output()
        .expect("umbra runs")
}

fn check(o: &Output) -> String {
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "umbra view failed:\n{out}\n{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("validation:")).collect();
    assert_eq!(lines, vec!["validation: 0 warnings, 0 errors"], "stderr:\n{err}");
    out
}

#[test]
fn the_viewer_cycles_every_setting_and_survives_resizes_with_zero_validation_messages() {
    let x = Xvfb::start();
    let dir = fresh_dir("view");
    let out = check(&view(&dir, &x, 300));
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
#[ignore = "soak: 10,000 frames, about two minutes"]
fn soak_ten_thousand_frames_with_resizes() {
    let x = Xvfb::start();
    let dir = fresh_dir("view-soak");
    let out = check(&view(&dir, &x, 10_000));
    println!("{out}");
    let rss: Vec<u64> = out
        .lines()
        .find(|l| l.starts_with("resident memory:"))
        .expect("an RSS line")
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    let (start, end) = (rss[0], rss[1]);
    println!("RSS {start} KiB -> {end} KiB");
    // Flat: allow allocator and driver caches to settle, not growth per frame.
    assert!(end < start + start / 5, "resident memory grew from {start} KiB to {end} KiB");
}
