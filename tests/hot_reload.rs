//! Shader hot reload (`umbra::vk::hot_reload`) on a copy of `shaders/`
//! under target/test-output/hot_reload/: the unchanged copy compiles at run
//! time to exactly the SPIR-V build.rs made; an edited constant gives new
//! SPIR-V; a syntax error names the file and line; a changed interface is
//! refused with what changed; a header change marks exactly the shaders
//! glslang reads it for; and on lavapipe (validation on), a pipeline built
//! after a reload runs the new code while one built before runs the old.

mod common;

use ash::vk;
use gpu_allocator::MemoryLocation;
use std::path::{Path, PathBuf};
use std::time::Duration;
use umbra::graph::{Access, FrameGraph};
use umbra::vk::bytes::{of_u32, word};
use umbra::vk::glsl;
use umbra::vk::hot_reload::{self, ReloadError, ShaderOverrides, Watcher};
use umbra::vk::pipeline::Pipeline;
use umbra::vk::reflect::{shaders, Shader};
use umbra::vk::Buffer;

/// A fresh copy of the repository's shaders/ for test `name`.
fn copy_of_shaders(name: &str) -> PathBuf {
    let root = common::output_dir().join("hot_reload").join(name);
    let _ = std::fs::remove_dir_all(&root);
    copy_tree(&hot_reload::source_root(), &root);
    root
}

fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_tree(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// Rewrite `file` under `root` with `change`, and move its modification
/// time a second on, so the watcher sees the write however coarse the
/// file system's clock (it compares times and lengths).
fn edit(root: &Path, file: &str, change: impl FnOnce(&str) -> String) {
    let path = root.join(file);
    let before = std::fs::read_to_string(&path).unwrap();
    let after = change(&before);
    assert_ne!(before, after, "the edit of {file} changed nothing");
    let modified = std::fs::metadata(&path).unwrap().modified().unwrap();
    std::fs::write(&path, after).unwrap();
    let f = std::fs::File::options().write(true).open(&path).unwrap();
    f.set_modified(modified + Duration::from_secs(1)).unwrap();
}

fn replace(from: &'static str, to: &'static str) -> impl FnOnce(&str) -> String {
    move |s| {
        assert!(s.contains(from), "`{from}` is not in the shader");
        s.replacen(from, to, 1)
    }
}

fn words_of(shader: &Shader) -> Vec<u32> {
    ash::util::read_spv(&mut std::io::Cursor::new(shader.spirv)).unwrap()
}

fn names(shaders: &[&Shader]) -> Vec<&'static str> {
    shaders.iter().map(|s| s.name).collect()
}

#[test]
fn an_unchanged_copy_compiles_to_the_build_time_spirv() {
    let root = copy_of_shaders("unchanged");
    let mut watcher = Watcher::new(&root).unwrap();
    assert!(watcher.changed().is_empty(), "nothing was edited");
    assert!(shaders::ALL.len() > 40, "build.rs lists {} shaders", shaders::ALL.len());
    for shader in shaders::ALL {
        // Ok also means the reflection equals the build-time tables.
        let words = watcher.compile_replacement(shader).unwrap_or_else(|e| panic!("{e}"));
        assert!(*words == *words_of(shader), "{}: the run-time SPIR-V differs from build.rs's", shader.name);
    }
}

#[test]
fn an_edited_constant_gives_new_valid_spirv() {
    let root = copy_of_shaders("edited");
    let mut watcher = Watcher::new(&root).unwrap();
    let overrides = ShaderOverrides::default();
    edit(&root, "post/tonemap.frag", replace("params.exposure)", "2.0 * params.exposure)"));
    let reload = watcher.reload(&overrides);
    assert!(reload.errors.is_empty(), "{:?}", reload.errors);
    assert_eq!(names(&reload.reloaded), ["post/tonemap.frag"]);
    let words = overrides.get(&shaders::POST_TONEMAP_FRAG).expect("the override is set");
    assert!(*words != *words_of(&shaders::POST_TONEMAP_FRAG), "the edit should change the SPIR-V");
    // Valid: naga validates it, and the reflection still matches.
    let module = glsl::reflect("tonemap", &words, glsl::Stage::Fragment).unwrap();
    assert_eq!(module.push_constant_size, 4);
    assert!(watcher.changed().is_empty(), "a change is reported once");
}

