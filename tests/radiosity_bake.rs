//! Radiosity bakes end to end (lecture section 51; the tests of the bake's
//! stages are in tests/radiosity.rs): a baked Cornell box bleeds colour
//! and renders as the CPU reference through its lightmap; a whole bake's
//! irradiance is the f64 iteration over ray-cast rows of the CPU's
//! elements; L_e on the GPU averages the f64 value at the collocation
//! points; a lightmap file round-trips and refuses another scene.

mod common;

use common::quads::closed_box;
use glam::Vec3;
use umbra::radiosity::atlas;
use umbra::radiosity::elements::elements;
use umbra::radiosity::matrix::Row;

/// `umbra bake` then a render with its lightmap, on the Cornell box: the
/// blocks' faces toward the red and the green wall take their colours, and
/// the GPU's render through the lightmap is the CPU reference's through the
/// same lightmap (and the golden image, the reference's at blessing).
#[test]
fn the_baked_cornell_box_bleeds_colour_and_renders_as_the_reference_through_its_lightmap() {
    use umbra::radiosity::bake::{bake, baked_input, lightmap, lit_by_bake, BakeOptions};
    use umbra::render::Renderer;
    let scene = umbra::scene::cornell::cornell_box();
    let lit = lit_by_bake(scene.clone());
    let plan = common::plan(&lit, &common::with(common::sized(128, 128), |s| s.lightmap.code(true)));
    let bake_options = BakeOptions { texel: 0.05, ..Default::default() };
    let (b, baked, frame) = common::with_gpu(|ctx| {
        let b = bake(ctx, &scene, &bake_options, &mut |_, _| {}).unwrap();
        let baked = baked_input(&scene, &b.lightmap).unwrap();
        let renderer = Renderer::new(ctx, lit.clone(), &plan.technique, Some(&baked)).unwrap();
        let frame = renderer.render(&plan.frame).unwrap();
        (b, baked, frame)
    });
    // The GPU's texels and dilation against the CPU's, from the same irradiance.
    let cpu = lightmap(&b.atlas, &b.elements, &b.solution.irradiance, &bake_options);
    let scale = cpu.texels.iter().flatten().fold(0.0f32, |m, x| m.max(x.abs()));
    let worst = (cpu.texels.iter().flatten())
        .zip(b.lightmap.texels.iter().flatten())
        .map(|(c, g)| (c - g).abs())
        .fold(0.0, f32::max);
    let defined = |m: &umbra::radiosity::bake::Lightmap| m.texels.iter().filter(|t| t[3] == 1.0).count();
    println!(
        "lightmap {}×{}: {} texels defined ({} elements), the GPU's differ from the CPU's by {:.1e} of the largest",
        cpu.width,
        cpu.height,
        defined(&b.lightmap),
        b.elements.elements.len(),
        worst / scale
    );
    assert_eq!(defined(&b.lightmap), defined(&cpu));
    assert!(defined(&cpu) > b.elements.elements.len(), "no texel dilated");
    // Equal on lavapipe; a GPU may divide the dilation's sums a rounding
    // away (GLSL's division is within 2.5 ulp).
    assert!(worst <= 1e-6 * scale, "the GPU's lightmap differs by {worst}");
    let block = scene.objects.iter().position(|o| o.name == "tall block").unwrap();
    let faces: Vec<usize> = (0..b.elements.elements.len())
        .filter(|&i| b.atlas.triangles[b.elements.elements[i].triangle].object == block)
        .collect();
    let ratio = |toward: f64| {
        let face: Vec<usize> =
            faces.iter().copied().filter(|&i| b.elements.elements[i].normal.x * toward > 0.9).collect();
        let e: glam::DVec3 = face.iter().map(|&i| b.solution.irradiance[i]).sum();
        e.x / e.y
    };
    let (red, green) = (ratio(1.0), ratio(-1.0));
    println!("the tall block's irradiance, red over green: {red:.3} facing the red wall, {green:.3} facing the green");
    assert!(red > 1.5 * green, "no colour bleeding: {red} vs {green}");
    // The oracle's own view of the same lightmap data.
    let lightmap = umbra::reference::lightmap::Lightmap {
        width: baked.width,
        height: baked.height,
        texels: &baked.texels,
        positions: &baked.positions,
    };
    let reference = umbra::reference::raycast::render_baked(&lit, &plan.technique, 128, 128, Some(&lightmap))
        .display(plan.frame.exposure as f64);
    let mean = common::flip_mean(&reference, &frame.ldr, 128, 128, None);
    println!("mean FLIP, GPU render through the lightmap vs the CPU reference through it: {mean:.5}");
    assert!(mean < common::FLIP_THRESHOLD, "{mean}");
    let golden = "cornell-radiosity.png";
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        common::write_png(&common::golden(golden), 128, 128, &reference);
    }
    common::assert_matches_golden(golden, &frame);
}

