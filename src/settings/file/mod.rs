//! Scene files (TOML; the format is in docs/scene-files.md): built-in
//! objects with transforms and materials (`objects.rs`), lights, glTF files
//! placed with material overrides (`gltf.rs`), the camera (`camera.rs`) and
//! render settings (`render.rs`, into `Settings`), the environment light
//! (`environment.rs`), optionally on top of a
//! built-in scene (`builtin = "cornell"`).
//!
//! An unknown key, a wrong type or a bad value is an error naming the file,
//! the line and the key or object, and what to write instead; nothing is
//! rendered from a file that does not load.
//!
//! Oracle: tests/scene_files.rs (the Cornell box from its file renders as
//! the built-in one; a corpus of malformed files, each refused by name).

mod bump;
mod camera;
mod csg;
mod curve;
mod deform;
mod environment;
mod gltf;
mod implicit;
mod objects;
mod optics;
mod patch;
mod render;
mod reshape;
mod subdivide;
mod sweep;

use super::{PlanError, Settings};
use crate::scene::environment::Environment;
use crate::scene::lighting::Lighting;
use crate::scene::{cornell, Light, Scene, MAX_LIGHTS};
use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    #[error("{path}: cannot read the scene file: {message}")]
    Read { path: String, message: String },
    #[error("{path}: {message}")]
    Syntax { path: String, message: String },
    #[error("{path}:{line}: {what}: {message}")]
    Value { path: String, line: usize, what: String, message: String },
    /// The file's render settings, refused by the plan (the origin names
    /// the file, line and key).
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// A glTF file given directly (`open`) that does not load.
    #[error(transparent)]
    Gltf(#[from] crate::scene::gltf::GltfError),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSpec {
    builtin: Option<Spanned<String>>,
    ambient: Option<Spanned<[f32; 3]>>,
    /// Sky and ground for hemispherical materials.
    hemisphere: Option<Spanned<HemisphereSpec>>,
    camera: Option<Spanned<camera::CameraSpec>>,
    render: Option<Spanned<render::RenderSpec>>,
    environment: Option<Spanned<environment::EnvironmentSpec>>,
    #[serde(default)]
    object: Vec<Spanned<objects::ObjectSpec>>,
    #[serde(default)]
    light: Vec<Spanned<objects::LightSpec>>,
    #[serde(default)]
    gltf: Vec<Spanned<gltf::GltfSpec>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HemisphereSpec {
    sky: [f32; 3],
    ground: [f32; 3],
    zenith: Option<[f32; 3]>,
}

/// A material's lighting model and its parameters (`scene/lighting.rs`).
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct LightingSpec {
    model: Option<String>,
    /// beckmann or ggx (Cook–Torrance).
    distribution: Option<String>,
    /// exact or schlick (Cook–Torrance).
    fresnel: Option<String>,
    specular: Option<f32>,
    exponent: Option<f32>,
    anisotropy: Option<f32>,
    anisotropy_deg: Option<f32>,
    ior: Option<f32>,
}

/// Reads spans as lines, and builds errors that name them.
struct Source<'a> {
    path: &'a str,
    text: &'a str,
    /// A glTF file given directly: its own errors are reported as they are.
    direct: bool,
}

impl Source<'_> {
    fn line(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())].matches('\n').count() + 1
    }

    fn error<T>(&self, span: &Spanned<T>, what: impl Into<String>, message: impl Into<String>) -> SceneFileError {
        SceneFileError::Value {
            path: self.path.into(),
            line: self.line(span.span().start),
            what: what.into(),
            message: message.into(),
        }
    }
}

