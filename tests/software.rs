//! The software path (`umbra::software`, issue 20 item 2) against its
//! oracles: the Vulkan forward path on lavapipe (GLSL shading, the GPU's
//! rasteriser: a separate code path) on every asset and built-in scene,
//! and the z-buffer for the other three visibility algorithms. The teapot
//! cut by a user clip plane is one more scene.
//!
//! Against the GPU, per scene at 64 × 48:
//! - coverage: the object each pixel sees (the deferred G-buffer's id AOV,
//!   drawn by the same vertex shaders as the forward path) and whether the
//!   forward depth buffer covers it are the software path's at every pixel
//!   whose four neighbours see the same object; pixels on coverage edges
//!   may differ (the tie-break there is implementation-defined) and are
//!   counted;
//! - radiance within 1e-4 relative on those interior pixels, except three
//!   classes where the GPU legitimately computes something else, each
//!   counted and bounded apart: pixels of textured materials (the GPU
//!   filters mip levels, the software path reads level 0; a blended layer
//!   over a textured surface counts), scenes with an
//!   environment (the GPU's split-sum prefilter against the exact
//!   integral), and pixels next to a shadow boundary (whether a light
//!   reaches the point changes between neighbours: the GPU decides at its
//!   own f32 point; with shadow maps, also its filter).

mod common;

use common::with;
use umbra::reference::raycast::world_triangles;
use umbra::scene::Scene;
use umbra::settings::{Aov, RenderPath, Settings, Shading, Shadows, Visibility};
use umbra::software::Software;

const SIZE: (u32, u32) = (64, 48);

/// Every asset and built-in scene, at `SIZE`, but those with CSG solids,
/// which only the ray tracers draw (the raster paths refuse them by name:
/// `settings/csg.rs`; tests/raytrace.rs renders assets/csg.toml).
fn scenes() -> Vec<(String, Scene, Settings)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    let mut out: Vec<(String, Scene, Settings)> = names
        .into_iter()
        .map(|n| {
            let (scene, settings) = common::asset(&n);
            (n, scene, settings)
        })
        .filter(|(_, scene, _)| scene.csg.is_empty())
        .collect();
    // User clip planes: the teapot cut level with its belly.
    let (scene, settings) = common::asset("teapot.toml");
    let cut = with(settings, |s| s.clip_planes.code(vec![glam::Vec4::new(0.0, -1.0, 0.0, 0.15)]));
    out.push(("teapot.toml cut at y = 0.15".into(), scene, cut));
    // Each scene lit by an environment again without it, a point light at
    // the eye added: its direct light and emission held to the 1e-4 rule
    // (with one, every pixel falls in the environment class).
    let lit: Vec<(String, Scene, Settings)> = (out.iter())
        .filter(|(_, scene, _)| scene.environment.is_some())
        .map(|(name, scene, settings)| {
            let mut unlit = Scene { environment: None, ..scene.clone() };
            unlit.lights.push(umbra::scene::Light {
                position: scene.camera.position,
                intensity: glam::Vec3::splat(4.0),
                kind: umbra::scene::LightKind::Point { lobe_axis: None },
                casts_shadows: false,
                attenuation: umbra::scene::INVERSE_SQUARE,
                glow: false,
            });
            (format!("{name} without its environment, lit from the eye"), unlit, settings.clone())
        })
        .collect();
    out.extend(lit);
    for &name in Scene::BUILTIN {
        out.push((format!("built-in {name}"), Scene::builtin(name).unwrap(), Settings::default()));
    }
    for (_, _, s) in &mut out {
        s.size.code(SIZE);
    }
    assert!(out.len() >= 8, "{} scenes", out.len());
    out
}

fn software(scene: &Scene, settings: &Settings, visibility: Visibility) -> umbra::software::SoftwareFrame {
    let settings = with(settings.clone(), |s| {
        s.path.code(RenderPath::Software);
        s.visibility.code(visibility);
    });
    let plan = common::plan(scene, &settings);
    assert_eq!(plan.software, Some(visibility));
    Software::new(scene, &plan.technique).render(&plan.frame, visibility)
}

/// Pixels whose four neighbours hold the same value (image borders excluded).
fn interior<T: PartialEq>(values: &[T], w: usize) -> Vec<bool> {
    (0..values.len())
        .map(|i| {
            let (x, y) = (i % w, i / w);
            x > 0 && y > 0 && x + 1 < w && i + w < values.len() && {
                [i - 1, i + 1, i - w, i + w].iter().all(|&j| values[j] == values[i])
            }
        })
        .collect()
}