/// The bake's irradiance against the same iteration in f64 over G from
/// rays (`reference::form_factors::hemicube_row`) and L_e at the
/// collocation points, all from the CPU's elements: the whole GPU pipeline
/// (elements, macroelements, hemicubes, assembly, solve) against a CPU path
/// that shares only the atlas.
#[test]
fn the_bakes_irradiance_is_the_cpu_iteration_over_ray_cast_rows() {
    use umbra::radiosity::bake::{bake, emission, BakeOptions};
    use umbra::radiosity::matrix::Sparse;
    use umbra::radiosity::solve::{averaging_rows, iterate_on_cpu};
    let scene = umbra::scene::cornell::cornell_box();
    let options = BakeOptions { texel: 0.1, ..Default::default() };
    let b = common::with_gpu(|ctx| bake(ctx, &scene, &options, &mut |_, _| {}).unwrap());
    let cube = options.hemicube();
    let pixels = cube.pixels();
    // The same texels and numbering (elements_found_on_the_gpu_are_the_cpus).
    let e = elements(&scene, &b.atlas, options.macro_size);
    assert!(e.texel_element == b.elements.texel_element);
    let rows: Vec<Row> = (e.elements.iter())
        .map(|x| {
            let row = umbra::reference::form_factors::hemicube_row(&b.atlas, &e, x, (&cube, &pixels));
            row.into_iter().map(|(m, g)| (m as u32, g as f32)).collect()
        })
        .collect();
    let reflectance: Vec<glam::DVec3> = e.elements.iter().map(|x| x.reflectance).collect();
    let (g, a) = (Sparse::from_rows(&rows), averaging_rows(&e));
    let (_, cpu) = iterate_on_cpu((&g, &a), &emission(&scene, &e, true), &reflectance, options.iterations);
    // The ceiling above the light quad sees its back 0.1 mm away, nearer
    // than the hemicube's near plane (a thousandth of a texel): the GPU
    // clips what the rays see there. Hidden from every view; left out.
    let light = scene.objects.iter().position(|o| o.name == "light").unwrap();
    let (lo, hi) = (b.atlas.triangles.iter().filter(|t| t.object == light).flat_map(|t| t.world))
        .fold((glam::DVec3::INFINITY, glam::DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(p), hi.max(p)));
    let over_the_light = |p: glam::DVec3| p.x >= lo.x && p.x <= hi.x && p.z >= lo.z && p.z <= hi.z && p.y > hi.y;
    let kept: Vec<usize> = (0..cpu.len()).filter(|&i| !over_the_light(e.elements[i].point)).collect();
    let largest = cpu.iter().map(|e| e.max_element()).fold(0.0, f64::max);
    let differences: Vec<f64> =
        kept.iter().map(|&i| (b.solution.irradiance[i] - cpu[i]).abs().max_element() / largest).collect();
    let worst = differences.iter().copied().fold(0.0, f64::max);
    let mean = differences.iter().sum::<f64>() / differences.len() as f64;
    println!(
        "{} of {} elements (those over the light left out): the bake's irradiance against the CPU's over ray-cast rows differs by {:.2e} at most, {:.2e} on average, of the largest ({largest:.3})",
        kept.len(),
        cpu.len(),
        worst,
        mean
    );
    assert!(kept.len() + 8 > cpu.len(), "{} elements left out", cpu.len() - kept.len());
    assert!(differences.iter().all(|d| d.is_finite()));
    // A GPU row differs from its ray-cast twin by up to 0.65% of π (the
    // pixels on macroelement edges; the test above), so an irradiance may
    // differ by about that part of the largest. Except where a column of a
    // side face runs along an edge of the light quad: a side face's column
    // sees lines parallel to the element's normal, as the light's edges
    // are for the walls, so a column whose centres pass within the
    // rasteriser's subpixel snapping of such an edge (1.7e-3 pixel, measured) goes to the light
    // on the GPU and to the ceiling by the rays, or the reverse, as a whole:
    // measured once in 248 elements with the hemicubes turned (4 pixels,
    // 0.0031 of weight, × L_e = 17: 1.25% of the largest irradiance), at
    // most one such column in an element. The bulk: 5.4e-4 on average.
    let beyond = differences.iter().filter(|&&d| d > 1e-2).count();
    assert!(
        mean < 1e-3 && beyond * 100 <= differences.len(),
        "{beyond} elements differ by over 1e-2, {mean} on average"
    );
    assert!(worst < 2.5e-2, "the bake's irradiance differs by {worst} of the largest");
}