fn finite(v: &[f32]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Load a scene file: its scene, and its render settings (which the
/// command line or the viewer may override).
pub fn load(path: &Path) -> Result<(Scene, Settings), SceneFileError> {
    open(path, |_| {})
}

/// Whether `path` names a glTF file (`.gltf` or `.glb`, any case).
pub fn is_gltf(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// The scene a command names: a scene file, or a glTF file (`is_gltf`),
/// which loads exactly as the one-line scene file `[[gltf]] path = "FILE"`
/// beside it would (its errors are the glTF loader's, naming the file).
/// `overrides` (the command line's flags) go over the file's settings
/// before a missing camera is framed, so the framing sees the final
/// image size.
pub fn open(path: &Path, overrides: impl FnOnce(&mut Settings)) -> Result<(Scene, Settings), SceneFileError> {
    let shown = path.display().to_string();
    if is_gltf(path) {
        let name = path.file_name().map_or(shown.clone(), |n| n.to_string_lossy().into_owned());
        let text = format!("[[gltf]]\npath = {}\n", toml::Value::String(name));
        return parse_source(&Source { path: &shown, text: &text, direct: true }, overrides);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneFileError::Read { path: shown.clone(), message: e.to_string() })?;
    parse_source(&Source { path: &shown, text: &text, direct: false }, overrides)
}

/// Parse scene-file text; `path` names it in errors. Each of the file's
/// settings must be in range (`Settings::check_values`); their
/// combinations are planned once the command line or the viewer has added
/// its own (`Settings::plan`).
pub fn parse(path: &str, text: &str) -> Result<(Scene, Settings), SceneFileError> {
    parse_source(&Source { path, text, direct: false }, |_| {})
}

fn parse_source(src: &Source, overrides: impl FnOnce(&mut Settings)) -> Result<(Scene, Settings), SceneFileError> {
    let (path, text) = (src.path, src.text);
    let spec: FileSpec = toml::from_str(text)
        .map_err(|e| SceneFileError::Syntax { path: path.into(), message: e.to_string().trim_end().to_string() })?;
    let name = Path::new(path).file_stem().map_or("scene".into(), |s| s.to_string_lossy().into_owned());
    let mut scene = match &spec.builtin {
        None => Scene::empty(&name, cornell::cornell_box().camera),
        Some(b) => match Scene::builtin(b.get_ref()) {
            Some(s) => s,
            None => {
                let known = Scene::BUILTIN.join(", ");
                return Err(src.error(
                    b,
                    "builtin",
                    format!("unknown built-in scene {:?}: use one of {known}", b.get_ref()),
                ));
            }
        },
    };
    if let Some(a) = &spec.ambient {
        if !finite(a.get_ref()) || a.get_ref().iter().any(|&x| x < 0.0) {
            return Err(src.error(a, "ambient", "must be three finite, non-negative numbers"));
        }
        scene.ambient = Vec3::from_array(*a.get_ref());
    }
    if let Some(h) = &spec.hemisphere {
        let HemisphereSpec { sky, ground, zenith } = h.get_ref();
        let zenith = zenith.unwrap_or([0.0, 1.0, 0.0]);
        let ok = [sky, ground].iter().all(|c| finite(&c[..]) && c.iter().all(|&x| x >= 0.0))
            && finite(&zenith)
            && Vec3::from_array(zenith).length() > 1e-9;
        if !ok {
            return Err(src.error(
                h,
                "hemisphere",
                "sky and ground must be finite and non-negative, zenith finite and non-zero",
            ));
        }
        scene.hemisphere = Some(crate::scene::lighting::Hemisphere {
            sky: Vec3::from_array(*sky),
            ground: Vec3::from_array(*ground),
            zenith: Vec3::from_array(zenith).normalize(),
        });
    }
    if let Some(e) = &spec.environment {
        scene.environment = Some(environment::environment(src, Path::new(path).parent().unwrap_or(Path::new("")), e)?);
    }
    let mut gltf_camera = None;
    let mut budget = objects::TRIANGLE_BUDGET;
    for g in &spec.gltf {
        let base = Path::new(path).parent().unwrap_or(Path::new(""));
        gltf_camera = gltf_camera.or(gltf::place_gltf(src, base, g, &mut scene, &mut budget)?);
    }
    let mut stereo = None;
    let mut unframed = false;
    match (&spec.camera, &spec.builtin) {
        (Some(c), _) => {
            scene.camera = camera::camera(src, c)?;
            let rig = c.get_ref().stereo.as_ref().map(|s| camera::stereo(src, c, s)).transpose()?;
            stereo = rig.map(|r| (r, src.origin(c, "camera.stereo")));
        }
        (None, None) => match gltf_camera {
            Some(c) => scene.camera = c,
            None => unframed = true,
        },
        (None, Some(_)) => {}
    }
    let mut cache = objects::MeshCache::new();
    for (i, o) in spec.object.iter().enumerate() {
        if let Some(solid) = objects::solid(src, i, o)? {
            scene.csg.push(solid);
            continue;
        }
        let (mut object, lattice) = objects::object(src, i, o, &mut budget, (&mut cache, &mut scene.implicit))?;
        let base = Path::new(path).parent().unwrap_or(Path::new(""));
        objects::bump(src, base, o, &mut object, &mut scene.textures)?;
        scene.objects.push(object);
        scene.objects.extend(lattice);
    }
    for (i, l) in spec.light.iter().enumerate() {
        let light = objects::light(src, i, l)?;
        push_light(src, l, &format!("light {}", i + 1), &mut scene, light)?;
    }
    let mut settings = match &spec.render {
        Some(r) => render::settings(src, r.get_ref())?,
        None => Settings::default(),
    };
    if let Some(s) = stereo {
        settings.stereo.set(Some(s.0), s.1);
    }
    if scene.objects.is_empty() && scene.csg.is_empty() {
        return Err(SceneFileError::Syntax {
            path: path.into(),
            message: if src.direct {
                "the glTF file places no meshes in its scene: nothing to render".into()
            } else {
                "the scene has no objects: add an [[object]]".into()
            },
        });
    }
    settings.check_values()?;
    overrides(&mut settings);
    if unframed {
        frame(path, &mut scene, settings.size.value);
    }
    if unlit(&scene) {
        scene.environment = Some(Environment::default());
    }
    Ok((scene, settings))
}

/// Give `scene` the camera that frames its bounding sphere in a `size`
/// image (`scene::framing`), and print it as a `[camera]` block.
fn frame(path: &str, scene: &mut Scene, (width, height): (u32, u32)) {
    use crate::scene::framing;
    let Some(b) = framing::scene_bounds(scene) else { return };
    scene.camera = framing::frame(b.centre, b.radius, width, height);
    eprintln!(
        "{path}: no camera given, so umbra framed the model with this one (paste it into a scene file to keep it):\n{}",
        framing::camera_toml(&scene.camera)
    );
}

/// Whether nothing would light `scene`: no lights, no emissive material, no
/// ambient or sky-and-ground, no environment. Such a scene gets the
/// built-in sky (`Environment::default()`), so every model is visible.
fn unlit(scene: &Scene) -> bool {
    scene.lights.is_empty()
        && scene.environment.is_none()
        && scene.hemisphere.is_none()
        && scene.ambient == Vec3::ZERO
        && scene.objects.iter().all(|o| o.material.emission.max_element() <= 0.0)
}

/// `base` with the parameters `spec` gives, checked; errors name `label`.
fn lighting<T>(
    src: &Source,
    span: &Spanned<T>,
    label: &str,
    spec: Option<&LightingSpec>,
    base: Lighting,
) -> Result<Lighting, SceneFileError> {
    use crate::scene::lighting::{Distribution, Fresnel, Model};
    let Some(s) = spec else { return Ok(base) };
    let err = |what: &str, message: String| src.error(span, format!("{label}: lighting.{what}"), message);
    let mut l = base;
    if let Some(name) = &s.model {
        l.model =
            Model::parse(name).ok_or_else(|| err("model", format!("`{name}` is not one of: {}", Model::names())))?;
    }
    l.distribution = match s.distribution.as_deref() {
        None => l.distribution,
        Some("beckmann") => Distribution::Beckmann,
        Some("ggx") => Distribution::TrowbridgeReitz,
        Some(other) => return Err(err("distribution", format!("`{other}` is not one of: beckmann, ggx"))),
    };
    l.fresnel = match s.fresnel.as_deref() {
        None => l.fresnel,
        Some("exact") => Fresnel::Exact,
        Some("schlick") => Fresnel::Schlick,
        Some(other) => return Err(err("fresnel", format!("`{other}` is not one of: exact, schlick"))),
    };
    l.specular = s.specular.unwrap_or(l.specular);
    l.exponent = s.exponent.unwrap_or(l.exponent);
    l.anisotropy = s.anisotropy.unwrap_or(l.anisotropy);
    l.anisotropy_angle = s.anisotropy_deg.map_or(l.anisotropy_angle, f32::to_radians);
    l.ior = s.ior.unwrap_or(l.ior);
    l.check().map_err(|m| src.error(span, format!("{label}: lighting"), m))?;
    Ok(l)
}

fn transform_of(translate: [f32; 3], rotate_deg: [f32; 3], scale: [f32; 3]) -> Mat4 {
    let [rx, ry, rz] = rotate_deg.map(f32::to_radians);
    Mat4::from_scale_rotation_translation(
        Vec3::from_array(scale),
        Quat::from_euler(EulerRot::ZYX, rz, ry, rx),
        Vec3::from_array(translate),
    )
}

/// Add `light` to `scene`, refusing the one past MAX_LIGHTS by `span`.
fn push_light<T>(
    src: &Source,
    span: &Spanned<T>,
    label: &str,
    scene: &mut Scene,
    light: Light,
) -> Result<(), SceneFileError> {
    if scene.lights.len() == MAX_LIGHTS {
        return Err(src.error(span, label, format!("a scene may have at most {MAX_LIGHTS} lights: remove some")));
    }
    scene.lights.push(light);
    Ok(())
}
