//! The `umbra` command line: `render` (the default), `view`, `graph` and `info`.

use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::sync::Arc;
use umbra::demo::{self, ViewOptions};
use umbra::graph::{dot, FrameGraph};
use umbra::radiosity::bake::BakeOptions;
use umbra::render::aov::Aov;
use umbra::render::{output, Readbacks, RenderOptions, Renderer, Show, DEFAULT_EXPOSURE};
use umbra::scene::lighting::Model;
use umbra::scene::stereo::{Stereo, StereoOutput};
use umbra::scene::{PositionSource, RenderPath, Scene, Shading, Shadows};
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

#[derive(Args, Clone)]
struct Common {
    /// A built-in scene name or a scene file (.toml).
    #[arg(default_value = "cornell")]
    scene: String,
    /// Image size, WIDTHxHEIGHT [default: the scene file's, else 512x512].
    #[arg(long, value_parser = parse_size)]
    size: Option<(u32, u32)>,
    /// Use the first Vulkan device whose name contains this.
    #[arg(long)]
    device: Option<String>,
    /// What to show: final (tonemapped radiance) or depth.
    #[arg(long, default_value = "final", value_parser = parse_show)]
    show: Show,
    /// Shadows: none, volumes (stencil, depth fail), volumes-depth-pass or
    /// maps [default: the scene file's, else none].
    #[arg(long, value_parser = parse_shadows)]
    shadows: Option<Shadows>,
    /// A user clip plane a,b,c,d: keeps a x + b y + c z + d >= 0 (world
    /// space, repeatable, at most 8) [default: the scene file's].
    #[arg(long = "clip", value_parser = parse_plane, allow_hyphen_values = true)]
    clip: Vec<[f32; 4]>,
    /// Shading method: phong, gouraud or flat [default: the scene file's, else phong].
    #[arg(long, value_parser = parse_shading)]
    shading: Option<Shading>,
    /// Rendering path: forward or deferred (a G-buffer, then one lighting
    /// pass) [default: the scene file's, else forward].
    #[arg(long, value_parser = parse_path)]
    path: Option<RenderPath>,
    /// The deferred path's world positions: depth (reconstructed) or stored
    /// [default: the scene file's, else depth].
    #[arg(long, value_parser = parse_position)]
    position: Option<PositionSource>,
    /// One lighting model for every material: lambert, phong, blinn-phong,
    /// anisotropic-blinn-phong, hemispherical, cook-torrance or oren-nayar
    /// [default: each material's own].
    #[arg(long, value_parser = parse_model)]
    lighting: Option<Model>,
}

fn parse_path(s: &str) -> Result<RenderPath, String> {
    RenderPath::parse(s).ok_or_else(|| format!("`{s}` is not a rendering path: use forward or deferred"))
}

fn parse_position(s: &str) -> Result<PositionSource, String> {
    PositionSource::parse(s).ok_or_else(|| format!("`{s}` is not a position source: use depth or stored"))
}

fn parse_model(s: &str) -> Result<Model, String> {
    Model::parse(s).ok_or_else(|| format!("`{s}` is not a lighting model: use one of {}", Model::names()))
}

impl Common {
    /// `scene` on `device`, every other setting the scene's own.
    fn of(scene: &str, device: Option<String>) -> Common {
        Common {
            scene: scene.into(),
            size: None,
            device,
            show: Show::Final,
            shadows: None,
            clip: Vec::new(),
            shading: None,
            path: None,
            position: None,
            lighting: None,
        }
    }
}

fn parse_shading(s: &str) -> Result<Shading, String> {
    Shading::parse(s).ok_or_else(|| format!("`{s}` is not a shading method: use phong, gouraud or flat"))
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
    #[arg(long, value_parser = parse_stereo)]
    stereo: Option<StereoOutput>,
    /// Also write G-buffer attachments as EXRs beside the output
    /// (OUT.NAME.exr): some of albedo, normal, scratch, material, emissive,
    /// model, id, depth, position, comma-separated. Renders through the deferred path.
    #[arg(long, value_parser = parse_aovs)]
    aov: Option<AovList>,
    /// Shade with a lightmap from `umbra bake` (its emission and direct
    /// lights are then the bake's).
    #[arg(long)]
    lightmap: Option<PathBuf>,
}

