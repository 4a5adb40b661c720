//! Radiosity (issue: radiosity; lecture section 51): the hemicube's form
//! factors against closed forms. Rows of G come from
//! `reference::form_factors::hemicube_row` (a ray per pixel centre, the
//! exact Lambert weights of `radiosity::hemicube`), are assembled into
//! F = (1/A) Σ Aᵢ Σⱼ Gᵢⱼ / π over the elements of the lightmap
//! (`radiosity::atlas`, `radiosity::elements`), and compared with:
//! two parallel, directly opposed unit squares at distance 1 (0.199825),
//! two perpendicular unit squares sharing an edge (0.200044), a
//! differential element under a coaxial parallel disc of radius r = h
//! (0.5). The table over hemicube sizes is printed; the lecture's 36 must
//! be within 2%.
//!
//! The GPU's rows (`radiosity::form_factors`: hemicubes rasterised block by
//! block, reduced in compute) must equal the ray-cast rows, sum to π in a
//! closed box (within 1%) and never exceed it, and give reciprocal form
//! factors between the Cornell box's walls (A_i F_ij = A_j F_ji within 3%).
//! The solve must match the same iteration in f64, converge geometrically,
//! give L_e with ρ = 0 and keep a closed box's energy balance; the GPU's
//! elements and macroelements must be the CPU's; an empty scene must be
//! refused. L_e, the lightmap and whole bakes: tests/radiosity_bake.rs.

mod common;

use common::quads::{closed_box, quad, scene_of};

use glam::Vec3;
use umbra::radiosity::atlas;
use umbra::radiosity::elements::elements;
use umbra::radiosity::form_factors::FormFactors;
use umbra::radiosity::hemicube::Hemicube;
use umbra::radiosity::matrix::Row;
use umbra::reference::form_factors::{assembled, parallel_rectangles, perpendicular_rectangles, point_to_disc};
use umbra::scene::{Material, Mesh, Object, Scene};

fn disc(radius: f32, height: f32, segments: usize) -> Object {
    let mut mesh = Mesh::default();
    let centre = Vec3::new(0.0, height, 0.0);
    for k in 0..segments {
        let at = |k: usize| {
            let a = k as f32 / segments as f32 * std::f32::consts::TAU;
            centre + Vec3::new(radius * a.cos(), 0.0, radius * a.sin())
        };
        // Counter-clockwise seen from below (facing -y).
        mesh.positions.extend_from_slice(&[centre, at(k), at(k + 1)]);
        mesh.normals.extend_from_slice(&[Vec3::NEG_Y; 3]);
    }
    Object::new("disc", mesh, Material::lambert(Vec3::splat(0.5), Vec3::ZERO))
}

/// Two parallel, directly opposed unit squares at distance 1, facing.
fn parallel_plates() -> Vec<Object> {
    vec![
        quad("a", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]], [0.5, 1.0, 0.5]),
        quad("b", [[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]], [0.5, 0.0, 0.5]),
    ]
}

/// F from object 0 to object 1 of a two-object scene at `texel` m.
fn form_factor(objects: Vec<Object>, texel: f64, resolution: u32) -> f64 {
    let scene = scene_of(objects);
    let atlas = atlas::build(&scene, texel).unwrap();
    let e = elements(&scene, &atlas, 1);
    let object = |i: usize| atlas.triangles[e.elements[i].triangle].object;
    let from: Vec<usize> = (0..e.elements.len()).filter(|&i| object(i) == 0).collect();
    let mut to: Vec<usize> =
        (0..e.elements.len()).filter(|&i| object(i) == 1).map(|i| e.elements[i].macroelement).collect();
    to.sort();
    to.dedup();
    assembled(&atlas, &e, &Hemicube::new(resolution), &from, &to)
}

