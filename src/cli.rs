//! The command line's arguments (clap): the subcommands, the flags every
//! command shares (`Common`, turned into `Settings` with each flag named as
//! its value's origin), and their value parsers. `main.rs` runs them.
//!
//! Oracle: tests/cli.rs (each flag reaches its setting; bad values are
//! refused naming the flag).

use crate::bake_command::{BakeArgs, BakeKnobs};
use crate::{ssao_flags, tracer_flags};
use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use umbra::scene::environment::{DiffuseMethod, Radiance};
use umbra::scene::lighting::Model;
use umbra::scene::stereo::StereoOutput;
use umbra::scene::Scene;
use umbra::settings::{
    parse_choice, Aov, Hidden, Origin, PositionSource, RenderPath, Settings, Shading, Shadows, Show, Style, Visibility,
};
use umbra::vk::swapchain::PresentMode;

#[derive(Parser)]
#[command(name = "umbra", version, about = "A Vulkan renderer built around an explicit frame graph")]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Render a scene to an image (the default command).
    Render(RenderArgs),
    /// Open a window and render the scene live (keys: see the README).
    View {
        #[command(flatten)]
        common: Common,
        /// Exposure applied before tonemapping [default: the scene file's, else 2].
        #[arg(long)]
        exposure: Option<f32>,
        /// Swapchain present mode: fifo, mailbox or immediate (falls back to fifo).
        #[arg(long, default_value = "fifo", value_parser = parse_present)]
        present: PresentMode,
        /// Exit after this many frames.
        #[arg(long)]
        frames: Option<u64>,
        /// Press every setting key and resize the window while running (tests, soak runs).
        #[arg(long)]
        script: bool,
        /// A lightmap from `umbra bake` that a key switches on and off (on at the start).
        #[arg(long, conflicts_with = "bake")]
        lightmap: Option<PathBuf>,
        /// Watch a shaders/ tree (default: the repository's) and hot-reload
        /// an edited shader: compiled again as build.rs does, its pipelines
        /// rebuilt; an error is printed and the old pipelines stay.
        #[arg(long, value_name = "DIR", num_args = 0..=1)]
        watch: Option<Option<PathBuf>>,
        /// Write a screenshot (PNG and EXR) every N frames.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
        screenshots: Option<u64>,
        /// Bake the scene's radiosity beside the viewer (with `umbra bake`'s
        /// options) and shade with its lightmap as the solve refines it.
        #[arg(long)]
        bake: bool,
        #[command(flatten, next_help_heading = "With --bake")]
        knobs: BakeKnobs,
    },
    /// Bake a scene's diffuse global illumination into an irradiance
    /// lightmap (the lecture's radiosity method), printing its table.
    Bake(BakeArgs),
    /// Write the compiled frame graph of a scene as Graphviz DOT.
    Graph {
        #[command(flatten)]
        common: Common,
        /// Where to write the DOT file.
        #[arg(long)]
        dot: PathBuf,
    },
    /// List the Vulkan devices and say which umbra would use.
    Info,
}

