//! The lecture's geometry as scene objects (issue 19): every asset of its
//! families renders on lavapipe with validation on (any message fails),
//! its golden image is the CPU reference's own (tests/common's
//! `golden_is_reference`: blessed from the reference only) and the GPU's
//! render matches it by FLIP; then with shadow maps, and with shadow
//! volumes (silhouettes of closed meshes; open ones face by face), which
//! the f64 reference's shadow rays must match too (volumes are exact;
//! maps are filtered, so their FLIP against the rays is printed, not
//! bounded).

mod common;

use common::with;
use umbra::scene::halfedge::HalfEdgeMesh;
use umbra::settings::{OpenCasters, Shadows};

/// The families' assets.
const ASSETS: &[&str] = &["curves.toml", "surfaces.toml", "subdivision.toml", "deform.toml", "implicit.toml"];

const SIZE: (u32, u32) = (100, 75);

fn closed(scene: &umbra::scene::Scene) -> bool {
    scene.objects.iter().all(|o| HalfEdgeMesh::from_triangles(&o.world_mesh().positions, 1e-6).is_closed_manifold())
}

#[test]
fn every_geometry_asset_renders_as_its_reference_golden_with_and_without_shadows() {
    for name in ASSETS {
        let (scene, settings) = common::asset(name);
        let settings = with(settings, |s| s.size.code(SIZE));
        let golden = format!("geometry-{}.png", name.trim_end_matches(".toml"));
        common::golden_is_reference(&golden, &scene, &settings);
        let frame = common::render(scene.clone(), &settings);
        common::assert_matches_golden(&golden, &frame);

        let maps = with(settings.clone(), |s| s.shadows.code(Shadows::Maps));
        let options = common::plan(&scene, &maps).frame;
        let reference = common::reference(&scene, &maps).display(options.exposure as f64);
        let frame = common::render(scene.clone(), &maps);
        let mean = common::flip_mean(&reference, &frame.ldr, options.width, options.height, None);
        println!("{name}: shadow maps against the reference's shadow rays: mean FLIP {mean:.5}");

        // Closed results cast silhouette volumes; open ones (a ground
        // plane, a lattice, an open patch) cast the lecture's elementary
        // volume face by face.
        let volumes = with(settings.clone(), |s| {
            s.shadows.code(Shadows::Volumes);
            if !closed(&scene) {
                s.open_casters.code(OpenCasters::Faces);
            }
        });
        let label = format!("{name} with shadow volumes ({} casters)", if closed(&scene) { "closed" } else { "open" });
        common::assert_matches_reference(&scene, &volumes, &label);
    }
}