#[test]
fn hemicube_form_factors_match_the_closed_forms_within_two_percent() {
    let perpendicular = || {
        vec![
            quad("floor", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]], [0.5, 1.0, 0.5]),
            quad("wall", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]], [0.5, 0.5, 1.0]),
        ]
    };
    let point = || {
        let e = 0.005;
        vec![
            quad("point", [[-e, 0.0, -e], [e, 0.0, -e], [e, 0.0, e], [-e, 0.0, e]], [0.0, 1.0, 0.0]),
            disc(1.0, 1.0, 256),
        ]
    };
    type Case<'a> = (&'a str, &'a dyn Fn() -> Vec<Object>, f64, f64);
    let cases: [Case; 3] = [
        ("parallel unit squares, distance 1", &parallel_plates, 0.1, parallel_rectangles(1.0, 1.0, 1.0)),
        ("perpendicular unit squares, shared edge", &perpendicular, 0.1, perpendicular_rectangles(1.0, 1.0, 1.0)),
        ("element under a disc, r = h = 1", &point, 0.01, point_to_disc(1.0, 1.0)),
    ];
    println!("| case | closed form | N = 8 | N = 16 | N = 36 | N = 72 |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for (label, objects, texel, exact) in cases {
        let errors: Vec<f64> =
            [8, 16, 36, 72].iter().map(|&n| (form_factor(objects(), texel, n) - exact) / exact).collect();
        let cells: Vec<String> = errors.iter().map(|e| format!("{:+.2}%", 100.0 * e)).collect();
        println!("| {label} | {exact:.6} | {} |", cells.join(" | "));
        assert!(errors[2].abs() < 0.02, "{label}: {:.2}% at the default size", 100.0 * errors[2]);
        // Pixel-centre sampling aliases, so the error is not monotone; the
        // largest cube's error is below the two smallest ones' worst (it
        // levels off at the elements' own collocation error).
        let (small, large) = (errors[0].abs().max(errors[1].abs()), errors[3].abs());
        assert!(large < small, "{label}: no better at 72 than at 8 and 16: {errors:?}");
    }
}

/// The scene's lightmap, elements and every row of G, assembled on the GPU
/// `block` rows at a time into pages of `page` entries (or as few as the
/// block allows).
fn gpu_rows(
    scene: &Scene,
    texel: f64,
    macro_size: u32,
    (block, page): (usize, u64),
) -> (atlas::Atlas, umbra::radiosity::elements::Elements, Vec<Row>) {
    let atlas = atlas::build(scene, texel).unwrap();
    let e = elements(scene, &atlas, macro_size);
    let (rows, pages): (Vec<Row>, usize) = common::with_gpu(|ctx| {
        let g =
            FormFactors::new(ctx, &atlas, &e, Hemicube::new(36)).unwrap().matrix(block, page, &mut |_| {}).unwrap().0;
        let s = g.read(ctx).unwrap();
        ((0..s.rows()).map(|i| s.row_entries(i)).collect(), g.pages.len())
    });
    let entries: usize = rows.iter().map(Vec::len).sum();
    println!("G of {}: {} rows, {entries} entries in {pages} pages", scene.name, rows.len());
    if page < u64::MAX {
        let blocks = rows.len().div_ceil(block);
        assert!(
            pages > 2 && pages < blocks,
            "{pages} pages of {blocks} blocks: the test should fill pages with blocks"
        );
    }
    (atlas, e, rows)
}

/// As the bake assembles G: 64 rows a block, pages as large as the device takes.
const BAKE_LIKE: (usize, u64) = (64, u64::MAX);

/// F from the elements of object `a` to those of object `b`, from rows.
fn assembled_from_rows(
    atlas: &atlas::Atlas,
    e: &umbra::radiosity::elements::Elements,
    rows: &[Row],
    a: usize,
    b: usize,
) -> f64 {
    let object = |i: usize| atlas.triangles[e.elements[i].triangle].object;
    let targets: std::collections::HashSet<u32> =
        (0..e.elements.len()).filter(|&i| object(i) == b).map(|i| e.elements[i].macroelement as u32).collect();
    let (mut area, mut sum) = (0.0, 0.0);
    for i in (0..e.elements.len()).filter(|&i| object(i) == a) {
        area += e.elements[i].area;
        sum += e.elements[i].area
            * rows[i].iter().filter(|(m, _)| targets.contains(m)).map(|(_, g)| *g as f64).sum::<f64>();
    }
    sum / area / std::f64::consts::PI
}

