//! The ray tracer's frame time against the forward path's, same scenes,
//! same size, same run (these machines are shared and noisy): the wall
//! time of a whole frame with its readback, median of FRAMES after a
//! warm-up one; the Whitted tracer at depth 1 (primary and shadow rays)
//! and at the default depth, each as a ratio to the forward frame, and
//! its primary rays per second (one a pixel); then the path tracer's
//! frame on the Cornell box at 1, 4 and 16 samples a pixel, as a ratio to
//! the forward frame, and its samples (paths) per second, and on
//! assets/ibl.toml (lit by the studio image alone) at 4 samples with the
//! environment met by escapes alone against next-event estimation of it
//! (one more shadow ray a vertex); then the
//! Whitted frame of caustic.toml with photon maps of 2¹⁶ and 2¹⁸ photons
//! against the same frame without, and the photons a second the
//! difference buys; last, the teapot (assets/teapot.toml) traced as its
//! 32 Bézier patches (`true_surfaces`) against its tessellation, as a
//! ratio.
//!
//! Run: `cargo bench --bench raytrace_paths`.

mod common;

use umbra::render::Renderer;
use umbra::settings::{RenderPath, Settings};
use umbra::vk::{Context, ContextOptions};

const FRAMES: usize = 5;
const SIZE: (u32, u32) = (256, 192);

fn main() {
    let ctx = Context::new(&ContextOptions::from_env()).expect("a Vulkan device");
    println!(
        "ray tracer against the forward path on {}, {}x{}, median of {FRAMES} frames, wall ms",
        ctx.info.name, SIZE.0, SIZE.1
    );
    let asset =
        |name: &str| umbra::settings::file::load(&std::path::Path::new("assets").join(name)).expect("the asset");
    let depth = umbra::raytrace::ray_tree::DEFAULT_DEPTH;
    println!("| scene | forward ms | raytrace depth 1 ms (ratio) | raytrace depth {depth} ms (ratio) | primary rays/s at depth {depth} |");
    println!("| --- | --- | --- | --- | --- |");
    let cornell = (umbra::scene::Scene::builtin("cornell").unwrap(), Settings::default());
    for (label, (scene, settings)) in
        [("Cornell box", cornell), ("mirror.toml", asset("mirror.toml")), ("glass.toml", asset("glass.toml"))]
    {
        let frame_ms = |path: RenderPath, ray_depth: u32| {
            let mut s = settings.clone();
            s.size.code(SIZE);
            s.path.code(path);
            s.ray_depth.code(ray_depth);
            median_frame_ms(&ctx, &scene, &s)
        };
        let forward = frame_ms(RenderPath::Forward, depth);
        let shallow = frame_ms(RenderPath::Raytrace, 1);
        let deep = frame_ms(RenderPath::Raytrace, depth);
        let rays = (SIZE.0 * SIZE.1) as f64 / (deep / 1e3);
        println!(
            "| {label} | {forward:.1} | {shallow:.1} ({:.2}) | {deep:.1} ({:.2}) | {rays:.3e} |",
            shallow / forward,
            deep / forward
        );
    }
    let scene = umbra::scene::Scene::builtin("cornell").unwrap();
    let frame_ms = |s: &Settings| median_frame_ms(&ctx, &scene, s);
    let mut s = Settings::default();
    s.size.code(SIZE);
    let forward = frame_ms(&s);
    println!("\npath tracer, Cornell box (forward frame {forward:.1} ms)");
    println!("| spp a frame | frame ms (ratio to forward) | samples/s |");
    println!("| --- | --- | --- |");
    s.path.code(RenderPath::Pathtrace);
    for spp in [1, 4, 16] {
        s.spp.code(spp);
        let ms = frame_ms(&s);
        let samples = (SIZE.0 * SIZE.1 * spp) as f64 / (ms / 1e3);
        println!("| {spp} | {ms:.1} ({:.2}) | {samples:.3e} |", ms / forward);
    }
    let (ibl, mut s) = asset("ibl.toml");
    s.size.code(SIZE);
    s.path.code(RenderPath::Pathtrace);
    s.spp.code(4);
    let plan = s.plan(&ibl).expect("a valid plan");
    let renderer = Renderer::new(&ctx, ibl, &plan.technique, None).expect("renderer");
    let tracer = renderer.path_tracer().expect("the path tracer");
    println!("\npath tracer, ibl.toml under studio.hdr, 4 spp a frame");
    println!("| environment | frame ms (ratio to escapes alone) | samples/s |");
    println!("| --- | --- | --- |");
    let mut escapes = 0.0;
    for (label, nee) in [("escapes alone", false), ("NEE + MIS", true)] {
        tracer.sample_environment(nee);
        let ms = common::median_ms(FRAMES, || {
            renderer.render(&plan.frame).expect("frame");
        });
        escapes = if nee { escapes } else { ms };
        let samples = (SIZE.0 * SIZE.1 * 4) as f64 / (ms / 1e3);
        println!("| {label} | {ms:.1} ({:.2}) | {samples:.3e} |", ms / escapes);
    }
    drop(renderer);
    let (scene, mut s) = asset("caustic.toml");
    s.size.code(SIZE);
    let photons_ms = |n: u32| {
        let mut s = s.clone();
        s.photons.code(n);
        let plan = s.plan(&scene).expect("a valid plan");
        let renderer = Renderer::new(&ctx, scene.clone(), &plan.technique, None).expect("renderer");
        common::median_ms(FRAMES, || {
            renderer.render(&plan.frame).expect("frame");
        })
    };
    let without = photons_ms(0);
    println!("\nphoton map, caustic.toml, Whitted depth {depth} (without photons {without:.1} ms)");
    println!("| photons | frame ms (ratio to without) | photons/s (shot, gridded and gathered) |");
    println!("| --- | --- | --- |");
    for n in [1 << 16, 1 << 18] {
        let ms = photons_ms(n);
        println!("| {n} | {ms:.1} ({:.2}) | {:.3e} |", ms / without, n as f64 / ((ms - without).max(1e-3) / 1e3));
    }
    let (teapot, mut s) = asset("teapot.toml");
    s.size.code(SIZE);
    s.path.code(RenderPath::Raytrace);
    let triangles: usize = teapot.objects.iter().filter(|o| o.patches.is_some()).map(|o| o.mesh.triangle_count()).sum();
    println!("\nteapot.toml traced (Whitted, depth {depth}): its 32 Bézier patches against its {triangles} triangles");
    println!("| teapot as | frame ms | ratio to the tessellation | primary rays/s |");
    println!("| --- | --- | --- | --- |");
    s.true_surfaces.code(false);
    let tessellated = median_frame_ms(&ctx, &teapot, &s);
    s.true_surfaces.code(true);
    let patches = median_frame_ms(&ctx, &teapot, &s);
    for (label, ms) in [("tessellation", tessellated), ("patches", patches)] {
        let rays = (SIZE.0 * SIZE.1) as f64 / (ms / 1e3);
        println!("| {label} | {ms:.1} | {:.2} | {rays:.3e} |", ms / tessellated);
    }
}

/// The median wall time of a frame of `scene` under `s`.
fn median_frame_ms(ctx: &std::sync::Arc<Context>, scene: &umbra::scene::Scene, s: &Settings) -> f64 {
    let plan = s.plan(scene).expect("a valid plan");
    let renderer = Renderer::new(ctx, scene.clone(), &plan.technique, None).expect("renderer");
    common::median_ms(FRAMES, || {
        renderer.render(&plan.frame).expect("frame");
    })
}
