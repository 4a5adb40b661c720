//! The radiosity bake against a ground truth of our own (issue 17; lecture
//! section 51): the Cornell box path-traced on the CPU
//! (`reference::pathtrace`, f64, its emissive quad the only light) at
//! 128 × 128, one camera ray through each pixel's centre, stored in
//! tests/golden/cornell-truth.exr (f32 RGB) with its noise in
//! cornell-truth.exr.txt. The ignored test `write_the_cornell_ground_truth`
//! writes both (the README's testing section gives the command).
//!
//! The bake at its default options, rendered through its lightmap on the
//! GPU at 128 × 128 (pixel centres too), is compared with it:
//! - per pixel the relative error Σ_c |gpu_c − truth_c| / Σ_c truth_c (RGB);
//! - interior pixels: those whose centre sees a surface and whose 7 × 7
//!   neighbourhood sees the same object through the same plane (the mask
//!   of where the object or the face normal changes, eroded by 3 pixels:
//!   away from silhouettes and the room's edges); their mean relative error
//!   must be at most 2%;
//! - the edge band (the other seen pixels, within 3 pixels of a change):
//!   printed, as the measure of the dark inner edges;
//! - the whole image's mean luminance within 1%.
//!
//! On failure a map of the signed relative error (red where the render is
//! brighter, blue where darker, full at 10%) and the render's display image
//! go to target/test-output/cornell-truth.*.png.

mod common;

use glam::DVec3;
use std::path::PathBuf;
use umbra::radiosity::bake::{bake, baked_input, lit_by_bake, BakeOptions};
use umbra::reference::pathtrace::{luminance, PathTracer, Sampling, Seen};

const SIZE: u32 = 128;
const TRUTH: &str = "cornell-truth.exr";
/// Samples per pixel of the ground truth (`UMBRA_TRUTH_SPP` overrides).
const TRUTH_SAMPLES: u32 = 16384;
const TRUTH_SEED: u64 = 17;
/// Pixels an interior pixel keeps from any change of surface.
const ERODE: i64 = 3;

fn truth_path() -> PathBuf {
    common::golden(TRUTH)
}

fn sidecar(path: &std::path::Path) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(".txt");
    name.into()
}

#[test]
#[ignore = "minutes of path tracing: run it in release to regenerate tests/golden/cornell-truth.exr"]
fn write_the_cornell_ground_truth() {
    let scene = umbra::scene::cornell::cornell_box();
    let spp = std::env::var("UMBRA_TRUTH_SPP").ok().and_then(|s| s.parse().ok()).unwrap_or(TRUTH_SAMPLES);
    let start = std::time::Instant::now();
    let image = PathTracer::new(&scene).render(SIZE, SIZE, spp, TRUTH_SEED, Sampling::Stratified);
    let seconds = start.elapsed().as_secs_f64();
    let (mean, mean_error) = image.mean_luminance();
    let mut relative: Vec<f64> = (image.radiance.iter().zip(&image.error))
        .filter(|(l, _)| luminance(**l) > 0.0)
        .map(|(l, e)| (e.x + e.y + e.z) / (l.x + l.y + l.z))
        .collect();
    relative.sort_by(f64::total_cmp);
    let at = |q: f64| relative[((relative.len() - 1) as f64 * q) as usize];
    let spp = image.samples;
    let text = format!(
        "samples = {spp}\nseed = {TRUTH_SEED}\nmean luminance = {mean:.6}\nmean luminance standard error = {mean_error:.3e}\n\
         pixel relative standard error, median = {:.3e}\npixel relative standard error, 95% = {:.3e}\nseconds = {seconds:.0}\n",
        at(0.5),
        at(0.95)
    );
    print!("{text}");
    let path = truth_path();
    std::fs::write(sidecar(&path), &text).unwrap();
    let w = SIZE as usize;
    exr::prelude::write_rgb_file(&path, w, w, |x, y| {
        let l = image.radiance[y * w + x].as_vec3();
        (l.x, l.y, l.z)
    })
    .unwrap();
}

/// The ground truth's radiance, row 0 at the top.
fn read_truth() -> Vec<DVec3> {
    let path = truth_path();
    let image = exr::prelude::read_first_rgba_layer_from_file(
        &path,
        |resolution, _| (resolution.width(), vec![DVec3::ZERO; resolution.width() * resolution.height()]),
        |(w, pixels), pos, (r, g, b, _): (f32, f32, f32, f32)| {
            pixels[pos.y() * *w + pos.x()] = DVec3::new(r as f64, g as f64, b as f64)
        },
    )
    .unwrap_or_else(|e| {
        panic!("cannot read {}: {e}; write it with the ignored test write_the_cornell_ground_truth", path.display())
    });
    assert_eq!(image.layer_data.size.width() as u32, SIZE, "{TRUTH}");
    image.layer_data.channel_data.pixels.1
}

