//! Implicit surfaces on the GPU (src/render/implicit.rs) against the CPU
//! twin (geom/implicit), on lavapipe with validation on: a sampled sphere
//! and a cluster of metaballs by marching cubes and by marching
//! tetrahedra give the same vertices (to f32 rounding) in the same order
//! and the same index lists, and closed meshes in the half-edge check.

mod common;

use glam::DVec3;
use umbra::geom::implicit::field::{Ball, Combine, Field, Primitive, Sdf};
use umbra::geom::implicit::{polygonise, Grid, Method, Surface};
use umbra::scene::halfedge::HalfEdgeMesh;

fn fields() -> Vec<(&'static str, Grid)> {
    let sphere = Field::Sdf(Sdf {
        shapes: vec![Primitive::Sphere { centre: DVec3::new(0.013, -0.021, 0.007), radius: 0.8 }],
        combine: Combine::Union,
        subtract: vec![],
    });
    let balls = [(-0.35, 0.0, 0.0), (0.35, 0.1, 0.0), (0.0, 0.45, 0.2), (0.05, -0.3, -0.3)].map(|(x, y, z)| Ball {
        centre: DVec3::new(x, y, z),
        radius: 0.6,
        strength: 1.0,
    });
    let (lo, hi) = (DVec3::splat(-1.0), DVec3::splat(1.0));
    vec![
        ("sphere", Grid::sample(&sphere, 0.0, lo, hi, [20, 18, 22])),
        ("metaballs", Grid::sample(&Field::Metaballs(balls.to_vec()), 0.3, lo, hi, [24, 24, 24])),
    ]
}

fn assert_same(name: &str, method: Method, gpu: &Surface, cpu: &Surface) {
    assert_eq!(gpu.positions.len(), cpu.positions.len(), "{name} {method:?}: vertex counts");
    assert_eq!(gpu.indices, cpu.indices, "{name} {method:?}: index lists");
    let worst =
        |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).map(|(p, q)| (*p - *q).abs().max_element()).fold(0.0, f64::max);
    let (dp, dn) = (worst(&gpu.positions, &cpu.positions), worst(&gpu.normals, &cpu.normals));
    println!(
        "{name} {method:?}: {} vertices, {} triangles, same indices; largest differences: position {dp:.2e}, normal {dn:.2e}",
        cpu.positions.len(),
        cpu.triangle_count()
    );
    assert!(dp < 1e-5 && dn < 1e-4, "{name} {method:?}: GPU vertices differ from the CPU's");
}

#[test]
fn gpu_polygonisation_equals_the_cpu_twin_and_is_closed() {
    common::with_gpu(|ctx| {
        for (name, grid) in fields() {
            for method in [Method::Cubes, Method::Tetrahedra] {
                let cpu = polygonise(&grid, method);
                let gpu = umbra::render::implicit::polygonise(ctx, &grid, method).expect("GPU polygonisation");
                assert_same(name, method, &gpu, &cpu);
                let (positions, _) = gpu.triangle_soup();
                let mesh = HalfEdgeMesh::from_triangles(&positions, 1e-7);
                assert_eq!(mesh.degenerate_triangles, 0, "{name} {method:?}");
                assert!(
                    mesh.is_closed_manifold(),
                    "{name} {method:?}: {} open and {} non-manifold edges",
                    mesh.open_edges.len(),
                    mesh.non_manifold_edges.len()
                );
                println!("{name} {method:?}: closed, Euler characteristic {}", mesh.euler_characteristic());
                assert_eq!(mesh.euler_characteristic(), 2, "{name} {method:?}: a sphere's topology");
            }
        }
    });
}

/// assets/implicit_blob.raw: 16³ u8 samples over [0, 1]³ of a density
/// falling off from two overlapping balls (255 at their centres, 128 at
/// radius 0.3 and 0.22), x fastest.
fn blob_volume() -> Vec<u8> {
    let n = 16;
    let centres = [(DVec3::new(0.45, 0.35, 0.5), 0.3), (DVec3::new(0.55, 0.68, 0.45), 0.22)];
    (0..n * n * n)
        .map(|k| {
            let p = DVec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64) / (n - 1) as f64;
            let density = centres.iter().map(|(c, r)| 1.0 - 0.5 * (p - *c).length() / r).fold(0.0, f64::max);
            (255.0 * density.clamp(0.0, 1.0)).round() as u8
        })
        .collect()
}

/// The committed volume is the generator's (set UMBRA_WRITE_ASSETS=1 to
/// write it after changing the generator).
#[test]
fn the_committed_raw_volume_is_the_generators() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/implicit_blob.raw");
    if std::env::var_os("UMBRA_WRITE_ASSETS").is_some() {
        std::fs::write(&path, blob_volume()).unwrap();
    }
    assert_eq!(std::fs::read(&path).expect("assets/implicit_blob.raw"), blob_volume());
}

/// assets/implicit.toml loads, every implicit object a closed mesh.
#[test]
fn the_implicit_asset_loads_closed_surfaces() {
    let (scene, _) = common::asset("implicit.toml");
    for o in scene.objects.iter().filter(|o| o.name != "floor") {
        let mesh = HalfEdgeMesh::from_triangles(&o.mesh.positions, 1e-7);
        println!(
            "{}: {} triangles, Euler characteristic {}",
            o.name,
            o.mesh.triangle_count(),
            mesh.euler_characteristic()
        );
        assert!(mesh.is_closed_manifold() && mesh.degenerate_triangles == 0, "{}", o.name);
        assert!(o.mesh.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5), "{}: unit normals", o.name);
    }
    let genus_one = scene.objects.iter().find(|o| o.name == "torus").unwrap();
    assert_eq!(HalfEdgeMesh::from_triangles(&genus_one.mesh.positions, 1e-7).euler_characteristic(), 0);
}