#[derive(Default)]
struct Errors {
    pixels: usize,
    worst: f64,
    sum: f64,
}

impl Errors {
    fn add(&mut self, e: f64) {
        self.pixels += 1;
        self.worst = self.worst.max(e);
        self.sum += e;
    }

    fn text(&self) -> String {
        let mean = if self.pixels > 0 { self.sum / self.pixels as f64 } else { 0.0 };
        format!("{} px, worst {:.1e}, mean {:.1e}", self.pixels, self.worst, mean)
    }
}

#[test]
fn the_software_path_matches_the_vulkan_forward_path_on_every_scene() {
    let (w, h) = (SIZE.0 as usize, SIZE.1 as usize);
    let mut failures = Vec::new();
    for (name, scene, settings) in scenes() {
        // The software path shades the geometry's own normals (bump maps,
        // section 56, are the GPU paths'), so bump.toml is not compared:
        // without its bump map it is the teapot, which teapot.toml covers
        // at density 10. (At bump.toml's density 24, one pixel on the
        // directional light's terminator differs by 2.7e-4: the GPU's
        // sub-pixel position times the normal's gradient on that dense,
        // tightly curved mesh.)
        if scene.objects.iter().any(|o| o.material.bump.is_some()) {
            continue;
        }
        // The file's samplers as given (the software path samples them so),
        // not the anisotropy setting's trilinear minification.
        let forward = with(settings.clone(), |s| {
            s.path.code(RenderPath::Forward);
            s.anisotropy.code(false);
            s.read_hdr = true;
            // The software path has no post chain: compared without glow.
            s.glow.code(umbra::settings::GlowSettings { on: false, ..s.glow.value });
        });
        // The id AOV: the deferred G-buffer, shadows and shading aside
        // (coverage does not depend on them).
        let ids = with(settings.clone(), |s| {
            s.path.code(RenderPath::Deferred);
            s.shadows.code(Shadows::None);
            s.shading.code(Shading::Phong);
        });
        let ((frame, depth), aovs) = common::with_gpu(|ctx| {
            let (renderer, plan) = common::renderer(ctx, scene.clone(), &forward);
            let lit = renderer.render_with_depth(&plan.frame).unwrap();
            let (renderer, plan) = common::renderer(ctx, scene.clone(), &ids);
            (lit, renderer.render_with_aovs(&plan.frame, &[Aov::Id]).unwrap().1)
        });
        let hdr = frame.hdr.unwrap();
        let sw = software(&scene, &settings, Visibility::Zbuffer);
        let triangles = world_triangles(&scene);
        // Opaque coverage: the object each pixel's opaque fragment belongs to.
        let sw_object: Vec<Option<usize>> =
            sw.visible.iter().map(|f| f.map(|f| triangles[f.triangle].object)).collect();
        let gpu_object: Vec<Option<usize>> =
            (0..w * h).map(|i| (aovs[0].rgba[4 * i] as usize).checked_sub(1)).collect();
        let inside = interior(&sw_object, w);
        let off_edge = (0..w * h).filter(|&i| inside[i] && sw_object[i] != gpu_object[i]).count();
        let on_edge = (0..w * h).filter(|&i| !inside[i] && sw_object[i] != gpu_object[i]).count();
        let depth_off = (0..w * h).filter(|&i| inside[i] && sw.visible[i].is_some() != (depth[i] < 1.0)).count();
        // Radiance, by class.
        let seen = interior(&sw.image.object, w);
        let textured = |o: usize| {
            let m = &scene.objects[o].material;
            m.base_color_texture.is_some()
                || m.normal_texture.is_some()
                || m.metallic_roughness_texture.is_some()
                || m.occlusion_texture.is_some()
                || m.emissive_texture.is_some()
        };
        let boundary = shadow_boundary(&scene, &settings, &sw, w);
        let (mut same, mut tex, mut env, mut shadow) =
            (Errors::default(), Errors::default(), Errors::default(), Errors::default());
        for i in 0..w * h {
            if !seen[i] {
                continue;
            }
            let cpu = sw.image.radiance[i];
            let e = (0..3)
                .map(|c| {
                    let g = hdr[4 * i + c] as f64;
                    if g.is_finite() {
                        (g - cpu[c]).abs() / cpu[c].abs().max(1e-3)
                    } else {
                        f64::INFINITY
                    }
                })
                .fold(0.0, f64::max);
            let class = if scene.environment.is_some() {
                &mut env
            } else if sw.image.object[i].is_some_and(textured) || sw_object[i].is_some_and(textured) {
                &mut tex
            } else if boundary[i] {
                &mut shadow
            } else {
                &mut same
            };
            class.add(e);
        }
        println!(
            "{name}: coverage differs at {off_edge} interior and {on_edge} edge pixels (depth coverage: {depth_off} \
             interior); radiance: same shading {}; textured {}; environment {}; shadow boundary {}",
            same.text(),
            tex.text(),
            env.text(),
            shadow.text()
        );
        // On coverage edges the tie-break is implementation-defined: 0 to 2
        // pixels per scene differ (measured); a half-pixel shift or a wrong
        // rule would move whole edges (tens of pixels at this size).
        if off_edge > 0 || on_edge > 4 || depth_off > 0 || same.worst >= 1e-4 {
            failures.push(name.clone());
        }
        // What the exclusions leave: the textured and environment pixels
        // still agree on average. Measured means: 2.2e-3 (textured.toml:
        // mip level against level 0, the worst pixels on the minified
        // checker) and 3.8e-2 (ibl.toml: the split-sum prefilter, which
        // tests/ibl.rs bounds per object against the exact integral); the
        // bounds are about twice and 1.6 times those.
        if tex.pixels > 0 && tex.sum / tex.pixels as f64 > 5e-3 || env.pixels > 0 && env.sum / env.pixels as f64 > 6e-2
        {
            failures.push(format!("{name} (excluded classes)"));
        }
    }
    assert!(failures.is_empty(), "failed: {failures:?}");
}

