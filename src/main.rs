//! The `umbra` command line: `render` (the default), `graph` and `info`.

use anyhow::{bail, Context as _, Result};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use std::sync::Arc;
use umbra::graph::{dot, FrameGraph};
use umbra::render::{output, Readbacks, RenderOptions, Renderer, DEFAULT_EXPOSURE};
use umbra::scene::Scene;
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
    /// Built-in scene name.
    #[arg(default_value = "cornell")]
    scene: String,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    size: (u32, u32),
    /// Use the first Vulkan device whose name contains this.
    #[arg(long)]
    device: Option<String>,
}

#[derive(Args, Clone)]
struct RenderArgs {
    #[command(flatten)]
    common: Common,
    /// Output file: .png (tonemapped sRGB) or .exr (linear HDR radiance).
    #[arg(long, default_value = "umbra.png")]
    out: PathBuf,
    /// Exposure applied before tonemapping (PNG only).
    #[arg(long, default_value_t = DEFAULT_EXPOSURE)]
    exposure: f32,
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

fn load_scene(name: &str) -> Result<Scene> {
    match Scene::builtin(name) {
        Some(s) => Ok(s),
        None => bail!("unknown scene `{name}`: the built-in scenes are {}", Scene::BUILTIN.join(", ")),
    }
}

fn context(device: &Option<String>) -> Result<Arc<Context>> {
    let options = ContextOptions { device: device.clone(), ..ContextOptions::from_env() };
    Ok(Context::new(&options)?)
}

fn render(args: RenderArgs) -> Result<()> {
    let kind = output::OutputKind::of(&args.out)?;
    let scene = load_scene(&args.common.scene)?;
    let ctx = context(&args.common.device)?;
    let (width, height) = args.common.size;
    let options = RenderOptions { width, height, exposure: args.exposure, read_hdr: kind == output::OutputKind::Exr };
    let renderer = Renderer::new(&ctx, scene)?;
    let frame = renderer.render(&options)?;
    output::write(&frame, &args.out)?;
    println!("wrote {} ({width}x{height}, {} on {})", args.out.display(), renderer.scene.name, ctx.info.name);
    println!("{}", frame.timings);
    println!(
        "transient memory: {} blocks for {} transients (aliased where lifetimes do not overlap)",
        frame.timings.memory_blocks, frame.timings.transients
    );
    Ok(())
}

fn graph(common: Common, dot_path: PathBuf) -> Result<()> {
    let scene = load_scene(&common.scene)?;
    let ctx = context(&common.device)?;
    let (width, height) = common.size;
    let options = RenderOptions { width, height, exposure: DEFAULT_EXPOSURE, read_hdr: false };
    let renderer = Renderer::new(&ctx, scene)?;
    let (ldr, _) = renderer.readbacks(&options)?;
    let mut g = FrameGraph::new();
    renderer.declare(&mut g, &options, &Readbacks { ldr: &ldr, hdr: None });
    let compiled = g.compile_for(&ctx)?;
    let text = dot::to_dot(&g.resources, &g.passes, &compiled);
    std::fs::write(&dot_path, text).with_context(|| format!("cannot write {}", dot_path.display()))?;
    println!("wrote {} ({} passes, {} culled)", dot_path.display(), compiled.order.len(), compiled.culled.len());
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
            common: Common { scene: "cornell".into(), size: (512, 512), device: None },
            out: PathBuf::from("umbra.png"),
            exposure: DEFAULT_EXPOSURE,
        }),
        Some(Command::Render(args)) => render(args),
        Some(Command::Graph { common, dot }) => graph(common, dot),
        Some(Command::Info) => info(),
    };
    if let Err(e) = result {
        eprintln!("umbra: error: {e:#}");
        std::process::exit(1);
    }
}
