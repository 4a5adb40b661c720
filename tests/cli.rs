//! The command line as a newcomer meets it: the default command, the EXR
//! output, `umbra graph` through Graphviz, and bad input. Every run has
//! `UMBRA_VALIDATION=1` and must end with a clean validation summary.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn workdir(name: &str) -> PathBuf {
    common::fresh_dir(&format!("cli-{name}"))
}

fn umbra(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(args)
        .current_dir(dir)
        .env("UMBRA_VALIDATION", "1")
        .env("UMBRA_PIPELINE_CACHE", dir.with_extension("pipeline-cache"))
        .output()
        .expect("umbra runs")
}

fn text(o: &Output) -> (String, String) {
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

fn assert_clean(o: &Output) {
    let (out, err) = text(o);
    assert!(o.status.success(), "umbra failed:\n{out}\n{err}");
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("validation:")).collect();
    assert_eq!(lines, vec!["validation: 0 warnings, 0 errors"], "stderr:\n{err}");
}

#[test]
fn the_default_command_writes_umbra_png_and_a_timing_table() {
    let dir = workdir("default");
    let o = umbra(&dir, &[]);
    assert_clean(&o);
    let (out, _) = text(&o);
    assert!(out.contains("wrote umbra.png"), "{out}");
    for pass in ["pass", "depth pre-pass", "forward lambert", "tonemap", "readback display", "total"] {
        assert!(out.lines().any(|l| l.starts_with(pass)), "no `{pass}` row in:\n{out}");
    }
    let (w, h, _) = common::read_png(&dir.join("umbra.png"));
    assert_eq!((w, h), (512, 512));
}

#[test]
fn a_corrupt_pipeline_cache_is_ignored_with_a_warning_and_rewritten() {
    let dir = workdir("pipeline-cache");
    let cache = dir.with_extension("pipeline-cache");
    let _ = std::fs::remove_dir_all(&cache);
    let args = ["render", "--size", "32x32"];
    assert_clean(&umbra(&dir, &args));
    let files: Vec<PathBuf> = std::fs::read_dir(&cache).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(files.len(), 1, "one cache file: {files:?}");
    let mut bytes = std::fs::read(&files[0]).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0xff;
    std::fs::write(&files[0], &bytes).unwrap();
    let o = umbra(&dir, &args);
    assert_clean(&o);
    let (_, err) = text(&o);
    let name = files[0].file_name().unwrap().to_string_lossy().into_owned();
    assert!(err.contains("warning: pipeline cache") && err.contains(&name) && err.contains("corrupt"), "{err}");
    let o = umbra(&dir, &args);
    assert_clean(&o);
    assert!(!text(&o).1.contains("warning: pipeline cache"), "the file was rewritten: {}", text(&o).1);
}

#[test]
fn render_writes_a_linear_exr_of_the_asked_size() {
    let dir = workdir("exr");
    let o = umbra(&dir, &["render", "--out", "x.exr", "--size", "256x256"]);
    assert_clean(&o);
    let img = image::open(dir.join("x.exr")).expect("an EXR").to_rgba32f();
    assert_eq!(img.dimensions(), (256, 256));
    // Linear radiance, not tonemapped: the light quad's emission (17, 12, 4) is there.
    let max_red = img.pixels().map(|p| p[0]).fold(0.0f32, f32::max);
    assert!(max_red > 16.9 && max_red < 18.0, "brightest red {max_red}");
}

#[test]
fn graph_writes_dot_that_graphviz_renders() {
    let dir = workdir("graph");
    let o = umbra(&dir, &["graph", "--dot", "g.dot"]);
    assert_clean(&o);
    let dot = std::fs::read_to_string(dir.join("g.dot")).unwrap();
    for needle in ["depth pre-pass", "forward lambert", "tonemap", "DepthStencilRead", "SampledFragment", "barrier"] {
        assert!(dot.contains(needle), "no `{needle}` in the DOT");
    }
    let svg = Command::new("dot")
        .args(["-Tsvg", "g.dot", "-o", "g.svg"])
        .current_dir(&dir)
        .output()
        .unwrap_or_else(|e| panic!("Graphviz `dot` is needed for this test ({e}): apt-get install graphviz"));
    assert!(svg.status.success(), "dot rejected the file: {}", String::from_utf8_lossy(&svg.stderr));
    assert!(std::fs::metadata(dir.join("g.svg")).unwrap().len() > 1000);
}

