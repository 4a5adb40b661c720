//! The one GLSL-to-SPIR-V path: compile options, `#include` resolution,
//! naga validation and reflection. `build.rs` pulls this file in with
//! `#[path]` to compile every shader under `shaders/` at build time; the
//! library compiles from disk with it at run time (hot reload,
//! [`super::hot_reload`]), so both read a file the same way. It uses only
//! std, shaderc and naga for that reason (no `ash`, nothing of the crate).
//!
//! - glslang (shaderc) targets Vulkan 1.1 / SPIR-V 1.3, which naga's SPIR-V
//!   reader accepts; no optimisation, no macros, warnings are errors.
//! - `#include "x.glsl"` resolves next to the including file, then in
//!   `ROOT/common/` ([`resolve_include`]).
//! - Every module is parsed and validated by naga; its reflection
//!   ([`Reflected`]) is owned data: build.rs writes it out as the
//!   `reflect::Reflection` tables, the run time compares it with them.
//!
//! Checked by `tests/hot_reload.rs` (a compiled copy equals the build-time
//! tables; edits, errors and include tracking) and by every GPU test, which
//! runs what build.rs compiled through here.

use glslang_static as _; // links Debian's static glslang and SPIRV-Tools
use std::cell::RefCell;
use std::path::{Path, PathBuf};
use std::rc::Rc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Vertex,
    Fragment,
    Compute,
}

impl Stage {
    /// The stage a shader file holds, by its extension (`.vert`, `.frag`,
    /// `.comp`); None for headers and anything else.
    pub fn of_file(path: &Path) -> Option<Stage> {
        match path.extension()?.to_str()? {
            "vert" => Some(Stage::Vertex),
            "frag" => Some(Stage::Fragment),
            "comp" => Some(Stage::Compute),
            _ => None,
        }
    }

    fn shaderc(self) -> shaderc::ShaderKind {
        match self {
            Stage::Vertex => shaderc::ShaderKind::Vertex,
            Stage::Fragment => shaderc::ShaderKind::Fragment,
            Stage::Compute => shaderc::ShaderKind::Compute,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DescriptorKind {
    UniformBuffer,
    StorageBuffer,
    SampledImage,
    StorageImage,
    Sampler,
}

impl DescriptorKind {
    /// In words, with its article: "a uniform buffer".
    pub fn describe(self) -> &'static str {
        match self {
            DescriptorKind::UniformBuffer => "a uniform buffer",
            DescriptorKind::StorageBuffer => "a storage buffer",
            DescriptorKind::SampledImage => "a sampled image",
            DescriptorKind::StorageImage => "a storage image",
            DescriptorKind::Sampler => "a sampler",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexFormat {
    Float,
    Vec2,
    Vec3,
    Vec4,
    Uint,
    UVec4,
    Int,
}

/// One descriptor binding a module declares.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReflectedBinding {
    pub set: u32,
    pub binding: u32,
    pub kind: DescriptorKind,
    pub count: u32,
    pub name: String,
}

/// One vertex-shader input.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReflectedInput {
    pub location: u32,
    pub format: VertexFormat,
    pub name: String,
}

/// What a module's pipeline layout and vertex input are built from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Reflected {
    pub stage: Stage,
    /// In declaration order.
    pub bindings: Vec<ReflectedBinding>,
    pub push_constant_size: u32,
    pub workgroup_size: [u32; 3],
    /// By location.
    pub vertex_inputs: Vec<ReflectedInput>,
    /// The stage's interface with its neighbours: each location-bound
    /// input and output (`in 0 vec3`, `out 1 vec4`), for hot reload to
    /// check that a recompiled stage still fits the pipeline's others.
    pub interface: Vec<String>,
}

/// One compiled, validated and reflected shader file.
#[derive(Debug)]
pub struct Compiled {
    pub words: Vec<u32>,
    pub reflection: Reflected,
    /// Every header glslang read for it, as resolved paths.
    pub includes: Vec<PathBuf>,
}

/// Why a shader file did not compile. Each message starts with the file.
#[derive(Debug, thiserror::Error)]
pub enum CompileError {
    #[error("{file}: {error}")]
    Read { file: String, error: std::io::Error },
    /// glslang's log: one `file:line: error: message` line per error.
    #[error("{0}")]
    Glsl(String),
    #[error("{file}: {what}")]
    Invalid { file: String, what: String },
    #[error("glslang (shaderc) failed to initialise: {0}")]
    Init(String),
}

/// The header `name` that the file `includer` includes: next to the
/// includer, else in `root/common/`.
pub fn resolve_include(root: &Path, includer: &Path, name: &str) -> Option<PathBuf> {
    let next_to = includer.parent().map(|d| d.join(name));
    next_to.into_iter().chain(std::iter::once(root.join("common").join(name))).find(|p| p.is_file())
}

/// Every shader file (`.vert`, `.frag`, `.comp`) under `root`, sorted.
pub fn shader_files(root: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    collect(root, &mut files);
    files.retain(|p| Stage::of_file(p).is_some());
    files.sort();
    files
}

/// Every file under `dir`, recursively, in no particular order.
pub fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            collect(&p, out);
        } else {
            out.push(p);
        }
    }
}

