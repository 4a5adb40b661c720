//! The radiosity bake on real scenes (issue 17 item 6; lecture section
//! 51): the project's textured glTF scene (textures, a hierarchy, a
//! blended pane and an alpha-masked fence) and its larger courtyard model
//! (about 5,000 triangles, over a hundred charts, twelve instances of one
//! mesh), baked at a coarse texel with validation on; at the default texel
//! both stay within every limit the bake has (elements, lightmap side,
//! storage-buffer range), which the atlas alone bounds; and the committed
//! courtyard is what its generator writes.

mod common;

use umbra::radiosity::atlas::{self, MAX_SIDE};
use umbra::radiosity::bake::{bake, BakeOptions};
use umbra::radiosity::coverage::MAX_ELEMENTS;

#[test]
fn the_committed_courtyard_is_what_its_generator_writes() {
    // `cargo test` builds the examples beside the test binaries.
    let exe = std::env::current_exe().unwrap();
    let generator = exe.parent().unwrap().parent().unwrap().join("examples").join("make_courtyard");
    let dir = common::fresh_dir("courtyard");
    let status = std::process::Command::new(&generator).arg(&dir).status().expect("run the generator");
    assert!(status.success());
    let assets = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join("courtyard");
    for name in ["scene.gltf", "scene.bin", "paving.png"] {
        let made = std::fs::read(dir.join(name)).unwrap();
        let committed = std::fs::read(assets.join(name)).unwrap();
        assert!(made == committed, "assets/courtyard/{name} differs: run `cargo run --example make_courtyard`");
    }
}

/// At the default texel the lightmap of each scene fits every limit: at
/// most MAX_ELEMENTS texels (so at most that many elements), sides within
/// MAX_SIDE, RGBA f32 texels within lavapipe's 128 MiB storage range.
#[test]
fn the_real_scenes_stay_within_the_bakes_limits_at_the_default_texel() {
    for name in ["textured.toml", "courtyard.toml"] {
        let (scene, _) = common::asset(name);
        let atlas = atlas::build(&scene, BakeOptions::default().texel).unwrap();
        let texels = atlas.width as usize * atlas.height as usize;
        println!(
            "{name}: {} triangles, {} charts, lightmap {}×{} at the default texel",
            atlas.triangles.len(),
            atlas.charts.len(),
            atlas.width,
            atlas.height
        );
        assert!(texels <= MAX_ELEMENTS, "{name}: {texels} texels");
        assert!(atlas.width <= MAX_SIDE && atlas.height <= MAX_SIDE);
        assert!(16 * texels <= 128 << 20, "{name}: {texels} texels");
    }
}

#[test]
fn the_textured_gltf_scene_and_the_courtyard_bake_at_a_coarse_texel() {
    for (name, texel, min_charts, min_triangles) in
        [("textured.toml", 0.2, 1 + 3 * 6 + 2, 40), ("courtyard.toml", 0.12, 12 * 6 + 20, 4000)]
    {
        let (scene, _) = common::asset(name);
        // A coarse hemicube too: this is about the scenes, not the form
        // factors' accuracy (tests/radiosity.rs), and t_G scales with it.
        let options = BakeOptions { texel, resolution: 12, ..Default::default() };
        let b = common::with_gpu(|ctx| bake(ctx, &scene, &options, &mut |_, _| {}).unwrap());
        let n = b.elements.elements.len();
        println!(
            "{name} at {texel} m: {} triangles, {} charts, {n} elements in {}×{} ({:.1}% of it used), {} nonzeros of G",
            b.atlas.triangles.len(),
            b.atlas.charts.len(),
            b.atlas.width,
            b.atlas.height,
            100.0 * b.packing(),
            b.nonzeros
        );
        assert!(b.atlas.triangles.len() >= min_triangles && b.atlas.charts.len() >= min_charts);
        // The solve converged to a finite, non-negative light everywhere,
        // and lit most of the scene.
        let last = b.solution.residuals.last().copied().unwrap();
        assert!(last <= 1e-4 * b.solution.radiance.iter().map(|l| l.max_element()).fold(0.0, f64::max));
        assert!(b.solution.irradiance.iter().all(|e| e.is_finite() && e.min_element() >= 0.0));
        let lit = b.solution.irradiance.iter().filter(|e| e.max_element() > 0.0).count();
        assert!(lit > n / 2, "{lit} of {n} elements receive light");
        // The textured ground's elements average its texture: several
        // reflectances, not the material's one.
        let ground = scene.objects.iter().position(|o| o.name.starts_with("ground")).unwrap();
        let mut reflectances: Vec<[u64; 3]> = (b.elements.elements.iter())
            .filter(|e| b.atlas.triangles[e.triangle].object == ground)
            .map(|e| e.reflectance.to_array().map(|c| (c * 1e4).round() as u64))
            .collect();
        reflectances.sort_unstable();
        reflectances.dedup();
        assert!(reflectances.len() > 3, "{name}: the ground's reflectances {reflectances:?}");
    }
}