/// Per pixel, how far (Chebyshev, in pixels, at most ERODE + 1) the
/// nearest pixel that sees another surface (another object, or another
/// plane of it, or nothing) is; None where the centre sees nothing.
fn distance_to_a_change(seen: &[Option<Seen>]) -> Vec<Option<i64>> {
    let n = SIZE as i64;
    let same = |a: &Seen, b: &Option<Seen>| b.is_some_and(|b| b.object == a.object && a.normal.dot(b.normal) > 0.999);
    (0..n * n)
        .map(|i| {
            let s = seen[i as usize]?;
            let (x, y) = (i % n, i / n);
            let mut d = ERODE + 1;
            for dy in -ERODE..=ERODE {
                for dx in -ERODE..=ERODE {
                    let (qx, qy) = (x + dx, y + dy);
                    if (0..n).contains(&qx) && (0..n).contains(&qy) && !same(&s, &seen[(qy * n + qx) as usize]) {
                        d = d.min(dx.abs().max(dy.abs()));
                    }
                }
            }
            Some(d)
        })
        .collect()
}

/// The comparison of a render with the ground truth.
struct Comparison {
    interior: f64,
    interior_pixels: usize,
    edge: f64,
    edge_pixels: usize,
    /// Mean luminance over the whole image, the render's over the truth's.
    luminance_ratio: f64,
    /// Per pixel, the relative error of its channels' sum, signed (dark:
    /// negative; 0 where the truth is black).
    signed: Vec<f64>,
}

fn compare(render: &[DVec3], truth: &[DVec3], distance: &[Option<i64>]) -> Comparison {
    let errors: Vec<f64> = (render.iter().zip(truth))
        .map(|(g, t)| {
            let sum = t.x + t.y + t.z;
            if sum > 0.0 {
                ((*g - *t).abs().element_sum()) / sum
            } else {
                0.0
            }
        })
        .collect();
    let signed = (render.iter().zip(truth))
        .map(|(g, t)| if t.element_sum() > 0.0 { g.element_sum() / t.element_sum() - 1.0 } else { 0.0 })
        .collect();
    let mean_over = |keep: &dyn Fn(i64) -> bool| {
        let picked: Vec<f64> =
            (errors.iter().zip(distance)).filter(|(_, d)| d.is_some_and(keep)).map(|(e, _)| *e).collect();
        (picked.iter().sum::<f64>() / picked.len().max(1) as f64, picked.len())
    };
    let (interior, interior_pixels) = mean_over(&|d| d > ERODE);
    let (edge, edge_pixels) = mean_over(&|d| d <= ERODE);
    let mean = |v: &[DVec3]| v.iter().map(|&l| luminance(l)).sum::<f64>() / v.len() as f64;
    Comparison { interior, interior_pixels, edge, edge_pixels, luminance_ratio: mean(render) / mean(truth), signed }
}

/// The Cornell box baked with `options` and rendered through its lightmap
/// on the GPU at SIZE × SIZE: linear radiance, and the display image.
fn baked_render(options: &BakeOptions) -> (Vec<DVec3>, Vec<u8>, usize) {
    let scene = umbra::scene::cornell::cornell_box();
    let lit = lit_by_bake(scene.clone());
    let settings = common::with(common::sized(SIZE, SIZE), |s| {
        s.lightmap.code(true);
        s.read_hdr = true;
    });
    let plan = common::plan(&lit, &settings);
    let (frame, n) = common::with_gpu(|ctx| {
        let b = bake(ctx, &scene, options, &mut |_, _| {}).unwrap();
        let baked = baked_input(&scene, &b.lightmap).unwrap();
        let renderer = umbra::render::Renderer::new(ctx, lit.clone(), &plan.technique, Some(&baked)).unwrap();
        (renderer.render(&plan.frame).unwrap(), b.elements.elements.len())
    });
    let hdr = frame.hdr.expect("the HDR readback");
    let radiance = hdr.chunks_exact(4).map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)).collect();
    (radiance, frame.ldr, n)
}

/// The truth, and each pixel's distance to a change of surface.
fn truth_and_mask() -> (Vec<DVec3>, Vec<Option<i64>>, Vec<Option<Seen>>) {
    let scene = umbra::scene::cornell::cornell_box();
    // No samples: only what each pixel's centre sees.
    let seen = PathTracer::new(&scene).render(SIZE, SIZE, 0, 0, Sampling::Independent).seen;
    (read_truth(), distance_to_a_change(&seen), seen)
}

