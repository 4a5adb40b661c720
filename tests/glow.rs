//! Glow (lecture section 53, `render/post/glow.rs`) against its oracles,
//! each with its numbers printed and bounded:
//! - the GPU's separable blur of an impulse and of a disc (and of sources
//!   in the margin outside the frame) equals the f64 two-dimensional
//!   convolution with pixel-integrated Gaussian weights of
//!   `reference/glow.rs`, the propagated depth its minimum exactly;
//! - the whole stage on an orthographic scene whose emitter covers known
//!   pixels: a source just off the frame's edge keeps its glow, one across
//!   the edge and one inside glow as the convolution of their pixels says,
//!   and a half-hidden source glows with half its multiplier and not over
//!   what hides it (the multiplier law and the depth test);
//! - goldens (FLIP): the Cornell box's light quad glowing, and
//!   assets/glow.toml's glowing point light behind a pillar; glow on and off
//!   with zero validation messages on the forward and deferred paths.
//!
//! The weights' own oracle (their sum is erf((d + ½)/(σ√2))) is the unit
//! test in `render/post/glow_blur.rs`.

mod common;

use ash::vk;
use glam::{Mat4, Vec3};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;
use umbra::graph::{Access, FrameGraph};
use umbra::reference::glow::{glow, Sources};
use umbra::render::post::glow_blur::GlowBlur;
use umbra::scene::material::Material;
use umbra::scene::primitives::cuboid;
use umbra::scene::{Camera, Object, Scene};
use umbra::settings::{GlowSettings, RenderPath, Settings};
use umbra::vk::bytes::{f32s, of_f32};
use umbra::vk::{Buffer, Context};

/// The GPU blur of `sources` (the frame and a margin of ⌈3σ⌉ each side)
/// onto a `frame`: RGB and depth per frame pixel.
fn gpu_blur(ctx: &Arc<Context>, sources: &Sources, frame: (u32, u32), sigma: f32) -> Vec<[f32; 4]> {
    let blur = GlowBlur::new(ctx).unwrap();
    let texels: Vec<f32> = sources.pixels.iter().flat_map(|(c, z)| [c[0], c[1], c[2], *z].map(|v| v as f32)).collect();
    let input =
        Buffer::with_data(ctx, "glow test sources", vk::BufferUsageFlags::STORAGE_BUFFER, &of_f32(&texels)).unwrap();
    let size = frame.0 as u64 * frame.1 as u64 * 16;
    let usage = vk::BufferUsageFlags::TRANSFER_DST;
    let mut out = Buffer::new(ctx, "glow test readback", size, usage, MemoryLocation::GpuToCpu).unwrap();
    {
        let mut graph = FrameGraph::new();
        let input = graph.import_buffer(&input, Some(Access::TransferDst), None);
        let halo = blur.declare(&mut graph, input, frame, sigma);
        let target = graph.import_buffer(&out, None, Some(Access::HostRead));
        graph.copy_buffer("readback glow", halo, target, size);
        graph.execute(ctx).unwrap();
    }
    f32s(&out.read().unwrap()).chunks_exact(4).map(|p| [p[0], p[1], p[2], p[3]]).collect()
}

/// Worst RGB difference over the peak, and whether every depth is the
/// oracle's exactly.
fn compare(gpu: &[[f32; 4]], cpu: &[([f64; 3], f64)]) -> (f64, f64, bool) {
    let peak = cpu.iter().flat_map(|(c, _)| *c).fold(0.0, f64::max);
    let worst = (gpu.iter().zip(cpu))
        .flat_map(|(g, (c, _))| (0..3).map(move |k| (g[k] as f64 - c[k]).abs()))
        .fold(0.0, f64::max);
    let depths = gpu.iter().zip(cpu).all(|(g, (_, z))| g[3] as f64 == *z);
    (worst / peak, peak, depths)
}

/// An empty sources image of the frame and its margin.
fn empty_sources((w, h): (usize, usize), d: usize) -> Sources {
    let size = (w + 2 * d, h + 2 * d);
    Sources { size, pixels: vec![([0.0; 3], 1.0); size.0 * size.1] }
}

