//! `umbra view` under Xvfb on lavapipe, validation on: the scripted mode
//! presses every setting key through every value (every view and G-buffer
//! attachment, every lighting model, shadows, shading, path, position
//! source, clip planes, stereo), drags, zooms, takes a screenshot and
//! resizes the window (and minimises it) while it runs; a refused
//! combination is printed and the viewer goes on; it must exit 0 with zero
//! validation messages. With `--watch`, an edited shader changes the next
//! screenshots, and a syntax error is printed with its file and line while
//! frames keep coming. Resident memory must stay flat over 1,000 frames;
//! the 10,000-frame soak is `#[ignore]`d (about seven minutes: the script
//! rebuilds techniques some thirty times a cycle):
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
    // A lightmap baked into the folder, for the lightmap key.
    let lightmap = dir.join("lightmap.exr");
    if lightmap.exists() {
        args.extend(["--lightmap", lightmap.to_str().expect("a UTF-8 path")]);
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

/// `umbra ARGS` in `dir` on `x`'s display, validation on, no pipeline cache.
fn validated(dir: &Path, x: &Xvfb, args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .current_dir(dir)
        .env("DISPLAY", &x.display)
        .env("UMBRA_VALIDATION", "1")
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
    // A coarse bake of the Cornell box, for the lightmap key.
    let baked = Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["bake", "cornell", "--texel", "0.06", "--lightmap", "lightmap.exr"])
        .current_dir(&dir)
        .env("UMBRA_PIPELINE_CACHE", "off")
        .output()
        .expect("umbra bake runs");
    assert!(baked.status.success(), "{}", String::from_utf8_lossy(&baked.stderr));
    // The whole script, and a few frames after its last step.
    let frames = umbra::demo::settings::SCRIPT_FRAMES as u32 + 5;
    let out = check(&view(&dir, &x, frames, true), true);
    let mut expected: Vec<String> = Vec::new();
    for &show in umbra::settings::Show::ALL {
        expected.push(format!("setting: view = {}", show.name()));
    }
    for model in umbra::scene::lighting::Model::ALL {
        expected.push(format!("setting: lighting = {}", model.name()));
    }
    for (name, values) in [
        ("shadows", umbra::settings::Shadows::names()),
        ("shading", umbra::settings::Shading::names()),
        ("path", umbra::settings::RenderPath::names()),
        ("position", umbra::settings::PositionSource::names()),
        ("visibility", umbra::settings::Visibility::names()),
    ] {
        expected.extend(values.split(", ").map(|v| format!("setting: {name} = {v}")));
    }
    for line in out.lines().filter(|l| l.starts_with("setting: ")) {
        println!("{line}");
    }
    for expected in expected.iter().map(String::as_str).chain([
        "setting: lighting = each material's own",
        "setting: clip planes = [",
        "setting: clip planes = none",
        "setting: stereo = anaglyph",
        "setting: stereo = off",
        "setting: msaa = 4x",
        "setting: msaa = 1x",
        "setting: anisotropy = off",
        "setting: anisotropy = on",
        "setting: hidden-line overlay = visible lines",
        "setting: hidden-line overlay = visible and hidden lines",
        "setting: hidden-line overlay = off",
        "setting: lightmap = off",
        "setting: lightmap = on",
        "setting: ssao = on",
        "setting: ssao = off",
        "refused: viewer key O: SSAO probes the deferred path's G-buffer",
        "refused: viewer key 3: Gouraud shading lights the vertices",
        "refused: viewer key 1: shadow volumes do not take clip planes",
        "setting: glow = on (sigma 4 px)",
        "refused: viewer key G: glow is a pass of the GPU paths' post chain",
        "setting: glow = off",
        "setting: photons = 65536",
        "setting: photons = off",
        "settings accepted again",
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
    ]) {
        assert!(out.contains(expected), "no `{expected}` in:\n{out}");
    }
    assert!(out.contains(&format!("frames: {frames},")), "not {frames} frames:\n{out}");
    let (steady, objects, allocations) = steady(&out);
    assert!(steady > 50, "only {steady} steady frames");
    assert_eq!((objects, allocations), (0, 0), "{steady} steady frames created objects or allocated memory");
    let resizes = out.lines().filter(|l| l.starts_with("window: resized to")).count();
    assert!(resizes >= 5, "only {resizes} resizes reached the window:\n{out}");
    // The screenshot has the size the window had then (160x120 in the script).
    let (w, h, _) = common::read_png(&dir.join("umbra-view-00150.png"));
    assert_eq!((w, h), (160, 120));
}