/// The largest difference, as a fraction of π, between a GPU row and the
/// ray-cast row of the same element (every `step`-th element): the pixels
/// that differ are those whose centres lie on a macroelement's edge, where
/// rasterisation and the ray test may disagree.
fn worst_row_difference(
    atlas: &atlas::Atlas,
    e: &umbra::radiosity::elements::Elements,
    rows: &[Row],
    step: usize,
) -> f64 {
    let (cube, mut worst) = (Hemicube::new(36), 0.0f64);
    let pixels = cube.pixels();
    for (i, row) in rows.iter().enumerate().step_by(step) {
        let cpu = umbra::reference::form_factors::hemicube_row(atlas, e, &e.elements[i], (&cube, &pixels));
        let mut diff = 0.0;
        for &(m, g) in row {
            let c = cpu.iter().find(|(k, _)| *k == m as usize).map_or(0.0, |(_, g)| *g);
            diff += (g as f64 - c).abs();
        }
        diff += cpu.iter().filter(|(k, _)| !row.iter().any(|(m, _)| *m as usize == *k)).map(|(_, g)| g).sum::<f64>();
        worst = worst.max(diff / std::f64::consts::PI);
    }
    worst
}

#[test]
fn the_gpus_rows_are_the_ray_cast_rows_and_give_the_closed_form() {
    let plates = scene_of(parallel_plates());
    let (atlas, e, rows) = gpu_rows(&plates, 0.1, 1, BAKE_LIKE);
    let worst = worst_row_difference(&atlas, &e, &rows, 1);
    let f = assembled_from_rows(&atlas, &e, &rows, 0, 1);
    let exact = parallel_rectangles(1.0, 1.0, 1.0);
    println!("GPU rows: F = {f:.6} against {exact:.6} ({:+.2}%); the worst row differs from its ray-cast twin by {:.3}% of π", 100.0 * (f / exact - 1.0), 100.0 * worst);
    assert!((f / exact - 1.0).abs() < 0.02);
    assert!(worst < 0.02, "a GPU row differs by {worst} of π from the ray-cast one");
    // In the Cornell box, where the light quad hangs 0.1 mm under the
    // ceiling (depth precision decides which of them a pixel sees).
    let cornell = umbra::scene::cornell::cornell_box();
    let (atlas, e, rows) = gpu_rows(&cornell, 0.1, 2, BAKE_LIKE);
    let worst = worst_row_difference(&atlas, &e, &rows, 7);
    println!(
        "Cornell box, every 7th of {} elements: the worst GPU row differs by {:.3}% of π",
        e.elements.len(),
        100.0 * worst
    );
    assert!(worst < 0.02, "a Cornell row differs by {worst} of π from the ray-cast one");
    // What the floor sees of the light, entry by entry.
    let light = cornell.objects.iter().position(|o| o.name == "light").unwrap();
    let light_macros: Vec<u32> = (0..e.elements.len())
        .filter(|&i| atlas.triangles[e.elements[i].triangle].object == light)
        .map(|i| e.elements[i].macroelement as u32)
        .collect();
    let floor = cornell.objects.iter().position(|o| o.name == "floor").unwrap();
    let cube = Hemicube::new(36);
    let pixels = cube.pixels();
    let seen = |row: &[(usize, f64)]| {
        row.iter().filter(|(m, _)| light_macros.contains(&(*m as u32))).map(|(_, g)| g).sum::<f64>()
    };
    let mut worst_light = 0.0f64;
    for i in (0..e.elements.len()).filter(|&i| atlas.triangles[e.elements[i].triangle].object == floor) {
        let cpu = seen(&umbra::reference::form_factors::hemicube_row(&atlas, &e, &e.elements[i], (&cube, &pixels)));
        let gpu_row: Vec<(usize, f64)> = rows[i].iter().map(|&(m, g)| (m as usize, g as f64)).collect();
        let gpu = seen(&gpu_row);
        if cpu == 0.0 {
            // Under a block: neither sees the light.
            assert!(gpu == 0.0, "element {i} sees {gpu} of a light its rays do not reach");
            continue;
        }
        worst_light = worst_light.max((gpu - cpu).abs() / cpu);
    }
    println!(
        "the floor's view of the light quad: the GPU's differs from the rays' by {:.2}% at most",
        100.0 * worst_light
    );
    assert!(worst_light < 0.1, "the GPU sees the light quad differently: {worst_light}");
}