fn assert_refused(name: &str, args: &[&str], mentions: &[&str]) {
    let dir = workdir(name);
    let o = umbra(&dir, args);
    let (out, err) = text(&o);
    // 1: umbra's own error; 2: a usage error reported by the argument parser.
    assert!(matches!(o.status.code(), Some(1 | 2)), "exit {:?}: {out}{err}", o.status.code());
    for m in mentions {
        assert!(err.contains(m), "the error should mention `{m}`:\n{err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
    assert!(left.is_empty(), "bad input left files behind: {left:?}");
}

#[test]
fn an_unknown_scene_is_refused_by_name() {
    assert_refused("scene", &["render", "no-such-scene"], &["no-such-scene", "cornell"]);
}

#[test]
fn a_malformed_size_is_refused() {
    assert_refused("size", &["render", "--size", "512by512"], &["512by512", "WIDTHxHEIGHT"]);
    assert_refused("size-zero", &["render", "--size", "0x64"], &["at least 1"]);
}

#[test]
fn an_unknown_output_format_is_refused_before_rendering() {
    assert_refused("format", &["render", "--out", "x.jpg"], &["x.jpg", ".png", ".exr"]);
}

#[test]
fn an_unwritable_output_leaves_nothing_behind() {
    let dir = workdir("unwritable");
    let o = umbra(&dir, &["render", "--size", "16x16", "--out", "missing/dir/x.png"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("missing/dir/x.png"), "{err}");
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none());
    // The temporary file is written, then the rename into place fails.
    std::fs::create_dir(dir.join("taken.png")).unwrap();
    let o = umbra(&dir, &["render", "--size", "16x16", "--out", "taken.png"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("taken.png"), "{err}");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("taken.png")], "a temporary file was left behind");
}

#[test]
fn without_a_vulkan_driver_umbra_says_what_to_install() {
    let dir = workdir("no-driver");
    let o = Command::new(env!("CARGO_BIN_EXE_umbra"))
        .args(["render", "--size", "16x16"])
        .current_dir(&dir)
        .env("VK_ICD_FILENAMES", dir.join("no-such-icd.json"))
        .env("VK_DRIVER_FILES", dir.join("no-such-icd.json"))
        .output()
        .unwrap();
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("mesa-vulkan-drivers"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(std::fs::read_dir(&dir).unwrap().next().is_none());
}

#[test]
fn device_chooses_by_name_and_refuses_an_unknown_one() {
    let dir = workdir("device");
    let o = umbra(&dir, &["render", "--size", "16x16", "--device", "LLVMPIPE"]);
    assert_clean(&o);
    assert!(text(&o).0.contains("llvmpipe"));
    assert_refused("device-unknown", &["render", "--device", "no-such-gpu"], &["no-such-gpu", "llvmpipe"]);
}

#[test]
fn shadow_volumes_refuse_the_open_teapot_by_name() {
    // The Utah teapot is open at its rim, spout and handle.
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/teapot.toml");
    let args = ["render", scene.to_str().unwrap(), "--shadows", "volumes", "--size", "32x24"];
    assert_refused("open-caster", &args, &["object `teapot` cannot cast shadow volumes", "open edges", "open_casters"]);
    assert_refused(
        "bad-shadows",
        &["render", "--shadows", "stencil"],
        &["`stencil` is not a shadow technique", "maps"],
    );
}

#[test]
fn clip_planes_may_start_with_a_minus_sign() {
    let dir = workdir("clip");
    let scene = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/teapot.toml");
    let o = umbra(
        &dir,
        &["render", scene.to_str().unwrap(), "--clip", "-1,0,0,0.2", "--clip", "0,-1,0,0.15", "--size", "32x24"],
    );
    assert_clean(&o);
    assert!(dir.join("umbra.png").exists());
}

/// `--aov` writes each asked attachment as an EXR beside the output,
/// through the deferred path, with the G-buffer passes in the timing table.
#[test]
fn aovs_are_written_as_exrs_beside_the_output() {
    let dir = workdir("aov");
    let o = umbra(&dir, &["render", "--size", "64x64", "--out", "box.png", "--aov", "albedo,normal,id,depth,position"]);
    assert_clean(&o);
    let (out, _) = text(&o);
    for pass in ["g-buffer", "deferred lighting", "tonemap"] {
        assert!(out.lines().any(|l| l.starts_with(pass)), "no `{pass}` row in:\n{out}");
    }
    for name in ["albedo", "normal", "id", "depth", "position"] {
        let img = image::open(dir.join(format!("box.{name}.exr"))).expect("an EXR").to_rgba32f();
        assert_eq!(img.dimensions(), (64, 64), "{name}");
    }
    // Unit normals, object ids among the Cornell box's eight objects (0: none).
    let normals = image::open(dir.join("box.normal.exr")).unwrap().to_rgba32f();
    let p = normals.get_pixel(32, 32);
    assert!(((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0).abs() < 1e-3);
    let ids = image::open(dir.join("box.id.exr")).unwrap().to_rgba32f();
    assert!(ids.pixels().all(|p| p[0] >= 0.0 && p[0] <= 8.0 && p[0].fract() == 0.0));
    assert_refused("aov-unknown", &["render", "--aov", "albedo,shine"], &["shine", "not an AOV"]);
}

#[test]
fn the_deferred_graph_shows_the_g_buffer_and_lighting_passes() {
    let dir = workdir("graph-deferred");
    let o = umbra(&dir, &["graph", "--path", "deferred", "--dot", "g.dot"]);
    assert_clean(&o);
    let dot = std::fs::read_to_string(dir.join("g.dot")).unwrap();
    for needle in ["g-buffer", "g-buffer normal", "g-buffer id", "deferred lighting", "tonemap"] {
        assert!(dot.contains(needle), "no `{needle}` in the DOT");
    }
}

#[test]
fn bake_refuses_bad_options_by_name() {
    assert_refused("bake-hemicube", &["bake", "--hemicube", "37"], &["hemicube of 37", "from 2 to 84"]);
    assert_refused("bake-hemicube-large", &["bake", "--hemicube", "86"], &["hemicube of 86", "from 2 to 84"]);
    assert_refused("bake-block", &["bake", "--block", "0"], &["block of 0"]);
    assert_refused("bake-texel", &["bake", "--texel=-1"], &["texel size -1"]);
}
