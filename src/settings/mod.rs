//! Render settings: one type that the command line, scene files and the
//! viewer all fill (DESIGN.md, Layout: "Settings fill one settings type,
//! validated once, in one place, into a frame plan"). Every value remembers
//! where it came from (`Origin`: a file's line and key, a flag, a viewer
//! key), so that a refused combination names the place to change.
//! `plan.rs` validates settings against a scene into the `FramePlan` that
//! the frame assembly (`render/`) and the CPU reference both match on.
//!
//! Oracle: the tests of `plan.rs` (every combination rule refused with
//! its origins named; a valid plan for every choice the viewer cycles).

mod choices;
mod csg;
pub mod file;
mod glow;
pub mod msaa;
mod photons;
pub mod plan;
mod raytrace;
pub mod ssao;
mod technique;

pub use choices::{
    parse_choice, Aov, Choice, Hidden, OpenCasters, PositionSource, RenderPath, Shading, Shadows, Show, Style,
    Visibility,
};
pub use glow::{GlowSettings, LIGHT_BILLBOARD_RADIUS, LIGHT_BILLBOARD_SEGMENTS, MAX_GLOW_SOURCES, MAX_GLOW_TRIANGLES};
pub use plan::{FramePlan, PlanError, RenderOptions, Technique};
pub use ssao::SsaoSettings;

use crate::scene::color::Gamut;
use crate::scene::lighting::Model;
use crate::scene::stereo::Stereo;
use glam::Vec4;

/// Where a setting's value came from.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Origin {
    /// Nobody set it.
    #[default]
    Default,
    /// A scene file: its path, the line of the table, the key.
    File { path: String, line: usize, key: String },
    /// A command-line flag, as typed (`--shadows`).
    Flag(String),
    /// A viewer key (`F4`).
    Key(String),
    /// A program (tests, benches) set it directly.
    Code,
}

impl Origin {
    /// The origin of `key` within this one: a scene file's table
    /// `render.shadow_maps` gives `render.shadow_maps.pcf`; a flag or a key
    /// stays itself.
    pub fn sub(&self, key: &str) -> Origin {
        match self {
            Origin::File { path, line, key: table } => {
                Origin::File { path: path.clone(), line: *line, key: format!("{table}.{key}") }
            }
            other => other.clone(),
        }
    }
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Origin::Default => write!(f, "the default"),
            Origin::File { path, line, key } => write!(f, "{path}:{line}: {key}"),
            Origin::Flag(flag) => write!(f, "{flag}"),
            Origin::Key(key) => write!(f, "viewer key {key}"),
            Origin::Code => write!(f, "the program"),
        }
    }
}

/// A setting's value and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Sourced<T> {
    pub value: T,
    pub origin: Origin,
}

impl<T> Sourced<T> {
    fn default_value(value: T) -> Sourced<T> {
        Sourced { value, origin: Origin::Default }
    }

    /// Replace the value, recording who did.
    pub fn set(&mut self, value: T, origin: Origin) {
        *self = Sourced { value, origin };
    }

    /// Set by a program (tests, benches, built-in callers).
    pub fn code(&mut self, value: T) {
        self.set(value, Origin::Code);
    }

    fn is_default(&self) -> bool {
        self.origin == Origin::Default
    }
}

/// How shadow maps are made (scene files' `[render.shadow_maps]`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowMapSettings {
    /// Texels per side of one map (a spot light's, a cube face's, a
    /// cascade's), `MAP_SIZES`.
    pub size: u32,
    /// Depth bias of the maps' rasterisation: constant (in the depth
    /// format's smallest steps) and slope-scaled (times the depth slope).
    pub bias_constant: f32,
    pub bias_slope: f32,
    /// Percentage-closer filtering over pcf × pcf texels (odd, at most `MAX_PCF`).
    pub pcf: u32,
    /// Cascades of a directional light (`CASCADES`), and the split
    /// scheme's λ: split i of k lies at λ n (f/n)^(i/k) + (1 − λ) (n + (f − n) i/k).
    pub cascades: u32,
    pub cascade_lambda: f32,
}

impl ShadowMapSettings {
    /// Texels a side of one map.
    pub const MAP_SIZES: std::ops::RangeInclusive<u32> = 16..=4096;
    /// Taps a side of the filter (shaders/common/shadow_maps.glsl loops over them).
    pub const MAX_PCF: u32 = 9;
    /// Cascades of a directional light (`MAX_CASCADES` in shadow_maps.glsl).
    pub const CASCADES: std::ops::RangeInclusive<u32> = 1..=4;

    /// The first out-of-range value: its key under `[render.shadow_maps]`
    /// and what to write instead.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        if !Self::MAP_SIZES.contains(&self.size) {
            return Err(("size", format!("{} is out of range {:?} texels", self.size, Self::MAP_SIZES)));
        }
        let biases = [self.bias_constant, self.bias_slope];
        if !biases.iter().all(|b| b.is_finite() && *b >= 0.0) {
            return Err(("bias", "[constant, slope] must be finite and not negative".into()));
        }
        if self.pcf.is_multiple_of(2) || self.pcf > Self::MAX_PCF {
            return Err(("pcf", format!("{} must be odd, 1 to {} (taps per side)", self.pcf, Self::MAX_PCF)));
        }
        if !Self::CASCADES.contains(&self.cascades) {
            return Err(("cascades", format!("{} is out of range {:?}", self.cascades, Self::CASCADES)));
        }
        if !(0.0..=1.0).contains(&self.cascade_lambda) {
            return Err(("cascade_lambda", "must lie in [0, 1]".into()));
        }
        Ok(())
    }
}