/// With a macroelement per element, m is past the 2048 columns that
/// scatter.comp's 64 invocations walk a word of 32 each: each walks
/// several words, and the rows must still be the ray-cast ones.
#[test]
fn rows_of_more_than_2048_columns_are_the_ray_cast_rows() {
    let cornell = umbra::scene::cornell::cornell_box();
    let (atlas, e, rows) = gpu_rows(&cornell, 0.03, 1, BAKE_LIKE);
    assert!(e.macroelements > 2048, "{} macroelements", e.macroelements);
    let worst = worst_row_difference(&atlas, &e, &rows, 41);
    println!("Cornell box, m = {}, every 41st row: the worst differs by {:.3}% of π", e.macroelements, 100.0 * worst);
    assert!(worst < 0.02, "a row differs by {worst} of π from the ray-cast one");
}

/// The GPU's elements (texel coverage blended over each triangle's box,
/// the largest piece's triangle, flags and a prefix sum) are the CPU's:
/// the same texels, the same triangles, their areas and collocation points
/// within f32's rounding (ties between two triangles' equal pieces aside);
/// thin triangles (a disc of 256 sectors) included; every collocation point
/// on its triangle.
#[test]
fn elements_found_on_the_gpu_are_the_cpus() {
    use umbra::radiosity::elements::texel_elements;
    let cornell = umbra::scene::cornell::cornell_box();
    let (teapot, _) = common::asset("teapot.toml");
    let disc = scene_of(vec![disc(1.0, 1.0, 256)]);
    for (scene, texel) in [(&cornell, 0.05), (&cornell, 0.013), (&teapot, 0.02), (&disc, 0.01)] {
        let atlas = atlas::build(scene, texel).unwrap();
        let cpu = texel_elements(scene, &atlas);
        let gpu = common::with_gpu(|ctx| umbra::radiosity::coverage::elements_on_gpu(ctx, scene, &atlas).unwrap());
        let same_texels =
            cpu.texel_element.iter().zip(&gpu.texel_element).filter(|(c, g)| c.is_some() == g.is_some()).count();
        let (mut other_triangle, mut area, mut point) = (0, 0.0f64, 0.0f64);
        for g in &gpu.elements {
            let Some(c) = cpu.texel_element[(g.y * atlas.width + g.x) as usize].map(|i| &cpu.elements[i as usize])
            else {
                continue;
            };
            let t = &atlas.triangles[g.triangle];
            let [a, b, c3] = t.world;
            let on = [(a, b), (b, c3), (c3, a)].iter().all(|&(p, q)| (q - p).cross(g.point - p).dot(t.normal) >= -1e-6);
            assert!(on && (g.point - a).dot(t.normal).abs() < 1e-5, "a collocation point off its triangle");
            if c.triangle != g.triangle {
                // A tie: the two triangles' pieces of the texel are as large.
                let piece = |i: usize| {
                    let square = umbra::geom::polygon::texel(g.x as f64, g.y as f64);
                    umbra::geom::polygon::area(&umbra::geom::polygon::clip(&square, &atlas.triangles[i].lightmap_ccw()))
                };
                let (mine, theirs) = (piece(g.triangle), piece(c.triangle));
                assert!((mine - theirs).abs() <= 1e-5 * theirs, "not a tie: {mine} against {theirs}");
                other_triangle += 1;
                continue;
            }
            area = area.max((g.area - c.area).abs() / (texel * texel));
            point = point.max((g.point - c.point).length() / texel);
        }
        println!(
            "{} at {texel} m: {} elements on the CPU, {} on the GPU; {} of {} texels agree on use; {other_triangle} pick another triangle; areas within {area:.1e} texel², points within {point:.1e} texel",
            scene.name,
            cpu.elements.len(),
            gpu.elements.len(),
            same_texels,
            cpu.texel_element.len()
        );
        assert_eq!(same_texels, cpu.texel_element.len());
        assert!(cpu.texel_element == gpu.texel_element, "elements numbered differently");
        assert_eq!(gpu.elements.len(), cpu.elements.len());
        // f32 keeps a vertex within about 1e-7 texel of the texel it is
        // clipped against; areas summed over many slivers (the disc's 256
        // sectors meet in one texel) and their centroids lose more.
        assert!(area < 1e-4 && point < 1e-3, "areas {area} texel², points {point} texel");
    }
}

