//! Analytic primitives of issue 18 (lecture sections 60 and 61): CSG solids
//! by interval lists (`raytrace::csg`) against analytic interval answers for
//! each operation and against `reference::csg`'s point-membership ray caster
//! (random trees, and a golden image); a scene file's `shape = "csg"`; and
//! the GLSL twins of CSG and of the ray–Bézier patch hits, run in a compute
//! pass on lavapipe with validation on, against the CPU (the patches' own
//! CPU tests are tests/raytrace_bezier.rs).

mod common;
mod prims;

use glam::{DMat4, DVec3};
use prims::{collapsed_edge_rays, random_tree, teapot, teapot_rays, transformed, Lcg};
use umbra::geom::bezier::{horner, patch_point};
use umbra::raytrace::bezier::Patches;
use umbra::raytrace::csg::{Csg, CsgError, CsgHit, Primitive, Solids, MAX_PRIMITIVES};
use umbra::reference::csg as oracle;

fn hit(tree: &Csg, o: DVec3, d: DVec3) -> Option<CsgHit> {
    Solids::new(std::slice::from_ref(tree)).unwrap().closest_hit(o, d, 0.0, f64::INFINITY)
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-12
}

/// Both hits of the ray: the first entry, and the exit found from just past it.
fn entry_and_exit(tree: &Csg, o: DVec3, d: DVec3) -> (CsgHit, CsgHit) {
    let solids = Solids::new(std::slice::from_ref(tree)).unwrap();
    let entry = solids.closest_hit(o, d, 0.0, f64::INFINITY).expect("an entry");
    let exit = solids.closest_hit(o, d, entry.t, f64::INFINITY).expect("an exit");
    eprintln!(
        "entry t {:.15} normal {:?} leaf {}; exit t {:.15} normal {:?} leaf {}",
        entry.t, entry.normal, entry.primitive, exit.t, exit.normal, exit.primitive
    );
    (entry, exit)
}