impl Default for ShadowMapSettings {
    fn default() -> Self {
        ShadowMapSettings { size: 1024, bias_constant: 2.0, bias_slope: 2.0, pcf: 3, cascades: 3, cascade_lambda: 0.75 }
    }
}

/// Every render setting, as given: nothing here is checked yet
/// (`Settings::plan` is where that happens).
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Image size, width × height.
    pub size: Sourced<(u32, u32)>,
    /// Multiplies radiance before the tonemapping operator.
    pub exposure: Sourced<f32>,
    pub show: Sourced<Show>,
    pub shadows: Sourced<Shadows>,
    pub open_casters: Sourced<OpenCasters>,
    pub shadow_maps: Sourced<ShadowMapSettings>,
    pub shading: Sourced<Shading>,
    pub path: Sourced<RenderPath>,
    /// The software path's visibility algorithm.
    pub visibility: Sourced<Visibility>,
    /// The deferred path's source of world positions.
    pub position: Sourced<PositionSource>,
    /// One lighting model for every material instead of their own.
    pub lighting: Sourced<Option<Model>>,
    /// User clip planes (a, b, c, d), world space: a point p is kept where
    /// a p.x + b p.y + c p.z + d >= 0 (lecture section 21).
    pub clip_planes: Sourced<Vec<Vec4>>,
    /// A stereo pair around the camera instead of its one view.
    pub stereo: Sourced<Option<Stereo>>,
    /// How the display brings colours outside the sRGB gamut into it.
    pub gamut: Sourced<Gamut>,
    /// G-buffer attachments to read back (the deferred path's).
    pub aovs: Sourced<Vec<Aov>>,
    /// Whether the frame shades with a baked lightmap.
    pub lightmap: Sourced<bool>,
    /// Bump maps' Newton-step texture-coordinate correction (where their
    /// material asks for it).
    pub bump_correction: Sourced<bool>,
    /// Screen-space ambient occlusion on the deferred path (`--ssao`), and
    /// how (`[render.ssao]`).
    pub ssao: Sourced<bool>,
    pub ssao_params: Sourced<SsaoSettings>,
    /// Samples a pixel of the GPU paths' attachments (MSAA; 1: off),
    /// one of the device's counts (`DeviceInfo::msaa_counts`).
    pub msaa: Sourced<u32>,
    /// Anisotropic filtering of material textures where the device has
    /// `samplerAnisotropy` (on by default; off where it has not).
    pub anisotropy: Sourced<bool>,
    /// Also read back the linear HDR radiance (an EXR output).
    pub read_hdr: bool,
    /// Glow around emitters (lecture section 53).
    pub glow: Sourced<GlowSettings>,
    /// The ray tracer's deepest ray tree (`--ray-depth`, `[render]
    /// ray_depth`): 1 is the primary ray alone.
    pub ray_depth: Sourced<u32>,
    /// The path tracer's samples a pixel a frame (`--spp`, `[render] spp`).
    pub spp: Sourced<u32>,
    /// The Whitted tracer's photons (`--photons`, `[render] photons`):
    /// 0 is off.
    pub photons: Sourced<u32>,
    /// The photon map's search radius in metres (`--photon-radius`,
    /// `[render] photon_radius`); None: `photons::default_radius`.
    pub photon_radius: Sourced<Option<f32>>,
    /// Whether the tracers hit Bézier surfaces (the teapot's patches)
    /// directly instead of their tessellation (`--true-surfaces`,
    /// `[render] true_surfaces`; on by default; raster paths draw the
    /// tessellation either way).
    pub true_surfaces: Sourced<bool>,
}

/// The default exposure: puts the Cornell box's directly lit floor near the
/// middle of the display range.
pub const DEFAULT_EXPOSURE: f32 = 2.0;

impl Default for Settings {
    fn default() -> Self {
        Settings {
            size: Sourced::default_value((512, 512)),
            exposure: Sourced::default_value(DEFAULT_EXPOSURE),
            show: Sourced::default_value(Show::Final),
            shadows: Sourced::default_value(Shadows::None),
            open_casters: Sourced::default_value(OpenCasters::Refuse),
            shadow_maps: Sourced::default_value(ShadowMapSettings::default()),
            shading: Sourced::default_value(Shading::Phong),
            path: Sourced::default_value(RenderPath::Forward),
            visibility: Sourced::default_value(Visibility::Zbuffer),
            position: Sourced::default_value(PositionSource::Depth),
            lighting: Sourced::default_value(None),
            clip_planes: Sourced::default_value(Vec::new()),
            stereo: Sourced::default_value(None),
            gamut: Sourced::default_value(Gamut::Clip),
            aovs: Sourced::default_value(Vec::new()),
            lightmap: Sourced::default_value(false),
            bump_correction: Sourced::default_value(true),
            ssao: Sourced::default_value(false),
            ssao_params: Sourced::default_value(SsaoSettings::default()),
            msaa: Sourced::default_value(1),
            anisotropy: Sourced::default_value(true),
            read_hdr: false,
            glow: Sourced::default_value(GlowSettings::default()),
            ray_depth: Sourced::default_value(crate::raytrace::ray_tree::DEFAULT_DEPTH),
            spp: Sourced::default_value(1),
            photons: Sourced::default_value(0),
            photon_radius: Sourced::default_value(None),
            true_surfaces: Sourced::default_value(true),
        }
    }
}