#[test]
fn the_gpu_blur_of_an_impulse_and_a_disc_is_the_f64_convolution() {
    let frame = (40usize, 36usize);
    common::with_gpu(|ctx| {
        for sigma in [1.0f32, 3.0] {
            let d = (3.0 * sigma).ceil() as usize;
            // An impulse inside, and one in the margin's corner (outside the
            // frame: it glows into it; beyond the margin is zero).
            let mut impulse = empty_sources(frame, d);
            let w = impulse.size.0;
            impulse.pixels[(d + 21) * w + d + 13] = ([1.0, 0.5, 2.0], 0.25);
            impulse.pixels[w + 2] = ([3.0, 3.0, 3.0], 0.625);
            // A disc of radius 6.3 px, its depth sloping, and a second one
            // centred 2 px beyond the frame's right edge.
            let mut disc = empty_sources(frame, d);
            for (cx, cy, r) in [(19.4, 17.7, 6.3), (frame.0 as f64 + 2.0, 9.5, 4.2)] {
                for y in 0..disc.size.1 {
                    for x in 0..disc.size.0 {
                        let (fx, fy) = (x as f64 - d as f64 + 0.5, y as f64 - d as f64 + 0.5);
                        if (fx - cx).powi(2) + (fy - cy).powi(2) <= r * r {
                            let z = (0.3 + 0.004 * fx) as f32 as f64;
                            disc.pixels[y * disc.size.0 + x] = ([2.0, 1.0, 0.25], z);
                        }
                    }
                }
            }
            for (name, sources) in [("impulse", &impulse), ("disc", &disc)] {
                let gpu = gpu_blur(ctx, sources, (frame.0 as u32, frame.1 as u32), sigma);
                let cpu = glow(sources, sigma as f64, d as i64, (d as i64, d as i64), frame);
                let (error, peak, depths) = compare(&gpu, &cpu);
                eprintln!(
                    "{name}, σ {sigma}: peak {peak:.6}, worst |GPU − f64| / peak {error:.2e}, depths exact: {depths}"
                );
                // f32 weights and sums of up to 2 × 19 taps: ~1e-7 relative.
                assert!(error < 2e-6, "{name} σ {sigma}: worst relative difference {error}");
                assert!(depths, "{name} σ {sigma}: the propagated depth is not the minimum over the taps");
            }
        }
    });
}

/// An orthographic camera on +z looking down −z: 64 × 64 pixels of
/// 0.1 m, so pixel column k spans x ∈ [−3.2 + 0.1 k, −3.2 + 0.1 (k + 1)]
/// and row k spans y ∈ [3.2 − 0.1 (k + 1), 3.2 − 0.1 k].
const SIDE: u32 = 64;

fn camera() -> Camera {
    let base = Scene::builtin("cornell").unwrap().camera;
    Camera {
        position: Vec3::new(0.0, 0.0, 5.0),
        direction: Vec3::NEG_Z,
        up: Vec3::Y,
        near: 0.5,
        far: 10.0,
        orthographic: Some(3.2),
        window: None,
        oblique: None,
        pixel_aspect: 1.0,
        ..base
    }
}

/// A box covering pixel columns x0..x1 and rows y0..y1 at depth z (its
/// front face at z + 0.05) of `emission`.
fn pixel_box(name: &str, [x0, x1, y0, y1]: [i32; 4], z: f32, emission: Vec3) -> Object {
    let (left, right) = (-3.2 + 0.1 * x0 as f32, -3.2 + 0.1 * x1 as f32);
    let (bottom, top) = (3.2 - 0.1 * y1 as f32, 3.2 - 0.1 * y0 as f32);
    let half = Vec3::new((right - left) / 2.0, (top - bottom) / 2.0, 0.05);
    let centre = Vec3::new((left + right) / 2.0, (bottom + top) / 2.0, z);
    Object::new(name, cuboid(half).transformed(Mat4::from_translation(centre)), Material::lambert(Vec3::ZERO, emission))
}

const GLOW: GlowSettings = GlowSettings { on: true, sigma: 2.5, intensity: 0.5 };