/// The viewer on a copy of shaders/ with `--watch`, a screenshot every 40
/// frames: the tonemap's exposure edited (four times brighter) changes
/// the screenshots after its reload; a syntax error then is printed with
/// the file and line, and frames keep coming with the last good pipelines.
#[test]
fn an_edited_shader_is_hot_reloaded_and_a_broken_one_keeps_the_old_pipeline() {
    use std::io::BufRead;
    let x = Xvfb::start();
    let dir = common::fresh_dir("view-watch");
    let shaders = dir.join("shaders");
    copy_tree(&Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders"), &shaders);
    let tonemap = shaders.join("post/tonemap.frag");
    let original = std::fs::read_to_string(&tonemap).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["view", "--frames", "600", "--size", "160x120", "--screenshots", "40", "--watch"])
        .arg(&shaders)
        .current_dir(&dir)
        .env("DISPLAY", &x.display)
        .env("UMBRA_VALIDATION", "1")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("umbra runs");
    let stdout = std::io::BufReader::new(child.stdout.take().expect("piped"));
    let touch = |text: &str| {
        std::fs::write(&tonemap, text).unwrap();
        // A later modification time than any the watcher saw.
        let later = std::time::SystemTime::now() + std::time::Duration::from_secs(2);
        std::fs::File::options().write(true).open(&tonemap).unwrap().set_modified(later).unwrap();
    };
    let (mut first, mut brighter, mut broken, mut after_error) = (None, None, false, None);
    let mut lines = Vec::new();
    for line in stdout.lines() {
        let line = line.unwrap();
        lines.push(line.clone());
        let shot = line.strip_prefix("screenshot: wrote ").filter(|p| p.ends_with(".png")).map(String::from);
        match (&first, &brighter, broken) {
            (None, _, _) if shot.is_some() => {
                first = shot;
                touch(&original.replace("params.exposure", "(4.0 * params.exposure)"));
            }
            (Some(_), None, _) if line.starts_with("reloaded: ") => brighter = Some(None),
            (Some(_), Some(None), _) if shot.is_some() => {
                brighter = Some(shot);
                touch(&original.replace("void main() {", "void main() { this is not glsl"));
            }
            (_, Some(Some(_)), false) if line.starts_with("shader error: ") => {
                assert!(line.contains("post/tonemap.frag:") && line.contains("error"), "{line}");
                broken = true;
            }
            (_, _, true) if shot.is_some() && after_error.is_none() => after_error = shot,
            _ => {}
        }
    }
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    let out = lines.join("\n");
    assert!(status.success(), "umbra view failed:\n{out}\n{err}");
    assert!(err.contains("validation: 0 warnings, 0 errors"), "{err}");
    let (first, brighter) =
        (first.expect("a first screenshot"), brighter.flatten().expect("a reload, then a screenshot"));
    assert!(broken, "no shader error printed:\n{out}");
    let after_error = after_error.expect("frames keep coming after the error");
    let mean = |name: &str| {
        let (_, _, rgba) = common::read_png(&dir.join(name));
        rgba.iter().map(|&v| v as f64).sum::<f64>() / rgba.len() as f64
    };
    let (a, b, c) = (mean(&first), mean(&brighter), mean(&after_error));
    println!("mean display value: {a:.1} before the edit, {b:.1} after it, {c:.1} after the broken edit");
    assert!(b > a + 10.0, "the edited tonemap did not brighten the picture: {a} then {b}");
    assert!((c - b).abs() < 1.0, "the broken shader changed the picture: {b} then {c}");
}