/// A shader's name: its path under `root` with `/` separators
/// (`post/tonemap.frag`), as `reflect::Shader::name` holds it.
pub fn name_of(root: &Path, path: &Path) -> String {
    path.strip_prefix(root).unwrap_or(path).to_string_lossy().replace('\\', "/")
}

pub fn bytes_of(words: &[u32]) -> Vec<u8> {
    words.iter().flat_map(|w| w.to_le_bytes()).collect()
}

/// glslang, set up once for any number of files.
pub struct Compiler(shaderc::Compiler);

impl Compiler {
    pub fn new() -> Result<Compiler, CompileError> {
        shaderc::Compiler::new().map(Compiler).map_err(|e| CompileError::Init(e.to_string()))
    }

    /// Compile the shader file `path` under `root` (its stage from its
    /// extension), validate the module with naga and reflect it. Messages
    /// name the file as `path` displays.
    pub fn compile(&self, root: &Path, path: &Path) -> Result<Compiled, CompileError> {
        let file = path.display().to_string();
        let stage = Stage::of_file(path).ok_or_else(|| CompileError::Invalid {
            file: file.clone(),
            what: "not a .vert, .frag or .comp file".into(),
        })?;
        let source = std::fs::read_to_string(path).map_err(|error| CompileError::Read { file: file.clone(), error })?;
        let includes = Rc::new(RefCell::new(Vec::new()));
        let mut options = shaderc::CompileOptions::new().map_err(|e| CompileError::Init(e.to_string()))?;
        options.set_target_env(shaderc::TargetEnv::Vulkan, shaderc::EnvVersion::Vulkan1_1 as u32);
        options.set_target_spirv(shaderc::SpirvVersion::V1_3);
        options.set_source_language(shaderc::SourceLanguage::GLSL);
        options.set_warnings_as_errors();
        let root_dir = root.to_path_buf();
        let read = includes.clone();
        // glslang names the includer as we named it: the top file as
        // `file`, each header by the resolved path returned here.
        options.set_include_callback(move |name, _ty, includer, _depth| {
            let found = resolve_include(&root_dir, Path::new(includer), name).ok_or_else(|| {
                format!("#include \"{name}\" not found next to {includer} or in {}", root_dir.join("common").display())
            })?;
            let content = std::fs::read_to_string(&found).map_err(|e| format!("{}: {e}", found.display()))?;
            read.borrow_mut().push(found.clone());
            Ok(shaderc::ResolvedInclude { resolved_name: found.display().to_string(), content })
        });
        let words = self
            .0
            .compile_into_spirv(&source, stage.shaderc(), &file, "main", Some(&options))
            .map(|a| a.as_binary().to_vec())
            .map_err(|e| CompileError::Glsl(glslang_log(e)))?;
        let reflection = reflect(&file, &words, stage)?;
        Ok(Compiled { words, reflection, includes: includes.take() })
    }
}

/// glslang's own lines, without shaderc's "N compilation errors:" header.
fn glslang_log(e: shaderc::Error) -> String {
    match e {
        shaderc::Error::CompilationError(_, log) => log.trim_end().to_string(),
        other => other.to_string(),
    }
}