#[derive(Args, Clone, Default)]
pub(crate) struct Common {
    /// A built-in scene name, a scene file (.toml) or a glTF file (.gltf, .glb).
    #[arg(default_value = "cornell")]
    pub(crate) scene: String,
    /// Image size, WIDTHxHEIGHT [default: the scene file's, else 512x512].
    #[arg(long, value_parser = parse_size)]
    pub(crate) size: Option<(u32, u32)>,
    /// Use the first Vulkan device whose name contains this.
    #[arg(long)]
    pub(crate) device: Option<String>,
    /// What to show: final (tonemapped radiance), depth, or a G-buffer
    /// attachment (albedo, normal, material, emissive, id: the deferred path's).
    #[arg(long, value_parser = parse_choice::<Show>)]
    pub(crate) show: Option<Show>,
    /// Shadows: none, volumes (stencil, depth fail), volumes-depth-pass or
    /// maps [default: the scene file's, else none].
    #[arg(long, value_parser = parse_choice::<Shadows>)]
    pub(crate) shadows: Option<Shadows>,
    /// A user clip plane a,b,c,d: keeps a x + b y + c z + d >= 0 (world
    /// space, repeatable, at most 8) [default: the scene file's].
    #[arg(long = "clip", value_parser = parse_plane, allow_hyphen_values = true)]
    pub(crate) clip: Vec<[f32; 4]>,
    /// Shading method: phong, gouraud or flat [default: the scene file's, else phong].
    #[arg(long, value_parser = parse_choice::<Shading>)]
    pub(crate) shading: Option<Shading>,
    /// Rendering path: forward, deferred (a G-buffer, then one lighting
    /// pass), software (the lecture's CPU pipeline, no Vulkan), raytrace
    /// (Whitted, in compute) or pathtrace (progressive, in compute)
    /// [default: the scene file's, else forward].
    #[arg(long, value_parser = parse_choice::<RenderPath>)]
    pub(crate) path: Option<RenderPath>,
    /// The software path's visibility algorithm: zbuffer, painter, bsp or
    /// scanline [default: the scene file's, else zbuffer].
    #[arg(long, value_parser = parse_choice::<Visibility>)]
    pub(crate) visibility: Option<Visibility>,
    /// The deferred path's world positions: depth (reconstructed) or stored
    /// [default: the scene file's, else depth].
    #[arg(long, value_parser = parse_choice::<PositionSource>)]
    pub(crate) position: Option<PositionSource>,
    /// One lighting model for every material: lambert, phong, blinn-phong,
    /// anisotropic-blinn-phong, hemispherical, cook-torrance or oren-nayar
    /// [default: each material's own].
    #[arg(long, value_parser = parse_choice::<Model>)]
    pub(crate) lighting: Option<Model>,
    /// The environment light: sky, uniform:R,G,B or an equirectangular
    /// .hdr or .exr image (a path from the working directory)
    /// [default: the scene file's, else none].
    #[arg(long, value_name = "SPEC")]
    pub(crate) env: Option<String>,
    /// Multiplies the environment's radiance [default: the scene file's, else 1].
    #[arg(long)]
    pub(crate) env_intensity: Option<f32>,
    /// Turns the environment about +y, degrees, counter-clockwise seen
    /// from above [default: the scene file's, else 0].
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) env_rotate: Option<f32>,
    /// The environment's diffuse term: quadrature (the golden-angle
    /// irradiance cube) or polynomial (the 9-polynomial fit)
    /// [default: the scene file's, else quadrature].
    #[arg(long, value_parser = parse_diffuse)]
    pub(crate) env_diffuse: Option<DiffuseMethod>,
    /// Bump maps' Newton-step texture-coordinate correction: on (where a
    /// material's `bump.correction` asks for it) or off [default: on].
    #[arg(long, value_parser = parse_on_off)]
    pub(crate) bump_correction: Option<bool>,
    /// Glow around emissive objects and lights with glow = true (lecture
    /// section 53) [default: the scene file's [render.glow], else off].
    #[arg(long)]
    pub(crate) glow: bool,
    /// The glow blur's sigma in pixels, 0.5 to 16 (turns glow on)
    /// [default: the scene file's, else 4].
    #[arg(long)]
    pub(crate) glow_sigma: Option<f32>,
    /// The glow's intensity, 0 to 100 (turns glow on) [default: the scene file's, else 1].
    #[arg(long)]
    pub(crate) glow_intensity: Option<f32>,
    #[command(flatten)]
    pub(crate) ssao: ssao_flags::SsaoFlags,
    /// MSAA: samples a pixel of the forward and deferred paths, one of the device's
    /// counts (`umbra info`; lavapipe: 1 or 4) [default: the scene file's, else 1].
    #[arg(long, value_name = "N")]
    pub(crate) msaa: Option<u32>,
    /// Anisotropic texture filtering: on or off [default: the scene
    /// file's, else on where the device has samplerAnisotropy].
    #[arg(long, value_name = "on|off", value_parser = parse_on_off)]
    pub(crate) anisotropy: Option<bool>,
    #[command(flatten)]
    pub(crate) tracers: tracer_flags::TracerFlags,
}