/// The glow the stage adds to `scene`'s linear radiance: with it on less
/// with it off.
fn added_glow(scene: &Scene) -> Vec<[f32; 3]> {
    let base = common::with(common::sized(SIDE, SIDE), |s| s.read_hdr = true);
    let [on, off] = [true, false].map(|on| {
        let settings = common::with(base.clone(), |s| s.glow.code(GlowSettings { on, ..GLOW }));
        common::render(scene.clone(), &settings).hdr.unwrap()
    });
    on.chunks_exact(4).zip(off.chunks_exact(4)).map(|(a, b)| [a[0] - b[0], a[1] - b[1], a[2] - b[2]]).collect()
}

/// The f64 glow of emitters at pixel rectangles, each with its multiplier,
/// on pixels not in `hidden`.
fn expected_glow(rects: &[([i32; 4], f64)], emission: Vec3, hidden: Option<[i32; 4]>) -> Vec<[f64; 3]> {
    let d = GLOW.radius() as i64;
    let mut sources = empty_sources((SIDE as usize, SIDE as usize), d as usize);
    let w = sources.size.0 as i64;
    for &([x0, x1, y0, y1], m) in rects {
        for y in y0..y1 {
            for x in x0..x1 {
                let c = emission.as_dvec3() * m * GLOW.intensity as f64;
                sources.pixels[((y as i64 + d) * w + x as i64 + d) as usize] = (c.to_array(), 0.5);
            }
        }
    }
    let inside = |i: usize, [x0, x1, y0, y1]: [i32; 4]| {
        let (x, y) = ((i % SIDE as usize) as i32, (i / SIDE as usize) as i32);
        (x0..x1).contains(&x) && (y0..y1).contains(&y)
    };
    let blurred = glow(&sources, GLOW.sigma as f64, d, (d, d), (SIDE as usize, SIDE as usize));
    (blurred.into_iter().enumerate())
        .map(|(i, (c, _))| if hidden.is_some_and(|h| inside(i, h)) { [0.0; 3] } else { c })
        .collect()
}

/// Worst difference over the peak, and the glow's energy in the frame,
/// GPU's and f64's.
fn against(gpu: &[[f32; 3]], cpu: &[[f64; 3]]) -> (f64, f64, f64) {
    let peak = cpu.iter().flatten().fold(0.0, |a: f64, &b| a.max(b));
    let worst =
        gpu.iter().zip(cpu).flat_map(|(g, c)| (0..3).map(move |k| (g[k] as f64 - c[k]).abs())).fold(0.0, f64::max);
    let energy = |v: &mut dyn Iterator<Item = f64>| v.sum::<f64>();
    let e_gpu = energy(&mut gpu.iter().flatten().map(|&v| v as f64));
    let e_cpu = energy(&mut cpu.iter().flatten().copied());
    (worst / peak, e_gpu, e_cpu)
}

#[test]
fn a_source_at_the_frame_edge_keeps_its_glow_and_each_glows_by_its_visible_pixels() {
    let emission = Vec3::new(2.0, 1.0, 0.5);
    let scene_of = |objects: Vec<Object>| Scene { objects, ..Scene::empty("glow edge", camera()) };
    // Wholly off the left edge (columns −6..−2), across the top edge,
    // inside; and inside with its left half hidden by a nearer black box.
    let off = [-6, -2, 27, 37];
    let across = [30, 40, -3, 4];
    let inside = [20, 30, 20, 30];
    let cases = [
        ("off the left edge", scene_of(vec![pixel_box("e", off, 0.0, emission)]), vec![(off, 1.0)], None),
        ("across the top edge", scene_of(vec![pixel_box("e", across, 0.0, emission)]), vec![(across, 1.0)], None),
        ("inside", scene_of(vec![pixel_box("e", inside, 0.0, emission)]), vec![(inside, 1.0)], None),
        (
            "inside, half hidden",
            scene_of(vec![
                pixel_box("e", inside, 0.0, emission),
                pixel_box("screen", [20, 25, 18, 32], 1.0, Vec3::ZERO),
            ]),
            // 50 of its 100 pixels visible: half the multiplier; no glow
            // over the screen, which stands in front of it.
            vec![(inside, 0.5)],
            Some([20, 25, 18, 32]),
        ),
    ];
    for (name, scene, rects, hidden) in cases {
        let gpu = added_glow(&scene);
        let cpu = expected_glow(&rects, emission, hidden);
        let (error, e_gpu, e_cpu) = against(&gpu, &cpu);
        eprintln!(
            "{name}: glow energy in the frame GPU {e_gpu:.5}, f64 {e_cpu:.5}; worst |GPU − f64| / peak {error:.2e}"
        );
        assert!(e_cpu > 0.5, "{name}: the case is meant to glow into the frame ({e_cpu})");
        assert!(error < 2e-6, "{name}: worst relative difference {error}");
        assert!((e_gpu - e_cpu).abs() < 1e-5 * e_cpu, "{name}: energy {e_gpu} against {e_cpu}");
    }
}