/// L_e on the GPU (4 × 4 samples a texel) against the f64 value at the
/// collocation points, shadowed through the GPU's BVH and the CPU's ray
/// caster, and unshadowed: emitters exactly, lit surfaces within the
/// lights' variation over a texel. Shadowed, the teapot's and the ball's
/// shadows take light from the floor that the unshadowed form gives it.
#[test]
fn emission_on_the_gpu_averages_what_the_cpu_gives_at_the_collocation_points() {
    let (mut scene, _) = common::asset("teapot.toml");
    scene.objects[0].material.emission = Vec3::new(0.5, 0.25, 0.125);
    let atlas = atlas::build(&scene, 0.04).unwrap();
    let e = elements(&scene, &atlas, 4);
    let gpu = common::with_gpu(|ctx| {
        let on = |shadowed| umbra::radiosity::emission::emission_on_gpu(ctx, &scene, &atlas, &e, shadowed).unwrap();
        [on(true), on(false)]
    });
    let floor = scene.objects.iter().position(|o| o.name == "floor").unwrap();
    let mut floor_sums = Vec::new();
    for (gpu, shadowed) in gpu.iter().zip([true, false]) {
        let cpu = umbra::radiosity::bake::emission(&scene, &e, shadowed);
        // Relative differences, sorted: a texel that the terminator, a
        // spot light's cone or a shadow's edge crosses is lit in part
        // where its collocation point is not (or the reverse), so the tail
        // is wide; the bulk must agree.
        let mut d: Vec<f64> =
            gpu.iter().zip(&cpu).map(|(g, c)| (*g - *c).abs().max_element() / c.max_element().max(1e-2)).collect();
        d.sort_by(f64::total_cmp);
        let at = |q: f64| d[((d.len() - 1) as f64 * q) as usize];
        // The floor's reflected L_e (less its emission) summed, GPU and CPU.
        let on_floor = |l: &[glam::DVec3]| -> f64 {
            (e.elements.iter().zip(l))
                .filter(|(x, _)| atlas.triangles[x.triangle].object == floor)
                .map(|(x, l)| l.y - x.emission.y)
                .sum()
        };
        let (g, c) = (on_floor(gpu), on_floor(&cpu));
        println!(
            "{} elements, {}: L_e GPU against CPU, relative difference median {:.2e}, 90% {:.2e}, 99% {:.2e}; the floor's sum {g:.3} (CPU {c:.3})",
            d.len(),
            if shadowed { "shadowed" } else { "unshadowed" },
            at(0.5),
            at(0.9),
            at(0.99)
        );
        assert!(at(0.5) < 0.01 && at(0.9) < 0.05, "median {}, 90% {}", at(0.5), at(0.9));
        assert!((g / c - 1.0).abs() < 0.01, "the floor's L_e: GPU {g}, CPU {c}");
        floor_sums.push(c);
    }
    // The shadows of the teapot and the ball (the sun's and the point
    // light's fall on the floor) take a measurable part of its light.
    assert!(floor_sums[0] < 0.95 * floor_sums[1], "shadowed {} vs unshadowed {}", floor_sums[0], floor_sums[1]);
    // The Cornell box's light quad emits exactly (17, 12, 4); nothing else does.
    let cornell = umbra::scene::cornell::cornell_box();
    let atlas = atlas::build(&cornell, 0.05).unwrap();
    let e = elements(&cornell, &atlas, 4);
    let gpu =
        common::with_gpu(|ctx| umbra::radiosity::emission::emission_on_gpu(ctx, &cornell, &atlas, &e, true).unwrap());
    for (x, l) in e.elements.iter().zip(&gpu) {
        assert!((*l - x.emission).abs().max_element() < 1e-5, "{l} vs {}", x.emission);
    }
}

/// A lightmap written and read back is the same, and a scene it was not
/// baked for refuses it by name; a missing sidecar is refused too.
#[test]
fn a_lightmap_file_round_trips_and_refuses_another_scene() {
    use umbra::radiosity::bake::{baked_input, lightmap, read_lightmap, write_lightmap, BakeOptions};
    let scene = closed_box(0.5, 1.0);
    let options = BakeOptions { texel: 0.25, ..Default::default() };
    let atlas = atlas::build(&scene, options.texel).unwrap();
    let e = elements(&scene, &atlas, 2);
    let irradiance: Vec<glam::DVec3> = (0..e.elements.len()).map(|i| glam::DVec3::splat(i as f64 * 0.01)).collect();
    let map = lightmap(&atlas, &e, &irradiance, &options);
    let dir = common::fresh_dir("lightmap-file");
    let path = dir.join("box.exr");
    write_lightmap(&map, &path).unwrap();
    let back = read_lightmap(&path).unwrap();
    assert_eq!(back, map);
    assert!(baked_input(&scene, &back).is_ok());
    let mut other = scene.clone();
    other.objects.pop();
    let err = baked_input(&other, &back).unwrap_err().to_string();
    assert!(err.contains("bake this scene"), "{err}");
    std::fs::remove_file(dir.join("box.exr.bake")).unwrap();
    let err = read_lightmap(&path).unwrap_err().to_string();
    assert!(err.contains("box.exr") && err.contains("bake it again"), "{err}");
    // Writing fails with the same error type, naming the file.
    let err = write_lightmap(&map, &dir.join("missing").join("box.exr")).unwrap_err().to_string();
    assert!(err.contains("box.exr.bake") && err.contains("cannot write it"), "{err}");
}