/// A scene with nothing to bake is refused by name, before any GPU pass.
#[test]
fn a_scene_without_triangles_is_refused() {
    use umbra::radiosity::bake::{bake, BakeOptions};
    let empty = scene_of(Vec::new());
    let message = common::with_gpu(|ctx| bake(ctx, &empty, &BakeOptions::default(), &mut |_, _| {}).err())
        .expect("an empty scene baked")
        .to_string();
    println!("{message}");
    assert!(message.contains("`test`") && message.contains("no surface to bake"), "{message}");
}

/// The GPU's macroelements (sorting network, flags, prefix sums) are the
/// CPU's, number for number, for 18 charts and 62, cells of one
/// texel or several.
#[test]
fn macroelements_numbered_on_the_gpu_are_the_cpus() {
    use umbra::radiosity::elements::texel_elements;
    let cornell = umbra::scene::cornell::cornell_box();
    let (teapot, _) = common::asset("teapot.toml");
    for (scene, texel, macro_size) in [(&cornell, 0.05, 4), (&cornell, 0.02, 1), (&teapot, 0.04, 2)] {
        let atlas = atlas::build(scene, texel).unwrap();
        let cpu = elements(scene, &atlas, macro_size);
        let mut gpu = texel_elements(scene, &atlas);
        common::with_gpu(|ctx| umbra::radiosity::macroelements::on_gpu(ctx, &atlas, &mut gpu, macro_size).unwrap());
        println!(
            "{}: {} charts, {}×{} texels, {} elements: {} macroelements of {macro_size}² texels on the GPU, {} on the CPU",
            scene.name,
            atlas.charts.len(),
            atlas.width,
            atlas.height,
            cpu.elements.len(),
            gpu.macroelements,
            cpu.macroelements
        );
        assert_eq!(gpu.macroelements, cpu.macroelements);
        let differ = cpu.elements.iter().zip(&gpu.elements).filter(|(c, g)| c.macroelement != g.macroelement).count();
        assert_eq!(differ, 0, "{differ} elements numbered differently");
    }
}