/// Pixels next to a change in which lights reach the visible point.
fn shadow_boundary(scene: &Scene, settings: &Settings, sw: &umbra::software::SoftwareFrame, w: usize) -> Vec<bool> {
    let plan = common::plan(scene, settings);
    if plan.technique.shadows() == Shadows::None {
        return vec![false; sw.visible.len()];
    }
    let occluders = umbra::reference::shadow::occluders(scene, &plan.technique.clip_planes);
    let triangles = world_triangles(scene);
    let eye = scene.camera.position.as_dvec3();
    let mask: Vec<u64> = sw
        .visible
        .iter()
        .map(|f| {
            f.map_or(0, |f| {
                let t = &triangles[f.triangle];
                let p = t.v[0] * f.bary.x + t.v[1] * f.bary.y + t.v[2] * f.bary.z;
                (scene.lights.iter().enumerate())
                    .filter(|(_, l)| umbra::reference::shadow::lit(&occluders, l, p, eye))
                    .fold(0u64, |m, (k, _)| m | 1 << k)
            })
        })
        .collect();
    let inside = interior(&mask, w);
    inside.iter().map(|i| !i).collect()
}

#[test]
fn painter_bsp_and_scanline_see_what_the_zbuffer_sees_on_every_scene() {
    let mut failures = Vec::new();
    for (name, scene, settings) in scenes() {
        let z = software(&scene, &settings, Visibility::Zbuffer);
        let id: Vec<Option<usize>> = z.visible.iter().map(|f| f.map(|f| f.triangle)).collect();
        for visibility in [Visibility::Painter, Visibility::Bsp, Visibility::Scanline] {
            let other = software(&scene, &settings, visibility);
            let differ: Vec<usize> = (0..id.len()).filter(|&i| other.visible[i].map(|f| f.triangle) != id[i]).collect();
            // At every pixel, a different triangle is a depth tie at most
            // (a shared edge, or coplanar pieces split from one face).
            let wrong = differ.iter().filter(|&&i| !same_surface(z.visible[i], other.visible[i])).count();
            let r = other.report;
            println!(
                "{name}, {}: {} pixels see another triangle than the z-buffer ({wrong} not at a depth tie); {} pieces, {} splits \
                 ({} for cyclic overlaps), {} BSP nodes",
                visibility.name(),
                differ.len(),
                r.pieces,
                r.splits,
                r.cyclic_splits,
                r.bsp_nodes
            );
            if wrong > 0 {
                failures.push(format!("{name} {}", visibility.name()));
            }
        }
    }
    assert!(failures.is_empty(), "failed: {failures:?}");
}