/// Parse and validate `words` with naga and reflect the module.
pub fn reflect(file: &str, words: &[u32], stage: Stage) -> Result<Reflected, CompileError> {
    use naga::{AddressSpace, ImageClass, TypeInner};
    let invalid = |what: String| CompileError::Invalid { file: file.into(), what };
    let module = naga::front::spv::parse_u8_slice(&bytes_of(words), &naga::front::spv::Options::default())
        .map_err(|e| invalid(format!("naga could not parse the SPIR-V: {e}")))?;
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all())
        .validate(&module)
        .map_err(|e| invalid(format!("naga validation failed: {}", e.emit_to_string(""))))?;
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).map_err(|e| invalid(format!("layout: {e}")))?;

    let mut bindings = Vec::new();
    let mut push_constant_size = 0u32;
    for (_, var) in module.global_variables.iter() {
        if var.space == AddressSpace::PushConstant {
            push_constant_size = push_constant_size.max(layouter[var.ty].size);
            continue;
        }
        let Some(rb) = &var.binding else { continue };
        let (inner, count) = match &module.types[var.ty].inner {
            TypeInner::BindingArray { base, size } => {
                let n = match size {
                    naga::ArraySize::Constant(n) => n.get(),
                    _ => return Err(invalid("runtime-sized binding arrays are not supported".into())),
                };
                (&module.types[*base].inner, n)
            }
            other => (other, 1),
        };
        let kind = match (var.space, inner) {
            (AddressSpace::Uniform, _) => DescriptorKind::UniformBuffer,
            (AddressSpace::Storage { .. }, _) => DescriptorKind::StorageBuffer,
            (AddressSpace::Handle, TypeInner::Sampler { .. }) => DescriptorKind::Sampler,
            (AddressSpace::Handle, TypeInner::Image { class: ImageClass::Storage { .. }, .. }) => {
                DescriptorKind::StorageImage
            }
            (AddressSpace::Handle, TypeInner::Image { .. }) => DescriptorKind::SampledImage,
            (space, _) => return Err(invalid(format!("unsupported resource in address space {space:?}"))),
        };
        let name = var.name.clone().unwrap_or_default();
        bindings.push(ReflectedBinding { set: rb.group, binding: rb.binding, kind, count, name });
    }

    let entry =
        module.entry_points.iter().find(|e| e.name == "main").ok_or_else(|| invalid("no entry point `main`".into()))?;
    let mut vertex_inputs = Vec::new();
    if stage == Stage::Vertex {
        for arg in &entry.function.arguments {
            if let Some(naga::Binding::Location { location, .. }) = arg.binding {
                let format = vertex_format(&module.types[arg.ty].inner)
                    .ok_or_else(|| invalid(format!("vertex input at location {location} has an unsupported type")))?;
                vertex_inputs.push(ReflectedInput { location, format, name: arg.name.clone().unwrap_or_default() });
            }
        }
    }
    vertex_inputs.sort_by_key(|i| i.location);
    let interface = interface(&module, entry);
    Ok(Reflected {
        stage,
        bindings,
        push_constant_size,
        workgroup_size: entry.workgroup_size,
        vertex_inputs,
        interface,
    })
}

/// The entry point's location-bound inputs and outputs, sorted, each as
/// its direction, location, interpolation and type.
fn interface(module: &naga::Module, entry: &naga::EntryPoint) -> Vec<String> {
    let describe = |dir: &str, binding: &Option<naga::Binding>, ty: naga::Handle<naga::Type>| match binding {
        Some(naga::Binding::Location { location, interpolation, .. }) => {
            Some(format!("{dir} {location} {interpolation:?} {:?}", module.types[ty].inner))
        }
        _ => None,
    };
    let members = |dir: &'static str, ty: naga::Handle<naga::Type>, binding: &Option<naga::Binding>| -> Vec<String> {
        match &module.types[ty].inner {
            naga::TypeInner::Struct { members, .. } if binding.is_none() => {
                members.iter().filter_map(|m| describe(dir, &m.binding, m.ty)).collect()
            }
            _ => describe(dir, binding, ty).into_iter().collect(),
        }
    };
    let mut out: Vec<String> = entry.function.arguments.iter().flat_map(|a| members("in", a.ty, &a.binding)).collect();
    if let Some(r) = &entry.function.result {
        out.extend(members("out", r.ty, &r.binding));
    }
    out.sort();
    out
}

fn vertex_format(inner: &naga::TypeInner) -> Option<VertexFormat> {
    use naga::{ScalarKind, TypeInner, VectorSize};
    let (kind, width, size) = match inner {
        TypeInner::Scalar(s) => (s.kind, s.width, 1),
        TypeInner::Vector { size, scalar } => (
            scalar.kind,
            scalar.width,
            match size {
                VectorSize::Bi => 2,
                VectorSize::Tri => 3,
                VectorSize::Quad => 4,
            },
        ),
        _ => return None,
    };
    if width != 4 {
        return None;
    }
    Some(match (kind, size) {
        (ScalarKind::Float, 1) => VertexFormat::Float,
        (ScalarKind::Float, 2) => VertexFormat::Vec2,
        (ScalarKind::Float, 3) => VertexFormat::Vec3,
        (ScalarKind::Float, 4) => VertexFormat::Vec4,
        (ScalarKind::Uint, 1) => VertexFormat::Uint,
        (ScalarKind::Uint, 4) => VertexFormat::UVec4,
        (ScalarKind::Sint, 1) => VertexFormat::Int,
        _ => return None,
    })
}