#[test]
fn a_syntax_error_names_the_file_and_line_and_keeps_the_old_code() {
    let root = copy_of_shaders("syntax_error");
    let mut watcher = Watcher::new(&root).unwrap();
    let overrides = ShaderOverrides::default();
    // Line 10 becomes the bad one.
    edit(&root, "post/tonemap.frag", |s| {
        let mut lines: Vec<&str> = s.lines().collect();
        lines.insert(9, "this is not glsl");
        lines.join("\n") + "\n"
    });
    let reload = watcher.reload(&overrides);
    assert!(reload.reloaded.is_empty());
    let [ReloadError::Compile(_)] = &reload.errors[..] else { panic!("one compile error, got {:?}", reload.errors) };
    let message = reload.errors[0].to_string();
    let expected = format!("{}:10: error:", root.join("post/tonemap.frag").display());
    assert!(message.starts_with(&expected), "`{message}` should start with `{expected}`");
    assert!(message.contains("the old pipeline stays"), "{message}");
    assert!(overrides.get(&shaders::POST_TONEMAP_FRAG).is_none(), "a failed compile sets no override");

    // In a header: the header's line, once for all its includers (the two
    // tonemap shaders).
    edit(&root, "post/tonemap.frag", replace("this is not glsl\n", ""));
    edit(&root, "common/color.glsl", |s| format!("{s}this is not glsl either\n"));
    let line = std::fs::read_to_string(root.join("common/color.glsl")).unwrap().lines().count();
    let reload = watcher.reload(&overrides);
    let messages: Vec<String> = reload.errors.iter().map(|e| e.to_string()).collect();
    let expected = format!("{}:{line}: error:", root.join("common/color.glsl").display());
    assert!(
        messages.len() == 1 && messages[0].starts_with(&expected),
        "one message starting with `{expected}`, got {messages:?}"
    );
    assert!(reload.reloaded.is_empty());
}

/// The one mismatch error `compile_replacement` gives for `shader` once
/// `file` is edited.
fn mismatch_after(name: &str, file: &str, change: impl FnOnce(&str) -> String, shader: &Shader) -> String {
    let root = copy_of_shaders(name);
    let watcher = Watcher::new(&root).unwrap();
    edit(&root, file, change);
    match watcher.compile_replacement(shader) {
        Err(e @ ReloadError::Mismatch { .. }) => {
            let message = e.to_string();
            let path = root.join(shader.name).display().to_string();
            assert!(message.starts_with(&path), "`{message}` should name {path}");
            assert!(message.ends_with("the pass's bindings no longer match; the old pipeline stays"), "{message}");
            message
        }
        other => panic!("{}: expected a mismatch, got {other:?}", shader.name),
    }
}

#[test]
fn a_changed_interface_is_refused_with_what_changed() {
    // A binding's kind, through a header.
    let message = mismatch_after(
        "binding_kind",
        "common/draw.glsl",
        replace("binding = 1) uniform Clip", "binding = 1) readonly buffer Clip"),
        &shaders::FORWARD_LAMBERT_VERT,
    );
    assert!(message.contains(": binding (1,1) was a uniform buffer, is now a storage buffer: "), "{message}");

    let message = mismatch_after(
        "push_constants",
        "post/tonemap.frag",
        replace("{ float exposure; }", "{ float exposure; float gain; }"),
        &shaders::POST_TONEMAP_FRAG,
    );
    assert!(message.contains(": the push constants were 4 bytes, are now 8: "), "{message}");

    let message = mismatch_after(
        "workgroup",
        "radiosity/scan_add.comp",
        replace("local_size_x = 1024", "local_size_x = 512"),
        &shaders::RADIOSITY_SCAN_ADD_COMP,
    );
    assert!(message.contains(": the workgroup size was [1024, 1, 1], is now [512, 1, 1]: "), "{message}");

    // A varying the fragment shader reads at location 2, now written at 13.
    let message = mismatch_after(
        "varying",
        "forward/lambert.vert",
        replace("layout(location = 2) out vec4 v_uv;", "layout(location = 13) out vec4 v_uv;"),
        &shaders::FORWARD_LAMBERT_VERT,
    );
    assert!(message.contains("`out 2 ") && message.contains("is gone from the stage's interface"), "{message}");
    assert!(message.contains("`out 13 ") && message.contains("is new in the stage's interface"), "{message}");

    // The display's colour output moved to an attachment the pass lacks.
    let message = mismatch_after(
        "output",
        "post/tonemap.frag",
        replace("layout(location = 0) out vec4 display;", "layout(location = 1) out vec4 display;"),
        &shaders::POST_TONEMAP_FRAG,
    );
    assert!(message.contains("`out 1 ") && message.contains("is new in the stage's interface"), "{message}");
}

