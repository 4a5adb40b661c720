//! Scene files (TOML; the format is in docs/scene-files.md): built-in
//! objects with transforms and materials, lights, the camera and render
//! settings, optionally on top of a built-in scene (`builtin = "cornell"`).
//!
//! An unknown key, a wrong type or a bad value is an error naming the file,
//! the line and the key or object, and what to write instead; nothing is
//! rendered from a file that does not load.
//!
//! Oracle: tests/scene_files.rs (the Cornell box from its file renders as
//! the built-in one; a corpus of malformed files, each refused by name).

use super::lighting::Lighting;
use super::stereo::{Stereo, StereoOutput, StereoRig};
use super::{
    cornell, primitives, teapot, Camera, Light, LightKind, Material, Mesh, Node, Object, OpenCasters, Scene,
    ShadowMapSettings, Shadows,
};
use glam::{EulerRot, Mat4, Quat, Vec3};
use serde::Deserialize;
use std::path::Path;
use std::sync::Arc;
use toml::Spanned;

#[derive(Debug, thiserror::Error)]
pub enum SceneFileError {
    #[error("{path}: cannot read the scene file: {message}")]
    Read { path: String, message: String },
    #[error("{path}: {message}")]
    Syntax { path: String, message: String },
    #[error("{path}:{line}: {what}: {message}")]
    Value { path: String, line: usize, what: String, message: String },
}

/// Render settings a scene file may give (the command line overrides them).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FileSettings {
    pub size: Option<(u32, u32)>,
    pub exposure: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSpec {
    builtin: Option<Spanned<String>>,
    ambient: Option<Spanned<[f32; 3]>>,
    /// Sky and ground for hemispherical materials.
    hemisphere: Option<Spanned<HemisphereSpec>>,
    camera: Option<Spanned<CameraSpec>>,
    render: Option<Spanned<RenderSpec>>,
    #[serde(default)]
    object: Vec<Spanned<ObjectSpec>>,
    #[serde(default)]
    light: Vec<Spanned<LightSpec>>,
    #[serde(default)]
    gltf: Vec<Spanned<GltfSpec>>,
}

/// A glTF file placed in the scene, with overrides of its materials.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GltfSpec {
    /// Relative to the scene file.
    path: String,
    #[serde(default)]
    translate: [f32; 3],
    #[serde(default)]
    rotate_deg: [f32; 3],
    #[serde(default = "unit_scale")]
    scale: [f32; 3],
    /// Crease angle for generated normals.
    crease_deg: Option<f32>,
    #[serde(default)]
    material: Vec<Spanned<MaterialOverride>>,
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

/// Replaces factors of the glTF material called `name`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialOverride {
    name: String,
    albedo: Option<[f32; 3]>,
    alpha: Option<f32>,
    emission: Option<[f32; 3]>,
    metallic: Option<f32>,
    roughness: Option<f32>,
    double_sided: Option<bool>,
    lighting: Option<LightingSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraSpec {
    position: [f32; 3],
    look_at: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    #[serde(default = "default_up")]
    up: [f32; 3],
    focal_length_mm: Option<f64>,
    film_height_mm: Option<f64>,
    near: Option<f64>,
    far: Option<f64>,
    /// Orthographic, with a view box this tall (m).
    ortho_height: Option<f64>,
    /// The lecture's perspective view volume [l, r, b, t, n, f].
    frustum: Option<[f64; 6]>,
    /// The lecture's orthographic view box [l, r, b, t, n, f].
    ortho_box: Option<[f64; 6]>,
    stereo: Option<StereoSpec>,
    /// A named parallel view: isometric, dimetric, cavalier or cabinet.
    axonometric: Option<String>,
    /// An oblique view [k, beta_deg] (with ortho_height or ortho_box).
    oblique: Option<[f64; 2]>,
    /// A pixel's width over its height (1: square pixels).
    pixel_aspect: Option<f64>,
}