/// The animated cube under the script (whose clock moves 1/30 s a frame):
/// it plays from the start, Space pauses it at frame 7 and resumes it at
/// frame 12, and key 6 (frame 17) says the scene has no environment. The screenshots
/// of frames 4 and 6 differ (the cube moved), those of frames 8 and 10,
/// taken while paused, are identical; zero validation messages.
#[test]
fn an_animated_scene_plays_and_pauses_with_zero_validation_messages() {
    let x = Xvfb::start();
    let dir = common::fresh_dir("view-animation");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/animated_cube.toml");
    let mut args = vec![std::ffi::OsStr::new("view"), scene.as_os_str()];
    args.extend(["--frames", "20", "--size", "160x120", "--script", "--screenshots", "2"].map(std::ffi::OsStr::new));
    let o = validated(&dir, &x, &args);
    let out = check(&o, true);
    for expected in [
        "setting: animation = paused at 0.23 s of 4.00 s",
        "setting: animation = playing at 0.23 s of 4.00 s",
        "setting: environment diffuse: the scene has no environment",
    ] {
        assert!(out.contains(expected), "no `{expected}` in:\n{out}");
    }
    let shot = |frame: u32| common::read_png(&dir.join(format!("umbra-view-{frame:05}.png"))).2;
    assert!(shot(4) != shot(6), "the cube did not move between frames 4 and 6");
    assert!(shot(8) == shot(10), "the paused cube moved between frames 8 and 10");
}

/// Copy a folder tree.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap().flatten() {
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).unwrap();
        }
    }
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
    // A steady frame reuses the transient cache's images, buffers, memory
    // and descriptor sets: it creates no Vulkan object and allocates nothing.
    let steady = steady(&out);
    println!("{steady:?}: steady frames, most Vulkan objects and allocations one made");
    assert!(steady.0 > 900, "only {} steady frames of 1000", steady.0);
    assert_eq!((steady.1, steady.2), (0, 0), "a steady frame created objects or allocated memory");
}

/// The "steady frames:" figures: how many, the most objects one created,
/// the most allocations one made.
fn steady(out: &str) -> (u64, u64, u64) {
    let numbers: Vec<u64> = out
        .lines()
        .find(|l| l.starts_with("steady frames:"))
        .expect("a steady-frames line")
        .split(|c: char| !c.is_ascii_digit())
        .filter_map(|w| w.parse().ok())
        .collect();
    (numbers[0], numbers[1], numbers[2])
}

#[test]
#[ignore = "soak: twice 10,000 frames, about seven minutes"]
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

/// `umbra view --bake`: the bake runs beside the viewer on its own context,
/// and every partial sum of the solve it refines (1, 2, 4 steps, then K =
/// 8) is switched in, in order, before `--frames` lets the run end; both
/// contexts finish with zero validation messages.
#[test]
fn the_viewer_shows_a_bake_refining_with_zero_validation_messages() {
    let x = Xvfb::start();
    let dir = common::fresh_dir("view-bake");
    let args =
        ["view", "cornell", "--bake", "--texel", "0.08", "--iterations", "8", "--frames", "3", "--size", "160x120"];
    let o = validated(&dir, &x, &args.map(std::ffi::OsStr::new));
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success(), "umbra view --bake failed:\n{out}\n{err}");
    let summaries: Vec<&str> = err.lines().filter(|l| l.starts_with("validation:")).collect();
    assert_eq!(summaries, ["validation: 0 warnings, 0 errors"; 2], "stderr:\n{err}");
    let shown: Vec<usize> = (out.lines())
        .filter_map(|l| l.strip_prefix("bake: the lightmap after ")?.split(' ').next()?.parse().ok())
        .collect();
    assert_eq!(shown, [1, 2, 4, 8], "{out}");
    assert!(out.contains("bake: finished"), "{out}");
    assert!(out.contains("bake: form factors 100%"), "{out}");
}