#[test]
fn a_header_change_marks_every_shader_that_includes_it() {
    let root = copy_of_shaders("header");
    let mut watcher = Watcher::new(&root).unwrap();
    // Oracle: the headers glslang itself read for each shader.
    let compiler = glsl::Compiler::new().unwrap();
    let includers = |header: &str| -> Vec<&'static str> {
        let header = root.join(header);
        shaders::ALL
            .iter()
            .filter(|s| compiler.compile(&root, &root.join(s.name)).unwrap().includes.contains(&header))
            .map(|s| s.name)
            .collect()
    };
    // One under common/ (included by headers too), one next to its includers.
    for header in ["common/color.glsl", "radiosity/scan.glsl"] {
        let expected = includers(header);
        assert!(!expected.is_empty() && expected.len() < shaders::ALL.len(), "{header}: {expected:?}");
        edit(&root, header, |s| format!("{s}// edited\n"));
        assert_eq!(names(&watcher.changed()), expected, "{header}");
    }
    assert!(watcher.changed().is_empty());
}

#[test]
fn a_folder_without_the_shaders_is_refused() {
    let empty = common::fresh_dir("hot_reload/empty");
    let Err(e) = Watcher::new(&empty) else { panic!("an empty folder was accepted") };
    let message = e.to_string();
    assert!(
        message.starts_with(&empty.display().to_string()) && message.contains("none of umbra's shaders"),
        "{message}"
    );
}

/// scan_add.comp over 2048 zeros with the block total 5: what each of the
/// two workgroups leaves in its first value.
fn run_scan_add(ctx: &std::sync::Arc<umbra::vk::Context>, pipeline: &Pipeline) -> [u32; 2] {
    const N: u32 = 2048;
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
    let mut values = Buffer::new(ctx, "values", 4 * N as u64, usage, MemoryLocation::GpuToCpu).unwrap();
    let totals = Buffer::new(ctx, "totals", 4, usage, MemoryLocation::GpuOnly).unwrap();
    {
        let mut graph = FrameGraph::new();
        let v = graph.import_buffer(&values, None, Some(Access::HostRead));
        let t = graph.import_buffer(&totals, None, None);
        graph.fill_buffer("zero values", v, 0);
        graph.fill_buffer("block totals", t, 5);
        // scan_add.comp's bindings: the values, then the block totals.
        (graph.compute_pass("scan add", pipeline))
            .read_write(v)
            .read(t)
            .constants(&of_u32(&[N, 0, 0, 0]))
            .dispatch([N, 1, 1]);
        graph.execute(ctx).unwrap();
    }
    let bytes = values.read().unwrap();
    [word(&bytes, 0), word(&bytes, 1024)]
}

#[test]
fn a_pipeline_built_after_a_reload_runs_the_new_code() {
    let root = copy_of_shaders("gpu");
    let mut watcher = Watcher::new(&root).unwrap();
    edit(&root, "radiosity/scan_add.comp", replace("totals.total[block - 1u];", "totals.total[block - 1u] + 1000u;"));
    common::with_gpu(|ctx| {
        let shader = &shaders::RADIOSITY_SCAN_ADD_COMP;
        let before = Pipeline::compute(ctx, "scan add (built)", shader).unwrap();
        let reload = watcher.reload(&ctx.shader_overrides);
        assert!(reload.errors.is_empty(), "{:?}", reload.errors);
        assert_eq!(names(&reload.reloaded), [shader.name]);
        let after = Pipeline::compute(ctx, "scan add (reloaded)", shader).unwrap();
        ctx.shader_overrides.remove(shader);
        let reverted = Pipeline::compute(ctx, "scan add (override removed)", shader).unwrap();
        assert_eq!(run_scan_add(ctx, &before), [0, 5], "the pipeline built before the reload");
        assert_eq!(run_scan_add(ctx, &after), [0, 1005], "the pipeline built after the reload");
        assert_eq!(run_scan_add(ctx, &reverted), [0, 5], "the pipeline built after the override's removal");
    });
}