/// A made-up G of `n` elements, each its own macroelement: row i eight
/// columns spread over all of them, four shared with its neighbours i ± 1
/// … (those of i / 4) and four its own, and the first repeated, out of
/// column order (so the row blocks' merge meets shared heads, unsorted
/// rows and a column twice), summing to 2.7 (below π: a closed room's
/// rows sum to π). Each kernel's solve against the CPU's f64 iteration
/// (with `forced`, row blocks built whatever their fill, which is low
/// here); returns the kernel each ran.
fn made_up_solve_agrees_with_the_cpu(
    n: usize,
    kernels: &[umbra::radiosity::solve::Kernel],
    forced: bool,
) -> Vec<umbra::radiosity::solve::Kernel> {
    use umbra::radiosity::blocks::Blocks;
    use umbra::radiosity::matrix::{Matrix, Sparse};
    use umbra::radiosity::solve::{iterate_on_cpu, Kernel, Solver};
    let a = Sparse::from_rows(&(0..n).map(|j| vec![(j as u32, 1.0)]).collect::<Vec<Row>>());
    let rows: Vec<Row> = (0..n)
        .map(|i| {
            let shared = (0..4).map(|k| (7 * (i / 4) + 613 * k) % n);
            let own = (4..8).map(|k| (7 * i + 613 * k) % n);
            let mut row: Row = shared.chain(own).map(|j| (j as u32, 0.3)).collect();
            row.push((row[0].0, 0.3));
            row
        })
        .collect();
    let g = Sparse::from_rows(&rows);
    let emitted: Vec<glam::DVec3> =
        (0..n).map(|i| if i % 97 == 0 { glam::DVec3::new(4.0, 3.0, 2.0) } else { glam::DVec3::ZERO }).collect();
    let reflectance: Vec<glam::DVec3> = (0..n).map(|i| glam::DVec3::splat(0.2 + 0.6 * (i % 5) as f64 / 4.0)).collect();
    let iterations = 12;
    let (cpu, cpu_e) = iterate_on_cpu((&g, &a), &emitted, &reflectance, iterations);
    assert!(cpu.iter().filter(|l| l.x > 0.0).count() > n / 2, "the light reaches too few elements");
    let mut ran = Vec::new();
    for &kernel in kernels {
        let solution = common::with_gpu(|ctx| {
            let solver = Solver::with_kernel(ctx, kernel).unwrap();
            let mut gpu_g = Matrix::upload(ctx, &g, u64::MAX).unwrap();
            if forced && solver.kernel() == Kernel::Blocks {
                gpu_g.blocks = Some(Blocks::in_pages_of(ctx, &gpu_g, u64::MAX).unwrap());
            }
            solver.solve(ctx, (&gpu_g, &a), (&emitted, &reflectance), iterations, None).unwrap()
        });
        let kernel = solution.kernel;
        let rel = |a: glam::DVec3, b: glam::DVec3| (a - b).abs().max_element() / b.abs().max_element().max(1e-6);
        let worst = (0..n)
            .map(|i| rel(solution.radiance[i], cpu[i]).max(rel(solution.irradiance[i], cpu_e[i])))
            .fold(0.0, f64::max);
        println!("{n} macroelements, {kernel:?}: GPU against CPU, worst relative difference {worst:.2e}");
        assert!(worst < 1e-5, "{kernel:?}: {worst}");
        ran.push(kernel);
    }
    ran
}

/// The CSR gather reads x from a uniform block up to `UNIFORM_X`
/// macroelements and from a storage buffer past it: the test below takes
/// the first, this one the second; the bake's kernel reads the same G too.
#[test]
fn the_solve_past_the_uniform_range_agrees_with_the_cpu() {
    use umbra::radiosity::solve::{Kernel, Solver, KERNEL, UNIFORM_X};
    let bakes = common::with_gpu(|ctx| Solver::new(ctx).unwrap().kernel());
    let ran = made_up_solve_agrees_with_the_cpu(UNIFORM_X + 904, &[Kernel::Csr, KERNEL], true);
    assert_eq!(ran, [Kernel::Csr, bakes], "a solve did not take its solver's kernel");
    // Left to itself, the bake's solver finds row blocks of this G too
    // empty (four of its rows' eight columns shared) and reads packets.
    let fallback = if bakes == Kernel::Blocks { Kernel::Packets { subgroup: true } } else { bakes };
    assert_eq!(made_up_solve_agrees_with_the_cpu(UNIFORM_X + 904, &[KERNEL], false), [fallback]);
}

/// Packets hold columns in u16: up to 65,536 macroelements they run, past
/// it the solve reads the CSR; row blocks hold u32 columns and run on both
/// sides of it. Each agrees with the CPU.
#[test]
fn the_solve_on_both_sides_of_the_packets_u16_columns_agrees_with_the_cpu() {
    use umbra::radiosity::packets::MAX_COLUMNS;
    use umbra::radiosity::solve::{Kernel, Solver, KERNEL};
    // Where the device cannot run row blocks the bake's solver reads
    // packets, and so the CSR past the u16 columns.
    let asked = Kernel::Packets { subgroup: true };
    let (packets, bakes) =
        common::with_gpu(|ctx| (Solver::with_kernel(ctx, asked).unwrap().kernel(), Solver::new(ctx).unwrap().kernel()));
    let past = if bakes == Kernel::Blocks { Kernel::Blocks } else { Kernel::Csr };
    assert_eq!(made_up_solve_agrees_with_the_cpu(MAX_COLUMNS, &[asked, KERNEL], true), [packets, bakes]);
    assert_eq!(made_up_solve_agrees_with_the_cpu(MAX_COLUMNS + 1, &[asked, KERNEL], true), [Kernel::Csr, past]);
    // Left to itself past the u16 columns, the bake's solver reads row
    // blocks however empty (this G's are), not the CSR.
    assert_eq!(made_up_solve_agrees_with_the_cpu(MAX_COLUMNS + 1, &[KERNEL], false), [past]);
}