/// Render `scene` with `settings` and compare with golden `name`
/// (`UMBRA_BLESS=1` writes it from the forward path's render).
fn golden_on_both_paths(name: &str, scene: Scene, settings: &Settings) {
    for path in [RenderPath::Forward, RenderPath::Deferred] {
        let settings = common::with(settings.clone(), |s| s.path.code(path));
        let frame = common::render(scene.clone(), &settings);
        let file = common::golden(name);
        if path == RenderPath::Forward && std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
            common::write_png(&file, frame.width, frame.height, &frame.ldr);
        }
        eprintln!("{name}, {} path:", path.name());
        common::assert_matches_golden(name, &frame);
    }
}

#[test]
fn the_cornell_box_light_quad_glows_as_its_golden() {
    let settings =
        common::with(common::sized(128, 128), |s| s.glow.code(GlowSettings { on: true, ..Default::default() }));
    golden_on_both_paths("glow-cornell.png", Scene::builtin("cornell").unwrap(), &settings);
}

#[test]
fn a_glowing_point_light_behind_a_pillar_matches_its_golden() {
    let (scene, settings) = common::asset("glow.toml");
    assert!(scene.lights.iter().any(|l| l.glow), "assets/glow.toml's light asks to glow");
    golden_on_both_paths("glow-point-light.png", scene, &settings);
}

#[test]
fn glow_off_changes_nothing_and_on_changes_only_near_the_light_on_every_path() {
    let scene = Scene::builtin("cornell").unwrap();
    for path in [RenderPath::Forward, RenderPath::Deferred] {
        let base = common::with(common::sized(64, 64), |s| {
            s.path.code(path);
            s.read_hdr = true;
        });
        let on = common::with(base.clone(), |s| s.glow.code(GlowSettings { on: true, ..Default::default() }));
        let off_explicit = common::with(base.clone(), |s| s.glow.code(GlowSettings::default()));
        let [plain, off, lit] = [&base, &off_explicit, &on].map(|s| common::render(scene.clone(), s).hdr.unwrap());
        assert_eq!(plain, off, "{}: glow off is the frame without it", path.name());
        let added: Vec<f32> = lit.iter().zip(&plain).map(|(a, b)| a - b).collect();
        let (min, total) = (added.iter().fold(0.0f32, |a, &b| a.min(b)), added.iter().sum::<f32>());
        eprintln!("{} path: glow adds {total:.3} in all, least {min:.2e}", path.name());
        assert!(min >= 0.0 && total > 1.0, "{}: glow only adds light ({min}, {total})", path.name());
        // The bottom half of the box is farther than 3σ from the light quad.
        let bottom: f32 = added[added.len() / 2 + 4 * 64 * 8..].iter().sum();
        assert!(bottom.abs() < 1e-6, "{}: glow reached the floor ({bottom})", path.name());
    }
    // Shadow volumes' depth has a stencil aspect (the sources pass reads its
    // depth), and their transients share memory with glow's; shadow maps on
    // the deferred path.
    use umbra::settings::Shadows;
    for (path, shadows) in [(RenderPath::Forward, Shadows::Volumes), (RenderPath::Deferred, Shadows::Maps)] {
        let settings = common::with(common::sized(64, 64), |s| {
            s.path.code(path);
            s.shadows.code(shadows);
            s.glow.code(GlowSettings { on: true, ..Default::default() });
        });
        let frame = common::render(scene.clone(), &settings);
        assert!(frame.timings.passes.iter().any(|p| p.name == "glow: sources"), "glow ran with {}", shadows.name());
    }
}
