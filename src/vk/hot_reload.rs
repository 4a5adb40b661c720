//! Shader hot reload: watch a shaders folder (the repository's `shaders/`
//! or a copy of it), recompile a changed file from disk with the same GLSL
//! path as build.rs ([`super::glsl`]: options, includes, naga validation,
//! reflection), check its reflection against the build-time tables, and
//! register the new SPIR-V as an override that [`super::pipeline`] uses
//! for every shader module it creates from then on.
//!
//! - [`Watcher::changed`] compares each file's modification time and length
//!   with the last call's; a changed header marks every shader that
//!   includes it, directly or through another header. Includes are found by
//!   reading the `#include "..."` lines with the compiler's own resolution
//!   ([`glsl::resolve_include`]), `#if`s not evaluated (a header behind a
//!   false `#if` still marks its includer: one compile too many, never one
//!   too few).
//! - [`Watcher::compile_replacement`] refuses a module whose bindings (set,
//!   binding, kind, count), push-constant size, vertex inputs or workgroup
//!   size differ from the build-time [`Shader`]'s: the pipeline layouts,
//!   descriptor sets and vertex streams built from those tables would no
//!   longer fit. The error names the file and every difference.
//! - [`ShaderOverrides`] (one per [`super::Context`]) maps a shader's name
//!   to its replacement SPIR-V.
//!
//! Checked by `tests/hot_reload.rs`.

use super::glsl::{self, CompileError, Reflected};
use super::reflect::{shaders, Reflection, Shader};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::SystemTime;