/// The Neumann series on the GPU against the same iteration in f64, and
/// two laws: with ρ = 0 the solution is L_e exactly; in a closed box of
/// albedo c the balance Σ A L (1 − c) = Σ A L_e holds (every watt emitted
/// or reflected lands somewhere in the box).
#[test]
fn the_solve_converges_geometrically_agrees_with_the_cpu_and_keeps_the_balance() {
    use umbra::radiosity::blocks::Blocks;
    use umbra::radiosity::matrix::{Matrix, Sparse};
    use umbra::radiosity::solve::{averaging_rows, iterate_on_cpu, Kernel, Solver};
    let scene = closed_box(0.5, 1.0);
    let (_, e, rows) = gpu_rows(&scene, 0.125, 2, BAKE_LIKE);
    let g = Sparse::from_rows(&rows);
    let a = averaging_rows(&e);
    let emitted: Vec<glam::DVec3> = e.elements.iter().map(|x| x.emission).collect();
    let reflectance: Vec<glam::DVec3> = e.elements.iter().map(|x| x.reflectance).collect();
    let black = vec![glam::DVec3::ZERO; reflectance.len()];
    // Sixteen steps: beyond, the residual reaches f32's rounding of L (1e-7).
    let iterations = 16;
    // G in pages of at most 1000 entries: a dispatch per page. The bake's
    // solver (row blocks, or packets where they would not pay), row blocks
    // whatever their fill with G's pages cut into pages of blocks of at
    // most 20 chunks, packets a subgroup a row and an invocation a row
    // (the fallbacks), and the CSR's, x in a uniform block.
    let others = [Kernel::Blocks, Kernel::Packets { subgroup: true }, Kernel::Packets { subgroup: false }, Kernel::Csr];
    let (solution, others, unreflected, pages, read_back, supported) = common::with_gpu(|ctx| {
        let solver = Solver::new(ctx).unwrap();
        let mut gpu_g = Matrix::upload(ctx, &g, 1000).unwrap();
        let s = solver.solve(ctx, (&gpu_g, &a), (&emitted, &reflectance), iterations, None).unwrap();
        if Blocks::supported(ctx) {
            let blocks = Blocks::in_pages_of(ctx, &gpu_g, 20).unwrap();
            println!("G's {} pages in {} pages of row blocks", gpu_g.pages.len(), blocks.pages.len());
            assert!(blocks.pages.len() > gpu_g.pages.len(), "no page of G was cut");
            gpu_g.blocks = Some(blocks);
        }
        let others = others.map(|k| {
            let other = Solver::with_kernel(ctx, k).unwrap();
            other.solve(ctx, (&gpu_g, &a), (&emitted, &reflectance), iterations, None).unwrap()
        });
        let unreflected = solver.solve(ctx, (&gpu_g, &a), (&emitted, &black), 3, None).unwrap();
        (s, others, unreflected, gpu_g.pages.len(), gpu_g.read(ctx).unwrap(), Blocks::supported(ctx))
    });
    println!("G: {} rows, {} entries in {pages} pages", g.rows(), g.nonzeros());
    // The closed box's rows share most columns (blocks' fill past
    // MIN_FILL): where the device runs them the bake's solver takes blocks.
    if supported {
        assert_eq!(solution.kernel, Kernel::Blocks, "the bake's solver passed over full row blocks");
    }
    assert!(pages > 10, "{pages} pages");
    assert!(read_back == g, "G uploaded in pages does not read back the same");
    let r = &solution.residuals;
    println!("residuals: {:?}", r.iter().map(|x| format!("{x:.2e}")).collect::<Vec<_>>());
    assert!(r.windows(2).all(|w| w[1] < w[0]), "the residual does not fall at every step");
    assert!(r[iterations - 1] < 1e-4 * r[0], "{} after {iterations} steps from {}", r[iterations - 1], r[0]);
    let (cpu, cpu_e) = iterate_on_cpu((&g, &a), &emitted, &reflectance, iterations);
    let rel = |a: glam::DVec3, b: glam::DVec3| (a - b).abs().max_element() / b.abs().max_element().max(1e-6);
    for solution in std::iter::once(&solution).chain(&others) {
        let kernel = solution.kernel;
        let worst = (0..cpu.len())
            .map(|i| rel(solution.radiance[i], cpu[i]).max(rel(solution.irradiance[i], cpu_e[i])))
            .fold(0.0, f64::max);
        println!("GPU ({kernel:?}) against CPU: worst relative difference {worst:.2e}");
        // f32 against f64: 5.8e-7 measured.
        assert!(worst < 1e-5, "{kernel:?}: {worst}");
    }
    assert!(
        unreflected.radiance.iter().zip(&emitted).all(|(l, le)| l.as_vec3() == le.as_vec3()),
        "rho = 0 must give L_e"
    );
    let sum = |v: &[glam::DVec3]| -> f64 { e.elements.iter().zip(v).map(|(x, l)| x.area * l.x).sum() };
    let balance = sum(&solution.radiance) * (1.0 - 0.5) / sum(&emitted);
    println!("closed box: Σ A L (1 − c) / Σ A L_e = {balance:.4}");
    // The closed box's rows sum to π within 0.5% (the test below): so much
    // of the energy may go astray.
    assert!((balance - 1.0).abs() < 0.005, "{balance}");
}