pub(crate) fn flag(name: &str) -> Origin {
    Origin::Flag(name.into())
}

impl Common {
    /// `scene` on `device`, every other setting the scene's own.
    pub(crate) fn of(scene: &str, device: Option<String>) -> Common {
        Common { scene: scene.into(), device, ..Default::default() }
    }

    /// The flags given, over `settings`.
    pub(crate) fn apply(&self, s: &mut Settings) {
        if let Some(v) = self.size {
            s.size.set(v, flag("--size"));
        }
        if let Some(v) = self.show {
            s.show.set(v, flag("--show"));
        }
        if let Some(v) = self.shadows {
            s.shadows.set(v, flag("--shadows"));
        }
        if let Some(v) = self.shading {
            s.shading.set(v, flag("--shading"));
        }
        if let Some(v) = self.path {
            s.path.set(v, flag("--path"));
        }
        if let Some(v) = self.visibility {
            s.visibility.set(v, flag("--visibility"));
        }
        if let Some(v) = self.position {
            s.position.set(v, flag("--position"));
        }
        if let Some(v) = self.lighting {
            s.lighting.set(Some(v), flag("--lighting"));
        }
        self.ssao.apply(s);
        if let Some(v) = self.msaa {
            s.msaa.set(v, flag("--msaa"));
        }
        if let Some(v) = self.anisotropy {
            s.anisotropy.set(v, flag("--anisotropy"));
        }
        self.tracers.apply(s);
        if !self.clip.is_empty() {
            s.clip_planes.set(self.clip.iter().map(|p| glam::Vec4::from_array(*p)).collect(), flag("--clip"));
        }
        if let Some(v) = self.bump_correction {
            s.bump_correction.set(v, flag("--bump-correction"));
        }
        let glow_flags =
            [("--glow-sigma", self.glow_sigma.is_some()), ("--glow-intensity", self.glow_intensity.is_some())];
        if let Some((name, _)) = glow_flags.into_iter().find(|g| g.1).or(self.glow.then_some(("--glow", true))) {
            let mut glow = s.glow.value;
            glow.on = true;
            glow.sigma = self.glow_sigma.unwrap_or(glow.sigma);
            glow.intensity = self.glow_intensity.unwrap_or(glow.intensity);
            s.glow.set(glow, flag(name));
        }
    }

    /// The `--env*` flags over the scene's environment (each replacing
    /// the file's value; any of them without one starts from the sky).
    pub(crate) fn apply_environment(&self, scene: &mut Scene) -> Result<()> {
        let given = self.env.is_some()
            || self.env_intensity.is_some()
            || self.env_rotate.is_some()
            || self.env_diffuse.is_some();
        if !given {
            return Ok(());
        }
        let mut env = scene.environment.take().unwrap_or_default();
        if let Some(spec) = &self.env {
            env.radiance = Radiance::parse(spec, std::path::Path::new(""))?;
        }
        if let Some(v) = self.env_intensity {
            if !(v.is_finite() && v >= 0.0) {
                bail!("--env-intensity {v}: must be a finite, non-negative number");
            }
            env.intensity = v;
        }
        if let Some(v) = self.env_rotate {
            if !v.is_finite() {
                bail!("--env-rotate {v}: must be a finite number of degrees");
            }
            env.rotation_deg = v;
        }
        if let Some(v) = self.env_diffuse {
            env.diffuse = v;
        }
        scene.environment = Some(env);
        Ok(())
    }
}

