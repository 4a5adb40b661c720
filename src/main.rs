//! The `umbra` command line: `render` (the default), `view`, `bake`,
//! `graph` and `info`. Flags fill the same `Settings` as scene files and
//! the viewer (each flag named as the origin of its value), over the scene
//! file's; `Settings::plan` validates them. The arguments are declared
//! in `cli.rs`; this file runs the commands.

mod bake_command;
mod cli;
mod ssao_flags;
mod tracer_flags;

use anyhow::{bail, Result};
use clap::Parser;
use cli::{flag, Cli, Command, Common, RenderArgs, ViewArgs};
use std::path::PathBuf;
use std::sync::Arc;
use umbra::demo::{self, ViewOptions};
use umbra::graph::{dot, FrameGraph};
use umbra::render::{output, Readbacks, Renderer};
use umbra::scene::lightmap::Baked;
use umbra::scene::stereo::Stereo;
use umbra::scene::Scene;
use umbra::settings::{FramePlan, Hidden, Settings, Style, Visibility};
use umbra::software::hidden_lines;
use umbra::vk::{Context, ContextOptions};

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