/// A stereo pair from physical viewing parameters (millimetres).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StereoSpec {
    eye_separation_mm: Option<f64>,
    screen_distance_mm: Option<f64>,
    screen_width_mm: Option<f64>,
    screen_height_mm: Option<f64>,
    output: Option<String>,
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RenderSpec {
    size: Option<[u32; 2]>,
    exposure: Option<f32>,
    shadows: Option<String>,
    open_casters: Option<String>,
    shadow_maps: Option<Spanned<ShadowMapSpec>>,
    /// clip or desaturate: how colours outside the sRGB gamut are shown.
    gamut: Option<String>,
    /// phong, gouraud or flat.
    shading: Option<String>,
    /// User clip planes [a, b, c, d]: kept where a x + b y + c z + d >= 0.
    clip: Option<Vec<[f32; 4]>>,
    /// forward or deferred.
    path: Option<String>,
    /// depth or stored: the deferred path's world positions.
    position: Option<String>,
    /// A lighting model for every material (overriding theirs).
    lighting: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShadowMapSpec {
    size: Option<u32>,
    bias: Option<[f32; 2]>,
    pcf: Option<u32>,
    cascades: Option<u32>,
    cascade_lambda: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum Shape {
    Box,
    Sphere,
    Cylinder,
    Cone,
    Torus,
    Teapot,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObjectSpec {
    name: Option<String>,
    shape: Shape,
    /// Box: full extents.
    size: Option<[f32; 3]>,
    radius: Option<f32>,
    height: Option<f32>,
    major_radius: Option<f32>,
    minor_radius: Option<f32>,
    segments: Option<u32>,
    /// Teapot: quads per patch side.
    density: Option<u32>,
    #[serde(default)]
    translate: [f32; 3],
    #[serde(default)]
    rotate_deg: [f32; 3],
    #[serde(default = "unit_scale")]
    scale: [f32; 3],
    #[serde(default = "default_albedo")]
    albedo: [f32; 3],
    #[serde(default)]
    emission: [f32; 3],
    #[serde(default)]
    metallic: f32,
    #[serde(default = "one")]
    roughness: f32,
    lighting: Option<LightingSpec>,
    #[serde(default = "yes")]
    casts_shadows: bool,
}

fn one() -> f32 {
    1.0
}

fn yes() -> bool {
    true
}

fn unit_scale() -> [f32; 3] {
    [1.0; 3]
}
fn default_albedo() -> [f32; 3] {
    [0.8; 3]
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "lowercase")]
enum LightKindSpec {
    Point,
    Spot,
    Directional,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LightSpec {
    kind: LightKindSpec,
    position: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    intensity: Option<[f32; 3]>,
    /// The intensity as CIE XYZ instead (converted to linear sRGB; a
    /// colour outside its gamut keeps a negative channel).
    intensity_xyz: Option<[f32; 3]>,
    inner_deg: Option<f32>,
    outer_deg: Option<f32>,
    #[serde(default = "yes")]
    casts_shadows: bool,
    /// [a, b, c]: intensity / (a d² + b d + c); [1, 0, 0] by default.
    attenuation: Option<[f32; 3]>,
}

/// Reads spans as lines, and builds errors that name them.
struct Source<'a> {
    path: &'a str,
    text: &'a str,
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

fn stereo(src: &Source, c: &Spanned<CameraSpec>, s: &StereoSpec) -> Result<Stereo, SceneFileError> {
    let d = StereoRig::default();
    let metres = |mm: Option<f64>, default: f64| mm.map_or(default, |x| x / 1000.0);
    let rig = StereoRig {
        eye_separation: metres(s.eye_separation_mm, d.eye_separation),
        screen_distance: metres(s.screen_distance_mm, d.screen_distance),
        screen_width: metres(s.screen_width_mm, d.screen_width),
        screen_height: metres(s.screen_height_mm, d.screen_height),
    };
    let all = [rig.eye_separation, rig.screen_distance, rig.screen_width, rig.screen_height];
    if !all.iter().all(|x| x.is_finite() && *x > 0.0 && *x < 1e3) {
        return Err(src.error(
            c,
            "camera.stereo",
            "the eye separation and the screen's distance, width and height must lie in (0, 1e6) mm",
        ));
    }
    let camera = c.get_ref();
    if camera.ortho_height.is_some() || camera.ortho_box.is_some() || camera.axonometric.is_some() {
        return Err(src.error(c, "camera.stereo", "a stereo pair is two perspective views: remove the parallel view"));
    }
    if camera.frustum.is_some() {
        return Err(src.error(
            c,
            "camera.stereo",
            "a stereo pair makes its own frusta from the screen: remove `frustum` (keep near and far as n, f)",
        ));
    }
    let output = match s.output.as_deref() {
        None => StereoOutput::Anaglyph,
        Some(name) => StereoOutput::parse(name).ok_or_else(|| {
            src.error(c, "camera.stereo.output", format!("`{name}` is not one of: anaglyph, side-by-side"))
        })?,
    };
    Ok(Stereo { rig, output })
}

fn shadow_maps(src: &Source, m: &Spanned<ShadowMapSpec>) -> Result<ShadowMapSettings, SceneFileError> {
    let s = m.get_ref();
    let d = ShadowMapSettings::default();
    let out = ShadowMapSettings {
        size: s.size.unwrap_or(d.size),
        bias_constant: s.bias.map_or(d.bias_constant, |b| b[0]),
        bias_slope: s.bias.map_or(d.bias_slope, |b| b[1]),
        pcf: s.pcf.unwrap_or(d.pcf),
        cascades: s.cascades.unwrap_or(d.cascades),
        cascade_lambda: s.cascade_lambda.unwrap_or(d.cascade_lambda),
    };
    let key = |k: &str| format!("render.shadow_maps.{k}");
    if !(16..=4096).contains(&out.size) {
        return Err(src.error(m, key("size"), format!("{} is out of range 16..=4096 texels", out.size)));
    }
    if !(finite(&[out.bias_constant, out.bias_slope]) && out.bias_constant >= 0.0 && out.bias_slope >= 0.0) {
        return Err(src.error(m, key("bias"), "[constant, slope] must be finite and not negative"));
    }
    if out.pcf.is_multiple_of(2) || out.pcf > 9 {
        return Err(src.error(m, key("pcf"), format!("{} must be odd, 1 to 9 (taps per side)", out.pcf)));
    }
    if !(1..=4).contains(&out.cascades) {
        return Err(src.error(m, key("cascades"), format!("{} is out of range 1..=4", out.cascades)));
    }
    if !(0.0..=1.0).contains(&out.cascade_lambda) {
        return Err(src.error(m, key("cascade_lambda"), "must lie in [0, 1]"));
    }
    Ok(out)
}

fn finite(v: &[f32]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Load a scene file.
pub fn load(path: &Path) -> Result<(Scene, FileSettings), SceneFileError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| SceneFileError::Read { path: shown.clone(), message: e.to_string() })?;
    parse(&shown, &text)
}

/// Parse scene-file text; `path` names it in errors.
pub fn parse(path: &str, text: &str) -> Result<(Scene, FileSettings), SceneFileError> {
    let spec: FileSpec = toml::from_str(text)
        .map_err(|e| SceneFileError::Syntax { path: path.into(), message: e.to_string().trim_end().to_string() })?;
    let src = Source { path, text };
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
    let mut gltf_camera = None;
    for g in &spec.gltf {
        let base = Path::new(path).parent().unwrap_or(Path::new(""));
        gltf_camera = gltf_camera.or(place_gltf(&src, base, g, &mut scene)?);
    }
    match (&spec.camera, &spec.builtin) {
        (Some(c), _) => {
            scene.camera = camera(&src, c)?;
            scene.stereo = c.get_ref().stereo.as_ref().map(|s| stereo(&src, c, s)).transpose()?;
        }
        (None, None) if gltf_camera.is_some() => scene.camera = gltf_camera.expect("checked"),
        (None, None) => {
            return Err(SceneFileError::Syntax {
                path: path.into(),
                message:
                    "no [camera] (and no camera in its glTF files): add one with at least `position` and `look_at`"
                        .into(),
            })
        }
        (None, Some(_)) => {}
    }
    let mut budget = TRIANGLE_BUDGET;
    let mut cache = MeshCache::new();
    for (i, o) in spec.object.iter().enumerate() {
        scene.objects.push(object(&src, i, o, &mut budget, &mut cache)?);
    }
    for (i, l) in spec.light.iter().enumerate() {
        if scene.lights.len() == crate::scene::MAX_LIGHTS {
            let message = format!("a scene may have at most {} lights: remove some", crate::scene::MAX_LIGHTS);
            return Err(src.error(l, format!("light {}", i + 1), message));
        }
        scene.lights.push(light(&src, i, l)?);
    }
    let mut settings = FileSettings::default();
    let mut lighting_override = None;
    if let Some(r) = &spec.render {
        let spec = r.get_ref();
        if let Some([w, h]) = spec.size {
            if w == 0 || h == 0 || w > 16384 || h > 16384 {
                return Err(src.error(
                    r,
                    "render.size",
                    format!("{w}x{h} is out of range: width and height must be 1..=16384"),
                ));
            }
            settings.size = Some((w, h));
        }
        if let Some(e) = spec.exposure {
            if !e.is_finite() || e <= 0.0 {
                return Err(src.error(r, "render.exposure", format!("{e} must be a positive number")));
            }
            settings.exposure = Some(e);
        }
        if let Some(name) = &spec.shadows {
            scene.shadows = Shadows::parse(name).ok_or_else(|| {
                let known: Vec<&str> = Shadows::ALL.iter().map(|s| s.name()).collect();
                src.error(r, "render.shadows", format!("`{name}` is not one of: {}", known.join(", ")))
            })?;
        }
        scene.open_casters = match spec.open_casters.as_deref() {
            None | Some("refuse") => OpenCasters::Refuse,
            Some("faces") => OpenCasters::Faces,
            Some(other) => {
                return Err(src.error(r, "render.open_casters", format!("`{other}` is not one of: refuse, faces")))
            }
        };
        if let Some(name) = &spec.shading {
            scene.shading = crate::scene::Shading::parse(name).ok_or_else(|| {
                src.error(r, "render.shading", format!("`{name}` is not one of: phong, gouraud, flat"))
            })?;
        }
        if let Some(name) = &spec.gamut {
            scene.gamut = crate::scene::color::Gamut::parse(name)
                .ok_or_else(|| src.error(r, "render.gamut", format!("`{name}` is not one of: clip, desaturate")))?;
        }
        if let Some(m) = &spec.shadow_maps {
            scene.shadow_maps = shadow_maps(&src, m)?;
        }
        if let Some(name) = &spec.path {
            scene.path = crate::scene::RenderPath::parse(name)
                .ok_or_else(|| src.error(r, "render.path", format!("`{name}` is not one of: forward, deferred")))?;
        }
        if let Some(name) = &spec.position {
            scene.position = crate::scene::PositionSource::parse(name)
                .ok_or_else(|| src.error(r, "render.position", format!("`{name}` is not one of: depth, stored")))?;
        }
        if let Some(name) = &spec.lighting {
            use crate::scene::lighting::Model;
            let model = Model::parse(name).ok_or_else(|| {
                src.error(r, "render.lighting", format!("`{name}` is not one of: {}", Model::names()))
            })?;
            lighting_override = Some(model);
        }
        if let Some(planes) = &spec.clip {
            scene.clip_planes = crate::scene::clip_planes(planes).map_err(|m| src.error(r, "render.clip", m))?;
        }
    }
    if scene.objects.is_empty() {
        return Err(SceneFileError::Syntax {
            path: path.into(),
            message: "the scene has no objects: add an [[object]]".into(),
        });
    }
    if let Some(model) = lighting_override {
        scene.override_lighting(model);
    }
    Ok((scene, settings))
}

/// The camera with its named parallel view, if any (lecture section 4):
/// isometric and dimetric look along fixed directions at `look_at` (from
/// the given distance); cavalier and cabinet are oblique projections along
/// the viewing direction, its receding axis at 45° and full or half length.
fn camera(src: &Source, c: &Spanned<CameraSpec>) -> Result<Camera, SceneFileError> {
    let s = c.get_ref();
    let mut camera = camera_lens(src, c)?;
    let parallel = camera.orthographic.is_some();
    // Oblique views leave the plane through look_at undistorted.
    let anchor = s.look_at.map_or(0.0, |t| camera.position.distance(Vec3::from_array(t)) as f64);
    let needs_parallel =
        || src.error(c, "camera", "axonometric and oblique views are parallel: give ortho_height or ortho_box");
    if let Some(name) = &s.axonometric {
        if !parallel {
            return Err(needs_parallel());
        }
        let direction = match name.as_str() {
            // All three axes foreshortened alike, by sqrt(2/3).
            "isometric" => Some(Vec3::splat(-1.0)),
            // x and y by sqrt(8/9), the depth axis z by half that (DIN 5).
            "dimetric" => Some(-Vec3::new(1.0, 1.0, 7f32.sqrt())),
            "cavalier" | "cabinet" => None,
            other => {
                return Err(src.error(
                    c,
                    "camera.axonometric",
                    format!("`{other}` is not one of: isometric, dimetric, cavalier, cabinet"),
                ))
            }
        };
        match direction {
            Some(d) => {
                let Some(target) = s.look_at.map(Vec3::from_array) else {
                    return Err(src.error(c, "camera.axonometric", "isometric and dimetric views need look_at"));
                };
                let distance = camera.position.distance(target);
                camera.direction = d.normalize();
                camera.position = target - camera.direction * distance;
                camera.up = Vec3::Y;
            }
            None => {
                let k = if name == "cavalier" { 1.0 } else { 0.5 };
                camera.oblique = Some([k, std::f64::consts::FRAC_PI_4, anchor]);
            }
        }
    }
    if let Some([k, beta_deg]) = s.oblique {
        if !parallel || s.axonometric.is_some() {
            return Err(src.error(c, "camera.oblique", "needs ortho_height or ortho_box, and no axonometric"));
        }
        if !(k.is_finite() && k > 0.0 && k <= 2.0 && beta_deg.is_finite()) {
            return Err(src.error(c, "camera.oblique", "[k, beta_deg] needs 0 < k <= 2 and a finite angle"));
        }
        camera.oblique = Some([k, beta_deg.to_radians(), anchor]);
    }
    Ok(camera)
}

fn camera_lens(src: &Source, c: &Spanned<CameraSpec>) -> Result<Camera, SceneFileError> {
    let s = c.get_ref();
    let position = Vec3::from_array(s.position);
    let direction = match (s.look_at, s.direction) {
        (Some(t), None) => Vec3::from_array(t) - position,
        (None, Some(d)) => Vec3::from_array(d),
        _ => return Err(src.error(c, "camera", "give exactly one of `look_at` and `direction`")),
    };
    let up = Vec3::from_array(s.up);
    if !finite(&s.position) || !direction.is_finite() || direction.length() < 1e-9 {
        return Err(src.error(c, "camera", "position and look_at/direction must be finite and distinct"));
    }
    if !up.is_finite() || up.length() < 1e-9 || direction.normalize().cross(up.normalize()).length() < 1e-6 {
        return Err(src.error(c, "camera.up", "must be finite, non-zero and not parallel to the viewing direction"));
    }
    let sane = |x: f64| x.is_finite() && x > 0.0 && x < 1e6;
    let lens = [s.focal_length_mm, s.film_height_mm, s.near, s.far, s.ortho_height];
    let given = [s.frustum, s.ortho_box];
    let volume = match given {
        [Some(v), None] | [None, Some(v)] if lens.iter().all(Option::is_none) => Some(v),
        [None, None] => None,
        _ => {
            return Err(src.error(
                c,
                "camera",
                "give the view volume one way: `frustum` or `ortho_box` (each [l, r, b, t, n, f]) alone, \
                 or the lens keys (focal_length_mm, film_height_mm, near, far, ortho_height)",
            ))
        }
    };
    let mut camera = Camera {
        position,
        direction: direction.normalize(),
        up: up.normalize(),
        focal_length: s.focal_length_mm.unwrap_or(35.0) / 1000.0,
        film_width: s.film_height_mm.unwrap_or(24.0) / 1000.0,
        film_height: s.film_height_mm.unwrap_or(24.0) / 1000.0,
        near: s.near.unwrap_or(0.01),
        far: s.far.unwrap_or(100.0),
        orthographic: s.ortho_height.map(|h| h / 2.0),
        window: None,
        oblique: None,
        pixel_aspect: s.pixel_aspect.unwrap_or(1.0),
    };
    if !(camera.pixel_aspect.is_finite() && (0.1..=10.0).contains(&camera.pixel_aspect)) {
        return Err(src.error(c, "camera: pixel_aspect", "must lie in [0.1, 10] (a pixel's width over its height)"));
    }
    if let Some([l, r, b, t, n, f]) = volume {
        let key = if s.frustum.is_some() { "camera.frustum" } else { "camera.ortho_box" };
        let finite = [l, r, b, t].iter().all(|x| x.is_finite() && x.abs() < 1e6);
        if !(finite && l < r && b < t && sane(n) && sane(f) && n < f) {
            return Err(src.error(c, key, "[l, r, b, t, n, f] needs l < r, b < t and 0 < n < f < 1e6, all finite"));
        }
        camera.window = Some([l, r, b, t]);
        (camera.near, camera.far) = (n, f);
        camera.orthographic = s.ortho_box.map(|_| (t - b) / 2.0);
        return Ok(camera);
    }
    if s.ortho_height.is_some_and(|h| !sane(h)) {
        return Err(src.error(c, "camera: ortho_height", "must lie in (0, 1e6) metres"));
    }
    let millimetres = [s.focal_length_mm, s.film_height_mm].map(|x| x.unwrap_or(1.0));
    if !(millimetres.into_iter().all(sane) && sane(camera.near) && sane(camera.far)) || camera.far <= camera.near {
        return Err(src.error(
            c,
            "camera",
            "needs focal_length_mm and film_height_mm in (0, 1e6) and 0 < near < far < 1e6",
        ));
    }
    Ok(camera)
}

fn positive(
    src: &Source,
    o: &Spanned<ObjectSpec>,
    what: &str,
    v: Option<f32>,
    default: f32,
) -> Result<f32, SceneFileError> {
    let v = v.unwrap_or(default);
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(src.error(o, what.to_string(), format!("{v} must be a positive number")))
    }
}

/// The most triangles one scene file may make, over all its objects.
pub const TRIANGLE_BUDGET: usize = 4_000_000;

/// How many triangles an object's shape will make.
fn triangle_estimate(s: &ObjectSpec, segments: u32) -> usize {
    let n = segments as usize;
    match s.shape {
        Shape::Box => 12,
        Shape::Sphere => n * (n / 2).max(2) * 2,
        Shape::Cylinder => 4 * n,
        Shape::Cone => 2 * n,
        Shape::Torus => 2 * n * n,
        Shape::Teapot => 64 * (s.density.unwrap_or(8) as usize).pow(2),
    }
}

/// Meshes made so far, by shape and parameters: objects with the same shape
/// and parameters share one mesh (uploaded once, drawn instanced).
type MeshCache = Vec<(String, Arc<Mesh>)>;

fn object(
    src: &Source,
    index: usize,
    o: &Spanned<ObjectSpec>,
    budget: &mut usize,
    cache: &mut MeshCache,
) -> Result<Object, SceneFileError> {
    let s = o.get_ref();
    let name = s.name.clone().unwrap_or_else(|| format!("object {}", index + 1));
    let label = format!("object `{name}`");
    let pos = |what: &str, v, d| positive(src, o, &format!("{label}: {what}"), v, d);
    let segments = s.segments.unwrap_or(32);
    if !(3..=1024).contains(&segments) {
        return Err(src.error(o, format!("{label}: segments"), format!("{segments} is out of range 3..=1024")));
    }
    let triangles = triangle_estimate(s, segments);
    if triangles > *budget {
        return Err(src.error(
            o,
            label,
            format!("the file's objects would make more than {TRIANGLE_BUDGET} triangles: lower segments or density, or use fewer objects"),
        ));
    }
    *budget -= triangles;
    let key = format!(
        "{:?} {:?} {:?} {:?} {:?} {:?} {segments} {:?}",
        s.shape, s.size, s.radius, s.height, s.major_radius, s.minor_radius, s.density
    );
    let made = match s.shape {
        Shape::Box => {
            let size = s.size.unwrap_or([1.0; 3]);
            if !finite(&size) || size.iter().any(|&x| x <= 0.0) {
                return Err(src.error(o, format!("{label}: size"), "must be three positive numbers"));
            }
            primitives::cuboid(Vec3::from_array(size) / 2.0)
        }
        Shape::Sphere => primitives::sphere(pos("radius", s.radius, 0.5)?, segments),
        Shape::Cylinder => primitives::cylinder(pos("radius", s.radius, 0.5)?, pos("height", s.height, 1.0)?, segments),
        Shape::Cone => primitives::cone(pos("radius", s.radius, 0.5)?, pos("height", s.height, 1.0)?, segments),
        Shape::Torus => {
            let (major, minor) =
                (pos("major_radius", s.major_radius, 0.5)?, pos("minor_radius", s.minor_radius, 0.15)?);
            if minor >= major {
                return Err(src.error(o, format!("{label}: minor_radius"), "must be less than major_radius"));
            }
            primitives::torus(major, minor, segments)
        }
        Shape::Teapot => {
            let density = s.density.unwrap_or(8);
            if !(1..=64).contains(&density) {
                return Err(src.error(o, format!("{label}: density"), format!("{density} is out of range 1..=64")));
            }
            teapot::teapot(density, 1.0)
        }
    };
    let all = [s.translate, s.rotate_deg, s.scale, s.albedo, s.emission];
    if !all.iter().all(|v| finite(v)) {
        return Err(src.error(o, label, "translate, rotate_deg, scale, albedo and emission must be finite"));
    }
    if s.scale.contains(&0.0) {
        return Err(src.error(o, format!("{label}: scale"), "no component may be zero"));
    }
    if s.albedo.iter().any(|&x| !(0.0..=1.0).contains(&x)) || s.emission.iter().any(|&x| x < 0.0) {
        return Err(src.error(o, label, "albedo must lie in [0, 1] and emission must not be negative"));
    }
    let transform = transform_of(s.translate, s.rotate_deg, s.scale);
    let normal_matrix = glam::Mat3::from_mat4(transform).inverse().transpose();
    let finite_mesh =
        normal_matrix.is_finite() && made.positions.iter().all(|p| transform.transform_point3(*p).is_finite());
    if !finite_mesh {
        return Err(src.error(
            o,
            label,
            "its size and transform make non-finite geometry: use a moderate scale and translate",
        ));
    }
    if !(0.0..=1.0).contains(&s.metallic) || !(0.0..=1.0).contains(&s.roughness) {
        return Err(src.error(o, label, "metallic and roughness must lie in [0, 1]"));
    }
    let lighting = lighting(src, o, &label, s.lighting.as_ref(), Default::default())?;
    let material = Material {
        metallic: s.metallic,
        roughness: s.roughness,
        lighting,
        ..Material::lambert(Vec3::from_array(s.albedo), Vec3::from_array(s.emission))
    };
    if transform.determinant() < 0.0 {
        // A mirror flips the winding: bake it into a mesh of its own.
        return Ok(Object {
            casts_shadows: s.casts_shadows,
            ..Object::new(&name, made.transformed(transform), material)
        });
    }
    let mesh = match cache.iter().find(|(k, _)| *k == key) {
        Some((_, m)) => m.clone(),
        None => {
            let m = Arc::new(made);
            cache.push((key, m.clone()));
            m
        }
    };
    Ok(Object { name, mesh, transform, material, casts_shadows: s.casts_shadows })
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

/// Load a glTF file into `scene` under its transform, with its material
/// overrides; returns its camera (placed too), if it has one.
fn place_gltf(
    src: &Source,
    base: &Path,
    g: &Spanned<GltfSpec>,
    scene: &mut Scene,
) -> Result<Option<Camera>, SceneFileError> {
    let s = g.get_ref();
    let label = format!("gltf `{}`", s.path);
    if !(finite(&s.translate) && finite(&s.rotate_deg) && finite(&s.scale)) || s.scale.iter().any(|&x| x <= 0.0) {
        return Err(src.error(g, label, "translate, rotate_deg and scale must be finite, and scale positive"));
    }
    let crease_deg = s.crease_deg.unwrap_or(super::gltf::LoadOptions::default().crease_deg);
    if !(0.0..=180.0).contains(&crease_deg) {
        return Err(src.error(g, format!("{label}: crease_deg"), "must lie in [0, 180] degrees"));
    }
    let loaded = super::gltf::load(&base.join(&s.path), &super::gltf::LoadOptions { crease_deg })
        .map_err(|e| src.error(g, label.clone(), e.to_string()))?;
    for o in &s.material {
        let m = o.get_ref();
        if !loaded.material_names.iter().any(|n| n.as_deref() == Some(m.name.as_str())) {
            let names: Vec<&str> = loaded.material_names.iter().flatten().map(String::as_str).collect();
            return Err(src.error(
                o,
                format!("{label}: material `{}`", m.name),
                format!("the file has no such material (it has: {})", names.join(", ")),
            ));
        }
        let unit = |v: Option<f32>| v.is_none_or(|x| (0.0..=1.0).contains(&x));
        let colour_ok = m.albedo.is_none_or(|a| a.iter().all(|&x| (0.0..=1.0).contains(&x)));
        let emission_ok = m.emission.is_none_or(|e| finite(&e) && e.iter().all(|&x| x >= 0.0));
        if !(colour_ok && emission_ok && unit(m.alpha) && unit(m.metallic) && unit(m.roughness)) {
            return Err(src.error(
                o,
                format!("{label}: material `{}`", m.name),
                "albedo, alpha, metallic and roughness must lie in [0, 1] and emission must not be negative",
            ));
        }
    }
    let transform = transform_of(s.translate, s.rotate_deg, s.scale);
    // The placed file is one node over its own tree.
    let (node_offset, object_offset) = (scene.nodes.len() + 1, scene.objects.len());
    let end = object_offset + loaded.objects.len();
    scene.nodes.push(Node {
        name: label.clone(),
        subtree_end: node_offset + loaded.nodes.len(),
        objects: object_offset..end,
    });
    scene.nodes.extend(loaded.nodes.into_iter().map(|n| Node {
        subtree_end: n.subtree_end + node_offset,
        objects: n.objects.start + object_offset..n.objects.end + object_offset,
        ..n
    }));
    let offset = scene.textures.len();
    scene.textures.extend(loaded.textures);
    for (mut object, material) in loaded.objects.into_iter().zip(loaded.object_materials) {
        let m = &mut object.material;
        for t in [&mut m.base_color_texture, &mut m.metallic_roughness_texture, &mut m.emissive_texture] {
            *t = t.map(|i| i + offset);
        }
        for t in [&mut m.normal_texture, &mut m.occlusion_texture] {
            *t = t.map(|(i, k)| (i + offset, k));
        }
        let name = material.and_then(|i| loaded.material_names[i].as_deref());
        for ov in s.material.iter().filter(|o| Some(o.get_ref().name.as_str()) == name) {
            let o = ov.get_ref();
            m.albedo = o.albedo.map_or(m.albedo, Vec3::from_array);
            m.emission = o.emission.map_or(m.emission, Vec3::from_array);
            m.alpha = o.alpha.unwrap_or(m.alpha);
            m.metallic = o.metallic.unwrap_or(m.metallic);
            m.roughness = o.roughness.unwrap_or(m.roughness);
            m.lighting = lighting(src, ov, &format!("material `{}`", o.name), o.lighting.as_ref(), m.lighting)?;
            m.double_sided = o.double_sided.unwrap_or(m.double_sided);
        }
        object.transform = transform * object.transform;
        scene.objects.push(object);
    }
    if scene.objects.len() > super::gltf::MAX_INSTANCES {
        return Err(src.error(
            g,
            label,
            format!("the scene would have more than {} objects", super::gltf::MAX_INSTANCES),
        ));
    }
    for mut l in loaded.lights {
        if scene.lights.len() == crate::scene::MAX_LIGHTS {
            let message = format!("a scene may have at most {} lights: remove some", crate::scene::MAX_LIGHTS);
            return Err(src.error(g, label, message));
        }
        l.position = transform.transform_point3(l.position);
        l.kind = match l.kind {
            LightKind::Spot { direction, inner, outer } => {
                LightKind::Spot { direction: transform.transform_vector3(direction).normalize(), inner, outer }
            }
            LightKind::Directional { direction } => {
                LightKind::Directional { direction: transform.transform_vector3(direction).normalize() }
            }
            point => point,
        };
        scene.lights.push(l);
    }
    Ok(loaded.camera.map(|mut c| {
        c.position = transform.transform_point3(c.position);
        c.direction = transform.transform_vector3(c.direction).normalize();
        c.up = transform.transform_vector3(c.up).normalize();
        c
    }))
}

fn light(src: &Source, index: usize, l: &Spanned<LightSpec>) -> Result<Light, SceneFileError> {
    let s = l.get_ref();
    let label = format!("light {}", index + 1);
    let intensity = match (s.intensity, s.intensity_xyz) {
        (Some(rgb), None) if finite(&rgb) && rgb.iter().all(|&x| x >= 0.0) => Vec3::from_array(rgb),
        (None, Some(xyz)) if finite(&xyz) && xyz.iter().all(|&x| x >= 0.0) => {
            crate::scene::color::xyz_to_linear_srgb(Vec3::from_array(xyz))
        }
        (Some(_), None) | (None, Some(_)) => {
            return Err(src.error(l, format!("{label}: intensity"), "must be three finite, non-negative numbers"))
        }
        _ => {
            return Err(src.error(
                l,
                format!("{label}: intensity"),
                "give exactly one of intensity (linear sRGB) and intensity_xyz",
            ))
        }
    };
    let position = |need: bool| match s.position {
        Some(p) if finite(&p) => Ok(Vec3::from_array(p)),
        Some(_) => Err(src.error(l, format!("{label}: position"), "must be finite")),
        None if need => Err(src.error(l, format!("{label}: position"), "is required for point and spot lights")),
        None => Ok(Vec3::ZERO),
    };
    let direction = || match s.direction {
        Some(d) if finite(&d) && Vec3::from_array(d).length() > 1e-9 => Ok(Vec3::from_array(d).normalize()),
        _ => Err(src.error(
            l,
            format!("{label}: direction"),
            "spot and directional lights need a finite, non-zero direction",
        )),
    };
    let kind = match s.kind {
        LightKindSpec::Point => LightKind::Point { lobe_axis: None },
        LightKindSpec::Spot => {
            let inner = s.inner_deg.unwrap_or(25.0);
            let outer = s.outer_deg.unwrap_or(30.0);
            if !(0.0 <= inner && inner < outer && outer < 90.0) {
                return Err(src.error(
                    l,
                    format!("{label}: inner_deg, outer_deg"),
                    "need 0 <= inner_deg < outer_deg < 90",
                ));
            }
            LightKind::Spot { direction: direction()?, inner: inner.to_radians(), outer: outer.to_radians() }
        }
        LightKindSpec::Directional => LightKind::Directional { direction: direction()? },
    };
    let position = position(!matches!(s.kind, LightKindSpec::Directional))?;
    let attenuation = match s.attenuation {
        None => crate::scene::INVERSE_SQUARE,
        Some(a @ [qa, qb, qc]) if finite(&a) && qa >= 0.0 && qb >= 0.0 && qc >= 0.0 && qa + qb + qc > 0.0 => {
            Vec3::from_array(a)
        }
        Some(_) => {
            return Err(src.error(
                l,
                format!("{label}: attenuation"),
                "[a, b, c] must be finite and non-negative, not all zero (intensity / (a d² + b d + c))",
            ))
        }
    };
    Ok(Light { position, intensity, kind, casts_shadows: s.casts_shadows, attenuation })
}

#[cfg(test)]
mod tests {
    use super::parse;
    use glam::Vec3;

    /// How long the world's unit axes look in the view's image plane.
    fn foreshortening(view: &str) -> [f32; 3] {
        let text = format!(
            "[camera]\nposition = [3, 3, 3]\nlook_at = [0, 0, 0]\northo_height = 2\naxonometric = \"{view}\"\n\
             [[object]]\nshape = \"sphere\"\n"
        );
        let (scene, _) = parse("axonometric.toml", &text).unwrap();
        let v = scene.camera.view().as_mat4();
        [Vec3::X, Vec3::Y, Vec3::Z].map(|a| v.transform_vector3(a).truncate().length())
    }

    #[test]
    fn isometric_foreshortens_all_three_axes_alike_and_dimetric_halves_the_depth_axis() {
        let [x, y, z] = foreshortening("isometric");
        let iso = (2.0f32 / 3.0).sqrt();
        assert!((x - iso).abs() < 1e-6 && (y - iso).abs() < 1e-6 && (z - iso).abs() < 1e-6, "{x} {y} {z}");
        let [x, y, z] = foreshortening("dimetric");
        assert!((x - y).abs() < 1e-6 && (z - x / 2.0).abs() < 1e-6, "{x} {y} {z}");
    }
}