#[derive(Args, Clone)]
struct BakeArgs {
    /// A built-in scene name or a scene file (.toml).
    #[arg(default_value = "cornell")]
    scene: String,
    /// Metres per lightmap texel (each used texel is an element) [default: 0.02].
    #[arg(long, conflicts_with = "elements")]
    texel: Option<f64>,
    /// Instead of --texel: about this many elements.
    #[arg(long)]
    elements: Option<usize>,
    /// Macroelement cells, texels a side.
    #[arg(long = "macro", default_value_t = BakeOptions::default().macro_size)]
    macro_size: u32,
    /// Hemicube pixels a side (even, at most 36).
    #[arg(long, default_value_t = BakeOptions::default().resolution)]
    hemicube: u32,
    /// Elements per hemicube block.
    #[arg(long, default_value_t = BakeOptions::default().block)]
    block: usize,
    /// Steps of the solve, K.
    #[arg(long, default_value_t = BakeOptions::default().iterations)]
    iterations: usize,
    /// The lightmap to write (RGBA f32 EXR, with FILE.bake beside it).
    #[arg(long, default_value = "lightmap.exr")]
    lightmap: PathBuf,
    /// Use the first Vulkan device whose name contains this.
    #[arg(long)]
    device: Option<String>,
}

/// The `--aov` list.
#[derive(Clone)]
struct AovList(Vec<Aov>);

fn parse_aovs(s: &str) -> Result<AovList, String> {
    Aov::parse_list(s).map(AovList)
}