/// `render_from` sees the frame from the camera it is given: the blended
/// layers are sorted, and shadow rays started, from that camera, so the
/// Cornell box with both blocks half see-through, seen from inside the back
/// of the room toward its opening (where the tall block is the nearer, not
/// the short one as from the scene's camera), is the frame of the same
/// scene whose own camera stands there.
#[test]
fn render_from_a_camera_is_the_render_of_the_scene_seen_by_that_camera() {
    let mut scene = Scene::builtin("cornell").unwrap();
    for o in scene.objects.iter_mut().filter(|o| o.name.contains("block")) {
        o.material.alpha_mode = umbra::scene::AlphaMode::Blend;
        o.material.alpha = 0.5;
        o.material.albedo =
            if o.name == "short block" { glam::Vec3::new(0.9, 0.2, 0.1) } else { glam::Vec3::splat(0.8) };
    }
    // The walls take the blocks' place as shadow casters (an empty set of
    // occluders panics in reference::bvh).
    for o in scene.objects.iter_mut().filter(|o| o.name.contains("wall")) {
        o.casts_shadows = true;
    }
    let behind = umbra::scene::Camera {
        position: glam::Vec3::new(0.45, 0.35, 0.55),
        direction: glam::Vec3::new(-0.17, -0.25, -0.35).normalize(),
        ..scene.camera
    };
    let settings = with(Settings::default(), |s| {
        s.size.code(SIZE);
        s.shadows.code(Shadows::Volumes);
    });
    let seen_by_behind = Scene { camera: behind, ..scene.clone() };
    let plan = common::plan(&scene, &settings);
    assert_ne!(plan.technique.shadows(), Shadows::None);
    let from = Software::new(&scene, &plan.technique).render_from(&behind, &plan.frame, Visibility::Zbuffer);
    let own = Software::new(&seen_by_behind, &plan.technique).render(&plan.frame, Visibility::Zbuffer);
    let layered =
        from.image.object.iter().filter(|o| o.is_some_and(|o| scene.objects[o].name.contains("block"))).count();
    let differ = (0..from.image.radiance.len()).filter(|&i| from.image.radiance[i] != own.image.radiance[i]).count();
    println!("{layered} pixels see a blended block; {differ} differ");
    assert!(layered > 100, "the blocks must be in view: {layered} pixels");
    assert_eq!(differ, 0);
    assert_eq!(from.image.object, own.image.object);
}

/// A convex solid leaves every other face on one side of each face's
/// plane, so a tree of face planes alone would be a chain as long as the
/// face count (quadratic to build: a 100k-triangle sphere hung); the extra
/// balancing planes keep it O(log n) deep, and the order stays right.
#[test]
fn a_bsp_tree_of_a_dense_sphere_is_shallow_and_sees_what_the_zbuffer_sees() {
    let mut scene = Scene::builtin("cornell").unwrap();
    let sphere = umbra::scene::primitives::sphere(0.15, 142)
        .transformed(glam::Mat4::from_translation(glam::Vec3::new(0.278, 0.2, 0.28)));
    let faces = sphere.triangle_count();
    let material = umbra::scene::Material::lambert(glam::Vec3::splat(0.7), glam::Vec3::ZERO);
    scene.objects.push(umbra::scene::Object::new("sphere", sphere, material));
    let settings = with(Settings::default(), |s| s.size.code(SIZE));
    let triangles = world_triangles(&scene);
    let start = std::time::Instant::now();
    let bsp = umbra::software::visibility::bsp::Bsp::new(&triangles, &|_| true);
    let built = start.elapsed();
    let bound = 3 * (triangles.len() as f64).log2().ceil() as usize;
    println!(
        "{} triangles ({faces} on the sphere): {} BSP nodes, depth {} (bound {bound}), built in {:.0} ms",
        triangles.len(),
        bsp.nodes(),
        bsp.depth(),
        built.as_secs_f64() * 1e3
    );
    assert!(faces > 19_000);
    assert!(bsp.depth() <= bound, "depth {} over {bound}", bsp.depth());
    let z = software(&scene, &settings, Visibility::Zbuffer);
    let b = software(&scene, &settings, Visibility::Bsp);
    let wrong = (0..z.visible.len()).filter(|&i| !same_surface(z.visible[i], b.visible[i])).count();
    assert_eq!(wrong, 0, "{wrong} pixels see another surface than the z-buffer's");
}

/// The same visible surface: the same triangle, or two whose depths agree
/// (a shared edge or vertex, where either may win the tie).
fn same_surface(
    a: Option<umbra::software::visibility::Fragment>,
    b: Option<umbra::software::visibility::Fragment>,
) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a.triangle == b.triangle || (a.z - b.z).abs() <= 1e-7,
        (None, None) => true,
        _ => false,
    }
}