/// Why a changed shader was not reloaded. The old pipeline stays.
#[derive(Debug, thiserror::Error)]
pub enum ReloadError {
    /// A GLSL error (`file:line: error: message`, glslang's words), a file
    /// that cannot be read, or a module naga rejects.
    #[error("{0}\n(the old pipeline stays)")]
    Compile(#[from] CompileError),
    #[error("{file}: {}: the pass's bindings no longer match; the old pipeline stays", .changes.join("; "))]
    Mismatch { file: String, changes: Vec<String> },
    #[error("{root}: {what}: give --watch a copy of the shaders/ folder")]
    Root { root: String, what: String },
}

/// Replacement SPIR-V by shader name, consulted whenever a shader module
/// is created. Thread-safe; cloning an entry is an `Arc` clone.
#[derive(Debug, Default)]
pub struct ShaderOverrides(Mutex<HashMap<&'static str, Arc<[u32]>>>);

impl ShaderOverrides {
    /// Pipelines created from now on run `words` for `shader`.
    pub fn set(&self, shader: &Shader, words: Arc<[u32]>) {
        self.map().insert(shader.name, words);
    }

    /// Back to the SPIR-V build.rs compiled.
    pub fn remove(&self, shader: &Shader) {
        self.map().remove(shader.name);
    }

    /// The replacement for `shader`, if one was set.
    pub fn get(&self, shader: &Shader) -> Option<Arc<[u32]>> {
        self.map().get(shader.name).cloned()
    }

    fn map(&self) -> std::sync::MutexGuard<'_, HashMap<&'static str, Arc<[u32]>>> {
        // A panic while holding the lock cannot leave the map half-written.
        self.0.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The repository's `shaders/`, the folder build.rs compiled: what
/// `umbra view --watch` watches unless given another.
pub fn source_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")
}

/// What a file looked like at the last look: modification time and length
/// (None: missing).
type Stamp = Option<(Option<SystemTime>, u64)>;

/// Watches the shader sources under one folder.
pub struct Watcher {
    root: PathBuf,
    compiler: glsl::Compiler,
    stamps: BTreeMap<PathBuf, Stamp>,
    /// Each build-time shader's headers, as of the last change.
    includes: BTreeMap<&'static str, BTreeSet<PathBuf>>,
}

/// The outcome of one [`Watcher::reload`].
#[derive(Debug, Default)]
pub struct Reload {
    /// Shaders whose override was set: rebuild the pipelines that use them.
    pub reloaded: Vec<&'static Shader>,
    /// Why shaders that changed did not compile or no longer match, each
    /// message once (an error in a header fails each of its includers
    /// alike); their pipelines stay as they are.
    pub errors: Vec<ReloadError>,
}

impl Watcher {
    /// Watch `root`, a folder laid out as `shaders/` (the build-time names
    /// are paths under it). What is on disk now is the starting point.
    pub fn new(root: impl Into<PathBuf>) -> Result<Watcher, ReloadError> {
        let root = root.into();
        let fail = |what: &str| ReloadError::Root { root: root.display().to_string(), what: what.into() };
        if !root.is_dir() {
            return Err(fail("not a folder"));
        }
        if !shaders::ALL.iter().any(|s| root.join(s.name).is_file()) {
            return Err(fail("holds none of umbra's shaders (e.g. post/tonemap.frag)"));
        }
        let compiler = glsl::Compiler::new()?;
        let mut watcher = Watcher { root, compiler, stamps: BTreeMap::new(), includes: BTreeMap::new() };
        watcher.stamps = watcher.look();
        watcher.includes = watcher.scan_includes();
        Ok(watcher)
    }

    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The build-time shaders whose file, or a header they include, changed
    /// (written, created or removed) since the last call, in name order.
    pub fn changed(&mut self) -> Vec<&'static Shader> {
        let now = self.look();
        let mut paths: BTreeSet<PathBuf> = BTreeSet::new();
        for (p, stamp) in &now {
            if self.stamps.get(p) != Some(stamp) {
                paths.insert(p.clone());
            }
        }
        paths.extend(self.stamps.keys().filter(|p| !now.contains_key(*p)).cloned());
        self.stamps = now;
        if paths.is_empty() {
            return Vec::new();
        }
        // A header a shader stopped including, or that is gone, still marks
        // it: the old and the new include sets both count.
        let new = self.scan_includes();
        let old = std::mem::replace(&mut self.includes, new);
        shaders::ALL
            .iter()
            .copied()
            .filter(|s| {
                let own = self.root.join(s.name);
                let before = old.get(s.name).into_iter().flatten();
                let after = self.includes.get(s.name).into_iter().flatten();
                paths.contains(&own) || before.chain(after).any(|h| paths.contains(h))
            })
            .collect()
    }

    /// Recompile `shader` from its file under the root; validated by naga
    /// and checked against the build-time reflection.
    pub fn compile_replacement(&self, shader: &Shader) -> Result<Arc<[u32]>, ReloadError> {
        let path = self.root.join(shader.name);
        let compiled = self.compiler.compile(&self.root, &path)?;
        let mut changes = differences(&shader.reflection, &compiled.reflection);
        // The built SPIR-V's own interface, reflected the same way.
        let words: Vec<u32> =
            shader.spirv.chunks_exact(4).map(|w| u32::from_le_bytes([w[0], w[1], w[2], w[3]])).collect();
        let built = glsl::reflect(shader.name, &words, compiled.reflection.stage)?;
        changes.extend(interface_changes(&built.interface, &compiled.reflection.interface));
        if !changes.is_empty() {
            return Err(ReloadError::Mismatch { file: path.display().to_string(), changes });
        }
        Ok(compiled.words.into())
    }

    /// [`Watcher::changed`], then [`Watcher::compile_replacement`] for each
    /// changed shader, setting the override of each that compiled. Call it
    /// once a frame.
    pub fn reload(&mut self, overrides: &ShaderOverrides) -> Reload {
        let mut reload = Reload::default();
        let mut messages = BTreeSet::new();
        for shader in self.changed() {
            match self.compile_replacement(shader) {
                Ok(words) => {
                    overrides.set(shader, words);
                    reload.reloaded.push(shader);
                }
                Err(e) => {
                    if messages.insert(e.to_string()) {
                        reload.errors.push(e);
                    }
                }
            }
        }
        reload
    }

    fn look(&self) -> BTreeMap<PathBuf, Stamp> {
        let mut files = Vec::new();
        glsl::collect(&self.root, &mut files);
        files
            .into_iter()
            .map(|p| {
                let stamp = std::fs::metadata(&p).ok().map(|m| (m.modified().ok(), m.len()));
                (p, stamp)
            })
            .collect()
    }

    fn scan_includes(&self) -> BTreeMap<&'static str, BTreeSet<PathBuf>> {
        shaders::ALL
            .iter()
            .map(|s| {
                let mut found = BTreeSet::new();
                includes_of(&self.root, &self.root.join(s.name), &mut found);
                (s.name, found)
            })
            .collect()
    }
}

/// The headers `file` includes, transitively, into `found`.
fn includes_of(root: &Path, file: &Path, found: &mut BTreeSet<PathBuf>) {
    let Ok(source) = std::fs::read_to_string(file) else { return };
    for line in source.lines() {
        let Some(rest) = line.trim_start().strip_prefix('#') else { continue };
        let Some(rest) = rest.trim_start().strip_prefix("include") else { continue };
        let Some(name) = rest.trim().strip_prefix('"').and_then(|r| r.split('"').next()) else { continue };
        if let Some(header) = glsl::resolve_include(root, file, name) {
            if found.insert(header.clone()) {
                includes_of(root, &header, found);
            }
        }
    }
}

/// How the reflection of a recompiled module differs from the build-time
/// one, a phrase per difference; empty when the pipeline still fits.
/// What a recompiled stage's interface (`glsl::interface`) lost and gained.
fn interface_changes(built: &[String], new: &[String]) -> Vec<String> {
    let gone = built.iter().filter(|v| !new.contains(v)).map(|v| format!("`{v}` is gone from the stage's interface"));
    let added = new.iter().filter(|v| !built.contains(v)).map(|v| format!("`{v}` is new in the stage's interface"));
    gone.chain(added).collect()
}

fn differences(built: &Reflection, new: &Reflected) -> Vec<String> {
    let mut out = Vec::new();
    let old_bindings: BTreeMap<_, _> = built.bindings.iter().map(|b| ((b.set, b.binding), b)).collect();
    let new_bindings: BTreeMap<_, _> = new.bindings.iter().map(|b| ((b.set, b.binding), b)).collect();
    for (&(set, binding), o) in &old_bindings {
        match new_bindings.get(&(set, binding)) {
            None => out.push(format!("binding ({set},{binding}) `{}` ({}) is gone", o.name, o.kind.describe())),
            Some(n) if n.kind != o.kind => {
                out.push(format!("binding ({set},{binding}) was {}, is now {}", o.kind.describe(), n.kind.describe()))
            }
            Some(n) if n.count != o.count => {
                out.push(format!("binding ({set},{binding}) held {} descriptors, now holds {}", o.count, n.count))
            }
            Some(_) => {}
        }
    }
    for (&(set, binding), n) in &new_bindings {
        if !old_bindings.contains_key(&(set, binding)) {
            out.push(format!("binding ({set},{binding}) `{}` ({}) is new", n.name, n.kind.describe()));
        }
    }
    if built.push_constant_size != new.push_constant_size {
        out.push(format!(
            "the push constants were {} bytes, are now {}",
            built.push_constant_size, new.push_constant_size
        ));
    }
    let old_inputs: BTreeMap<_, _> = built.vertex_inputs.iter().map(|i| (i.location, i.format)).collect();
    let new_inputs: BTreeMap<_, _> = new.vertex_inputs.iter().map(|i| (i.location, i.format)).collect();
    for (location, format) in &old_inputs {
        match new_inputs.get(location) {
            None => out.push(format!("vertex input {location} ({format:?}) is gone")),
            Some(f) if f != format => out.push(format!("vertex input {location} was {format:?}, is now {f:?}")),
            Some(_) => {}
        }
    }
    for (location, format) in &new_inputs {
        if !old_inputs.contains_key(location) {
            out.push(format!("vertex input {location} ({format:?}) is new"));
        }
    }
    if built.workgroup_size != new.workgroup_size {
        out.push(format!("the workgroup size was {:?}, is now {:?}", built.workgroup_size, new.workgroup_size));
    }
    out
}