fn parse_stereo(s: &str) -> Result<StereoOutput, String> {
    StereoOutput::parse(s).ok_or_else(|| format!("`{s}` is not a stereo output: use anaglyph or side-by-side"))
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

fn parse_show(s: &str) -> Result<Show, String> {
    Show::parse(s).ok_or_else(|| {
        let names: Vec<_> = Show::ALL.iter().map(|v| v.name()).collect();
        format!("`{s}` is not a view: use one of {}", names.join(", "))
    })
}

fn parse_present(s: &str) -> Result<PresentMode, String> {
    match s {
        "fifo" => Ok(PresentMode::Fifo),
        "mailbox" => Ok(PresentMode::Mailbox),
        "immediate" => Ok(PresentMode::Immediate),
        _ => Err(format!("`{s}` is not a present mode: use fifo, mailbox or immediate")),
    }
}

/// A loaded scene with the size and exposure to render it at: the command
/// line's, else the scene file's, else the defaults.
struct Loaded {
    scene: Scene,
    size: (u32, u32),
    exposure: f32,
}

fn parse_plane(s: &str) -> Result<[f32; 4], String> {
    let numbers: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{s}` is not a plane a,b,c,d: {e}"))?;
    numbers.try_into().map_err(|_| format!("`{s}` is not a plane: give four numbers a,b,c,d"))
}

fn parse_shadows(s: &str) -> Result<Shadows, String> {
    Shadows::parse(s).ok_or_else(|| {
        let names: Vec<_> = Shadows::ALL.iter().map(|v| v.name()).collect();
        format!("`{s}` is not a shadow technique: use one of {}", names.join(", "))
    })
}

fn load_scene(common: &Common, exposure: Option<f32>) -> Result<Loaded> {
    let name = &common.scene;
    let (mut scene, settings) = if name.ends_with(".toml") || std::path::Path::new(name).is_file() {
        umbra::scene::file::load(std::path::Path::new(name))?
    } else {
        match Scene::builtin(name) {
            Some(s) => (s, Default::default()),
            None => bail!(
                "unknown scene `{name}`: give a scene file (.toml) or a built-in scene ({})",
                Scene::BUILTIN.join(", ")
            ),
        }
    };
    scene.shadows = common.shadows.unwrap_or(scene.shadows);
    scene.shading = common.shading.unwrap_or(scene.shading);
    scene.path = common.path.unwrap_or(scene.path);
    scene.position = common.position.unwrap_or(scene.position);
    if let Some(model) = common.lighting {
        scene.override_lighting(model);
    }
    if !common.clip.is_empty() {
        scene.clip_planes = umbra::scene::clip_planes(&common.clip).map_err(|m| anyhow::anyhow!("--clip: {m}"))?;
    }
    Ok(Loaded {
        scene,
        size: common.size.or(settings.size).unwrap_or((512, 512)),
        exposure: exposure.or(settings.exposure).unwrap_or(DEFAULT_EXPOSURE),
    })
}

fn context(device: &Option<String>) -> Result<Arc<Context>> {
    let options = ContextOptions { device: device.clone(), ..ContextOptions::from_env() };
    Ok(Context::new(&options)?)
}

fn render(args: RenderArgs) -> Result<()> {
    let kind = output::OutputKind::of(&args.out)?;
    let Loaded { mut scene, size: (width, height), exposure } = load_scene(&args.common, args.exposure)?;
    if let Some(output) = args.stereo {
        let rig = scene.stereo.map_or_else(Default::default, |s| s.rig);
        scene.stereo = Some(Stereo { rig, output });
    }
    if scene.stereo.is_some() && scene.camera.orthographic.is_some() {
        bail!("a stereo pair is two perspective views: the scene's camera is orthographic");
    }
    if scene.stereo.is_some() && scene.gamut == umbra::scene::color::Gamut::Desaturate {
        bail!("a stereo pair is rendered one view at a time, and the lecture's desaturation takes one factor for the whole picture: use gamut = \"clip\" with stereo");
    }
    let aovs = args.aov.map(|a| a.0).unwrap_or_default();
    if !aovs.is_empty() {
        if scene.stereo.is_some() {
            bail!("--aov writes one view's G-buffer: render the stereo pair without it");
        }
        scene.path = RenderPath::Deferred;
    }
    let ctx = context(&args.common.device)?;
    let options =
        RenderOptions { width, height, exposure, show: args.common.show, read_hdr: kind == output::OutputKind::Exr };
    let baked = match &args.lightmap {
        Some(path) => {
            let lightmap = umbra::radiosity::bake::read_lightmap(path)?;
            let baked = umbra::radiosity::bake::baked_input(&scene, &lightmap)?;
            scene = umbra::radiosity::bake::lit_by_bake(scene);
            Some(baked)
        }
        None => None,
    };
    let mut renderer = Renderer::with_lightmap(&ctx, scene, baked.as_ref())?;
    let (frame, aov_images) = match renderer.scene.stereo {
        Some(stereo) => (umbra::render::stereo::render(&mut renderer, &options, &stereo)?, Vec::new()),
        None if aovs.is_empty() => (renderer.render(&options)?, Vec::new()),
        None => renderer.render_with_aovs(&options, &aovs)?,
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

fn bake(args: BakeArgs) -> Result<()> {
    use umbra::radiosity::bake;
    let Loaded { scene, .. } = load_scene(&Common::of(&args.scene, args.device.clone()), None)?;
    let texel = match (args.texel, args.elements) {
        (Some(t), _) => t,
        (None, Some(n)) => bake::texel_for(&scene, n),
        (None, None) => BakeOptions::default().texel,
    };
    let options = BakeOptions {
        texel,
        macro_size: args.macro_size,
        resolution: args.hemicube,
        block: args.block,
        iterations: args.iterations,
    };
    let ctx = context(&args.device)?;
    // A bar per stage on a terminal, with its time so far and what is
    // left at that pace; quiet when stderr is not one.
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let mut started = (String::new(), std::time::Instant::now());
    let mut progress = |stage: &str, fraction: f64| {
        if !terminal {
            return;
        }
        if started.0 != stage {
            started = (stage.to_string(), std::time::Instant::now());
        }
        let elapsed = started.1.elapsed().as_secs_f64();
        let left = if fraction > 0.0 { format!("{:.1}", elapsed * (1.0 - fraction) / fraction) } else { "?".into() };
        let bar: String = (0..30).map(|k| if (k as f64) < 30.0 * fraction { '#' } else { '.' }).collect();
        eprint!("\r{stage:<20} [{bar}] {:>5.1}%  {elapsed:>6.1} s, {left:>6} s left ", 100.0 * fraction);
        if fraction >= 1.0 {
            eprintln!();
        }
    };
    let b = bake::bake(&ctx, &scene, &options, &mut progress)?;
    bake::write_lightmap(&b.lightmap, &args.lightmap)?;
    let (n, m) = (b.elements.elements.len(), b.elements.macroelements);
    let nnz = b.nonzeros;
    println!(
        "wrote {} ({}x{} texels, {} on {})",
        args.lightmap.display(),
        b.atlas.width,
        b.atlas.height,
        scene.name,
        ctx.info.name
    );
    println!(
        "| n | m | w × h | nonzeros of G | density | t_prep s | t_G s | t_draw s | t_solve s | L_e s | iterations s | texture s | residual |"
    );
    println!("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |");
    let t = b.times;
    println!(
        "| {n} | {m} | {}×{} | {nnz} | {:.2}% | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {:.2} | {:.3} | {:.1e} after {} |",
        b.atlas.width,
        b.atlas.height,
        100.0 * nnz as f64 / (n as f64 * m as f64),
        t.prep,
        t.g,
        t.draw,
        t.solve,
        t.emission,
        t.iterations,
        t.texture,
        b.solution.residuals.last().copied().unwrap_or(0.0),
        options.iterations
    );
    Ok(())
}

fn graph(common: Common, dot_path: PathBuf) -> Result<()> {
    let Loaded { scene, size: (width, height), exposure } = load_scene(&common, None)?;
    let ctx = context(&common.device)?;
    let options = RenderOptions { width, height, exposure, show: common.show, read_hdr: false };
    let renderer = Renderer::new(&ctx, scene)?;
    let (ldr, _) = renderer.readbacks(&options)?;
    let mut g = FrameGraph::new();
    renderer.declare(&mut g, &options, &Readbacks { ldr: &ldr, hdr: None });
    let compiled = g.compile_for(&ctx)?;
    let text = dot::to_dot(&g.resources, &g.passes, &compiled);
    output::write_atomically(&dot_path, |tmp| std::fs::write(tmp, &text).map_err(|e| e.to_string()))?;
    println!("wrote {} ({} passes, {} culled)", dot_path.display(), compiled.order.len(), compiled.culled.len());
    Ok(())
}

fn view(
    common: Common,
    exposure: Option<f32>,
    present_mode: PresentMode,
    frames: Option<u64>,
    script: bool,
) -> Result<()> {
    let Loaded { scene, size: (width, height), exposure } = load_scene(&common, exposure)?;
    let render = RenderOptions { width, height, exposure, show: common.show, read_hdr: false };
    Renderer::check(&render)?;
    let options = ViewOptions {
        render,
        present_mode,
        frames,
        script,
        device: common.device,
        validation: ContextOptions::from_env().validation,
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
        }),
        Some(Command::Bake(args)) => bake(args),
        Some(Command::Render(args)) => render(args),
        Some(Command::View { common, exposure, present, frames, script }) => {
            view(common, exposure, present, frames, script)
        }
        Some(Command::Graph { common, dot }) => graph(common, dot),
        Some(Command::Info) => info(),
    };
    if let Err(e) = result {
        eprintln!("umbra: error: {e:#}");
        std::process::exit(1);
    }
}