#[test]
fn rows_sum_to_pi_in_a_closed_box_and_never_exceed_it_in_the_cornell_box() {
    let (_, e, rows) = gpu_rows(&closed_box(0.5, 0.0), 0.125, 2, BAKE_LIKE);
    let sums: Vec<f64> = rows.iter().map(|r| r.iter().map(|(_, g)| *g as f64).sum()).collect();
    let (lo, hi) = sums.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &s| (lo.min(s), hi.max(s)));
    let pi = std::f64::consts::PI;
    println!("closed box, {} elements: row sums in [{:.5}, {:.5}] (π = {pi:.5})", e.elements.len(), lo, hi);
    assert!(e.elements.len() == 384);
    assert!((lo / pi - 1.0).abs() < 0.01 && (hi / pi - 1.0).abs() < 0.01);

    let cornell = umbra::scene::cornell::cornell_box();
    // Blocks of 16 rows into pages of 20000 entries: G in several pages,
    // each of several blocks, most starting past entry 0.
    let (atlas, e, rows) = gpu_rows(&cornell, 0.05, 2, (16, 20_000));
    let worst = rows.iter().map(|r| r.iter().map(|(_, g)| *g as f64).sum::<f64>()).fold(0.0f64, f64::max);
    println!(
        "Cornell box, {} elements, {} macroelements: the largest row sum is {worst:.5}",
        e.elements.len(),
        e.macroelements
    );
    assert!(worst <= pi * (1.0 + 1e-4), "a row sums to {worst} > π");
    // Reciprocity between whole walls: A_i F_ij = A_j F_ji.
    let index = |name: &str| cornell.objects.iter().position(|o| o.name == name).unwrap();
    let area = |o: usize| atlas.triangles.iter().filter(|t| t.object == o).map(|t| t.area()).sum::<f64>();
    for (a, b) in [
        ("floor", "ceiling"),
        ("floor", "back wall"),
        ("left wall (red)", "right wall (green)"),
        ("ceiling", "tall block"),
    ] {
        let (i, j) = (index(a), index(b));
        let (fij, fji) = (assembled_from_rows(&atlas, &e, &rows, i, j), assembled_from_rows(&atlas, &e, &rows, j, i));
        let (x, y) = (area(i) * fij, area(j) * fji);
        println!("{a} and {b}: A F = {x:.5}, {y:.5} ({:+.2}%)", 100.0 * (x / y - 1.0));
        assert!((x / y - 1.0).abs() < 0.03, "{a} and {b}: {x} vs {y}");
    }
}
