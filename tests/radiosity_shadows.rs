//! Shadowed direct light in the radiosity bake (issue 17 item 2; lecture
//! section 51.6, whose L_0 ignores occlusion): in the teapot scene the
//! floor in the teapot's shadow is darker than the floor beside it, by
//! what the oracles predict. The prediction at a floor element i is the
//! balance L_i = L_e,i + c_i/π Σ_m G_im (A L)_m with L_e from the f64
//! ray-cast oracle (`bake::emission`, shadowed through `reference::shadow`)
//! and row i of G from rays through the hemicube's pixels
//! (`reference::form_factors::hemicube_row`), gathering the bake's own
//! radiance L: neither shares the GPU's shadow rays, BVH or hemicube
//! raster. The GPU's L_e and BVH traversal are checked element by element
//! in tests/radiosity.rs; the BVH's CPU side against brute force in
//! `raytrace::bvh`.

mod common;

use glam::DVec3;
use umbra::radiosity::bake::{bake, emission, BakeOptions};
use umbra::radiosity::elements::{elements, Elements};

/// L_e (f64) at the elements' collocation points moved by `shift`.
fn emission_at(scene: &umbra::scene::Scene, e: &Elements, shift: DVec3, shadowed: bool) -> Vec<DVec3> {
    let mut moved = e.clone();
    moved.elements.iter_mut().for_each(|x| x.point += shift);
    emission(scene, &moved, shadowed)
}