#[derive(Args, Clone)]
pub(crate) struct RenderArgs {
    #[command(flatten)]
    pub(crate) common: Common,
    /// Output file: .png (tonemapped sRGB) or .exr (linear HDR radiance).
    #[arg(long, default_value = "umbra.png")]
    pub(crate) out: PathBuf,
    /// Exposure applied before tonemapping (PNG only) [default: the scene file's, else 2].
    #[arg(long)]
    pub(crate) exposure: Option<f32>,
    /// Render a stereo pair (the scene file's [camera.stereo], else a 24"
    /// monitor at 60 cm) as anaglyph or side-by-side.
    #[arg(long, value_parser = parse_choice::<StereoOutput>)]
    pub(crate) stereo: Option<StereoOutput>,
    /// Also write G-buffer attachments as EXRs beside the output
    /// (OUT.NAME.exr): some of albedo, normal, scratch, material, emissive,
    /// model, id, depth, position, comma-separated. Renders through the deferred path.
    #[arg(long, value_parser = parse_aovs)]
    pub(crate) aov: Option<AovList>,
    /// Shade with a lightmap from `umbra bake`: c/π times its irradiance in
    /// place of the ambient; the lights stay live (their contact shadows
    /// come from --shadows), except those standing for emitters (the
    /// Cornell box's), which the bake holds.
    #[arg(long)]
    pub(crate) lightmap: Option<PathBuf>,
    /// shaded (the renderer's image) or lines: a hidden-line drawing of the
    /// visible silhouettes, creases and boundaries (Appel's quantitative
    /// invisibility), written to a .svg or .png --out with no GPU.
    #[arg(long, default_value = "shaded", value_parser = parse_choice::<Style>)]
    pub(crate) style: Style,
    /// With --style lines: none (left out) or dashed [default: none].
    #[arg(long, value_parser = parse_choice::<Hidden>)]
    pub(crate) hidden: Option<Hidden>,
    /// With --style lines: edges between faces whose normals differ by more
    /// than this many degrees are drawn as creases [default: 30].
    #[arg(long, value_name = "DEG")]
    pub(crate) crease_angle: Option<f64>,
}

/// The `--aov` list.
#[derive(Clone)]
pub(crate) struct AovList(pub(crate) Vec<Aov>);

fn parse_aovs(s: &str) -> Result<AovList, String> {
    Aov::parse_list(s).map(AovList)
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("`{s}` is not a size: write WIDTHxHEIGHT, e.g. 512x512");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if w == 0 || h == 0 {
        return Err(format!("`{s}`: width and height must be at least 1"));
    }
    Ok((w, h))
}

fn parse_diffuse(s: &str) -> Result<DiffuseMethod, String> {
    DiffuseMethod::parse(s).ok_or_else(|| format!("`{s}` is not one of: {}", DiffuseMethod::NAMES))
}

/// `on` or `off` (the flags that take either).
pub(crate) fn parse_on_off(s: &str) -> Result<bool, String> {
    match s {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(format!("`{s}` is not one of: on, off")),
    }
}

fn parse_present(s: &str) -> Result<PresentMode, String> {
    match s {
        "fifo" => Ok(PresentMode::Fifo),
        "mailbox" => Ok(PresentMode::Mailbox),
        "immediate" => Ok(PresentMode::Immediate),
        _ => Err(format!("`{s}` is not a present mode: use fifo, mailbox or immediate")),
    }
}

fn parse_plane(s: &str) -> Result<[f32; 4], String> {
    let numbers: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{s}` is not a plane a,b,c,d: {e}"))?;
    numbers.try_into().map_err(|_| format!("`{s}` is not a plane: give four numbers a,b,c,d"))
}

/// What `umbra view` was asked.
pub(crate) struct ViewArgs {
    pub(crate) common: Common,
    pub(crate) exposure: Option<f32>,
    pub(crate) present_mode: PresentMode,
    pub(crate) frames: Option<u64>,
    pub(crate) script: bool,
    pub(crate) lightmap: Option<PathBuf>,
    pub(crate) bake: Option<BakeKnobs>,
    pub(crate) watch: Option<Option<PathBuf>>,
    pub(crate) screenshots: Option<u64>,
}
