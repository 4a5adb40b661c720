//! The `umbra` command line: `render` (the default), `view`, `bake`,
//! `graph` and `info`. Flags fill the same `Settings` as scene files and
//! the viewer (each flag named as the origin of its value), over the scene
//! file's; `Settings::plan` validates them.

mod bake_command;
mod ssao_flags;
mod tracer_flags;

use anyhow::{bail, Result};
use bake_command::{BakeArgs, BakeKnobs};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::sync::Arc;
use umbra::demo::{self, ViewOptions};
use umbra::graph::{dot, FrameGraph};
use umbra::render::{output, Readbacks, Renderer};
use umbra::scene::environment::{DiffuseMethod, Radiance};
use umbra::scene::lighting::Model;
use umbra::scene::lightmap::Baked;
use umbra::scene::stereo::{Stereo, StereoOutput};
use umbra::scene::Scene;
use umbra::settings::{
    parse_choice, Aov, FramePlan, Hidden, Origin, PositionSource, RenderPath, Settings, Shading, Shadows, Show, Style,
    Visibility,
};
use umbra::software::hidden_lines;
use umbra::vk::swapchain::PresentMode;
use umbra::vk::{Context, ContextOptions};

#[derive(Parser)]
#[command(name = "umbra", version, about = "A Vulkan renderer built around an explicit frame graph")]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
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
struct Common {
    /// A built-in scene name, a scene file (.toml) or a glTF file (.gltf, .glb).
    #[arg(default_value = "cornell")]
    scene: String,
    /// Image size, WIDTHxHEIGHT [default: the scene file's, else 512x512].
    #[arg(long, value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Use the first Vulkan device whose name contains this.
    #[arg(long)]
    device: Option<String>,
    /// What to show: final (tonemapped radiance), depth, or a G-buffer
    /// attachment (albedo, normal, material, emissive, id: the deferred path's).
    #[arg(long, value_parser = parse_choice::<Show>)]
    show: Option<Show>,
    /// Shadows: none, volumes (stencil, depth fail), volumes-depth-pass or
    /// maps [default: the scene file's, else none].
    #[arg(long, value_parser = parse_choice::<Shadows>)]
    shadows: Option<Shadows>,
    /// A user clip plane a,b,c,d: keeps a x + b y + c z + d >= 0 (world
    /// space, repeatable, at most 8) [default: the scene file's].
    #[arg(long = "clip", value_parser = parse_plane, allow_hyphen_values = true)]
    clip: Vec<[f32; 4]>,
    /// Shading method: phong, gouraud or flat [default: the scene file's, else phong].
    #[arg(long, value_parser = parse_choice::<Shading>)]
    shading: Option<Shading>,
    /// Rendering path: forward, deferred (a G-buffer, then one lighting
    /// pass) or software (the lecture's CPU pipeline, no Vulkan)
    /// [default: the scene file's, else forward].
    #[arg(long, value_parser = parse_choice::<RenderPath>)]
    path: Option<RenderPath>,
    /// The software path's visibility algorithm: zbuffer, painter, bsp or
    /// scanline [default: the scene file's, else zbuffer].
    #[arg(long, value_parser = parse_choice::<Visibility>)]
    visibility: Option<Visibility>,
    /// The deferred path's world positions: depth (reconstructed) or stored
    /// [default: the scene file's, else depth].
    #[arg(long, value_parser = parse_choice::<PositionSource>)]
    position: Option<PositionSource>,
    /// One lighting model for every material: lambert, phong, blinn-phong,
    /// anisotropic-blinn-phong, hemispherical, cook-torrance or oren-nayar
    /// [default: each material's own].
    #[arg(long, value_parser = parse_choice::<Model>)]
    lighting: Option<Model>,
    /// The environment light: sky, uniform:R,G,B or an equirectangular
    /// .hdr or .exr image (a path from the working directory)
    /// [default: the scene file's, else none].
    #[arg(long, value_name = "SPEC")]
    env: Option<String>,
    /// Multiplies the environment's radiance [default: the scene file's, else 1].
    #[arg(long)]
    env_intensity: Option<f32>,
    /// Turns the environment about +y, degrees, counter-clockwise seen
    /// from above [default: the scene file's, else 0].
    #[arg(long, allow_hyphen_values = true)]
    env_rotate: Option<f32>,
    /// The environment's diffuse term: quadrature (the golden-angle
    /// irradiance cube) or polynomial (the 9-polynomial fit)
    /// [default: the scene file's, else quadrature].
    #[arg(long, value_parser = parse_diffuse)]
    env_diffuse: Option<DiffuseMethod>,
    /// Bump maps' Newton-step texture-coordinate correction: on (where a
    /// material's `bump.correction` asks for it) or off [default: on].
    #[arg(long, value_parser = parse_on_off)]
    bump_correction: Option<bool>,
    /// Glow around emissive objects and lights with glow = true (lecture
    /// section 53) [default: the scene file's [render.glow], else off].
    #[arg(long)]
    glow: bool,
    /// The glow blur's sigma in pixels, 0.5 to 16 (turns glow on)
    /// [default: the scene file's, else 4].
    #[arg(long)]
    glow_sigma: Option<f32>,
    /// The glow's intensity, 0 to 100 (turns glow on) [default: the scene file's, else 1].
    #[arg(long)]
    glow_intensity: Option<f32>,
    #[command(flatten)]
    ssao: ssao_flags::SsaoFlags,
    /// MSAA: samples a pixel of the forward and deferred paths, one of the device's
    /// counts (`umbra info`; lavapipe: 1 or 4) [default: the scene file's, else 1].
    #[arg(long, value_name = "N")]
    msaa: Option<u32>,
    /// Anisotropic texture filtering: on or off [default: the scene
    /// file's, else on where the device has samplerAnisotropy].
    #[arg(long, value_name = "on|off", value_parser = parse_on_off)]
    anisotropy: Option<bool>,
    #[command(flatten)]
    tracers: tracer_flags::TracerFlags,
}