#[test]
fn the_floor_in_the_teapots_shadow_is_as_dark_as_the_ray_cast_oracles_predict() {
    // The teapot scene with a coarser teapot (1024 triangles, not 6400),
    // a 5 cm texel and a hemicube of 12, so that the ray-cast rows (every
    // pixel against every triangle) stay cheap; the GPU and the rays use
    // the same hemicube pixels.
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/teapot.toml")).unwrap();
    assert!(text.contains("density = 10"));
    let path = common::fresh_dir("radiosity-shadows").join("teapot.toml");
    std::fs::write(&path, text.replace("density = 10", "density = 4")).unwrap();
    let scene = umbra::settings::file::load(&path).unwrap().0;
    let options = BakeOptions { texel: 0.05, resolution: 12, ..Default::default() };
    let b = common::with_gpu(|ctx| bake(ctx, &scene, &options, &mut |_, _| {}).unwrap());
    let e = elements(&scene, &b.atlas, options.macro_size);
    assert!(e.texel_element == b.elements.texel_element, "the GPU's elements are the CPU's");
    let floor = scene.objects.iter().position(|o| o.name == "floor").unwrap();
    let teapot = scene.objects.iter().position(|o| o.name == "teapot").unwrap();
    let axis = {
        let p: Vec<glam::Vec3> = scene.objects[teapot].world_positions().collect();
        let (lo, hi) = p.iter().fold((glam::Vec3::MAX, glam::Vec3::MIN), |(lo, hi), &q| (lo.min(q), hi.max(q)));
        ((lo + hi) / 2.0).as_dvec3() * DVec3::new(1.0, 0.0, 1.0)
    };
    // The floor's top within 40 cm of the teapot, classified by the f64
    // oracle at the collocation point and half a texel off it each way
    // (a texel the shadow's edge crosses is neither): in the shadow of
    // every light that lights its surroundings (below 15% of the
    // unshadowed light), or lit by all of them, evenly over the texel.
    let half = options.texel / 2.0;
    let shifts = [DVec3::ZERO, DVec3::X * half, -DVec3::X * half, DVec3::Z * half, -DVec3::Z * half];
    let lit: Vec<Vec<DVec3>> = shifts.iter().map(|&s| emission_at(&scene, &e, s, true)).collect();
    let open: Vec<Vec<DVec3>> = shifts.iter().map(|&s| emission_at(&scene, &e, s, false)).collect();
    let (mut under, mut beside) = (Vec::new(), Vec::new());
    for (i, x) in e.elements.iter().enumerate() {
        let near = x.point.distance(axis) < 0.4;
        if !(near && b.atlas.triangles[x.triangle].object == floor && x.normal.y > 0.9) {
            continue;
        }
        let dark = (0..shifts.len()).all(|s| lit[s][i].max_element() < 0.15 * open[s][i].max_element());
        // Where the unshadowed light bends over the texel (a spot light's
        // cone), its 4 × 4 samples' mean is not the centre's value; a
        // gradient averages out.
        let off_centre = (1..shifts.len()).map(|s| open[s][i]).sum::<DVec3>() / 4.0 - open[0][i];
        let even = off_centre.abs().max_element() < 0.005 * open[0][i].max_element();
        let bright = even && (0..shifts.len()).all(|s| (lit[s][i] - open[s][i]).abs().max_element() == 0.0);
        if dark {
            under.push(i);
        } else if bright {
            beside.push(i);
        }
    }
    // Eight of each, spread over them.
    let spread =
        |ids: Vec<usize>| -> Vec<usize> { (0..8).filter_map(|k| ids.get(k * ids.len() / 8).copied()).collect() };
    let (all_under, all_beside) = (under.len(), beside.len());
    let (under, beside) = (spread(under), spread(beside));
    // The balance at those elements: L_e (f64) + c/π × the ray-cast row of
    // G against A L, L the bake's radiance.
    let averaged: Vec<DVec3> = {
        let mut x = vec![DVec3::ZERO; e.macroelements];
        for (j, (m, w)) in e.averaging().into_iter().enumerate() {
            x[m] += b.solution.radiance[j] * w;
        }
        x
    };
    let cube = options.hemicube();
    let pixels = cube.pixels();
    let le = &lit[0];
    let predicted = |i: usize| -> DVec3 {
        let row = umbra::reference::form_factors::hemicube_row(&b.atlas, &e, &e.elements[i], (&cube, &pixels));
        let gathered: DVec3 = row.iter().map(|&(m, g)| averaged[m] * g).sum();
        le[i] + e.elements[i].reflectance / std::f64::consts::PI * gathered
    };
    let mean = |ids: &[usize], f: &dyn Fn(usize) -> DVec3| ids.iter().map(|&i| f(i)).sum::<DVec3>() / ids.len() as f64;
    let baked = |i: usize| b.solution.radiance[i];
    let (bake_under, bake_beside) = (mean(&under, &baked), mean(&beside, &baked));
    let (oracle_under, oracle_beside) = (mean(&under, &predicted), mean(&beside, &predicted));
    // Each element's difference from its balance, of the light beside.
    let worst = (under.iter().chain(&beside))
        .map(|&i| (baked(i) - predicted(i)).abs().max_element() / oracle_beside.max_element())
        .fold(0.0, f64::max);
    let ratio = |a: DVec3, b: DVec3| a.element_sum() / b.element_sum();
    println!(
        "{} elements; the floor near the teapot: {} in its shadow, {} lit by every light (8 of each compared); radiance in the shadow {:.4} \
         (oracle {:.4}), beside it {:.4} (oracle {:.4}); shadow / beside {:.3} (oracle {:.3}); worst element {:.2}%",
        b.elements.elements.len(),
        all_under,
        all_beside,
        bake_under.element_sum() / 3.0,
        oracle_under.element_sum() / 3.0,
        bake_beside.element_sum() / 3.0,
        oracle_beside.element_sum() / 3.0,
        ratio(bake_under, bake_beside),
        ratio(oracle_under, oracle_beside),
        100.0 * worst
    );
    assert!(all_under >= 8 && all_beside >= 8, "{all_under} in the shadow, {all_beside} beside");
    // The shadow is there (the unshadowed bake's floor is lit alike), and
    // as deep as predicted: each element within 1% (of the light beside)
    // of its balance (0.34% measured), the ratio within 0.01 (0.000).
    assert!(ratio(oracle_under, oracle_beside) < 0.5, "the oracle sees no shadow");
    assert!(worst < 0.01, "an element differs from its balance by {worst}");
    let gap = (ratio(bake_under, bake_beside) - ratio(oracle_under, oracle_beside)).abs();
    assert!(
        gap < 0.01,
        "shadow / beside: bake {} vs oracle {}",
        ratio(bake_under, bake_beside),
        ratio(oracle_under, oracle_beside)
    );
}
