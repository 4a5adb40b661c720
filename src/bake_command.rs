//! `umbra bake`: the command line's radiosity bake (lecture section 51,
//! `radiosity::bake`), its options (shared with `umbra view --bake`), its
//! progress bars and the lecture's table. Oracle: tests/cli.rs (bad
//! options refused by name) and tests/radiosity*.rs for the bake itself.

use crate::cli::Common;
use crate::{context, load_scene};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use umbra::radiosity::bake::BakeOptions;
use umbra::scene::Scene;

#[derive(Args, Clone)]
pub struct BakeArgs {
    /// A built-in scene name, a scene file (.toml) or a glTF file (.gltf, .glb).
    #[arg(default_value = "cornell")]
    scene: String,
    #[command(flatten)]
    knobs: BakeKnobs,
    /// The lightmap to write (RGBA f32 EXR, with FILE.bake beside it).
    #[arg(long, default_value = "lightmap.exr")]
    lightmap: PathBuf,
    /// Use the first Vulkan device whose name contains this.
    #[arg(long)]
    device: Option<String>,
}

/// How to bake: `umbra bake`'s options, and `umbra view --bake`'s.
#[derive(Args, Clone)]
pub struct BakeKnobs {
    /// Metres per lightmap texel (each used texel is an element) [default: 0.02].
    #[arg(long, conflicts_with = "elements")]
    texel: Option<f64>,
    /// Instead of --texel: about this many elements.
    #[arg(long)]
    elements: Option<usize>,
    /// Macroelement cells, texels a side.
    #[arg(long = "macro", default_value_t = BakeOptions::default().macro_size)]
    macro_size: u32,
    /// Hemicube pixels a side (even, at most 84).
    #[arg(long, default_value_t = BakeOptions::default().resolution)]
    hemicube: u32,
    /// Elements per hemicube block.
    #[arg(long, default_value_t = BakeOptions::default().block)]
    block: usize,
    /// Steps of the solve, K.
    #[arg(long, default_value_t = BakeOptions::default().iterations)]
    iterations: usize,
    /// The lecture's L_0: direct light from the lights ignores occlusion.
    #[arg(long)]
    unshadowed: bool,
    /// The lecture's hemicubes, each aligned with its chart (not turned by
    /// its own angle about the normal): the bands of their aliasing show.
    #[arg(long)]
    aligned_hemicubes: bool,
    /// Leave the lightmap unstitched where charts meet on smooth surfaces:
    /// the charts' borders show as lines.
    #[arg(long)]
    unstitched: bool,
}

impl BakeKnobs {
    /// The bake's options for `scene` (`--elements` sets the texel for it).
    pub fn options(&self, scene: &Scene) -> BakeOptions {
        let texel = match (self.texel, self.elements) {
            (Some(t), _) => t,
            (None, Some(n)) => umbra::radiosity::bake::texel_for(scene, n),
            (None, None) => BakeOptions::default().texel,
        };
        BakeOptions {
            texel,
            macro_size: self.macro_size,
            resolution: self.hemicube,
            block: self.block,
            iterations: self.iterations,
            shadowed: !self.unshadowed,
            turned: !self.aligned_hemicubes,
            stitched: !self.unstitched,
        }
    }
}

pub fn bake(args: BakeArgs) -> Result<()> {
    use umbra::radiosity::bake;
    let (scene, _) = load_scene(&Common::of(&args.scene, args.device.clone()))?;
    let options = args.knobs.options(&scene);
    let ctx = context(&args.device)?;
    let mut bars = umbra::progress::StageBars::new();
    let b = bake::bake(&ctx, &scene, &options, &mut |stage, fraction| bars.update(stage, fraction))?;
    drop(bars);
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
        "| n | m | w × h | charts | packing | nonzeros of G | density | t_prep s | t_G s | t_draw s | t_solve s | L_e s | direct light | repack s | iterations s | texture s | step ms | copy of G ms | copy of G as read ms | block fill | residual |"
    );
    println!("|{}", " --- |".repeat(21));
    let t = b.times;
    println!(
        "| {n} | {m} | {}×{} | {} | {:.1}% | {nnz} | {:.2}% | {:.2} | {:.2} | {:.2} | {:.2} | {:.3} | {} | {:.2} | {:.2} | {:.3} | {:.2} | {:.2} | {:.2} | {} | {:.1e} after {} |",
        b.atlas.width,
        b.atlas.height,
        b.atlas.charts.len(),
        100.0 * b.packing(),
        100.0 * nnz as f64 / (n as f64 * m as f64),
        t.prep,
        t.g,
        t.draw,
        t.solve,
        t.emission,
        if options.shadowed { "shadowed" } else { "unshadowed" },
        t.repack,
        t.iterations,
        t.texture,
        t.step_ms,
        t.copy_ms,
        t.repacked_copy_ms,
        t.block_fill.map_or("packets or CSR".to_string(), |f| format!("{:.1}%", 100.0 * f)),
        b.solution.residuals.last().copied().unwrap_or(0.0),
        options.iterations
    );
    Ok(())
}