/// Per surface seen (object, plane), the mean signed error of its
/// interior pixels, largest first.
fn by_surface(c: &Comparison, distance: &[Option<i64>], seen: &[Option<Seen>]) -> String {
    let names: Vec<String> = umbra::scene::cornell::cornell_box().objects.iter().map(|o| o.name.clone()).collect();
    let mut groups: Vec<(Seen, f64, usize)> = Vec::new();
    for ((e, d), s) in c.signed.iter().zip(distance).zip(seen) {
        let (Some(s), Some(d)) = (s, d) else { continue };
        if *d <= ERODE {
            continue;
        }
        match groups.iter_mut().find(|g| g.0.object == s.object && g.0.normal.dot(s.normal) > 0.999) {
            Some(g) => (g.1, g.2) = (g.1 + e, g.2 + 1),
            None => groups.push((*s, *e, 1)),
        }
    }
    groups.sort_by_key(|g| std::cmp::Reverse(g.2));
    (groups.iter().filter(|g| g.2 >= 50))
        .map(|(s, sum, n)| {
            let nn = s.normal;
            format!(
                "{} ({:+.1} {:+.1} {:+.1}): {:+.2}% ({n})",
                names[s.object],
                nn.x,
                nn.y,
                nn.z,
                100.0 * sum / *n as f64
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

fn write_failure_images(name: &str, c: &Comparison, ldr: &[u8]) {
    let out = common::output_dir();
    // Red where the render is brighter, blue where darker: full at 10%.
    let heat: Vec<u8> = c
        .signed
        .iter()
        .flat_map(|e| {
            let v = (e / 0.1).clamp(-1.0, 1.0);
            [(255.0 * v.max(0.0)) as u8, 0, (255.0 * (-v).max(0.0)) as u8, 255]
        })
        .collect();
    // Four times as large, to be seen.
    let big = |rgba: &[u8]| -> Vec<u8> {
        let n = SIZE as usize;
        (0..16 * n * n)
            .flat_map(|k| (0..4).map(move |c| rgba[4 * ((k / (4 * n) / 4) * n + k % (4 * n) / 4) + c]))
            .collect()
    };
    common::write_png(&out.join(format!("{name}.error.png")), 4 * SIZE, 4 * SIZE, &big(&heat));
    common::write_png(&out.join(format!("{name}.actual.png")), 4 * SIZE, 4 * SIZE, &big(ldr));
}

fn report(label: &str, c: &Comparison) {
    println!(
        "| {label} | {:.2}% ({} px) | {:.2}% ({} px) | {:+.2}% |",
        100.0 * c.interior,
        c.interior_pixels,
        100.0 * c.edge,
        c.edge_pixels,
        100.0 * (c.luminance_ratio - 1.0)
    );
}

#[test]
fn the_baked_cornell_box_renders_as_its_path_traced_ground_truth() {
    let (truth, distance, seen) = truth_and_mask();
    let options = BakeOptions::default();
    let (render, ldr, n) = baked_render(&options);
    let c = compare(&render, &truth, &distance);
    let noise = std::fs::read_to_string(sidecar(&truth_path())).unwrap_or_default();
    println!("ground truth: {}", noise.lines().collect::<Vec<_>>().join("; "));
    println!("| bake | interior mean relative error | edge band | mean luminance |");
    println!("| --- | --- | --- | --- |");
    report(&format!("default ({n} elements)"), &c);
    println!("by surface, interior: {}", by_surface(&c, &distance, &seen));
    let fails = c.interior > 0.02 || (c.luminance_ratio - 1.0).abs() > 0.01;
    if fails {
        write_failure_images("cornell-truth", &c, &ldr);
    }
    assert!(c.interior_pixels > 8000, "{} interior pixels", c.interior_pixels);
    assert!(
        !fails,
        "interior error {:.2}% (at most 2%), mean luminance {:+.2}% (within 1%): see target/test-output/cornell-truth.*.png",
        100.0 * c.interior,
        100.0 * (c.luminance_ratio - 1.0)
    );
}

/// The error table over bake sizes (`UMBRA_TRUTH_ELEMENTS`, comma-separated
/// element counts; the default bake's and the lecture's 12800 and 26000
/// otherwise), each with the hemicubes turned (the default) and not:
/// slow, so ignored.
#[test]
#[ignore = "several bakes: run it in release for the README's table"]
fn the_error_table_over_bake_sizes() {
    let (truth, distance, seen) = truth_and_mask();
    let scene = umbra::scene::cornell::cornell_box();
    let sizes: Vec<usize> = std::env::var("UMBRA_TRUTH_ELEMENTS")
        .ok()
        .map(|s| s.split(',').filter_map(|x| x.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![0, 12800, 26000]);
    println!("| bake | interior mean relative error | edge band | mean luminance |");
    println!("| --- | --- | --- | --- |");
    for elements in sizes {
        // 0: the default texel size.
        let texel = if elements == 0 {
            BakeOptions::default().texel
        } else {
            umbra::radiosity::bake::texel_for(&scene, elements)
        };
        for turned in [false, true] {
            let macro_size = std::env::var("UMBRA_TRUTH_MACRO").ok().and_then(|m| m.parse().ok());
            let options = BakeOptions { texel, turned, ..Default::default() };
            let options = BakeOptions { macro_size: macro_size.unwrap_or(options.macro_size), ..options };
            let (render, ldr, n) = baked_render(&options);
            let orientation = if turned { "turned" } else { "fixed" };
            let c = compare(&render, &truth, &distance);
            report(&format!("{n} elements, texel {texel:.4} m, hemicubes {orientation}"), &c);
            write_failure_images(&format!("cornell-truth-{n}-{orientation}"), &c, &ldr);
            println!("  by surface: {}", by_surface(&c, &distance, &seen));
        }
    }
}