fn flag(name: &str) -> Origin {
    Origin::Flag(name.into())
}

impl Common {
    /// `scene` on `device`, every other setting the scene's own.
    fn of(scene: &str, device: Option<String>) -> Common {
        Common { scene: scene.into(), device, ..Default::default() }
    }

    /// The flags given, over `settings`.
    fn apply(&self, s: &mut Settings) {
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
    fn apply_environment(&self, scene: &mut Scene) -> Result<()> {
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
struct RenderArgs {
    #[command(flatten)]
    common: Common,
    /// Output file: .png (tonemapped sRGB) or .exr (linear HDR radiance).
    #[arg(long, default_value = "umbra.png")]
    out: PathBuf,
    /// Exposure applied before tonemapping (PNG only) [default: the scene file's, else 2].
    #[arg(long)]
    exposure: Option<f32>,
    /// Render a stereo pair (the scene file's [camera.stereo], else a 24"
    /// monitor at 60 cm) as anaglyph or side-by-side.
    #[arg(long, value_parser = parse_choice::<StereoOutput>)]
    stereo: Option<StereoOutput>,
    /// Also write G-buffer attachments as EXRs beside the output
    /// (OUT.NAME.exr): some of albedo, normal, scratch, material, emissive,
    /// model, id, depth, position, comma-separated. Renders through the deferred path.
    #[arg(long, value_parser = parse_aovs)]
    aov: Option<AovList>,
    /// Shade with a lightmap from `umbra bake`: c/π times its irradiance in
    /// place of the ambient; the lights stay live (their contact shadows
    /// come from --shadows), except those standing for emitters (the
    /// Cornell box's), which the bake holds.
    #[arg(long)]
    lightmap: Option<PathBuf>,
    /// shaded (the renderer's image) or lines: a hidden-line drawing of the
    /// visible silhouettes, creases and boundaries (Appel's quantitative
    /// invisibility), written to a .svg or .png --out with no GPU.
    #[arg(long, default_value = "shaded", value_parser = parse_choice::<Style>)]
    style: Style,
    /// With --style lines: none (left out) or dashed [default: none].
    #[arg(long, value_parser = parse_choice::<Hidden>)]
    hidden: Option<Hidden>,
    /// With --style lines: edges between faces whose normals differ by more
    /// than this many degrees are drawn as creases [default: 30].
    #[arg(long, value_name = "DEG")]
    crease_angle: Option<f64>,
}

/// The `--aov` list.
#[derive(Clone)]
struct AovList(Vec<Aov>);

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
fn parse_on_off(s: &str) -> Result<bool, String> {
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

/// The scene and its settings: a scene file's or a glTF file's (or a
/// built-in scene with the defaults), the flags of `common` over them.
fn load_scene(common: &Common) -> Result<(Scene, Settings)> {
    let name = &common.scene;
    let path = std::path::Path::new(name);
    let (mut scene, settings) = if name.ends_with(".toml") || umbra::settings::file::is_gltf(path) || path.is_file() {
        umbra::settings::file::open(path, |s| common.apply(s))?
    } else {
        match Scene::builtin(name) {
            Some(scene) => {
                let mut settings = Settings::default();
                common.apply(&mut settings);
                (scene, settings)
            }
            None => bail!(
                "unknown scene `{name}`: give a scene file (.toml), a glTF file (.gltf, .glb) or a built-in scene ({})",
                Scene::BUILTIN.join(", ")
            ),
        }
    };
    common.apply_environment(&mut scene)?;
    Ok((scene, settings))
}

fn context(device: &Option<String>) -> Result<Arc<Context>> {
    let options = ContextOptions { device: device.clone(), ..ContextOptions::from_env() };
    Ok(Context::new(&options)?)
}

/// A lightmap file for `scene`: what the renderer shades with, and the
/// scene lit by the bake (its stand-in lights left out).
fn lightmap_for(scene: &Scene, path: &std::path::Path) -> Result<(Baked, Scene)> {
    let lightmap = umbra::radiosity::bake::read_lightmap(path)?;
    let baked = umbra::radiosity::bake::baked_input(scene, &lightmap)?;
    Ok((baked, umbra::radiosity::bake::lit_by_bake(scene.clone())))
}

/// `--style lines`: a hidden-line drawing, no Vulkan; flags that only
/// shading reads are refused.
fn render_lines(args: &RenderArgs) -> Result<()> {
    let format = hidden_lines::Format::of(&args.out)?;
    let c = &args.common;
    let shading_only = [
        ("--exposure", args.exposure.is_some()),
        ("--stereo", args.stereo.is_some()),
        ("--aov", args.aov.is_some()),
        ("--lightmap", args.lightmap.is_some()),
        ("--device", c.device.is_some()),
        ("--show", c.show.is_some()),
        ("--shadows", c.shadows.is_some()),
        ("--shading", c.shading.is_some()),
        ("--path", c.path.is_some()),
        ("--position", c.position.is_some()),
        ("--lighting", c.lighting.is_some()),
        ("--visibility", c.visibility.is_some()),
        ("--ssao, --ssao-*", c.ssao.given()),
        (
            "--env, --env-*",
            c.env.is_some() || c.env_intensity.is_some() || c.env_rotate.is_some() || c.env_diffuse.is_some(),
        ),
    ];
    if let Some((name, _)) = shading_only.iter().find(|(_, given)| *given) {
        bail!("{name} shades the image: a --style lines drawing has no shading; leave it out or use --style shaded");
    }
    let (scene, settings) = load_scene(c)?;
    let plan = settings.plan(&scene)?;
    let options = hidden_lines::Options {
        crease_angle_deg: args.crease_angle.unwrap_or(hidden_lines::Options::default().crease_angle_deg),
        clip_planes: plan.technique.clip_planes.clone(),
    };
    let size = (plan.frame.width, plan.frame.height);
    let drawing = hidden_lines::draw(&scene, size, &options)?;
    hidden_lines::write(&drawing, args.hidden.unwrap_or(Hidden::None), &args.out)?;
    let visible = drawing.visible().count();
    let written = match format {
        hidden_lines::Format::Svg => "vector SVG",
        hidden_lines::Format::Png => "PNG, Bresenham's lines",
    };
    println!("wrote {} ({}x{}, {} as lines, {written})", args.out.display(), size.0, size.1, scene.name);
    println!("segments: {} ({visible} visible); {}", drawing.segments.len(), drawing.stats);
    Ok(())
}

fn render(args: RenderArgs) -> Result<()> {
    if args.style == Style::Lines {
        return render_lines(&args);
    }
    if let Some(flag) = [("--hidden", args.hidden.is_some()), ("--crease-angle", args.crease_angle.is_some())]
        .iter()
        .find_map(|(name, given)| given.then_some(name))
    {
        bail!("{flag} needs --style lines: it is a setting of hidden-line drawings");
    }
    let kind = output::OutputKind::of(&args.out)?;
    let (mut scene, mut settings) = load_scene(&args.common)?;
    if let Some(e) = args.exposure {
        settings.exposure.set(e, flag("--exposure"));
    }
    if let Some(output) = args.stereo {
        let rig = settings.stereo.value.map_or_else(Default::default, |s| s.rig);
        settings.stereo.set(Some(Stereo { rig, output }), flag("--stereo"));
    }
    if let Some(aovs) = args.aov {
        settings.aovs.set(aovs.0, flag("--aov"));
    }
    settings.lightmap.set(args.lightmap.is_some(), flag("--lightmap"));
    settings.read_hdr = kind == output::OutputKind::Exr;
    let plan = settings.plan(&scene)?;
    if let Some(visibility) = plan.software {
        return render_software(&scene, &plan, visibility, &args.out);
    }
    let ctx = context(&args.common.device)?;
    let baked = match &args.lightmap {
        Some(path) => {
            let (baked, lit) = lightmap_for(&scene, path)?;
            scene = lit;
            Some(baked)
        }
        None => None,
    };
    let options = plan.frame;
    let mut renderer = Renderer::new(&ctx, scene, &plan.technique, baked.as_ref())?;
    let (frame, aov_images) = match plan.stereo {
        Some(stereo) => (umbra::render::stereo::render(&mut renderer, &options, &stereo)?, Vec::new()),
        None if plan.aovs.is_empty() => (renderer.render(&options)?, Vec::new()),
        None => renderer.render_with_aovs(&options, &plan.aovs)?,
    };
    output::write(&frame, &args.out)?;
    for image in &aov_images {
        let path = output::aov_path(&args.out, image.aov);
        output::write_aov(image, &path)?;
        println!("wrote {}", path.display());
    }
    let (w, h) = (frame.width, frame.height);
    println!("wrote {} ({w}x{h}, {} on {})", args.out.display(), renderer.scene.name, ctx.info.name);
    println!("{}", frame.timings);
    if renderer.scene.environment.is_some() {
        println!("environment precompute (once per scene):\n{}", renderer.environment().precomputed.timings);
    }
    let c = frame.counts;
    println!(
        "objects: {} drawn in {} instanced draws per pass, {} culled (view frustum: {} subtrees culled whole, {} bounds tested)",
        c.drawn, c.draw_calls, c.culled, c.culled_subtrees, c.bound_tests
    );
    println!(
        "transient memory: {} blocks for {} transients (aliased where lifetimes do not overlap)",
        frame.timings.memory_blocks, frame.timings.transients
    );
    Ok(())
}

/// `render` on the software path: no Vulkan context.
fn render_software(scene: &Scene, plan: &FramePlan, visibility: Visibility, out: &std::path::Path) -> Result<()> {
    let software = umbra::software::Software::new(scene, &plan.technique);
    let frame = software.render(&plan.frame, visibility);
    let hdr = plan.frame.read_hdr.then(|| frame.hdr());
    output::write_pixels((plan.frame.width, plan.frame.height), &frame.ldr, hdr.as_deref(), out)?;
    let (w, h) = (plan.frame.width, plan.frame.height);
    println!("wrote {} ({w}x{h}, {} on the software path, {})", out.display(), scene.name, visibility.name());
    println!("{}", frame.timings);
    let r = frame.report;
    println!(
        "pieces drawn: {} (painter's splits: {}, of them for cyclic overlaps: {}; BSP nodes: {})",
        r.pieces, r.splits, r.cyclic_splits, r.bsp_nodes
    );
    Ok(())
}

fn graph(common: Common, dot_path: PathBuf) -> Result<()> {
    let (scene, settings) = load_scene(&common)?;
    let plan = settings.plan(&scene)?;
    let ctx = context(&common.device)?;
    let renderer = Renderer::new(&ctx, scene, &plan.technique, None)?;
    let (ldr, _) = renderer.readbacks(&plan.frame)?;
    let mut g = FrameGraph::new();
    renderer.declare(&mut g, &plan.frame, &Readbacks { ldr: &ldr, hdr: None });
    let compiled = g.compile_for(&ctx)?;
    let text = dot::to_dot(&g.resources, &g.passes, &compiled);
    umbra::files::write_atomically(&dot_path, |tmp| std::fs::write(tmp, &text).map_err(|e| e.to_string()))?;
    println!("wrote {} ({} passes, {} culled)", dot_path.display(), compiled.order.len(), compiled.culled.len());
    Ok(())
}

/// What `umbra view` was asked.
struct ViewArgs {
    common: Common,
    exposure: Option<f32>,
    present_mode: PresentMode,
    frames: Option<u64>,
    script: bool,
    lightmap: Option<PathBuf>,
    bake: Option<BakeKnobs>,
    watch: Option<Option<PathBuf>>,
    screenshots: Option<u64>,
}

fn view(args: ViewArgs) -> Result<()> {
    let (scene, mut settings) = load_scene(&args.common)?;
    if let Some(e) = args.exposure {
        settings.exposure.set(e, flag("--exposure"));
    }
    let lightmap = match &args.lightmap {
        Some(path) => {
            settings.lightmap.set(true, flag("--lightmap"));
            Some(lightmap_for(&scene, path)?)
        }
        None => None,
    };
    settings.plan(&scene)?;
    let options = ViewOptions {
        settings,
        present_mode: args.present_mode,
        frames: args.frames,
        script: args.script,
        device: args.common.device,
        validation: ContextOptions::from_env().validation,
        lightmap,
        bake: args.bake.map(|knobs| knobs.options(&scene)),
        watch: args.watch.map(|dir| dir.unwrap_or_else(umbra::vk::hot_reload::source_root)),
        screenshot_every: args.screenshots,
    };
    let report = demo::run(scene, options)?;
    println!(
        "frames: {}, swapchain (re)creations: {}, minimised frames skipped: {}",
        report.frames, report.swapchain_recreations, report.skipped_minimised
    );
    println!("{}", report.frame_stats);
    if let (Some(a), Some(b)) = (report.rss_start_kib, report.rss_end_kib) {
        let half = report.rss_half_kib.map(|h| format!("{h} KiB half-way, ")).unwrap_or_default();
        println!("resident memory: {a} KiB after the first frame, {half}{b} KiB at exit");
    }
    Ok(())
}

fn info() -> Result<()> {
    let devices = umbra::vk::context::list_devices()?;
    for d in &devices {
        println!(
            "{} ({:?}, Vulkan {}.{}.{})",
            d.name,
            d.kind,
            ash::vk::api_version_major(d.api_version),
            ash::vk::api_version_minor(d.api_version),
            ash::vk::api_version_patch(d.api_version)
        );
    }
    let ctx = Context::new(&ContextOptions::from_env())?;
    println!("umbra uses: {}", ctx.info.name);
    let counts: Vec<String> = ctx.info.msaa_counts.iter().map(u32::to_string).collect();
    let anisotropy = ctx.info.max_anisotropy.map_or("none".into(), |a| format!("up to {a}"));
    println!("MSAA counts (--msaa): {}; anisotropic filtering: {anisotropy}", counts.join(", "));
    Ok(())
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        None => render(RenderArgs {
            common: Common::of("cornell", None),
            out: PathBuf::from("umbra.png"),
            exposure: None,
            stereo: None,
            aov: None,
            lightmap: None,
            style: Style::Shaded,
            hidden: None,
            crease_angle: None,
        }),
        Some(Command::Bake(args)) => bake_command::bake(args),
        Some(Command::Render(args)) => render(args),
        Some(Command::View {
            common,
            exposure,
            present,
            frames,
            script,
            lightmap,
            bake,
            knobs,
            watch,
            screenshots,
        }) => {
            let bake = bake.then_some(knobs);
            view(ViewArgs {
                common,
                exposure,
                present_mode: present,
                frames,
                script,
                lightmap,
                bake,
                watch,
                screenshots,
            })
        }
        Some(Command::Graph { common, dot }) => graph(common, dot),
        Some(Command::Info) => info(),
    };
    if let Err(e) = result {
        eprintln!("umbra: error: {e:#}");
        std::process::exit(1);
    }
}