#[test]
fn union_enters_at_the_first_sphere_and_leaves_at_the_second() {
    let tree = Csg::union(
        Csg::Leaf(Primitive::sphere(DVec3::new(-0.5, 0.0, 0.0), 1.0, 7)),
        Csg::Leaf(Primitive::sphere(DVec3::new(0.5, 0.0, 0.0), 1.0, 9)),
    );
    let (o, d) = (DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
    let (entry, exit) = entry_and_exit(&tree, o, d);
    assert_eq!((entry.t, entry.primitive, entry.material, entry.front), (3.5, 0, 7, true));
    assert!(close(entry.normal, DVec3::NEG_X));
    assert_eq!((exit.t, exit.primitive, exit.material, exit.front), (6.5, 1, 9, false));
    assert!(close(exit.normal, DVec3::X));
    // From inside, where the spheres overlap: the exit through the second.
    let inside = hit(&tree, DVec3::ZERO, DVec3::X).unwrap();
    assert_eq!((inside.t, inside.primitive, inside.front), (1.5, 1, false));
    // Across both at x = 0: one interval of half-length √0.75.
    let across = entry_and_exit(&tree, DVec3::new(0.0, 0.0, 5.0), DVec3::NEG_Z);
    assert!((across.0.t - (5.0 - 0.75f64.sqrt())).abs() < 1e-12 && (across.1.t - (5.0 + 0.75f64.sqrt())).abs() < 1e-12);
}

#[test]
fn intersection_of_a_cube_and_a_sphere_takes_whichever_surface_is_inner() {
    let tree = Csg::intersection(
        Csg::Leaf(Primitive::cuboid(DVec3::ZERO, DVec3::ONE, 1)),
        Csg::Leaf(Primitive::sphere(DVec3::ZERO, 1.25, 2)),
    );
    // Through a face's centre the cube is inner: x = ±1.
    let (entry, exit) = entry_and_exit(&tree, DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
    assert_eq!((entry.t, entry.material, exit.t, exit.material), (4.0, 1, 6.0, 1));
    assert!(close(entry.normal, DVec3::NEG_X) && close(exit.normal, DVec3::X));
    // Along the diagonal the sphere is inner: |p| = 1.25, normal radial.
    let d = DVec3::ONE.normalize();
    let (entry, exit) = entry_and_exit(&tree, -d * 5.0, d);
    assert!((entry.t - 3.75).abs() < 1e-12 && (exit.t - 6.25).abs() < 1e-12);
    assert_eq!((entry.material, exit.material), (2, 2));
    assert!(close(entry.normal, -d) && close(exit.normal, d));
    // Outside the sphere, inside the cube's slab: a miss.
    assert_eq!(hit(&tree, DVec3::new(0.95, 0.95, 5.0), DVec3::NEG_Z), None);
}

#[test]
fn difference_drills_a_cylinder_through_a_box_with_reversed_normals() {
    let tree = Csg::difference(
        Csg::Leaf(Primitive::cuboid(DVec3::ZERO, DVec3::ONE, 1)),
        Csg::Leaf(Primitive::cylinder(DVec3::ZERO, 0.5, 2.0, 2)),
    );
    let solids = Solids::new(std::slice::from_ref(&tree)).unwrap();
    let (o, d) = (DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
    // [-1, -0.5] and [0.5, 1]: in at the box, out into the hole, back in
    // from the hole, out of the box.
    let expect = [
        (4.0, 0, DVec3::NEG_X, true),
        (4.5, 1, DVec3::X, false),
        (5.5, 1, DVec3::NEG_X, true),
        (6.0, 0, DVec3::X, false),
    ];
    let mut t = 0.0;
    for (k, (et, leaf, normal, front)) in expect.into_iter().enumerate() {
        let h = solids.closest_hit(o, d, t, f64::INFINITY).unwrap_or_else(|| panic!("endpoint {k}"));
        eprintln!("endpoint {k}: t {} leaf {} normal {:?} front {}", h.t, h.primitive, h.normal, h.front);
        assert_eq!((h.t, h.primitive, h.front), (et, leaf, front), "endpoint {k}");
        assert!(close(h.normal, normal), "endpoint {k}: {:?}", h.normal);
        t = h.t;
    }
    assert_eq!(solids.closest_hit(o, d, t, f64::INFINITY), None);
    // Down the hole: nothing; beside it, the box's top.
    assert_eq!(hit(&tree, DVec3::new(0.0, 5.0, 0.0), DVec3::NEG_Y), None);
    let top = hit(&tree, DVec3::new(0.75, 5.0, 0.0), DVec3::NEG_Y).unwrap();
    assert_eq!((top.t, top.primitive), (4.0, 0));
    assert!(close(top.normal, DVec3::Y));
    // A subtracted difference flips twice: A − (B − C) shows C's surface
    // outward where C fills B's hole.
    let plug = Csg::difference(
        Csg::Leaf(Primitive::cuboid(DVec3::ZERO, DVec3::ONE, 1)),
        Csg::difference(
            Csg::Leaf(Primitive::cuboid(DVec3::ZERO, DVec3::splat(0.5), 2)),
            Csg::Leaf(Primitive::sphere(DVec3::ZERO, 0.25, 3)),
        ),
    );
    let (o, d) = (DVec3::new(-5.0, 0.0, 0.0), DVec3::X);
    let solids = Solids::new(std::slice::from_ref(&plug)).unwrap();
    let ts: Vec<(f64, u32, bool)> = std::iter::successors(solids.closest_hit(o, d, 0.0, f64::INFINITY), |h| {
        solids.closest_hit(o, d, h.t, f64::INFINITY)
    })
    .map(|h| {
        let outward = if h.front { -d } else { d };
        assert!(h.normal.dot(outward) > 0.999, "t {}: the normal {:?} is not the solid's outward one", h.t, h.normal);
        (h.t, h.primitive, h.front)
    })
    .collect();
    eprintln!("A − (B − C) along x: {ts:?}");
    assert_eq!(
        ts,
        [(4.0, 0, true), (4.5, 1, false), (4.75, 2, true), (5.25, 2, false), (5.5, 1, true), (6.0, 0, false)]
    );
}

#[test]
fn transformed_leaves_hit_where_their_placed_surfaces_are() {
    // A cube turned 45° about y: the same square either way round; from
    // z = 0.2 along x it is entered through the face x − z = −√2.
    let turned = Primitive::cuboid(DVec3::ZERO, DVec3::ONE, 0).transformed(DMat4::from_rotation_y(45f64.to_radians()));
    let h = hit(&Csg::Leaf(turned), DVec3::new(-5.0, 0.0, 0.2), DVec3::X).unwrap();
    eprintln!("turned cube: t {} normal {:?}", h.t, h.normal);
    assert!((h.t - (5.0 - 2f64.sqrt() + 0.2)).abs() < 1e-12);
    assert!((h.normal - DVec3::new(-1.0, 0.0, 1.0).normalize()).length() < 1e-12);
    // An ellipsoid (a sphere scaled by (2, 1, 1)): the normal is W⁻ᵀ's.
    let ellipsoid = Primitive::sphere(DVec3::ZERO, 1.0, 0).transformed(DMat4::from_scale(DVec3::new(2.0, 1.0, 1.0)));
    let h = hit(&Csg::Leaf(ellipsoid), DVec3::new(1.0, 5.0, 0.0), DVec3::NEG_Y).unwrap();
    let y = 0.75f64.sqrt();
    assert!((h.t - (5.0 - y)).abs() < 1e-12, "t {}", h.t);
    assert!((h.normal - DVec3::new(0.25, y, 0.0).normalize()).length() < 1e-12, "{:?}", h.normal);
}

#[test]
fn a_solid_of_more_leaves_than_the_bound_is_refused_by_name() {
    let leaf = || Csg::Leaf(Primitive::sphere(DVec3::ZERO, 1.0, 0));
    let mut tree = leaf();
    for _ in 0..MAX_PRIMITIVES {
        tree = Csg::union(tree, leaf());
    }
    let e = Solids::new(&[leaf(), tree]).unwrap_err();
    assert_eq!(e, CsgError::TooManyPrimitives { solid: 1, leaves: MAX_PRIMITIVES + 1 });
    assert!(e.to_string().contains("split it into several solids"), "{e}");
    let flat = Primitive::cuboid(DVec3::ZERO, DVec3::new(1.0, 0.0, 1.0), 0);
    assert_eq!(Solids::new(&[Csg::Leaf(flat)]), Err(CsgError::Degenerate { solid: 0, primitive: 0 }));
}

#[test]
fn random_trees_hit_where_point_membership_says_the_boundary_is() {
    let mut rng = Lcg(18);
    let (mut hits, mut misses, mut worst_t, mut worst_n) = (0, 0, 0.0f64, 0.0f64);
    for _ in 0..60 {
        let leaves = 2 + (rng.unit() * (MAX_PRIMITIVES - 1) as f64) as usize;
        let tree = random_tree(&mut rng, leaves);
        let solids = Solids::new(std::slice::from_ref(&tree)).unwrap();
        for _ in 0..40 {
            let o = rng.direction() * 6.0;
            let d = (rng.vec(-1.0, 1.0) - o).normalize();
            let got = solids.closest_hit(o, d, 0.0, f64::INFINITY);
            let want = oracle::hit(&tree, o, d, 0.0);
            match (got, want) {
                (None, None) => misses += 1,
                (Some(g), Some(w)) => {
                    hits += 1;
                    worst_t = worst_t.max((g.t - w.t).abs());
                    worst_n = worst_n.max((g.normal - w.normal).length());
                    assert_eq!((g.material, g.front), (w.material, w.entering), "tree {tree:?}\nray {o:?} {d:?}");
                }
                (g, w) => panic!("interval lists {g:?}, point membership {w:?}\ntree {tree:?}\nray {o:?} {d:?}"),
            }
        }
    }
    eprintln!("random CSG trees: {hits} hits, {misses} misses; worst |Δt| {worst_t:.2e}, worst |Δn| {worst_n:.2e}");
    assert!(hits > 500 && misses > 100, "the cases exercise too little");
    assert!(worst_t < 1e-9 && worst_n < 1e-9);
}

/// The golden test's solid (`csg::drilled_ball`).
fn golden_solid() -> Csg {
    umbra::raytrace::csg::drilled_ball()
}

const VIEW: oracle::View =
    oracle::View { eye: DVec3::new(2.2, 1.6, 2.8), target: DVec3::new(0.0, -0.2, 0.0), fov_y_deg: 40.0 };
const LIGHT: DVec3 = DVec3::new(3.0, 4.0, 2.0);
const SIZE: u32 = 128;

/// The golden image from the reference (written with UMBRA_BLESS=1),
/// checked to be the reference's; returns its pixels and the rays.
fn golden_csg() -> (Vec<u8>, Vec<(DVec3, DVec3)>) {
    let tree = golden_solid();
    let rays = oracle::primary_rays(&VIEW, SIZE, SIZE);
    let hits: Vec<_> = rays.iter().map(|(o, d)| oracle::hit(&tree, *o, *d, 0.0)).collect();
    let reference = oracle::shade(&rays, &hits, LIGHT);
    let path = common::golden("csg.png");
    if std::env::var("UMBRA_BLESS").is_ok_and(|v| v == "1") {
        common::write_png(&path, SIZE, SIZE, &reference);
    }
    let (w, h, stored) = common::read_png(&path);
    assert_eq!((w, h), (SIZE, SIZE));
    let max = stored.iter().zip(&reference).map(|(a, b)| a.abs_diff(*b)).max().unwrap();
    assert!(max <= 1, "tests/golden/csg.png is not the reference's image (max difference {max} levels): rebless it");
    (stored, rays)
}

/// The hits of `Solids` as the reference's shading takes them.
fn as_surface(h: Option<CsgHit>) -> Option<oracle::SurfaceHit> {
    h.map(|h| oracle::SurfaceHit { t: h.t, normal: h.normal, material: h.material, entering: h.front })
}

fn assert_flip(label: &str, golden: &[u8], image: &[u8]) -> f32 {
    let mean = common::flip_mean(golden, image, SIZE, SIZE, None);
    eprintln!("mean FLIP, {label} vs golden csg.png: {mean:.6} (threshold {})", common::FLIP_THRESHOLD);
    if mean >= common::FLIP_THRESHOLD {
        let out = common::output_dir();
        common::write_png(&out.join(format!("csg.{label}.png")), SIZE, SIZE, image);
        panic!("{label}: mean FLIP {mean} >= {}: see target/test-output/csg.{label}.png", common::FLIP_THRESHOLD);
    }
    mean
}

#[test]
fn the_csg_golden_image_is_the_reference_and_the_interval_lists_draw_it() {
    let (golden, rays) = golden_csg();
    let solids = Solids::new(&[golden_solid()]).unwrap();
    let hits: Vec<_> = rays.iter().map(|(o, d)| as_surface(solids.closest_hit(*o, *d, 0.0, f64::INFINITY))).collect();
    let covered = hits.iter().filter(|h| h.is_some()).count();
    eprintln!("csg golden: {covered} of {} pixels on the solid", rays.len());
    assert!(covered > rays.len() / 5);
    assert_flip("cpu", &golden, &oracle::shade(&rays, &hits, LIGHT));
}

/// A hit as prims_test.comp writes it.
#[derive(Debug, Clone, Copy)]
struct GpuHit {
    t: f64,
    normal: DVec3,
    uv: (f64, f64),
    id: u32,
    material: u32,
    front: bool,
}

/// Runs shaders/raytrace/prims_test.comp over each batch of rays (mode 0:
/// the CSG solids, 1: the patches) in one frame graph, validation on.
fn gpu_hits(solids: &Solids, patches: &Patches, batches: &[(u32, &[(DVec3, DVec3)])]) -> Vec<Vec<Option<GpuHit>>> {
    use ash::vk;
    use gpu_allocator::MemoryLocation;
    use umbra::graph::{Access, FrameGraph};
    use umbra::vk::bytes::{f32s, of_f32, of_u32, word};
    use umbra::vk::pipeline::Pipeline;
    use umbra::vk::reflect::shaders;
    use umbra::vk::Buffer;
    common::with_gpu(|ctx| {
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let upload = |name: &str, bytes: &[u8]| Buffer::with_data(ctx, name, storage, bytes).unwrap();
        let scene: Vec<Buffer> = (solids.gpu_buffers().into_iter().chain(patches.gpu_buffers()))
            .map(|(name, bytes)| upload(name, &bytes))
            .collect();
        let pipeline = Pipeline::compute(ctx, "prims test", &shaders::RAYTRACE_PRIMS_TEST_COMP).unwrap();
        let mut io = Vec::new();
        for (k, (_, rays)) in batches.iter().enumerate() {
            let floats: Vec<f32> = (rays.iter())
                .flat_map(|(o, d)| [o.x, o.y, o.z, 0.0, d.x, d.y, d.z, f64::INFINITY].map(|x| x as f32))
                .collect();
            let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
            let size = 48 * rays.len() as u64;
            let hits =
                Buffer::new(ctx, &format!("prims test hits {k}"), size, usage, MemoryLocation::GpuToCpu).unwrap();
            io.push((upload(&format!("prims test rays {k}"), &of_f32(&floats)), hits));
        }
        {
            let mut graph = FrameGraph::new();
            let uploaded = Some(Access::TransferDst);
            let bound: Vec<_> = scene.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
            for ((mode, rays), (ray_buffer, hit_buffer)) in batches.iter().zip(&io) {
                let r = graph.import_buffer(ray_buffer, uploaded, None);
                let h = graph.import_buffer(hit_buffer, None, Some(Access::HostRead));
                let n = rays.len() as u32;
                let pass = bound
                    .iter()
                    .fold(graph.compute_pass(&format!("prims test, mode {mode}"), &pipeline), |p, b| p.read(*b));
                pass.read(r).write(h).constants(&of_u32(&[n, *mode, 0, 0])).dispatch([n, 1, 1]);
            }
            graph.execute(ctx).unwrap();
        }
        io.iter_mut()
            .map(|(_, hits)| {
                let bytes = hits.read().unwrap();
                let f = f32s(&bytes);
                (0..bytes.len() / 48)
                    .map(|i| {
                        let v = |c: usize| f[12 * i + c] as f64;
                        (v(3) >= 0.0).then(|| GpuHit {
                            t: v(3),
                            normal: DVec3::new(v(0), v(1), v(2)),
                            uv: (v(4), v(5)),
                            id: word(&bytes, 12 * i + 8),
                            material: word(&bytes, 12 * i + 9),
                            front: word(&bytes, 12 * i + 10) == 1,
                        })
                    })
                    .collect()
            })
            .collect()
    })
}

#[test]
fn the_glsl_twins_hit_as_the_cpu_does() {
    // Several random solids at once (the nearest over solids), random rays.
    let mut rng = Lcg(61);
    let trees: Vec<Csg> = (0..6)
        .map(|k| {
            let shift =
                DMat4::from_translation(DVec3::new(2.5 * (k % 3) as f64 - 2.5, 2.5 * (k / 3) as f64 - 1.25, 0.0));
            let tree = random_tree(&mut rng, 2 + k % (MAX_PRIMITIVES - 1));
            transformed(tree, shift)
        })
        .collect();
    let solids = Solids::new(&trees).unwrap();
    // From in front, each through a point near one solid's centre.
    let csg_rays: Vec<(DVec3, DVec3)> = (0..2000)
        .map(|_| {
            let o = DVec3::new(rng.range(-5.0, 5.0), rng.range(-4.0, 4.0), 8.0);
            let centre = solids.solids[(rng.unit() * trees.len() as f64) as usize];
            let target = (centre.lo + centre.hi) / 2.0 + rng.vec(-0.7, 0.7);
            (o, (target - o).normalize())
        })
        .collect();
    let (golden, image_rays) = golden_csg();
    let image_solids = Solids::new(&[golden_solid()]).unwrap();
    let patches = teapot();
    let mut teapot_rays = teapot_rays(300);
    teapot_rays.extend(collapsed_edge_rays().into_iter().map(|(o, d, _)| (o, d)));
    let [csg, image, bezier]: [Vec<Option<GpuHit>>; 3] = {
        let mut out = gpu_hits(&solids, &patches, &[(0, &csg_rays), (1, &teapot_rays)]);
        let image = gpu_hits(&image_solids, &patches, &[(0, &image_rays)]).remove(0);
        let bezier = out.remove(1);
        [out.remove(0), image, bezier]
    };

    // CSG: the same leaf, material and side, t and normal to f32's rounding.
    let (mut hits, mut disagree, mut worst_t, mut worst_n) = (0, 0, 0.0f64, 0.0f64);
    for ((o, d), g) in csg_rays.iter().zip(&csg) {
        let c = solids.closest_hit(*o, *d, 0.0, f64::INFINITY);
        match (c, g) {
            (None, None) => {}
            (Some(c), Some(g)) if (c.primitive, c.material, c.front) == (g.id, g.material, g.front) => {
                hits += 1;
                worst_t = worst_t.max((c.t - g.t).abs() / c.t);
                worst_n = worst_n.max((c.normal - g.normal).length());
            }
            (c, g) => {
                disagree += 1;
                eprintln!("CSG ray {o:?} {d:?}: CPU {c:?}, GPU {g:?}");
            }
        }
    }
    eprintln!("GLSL CSG: {hits} hits agree, {disagree} of {} rays disagree; worst relative |Δt| {worst_t:.2e}, worst |Δn| {worst_n:.2e}", csg_rays.len());
    assert!(hits > 800, "the rays exercise too little");
    assert!(disagree * 500 <= csg_rays.len(), "more than 0.2% of the rays disagree (edges within f32 rounding)");
    assert!(worst_t < 5e-6 && worst_n < 2e-4);

    // The golden image from the GPU's hits.
    let hits: Vec<_> = image
        .iter()
        .map(|h| h.map(|h| oracle::SurfaceHit { t: h.t, normal: h.normal, material: h.material, entering: h.front }))
        .collect();
    assert_flip("gpu", &golden, &oracle::shade(&image_rays, &hits, LIGHT));

    // Bézier: on the patch (f64 Horner at the GPU's (u, v)), and as the CPU.
    let (mut hits, mut grazing, mut on_patch, mut worst_t, mut worst_uv) = (0, 0, 0.0f64, 0.0f64, 0.0f64);
    for ((o, d), g) in teapot_rays.iter().zip(&bezier) {
        let (c, _) = patches.closest_hit(*o, *d, 0.0, f64::INFINITY);
        match (c, g) {
            (None, None) => {}
            (Some(c), Some(g)) => {
                hits += 1;
                let p = &patches.patches[g.id as usize];
                let on = patch_point(&p.net, g.uv.0, g.uv.1, horner);
                on_patch = on_patch.max((on - (*o + *d * g.t)).length() / p.size());
                worst_t = worst_t.max((c.t - g.t).abs() / c.t);
                // (u, v) is unique where the patch is regular: on a collapsed
                // edge any v is the same point.
                let (pu, pv) = umbra::geom::bezier::patch_partials(&p.net, c.u, c.v);
                if c.patch == g.id && pu.length() > 1e-6 && pv.length() > 1e-6 {
                    worst_uv = worst_uv.max((c.u - g.uv.0).abs().max((c.v - g.uv.1).abs()));
                }
            }
            (c, g) => {
                let cos = c.map(|c| c.normal.dot(*d).abs()).unwrap_or(0.0);
                eprintln!("teapot ray {o:?} {d:?}: CPU {c:?}, GPU {g:?}");
                assert!(c.is_none() || cos < 0.2, "only a grazing ray may hit on one side and miss on the other");
                grazing += 1;
            }
        }
    }
    eprintln!("GLSL Bézier: {hits} hits agree, {grazing} grazing disagree; worst |p(u,v) − hit| / size {on_patch:.2e}, relative |Δt| {worst_t:.2e}, |Δ(u,v)| {worst_uv:.2e} where the patch is regular");
    assert!(hits > 150 && grazing * 100 <= teapot_rays.len());
    assert!(on_patch < 1e-5, "a GPU hit off its patch by {on_patch:.2e} of its size");
    assert!(worst_t < 5e-6, "t differs from the CPU's by {worst_t:.2e}");
    assert!(worst_uv < 1e-4, "(u, v) differs from the CPU's by {worst_uv:.2e}");
}

/// The golden solid written as a scene file's `shape = "csg"` object.
const GOLDEN_TOML: &str = r#"
[camera]
position = [2.2, 1.6, 2.8]
look_at = [0, -0.2, 0]
[[object]]
name = "drilled ball on a slab"
shape = "csg"
[object.csg]
op = "union"
[object.csg.a]
op = "difference"
a = { op = "difference", a = { shape = "sphere", radius = 0.9 }, b = { shape = "box", size = [1, 1, 1], translate = [0.5, 0.5, 0.5], albedo = [0.2, 0.6, 0.8] } }
b = { shape = "cylinder", radius = 0.3, height = 3, rotate_deg = [0, 0, 90], albedo = [0.9, 0.8, 0.3] }
[object.csg.b]
op = "intersection"
translate = [0, -0.95, 0]
a = { shape = "box", size = [1.9, 0.3, 1.9] }
b = { shape = "sphere", radius = 1.25 }
"#;

#[test]
fn a_scene_file_csg_object_is_the_solid_its_tree_describes() {
    let (scene, _) = umbra::settings::file::parse("golden.toml", GOLDEN_TOML).unwrap();
    let solid = &scene.csg[0];
    assert_eq!(
        (solid.name.as_str(), solid.source.as_str(), solid.tree.leaves()),
        ("drilled ball on a slab", "golden.toml:5", 5)
    );
    let albedos: Vec<[f32; 3]> = solid.materials.iter().map(|m| m.albedo.to_array()).collect();
    assert_eq!(albedos, [[0.8; 3], [0.2, 0.6, 0.8], [0.9, 0.8, 0.3]]);
    let from_file = Solids::new(std::slice::from_ref(&solid.tree)).unwrap();
    let in_code = Solids::new(&[golden_solid()]).unwrap();
    let rays = oracle::primary_rays(&VIEW, SIZE, SIZE);
    let (mut hits, mut worst) = (0, 0.0f64);
    for (o, d) in &rays {
        match (from_file.closest_hit(*o, *d, 0.0, f64::INFINITY), in_code.closest_hit(*o, *d, 0.0, f64::INFINITY)) {
            (Some(a), Some(b)) => {
                hits += 1;
                worst = worst.max((a.t - b.t).abs()).max((a.normal - b.normal).length());
                assert_eq!(a.primitive, b.primitive);
            }
            (None, None) => {}
            (a, b) => panic!("ray {o:?} {d:?}: from the file {a:?}, in code {b:?}"),
        }
    }
    // The file's numbers are f32s.
    eprintln!("scene-file solid: {hits} hits as the coded one's, worst |Δt|, |Δn| {worst:.2e}");
    assert!(hits > 8000 && worst < 1e-5);
}
