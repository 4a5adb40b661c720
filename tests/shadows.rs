//! Shadows (issue: shadows) against the exact ray-cast oracle of
//! `reference/shadow.rs`: per covered pixel, the point the GPU saw (from its
//! depth buffer) is lit or shadowed by a shadow ray through a BVH, and the
//! GPU's answer is read from its radiance: the light's share of a pixel is
//! (radiance with the light unshadowed) − (radiance without lights), and
//! the GPU shadowed the pixel if its shadowed render kept less than half
//! of that share. Pixels where the light adds (almost) nothing cannot show
//! a shadow and are counted apart. Every test prints what it measured.

mod common;

use common::with;
use glam::{DVec3, Vec3};
use umbra::reference::shadow::{lit, occluders, points_from_depth};
use umbra::render::Renderer;
use umbra::scene::{Light, LightKind, Scene};
use umbra::settings::{OpenCasters, RenderPath, Settings, Shadows};

/// The Cornell box lit by one point light at the centre of its light quad,
/// 1 mm below it, emitting downward as the quad does.
fn cornell_point_light() -> Scene {
    let mut scene = Scene::builtin("cornell").unwrap();
    let quad = scene.objects.iter().find(|o| o.name == "light").unwrap();
    let corners: Vec<Vec3> = quad.world_positions().collect();
    let centre = corners.iter().sum::<Vec3>() / corners.len() as f32;
    let intensity = scene.lights.iter().map(|l| l.intensity).sum();
    let kind = LightKind::Point { lobe_axis: Some(Vec3::NEG_Y) };
    scene.lights = vec![Light {
        position: centre - Vec3::Y * 0.001,
        intensity,
        kind,
        casts_shadows: true,
        attenuation: umbra::scene::INVERSE_SQUARE,
        glow: false,
    }];
    scene
}

/// What the comparison found.
#[derive(Debug)]
struct Agreement {
    covered: usize,
    /// Pixels where the light adds less than 1/1000 of its largest share.
    unobservable: usize,
    /// Pixels left out near the edges of shadows (shadow maps only).
    near_edges: usize,
    compared: usize,
    /// Of those, the pixels the oracle finds in shadow.
    shadowed: usize,
    agreed: usize,
    /// Agreed pixels the oracle finds in shadow.
    agreed_in_shadow: usize,
}

impl Agreement {
    fn fraction(&self) -> f64 {
        self.agreed as f64 / self.compared as f64
    }

    /// The agreement over the pixels the oracle finds in shadow: a render
    /// with no shadows at all scores 0 here.
    fn fraction_in_shadow(&self) -> f64 {
        self.agreed_in_shadow as f64 / self.shadowed as f64
    }

    fn print(&self, label: &str) {
        println!(
            "{label}: {} of {} compared pixels agree with the oracle ({:.3}%), {} of the {} in shadow ({:.3}%); \
             {} covered, {} where the light adds nothing, {} near shadow edges",
            self.agreed,
            self.compared,
            100.0 * self.fraction(),
            self.agreed_in_shadow,
            self.shadowed,
            100.0 * self.fraction_in_shadow(),
            self.covered,
            self.unobservable,
            self.near_edges
        );
    }

    /// At least 100 lit and 100 shadowed pixels were compared, so that
    /// neither "all lit" nor "all shadowed" could pass.
    fn assert_mixed(&self) {
        assert!(self.shadowed >= 100 && self.compared - self.shadowed >= 100, "{self:?}");
    }
}

fn luminance(hdr: &[f32], i: usize) -> f64 {
    umbra::reference::color::luminance(glam::Vec3::from_slice(&hdr[4 * i..4 * i + 3]).as_dvec3())
}

/// The GPU's shadows of `scene`'s one light by `shadows` (the rest of
/// the frame as `settings` give it) against the oracle, leaving out the
/// pixels within `band` pixels of an edge of the oracle's shadows.
fn agreement(
    scene: &Scene,
    settings: &Settings,
    shadows: Shadows,
    (width, height): (u32, u32),
    band: usize,
) -> Agreement {
    assert_eq!(scene.lights.len(), 1);
    let settings = with(settings.clone(), |s| {
        s.size.code((width, height));
        s.read_hdr = true;
    });
    let unshadowed = with(settings.clone(), |s| s.shadows.code(Shadows::None));
    let unlit = Scene { lights: Vec::new(), ..scene.clone() };
    let shadowed = with(settings.clone(), |s| s.shadows.code(shadows));
    let ([with_light, without_light, with_shadows], depth) = common::with_gpu(|ctx| {
        let frame = |scene: &Scene, settings: &Settings| {
            let (renderer, plan) = common::renderer(ctx, scene.clone(), settings);
            renderer.render(&plan.frame).unwrap().hdr.unwrap()
        };
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &shadowed);
        let (shadowed_frame, depth) = renderer.render_with_depth(&plan.frame).unwrap();
        ([frame(scene, &unshadowed), frame(&unlit, &unshadowed), shadowed_frame.hdr.unwrap()], depth)
    });
    // The projection the shadowed frame drew with (volumes put the far plane at infinity).
    let view_proj = match shadows.volumes() {
        true => scene.camera.view_proj_infinite_far_f64(width, height).unwrap(),
        false => scene.camera.projection(width, height).vulkan() * scene.camera.view(),
    };
    let points = points_from_depth(&depth, width, height, view_proj);
    let bvh = occluders(scene, &settings.clip_planes.value);
    let eye = scene.camera.position.as_dvec3();
    let oracle: Vec<Option<bool>> = points.iter().map(|p| p.map(|p| lit(&bvh, &scene.lights[0], p, eye))).collect();
    let near_edge = edge_band(&oracle, width as usize, band);
    let share = |i: usize| luminance(&with_light, i) - luminance(&without_light, i);
    let largest = (0..points.len()).map(share).fold(0.0, f64::max);
    assert!(largest > 0.0, "the light reaches nothing in view");
    let mut a = Agreement {
        covered: 0,
        unobservable: 0,
        near_edges: 0,
        compared: 0,
        shadowed: 0,
        agreed: 0,
        agreed_in_shadow: 0,
    };
    for (i, o) in oracle.iter().enumerate() {
        let Some(oracle_lit) = *o else { continue };
        a.covered += 1;
        if share(i) <= 1e-3 * largest {
            a.unobservable += 1;
            continue;
        }
        if near_edge[i] {
            a.near_edges += 1;
            continue;
        }
        let gpu_lit = luminance(&with_shadows, i) - luminance(&without_light, i) > 0.5 * share(i);
        a.compared += 1;
        a.shadowed += usize::from(!oracle_lit);
        a.agreed += usize::from(gpu_lit == oracle_lit);
        a.agreed_in_shadow += usize::from(!gpu_lit && !oracle_lit);
    }
    a
}

/// The pixels within `band` pixels (in x and y) of one whose lit-or-not
/// differs from a neighbour's.
fn edge_band(lit: &[Option<bool>], width: usize, band: usize) -> Vec<bool> {
    let height = lit.len() / width;
    let mut out = vec![false; lit.len()];
    if band == 0 {
        return out;
    }
    let edge = |x: usize, y: usize| {
        let here = lit[y * width + x];
        let differs =
            |nx: usize, ny: usize| here.is_some() && lit[ny * width + nx].is_some() && lit[ny * width + nx] != here;
        (x + 1 < width && differs(x + 1, y)) || (y + 1 < height && differs(x, y + 1))
    };
    for y in 0..height {
        for x in 0..width {
            if edge(x, y) {
                for by in y.saturating_sub(band)..(y + band + 2).min(height) {
                    for bx in x.saturating_sub(band)..(x + band + 2).min(width) {
                        out[by * width + bx] = true;
                    }
                }
            }
        }
    }
    out
}

#[test]
fn cornell_shadow_volumes_agree_with_the_oracle() {
    let scene = cornell_point_light();
    for shadows in [Shadows::Volumes, Shadows::VolumesDepthPass] {
        let a = agreement(&scene, &Settings::default(), shadows, (256, 256), 0);
        a.print(&format!("Cornell box, point light, {}", shadows.name()));
        assert!(a.compared > a.covered / 2, "too few pixels compared: {a:?}");
        a.assert_mixed();
        assert!(a.fraction() >= 0.999, "{a:?}");
    }
}

/// The Cornell camera moved into the tall block's shadow, low behind it,
/// looking past it to the front of the room (the floor beside it, the red
/// wall, the block's lit side).
fn camera_in_shadow() -> Scene {
    let mut scene = cornell_point_light();
    scene.camera.position = Vec3::new(0.50, 0.10, 0.48);
    scene.camera.direction = Vec3::new(-0.4, -0.3, -1.0).normalize();
    scene
}

/// Whether `p` is in the shadow of `scene`'s one light (the occluders
/// built once, for tests that ask often).
fn shadow_test(scene: &Scene) -> impl Fn(Vec3) -> bool {
    let (occ, light) = (occluders(scene, &[]), scene.lights[0]);
    move |p| !lit(&occ, &light, p.as_dvec3(), p.as_dvec3() + DVec3::X)
}

#[test]
fn with_the_camera_inside_a_volume_depth_fail_is_right_and_depth_pass_is_not() {
    let scene = camera_in_shadow();
    assert!(shadow_test(&scene)(scene.camera.position), "the camera stands in the tall block's shadow");
    let fail = agreement(&scene, &Settings::default(), Shadows::Volumes, (192, 192), 0);
    fail.print("camera inside a volume, depth fail");
    fail.assert_mixed();
    assert!(fail.fraction() >= 0.999, "{fail:?}");
    let pass = agreement(&scene, &Settings::default(), Shadows::VolumesDepthPass, (192, 192), 0);
    pass.print("camera inside a volume, depth pass");
    // Depth pass counts from the eye, which starts at 1 here: it inverts
    // the shadows of the volume it stands in.
    assert!(pass.fraction() < 0.9, "{pass:?}");
}

#[test]
fn a_volume_crossing_the_near_plane_is_still_right_with_depth_fail() {
    // Slide the camera from inside the shadow toward outside until it
    // stands on the volume's boundary, looking away from the light along
    // it: the near plane then straddles a side face, and half the view
    // lies in the shadow.
    let inside = camera_in_shadow();
    let light = inside.lights[0].position;
    let outside = Vec3::new(0.50, 0.10, 0.20);
    let in_shadow = shadow_test(&inside);
    assert!(in_shadow(inside.camera.position) && !in_shadow(outside));
    let (mut lo, mut hi) = (0.0f32, 1.0f32);
    for _ in 0..40 {
        let mid = (lo + hi) / 2.0;
        if in_shadow(inside.camera.position.lerp(outside, mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let mut scene = inside.clone();
    scene.camera.position = inside.camera.position.lerp(outside, (lo + hi) / 2.0);
    scene.camera.direction = (scene.camera.position - light).normalize();
    scene.camera.up = Vec3::Z;
    let (w, h) = (192, 192);
    let corners = near_plane_corners(&scene, w, h);
    let shadowed = corners.iter().filter(|&&c| in_shadow(c)).count();
    assert!(shadowed > 0 && shadowed < 4, "{shadowed} of the near plane's corners in shadow");
    println!("near plane: {shadowed} of its 4 corners inside the volume");
    let a = agreement(&scene, &Settings::default(), Shadows::Volumes, (w, h), 0);
    a.print("volume crossing the near plane, depth fail");
    a.assert_mixed();
    assert!(a.fraction() >= 0.999, "{a:?}");
    let pass = agreement(&scene, &Settings::default(), Shadows::VolumesDepthPass, (w, h), 0);
    pass.print("volume crossing the near plane, depth pass");
    assert!(pass.fraction() < 0.99, "depth pass should break where the near plane cuts the volume: {pass:?}");
}

fn near_plane_corners(scene: &Scene, width: u32, height: u32) -> Vec<Vec3> {
    let inverse = scene.camera.view_proj_infinite_far_f64(width, height).unwrap().inverse();
    [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
        .iter()
        .map(|&(x, y)| {
            let h = inverse * glam::DVec4::new(x, y, 0.0, 1.0);
            (h.truncate() / h.w).as_vec3()
        })
        .collect()
}

/// assets/teapot.toml lit by its point light alone; the teapot (open at its
/// rim, spout and handle) cast face by face.
fn teapot_point_light() -> (Scene, Settings) {
    let (scene, settings) = teapot_light("point");
    (scene, with(settings, |s| s.open_casters.code(OpenCasters::Faces)))
}

#[test]
fn teapot_shadow_volumes_agree_with_the_oracle() {
    let (scene, settings) = teapot_point_light();
    let a = agreement(&scene, &settings, Shadows::Volumes, (256, 192), 0);
    a.print("teapot, point light, depth fail, open teapot cast face by face");
    a.assert_mixed();
    assert!(a.fraction() >= 0.999, "{a:?}");
}

/// assets/teapot.toml lit by its light of `kind` alone, with the settings
/// the file gives.
fn teapot_light(kind: &str) -> (Scene, Settings) {
    let (mut scene, settings) = common::asset("teapot.toml");
    scene.lights.retain(|l| {
        let k = match l.kind {
            LightKind::Point { .. } => "point",
            LightKind::Spot { .. } => "spot",
            LightKind::Directional { .. } => "directional",
        };
        k == kind
    });
    (scene, settings)
}

/// `scene` cut by the plane y = 0.15: the maps' pass cuts the casters as
/// the oracle's occluders are cut.
fn cut((scene, settings): (Scene, Settings)) -> (Scene, Settings) {
    (scene, with(settings, |s| s.clip_planes.code(vec![glam::Vec4::new(0.0, -1.0, 0.0, 0.15)])))
}

/// Shadow maps blur and shift a shadow's edge by a texel or so (the map's
/// sampling, the bias, the filter): they are checked outside a band of two
/// pixels around the oracle's edges, on the Cornell box's point light (a
/// cube map), the teapot scene's point, spot and directional lights, and
/// the teapot cut by a clip plane.
#[test]
fn shadow_maps_agree_with_the_oracle_away_from_shadow_edges() {
    let deferred =
        |(scene, settings): (Scene, Settings)| (scene, with(settings, |s| s.path.code(RenderPath::Deferred)));
    let cases = [
        ("Cornell box, point light (cube)", (cornell_point_light(), Settings::default()), (256, 256)),
        ("teapot, point light (cube)", teapot_light("point"), (256, 192)),
        ("teapot, spot light", teapot_light("spot"), (256, 192)),
        ("teapot, directional light (cascades)", teapot_light("directional"), (256, 192)),
        ("teapot cut at y = 0.15, point light (cube)", cut(teapot_light("point")), (256, 192)),
        // The deferred lighting pass reads the same maps.
        ("teapot, spot light, deferred", deferred(teapot_light("spot")), (256, 192)),
    ];
    for (label, (scene, settings), size) in cases {
        let a = agreement(&scene, &settings, Shadows::Maps, size, 2);
        a.print(&format!("{label}, shadow maps"));
        a.assert_mixed();
        assert!(a.fraction() >= 0.99 && a.fraction_in_shadow() >= 0.99, "{label}: {a:?}");
    }
}

/// A coarse sphere (10 segments) with smooth normals, lit from the side:
/// its terminator runs across facets that face away from the light but
/// whose interpolated normals still catch it. Those facets shadow
/// themselves (the oracle's ray goes into the solid), and so must the
/// volumes, whose dark caps sit just behind them as the eye sees them.
#[test]
fn a_coarse_smooth_sphere_shadows_its_own_dark_facets() {
    let text = "[camera]\nposition = [0, 0.3, 2.2]\nlook_at = [0, 0.3, 0]\n\
                [[object]]\nname = \"floor\"\nshape = \"box\"\nsize = [3, 0.02, 3]\ntranslate = [0, -0.01, 0]\n\
                [[object]]\nname = \"ball\"\nshape = \"sphere\"\nradius = 0.3\nsegments = 10\ntranslate = [0, 0.3, 0]\n\
                [[light]]\nkind = \"directional\"\ndirection = [-1, -0.3, -0.2]\nintensity = [1, 1, 1]\n";
    let (scene, settings) = umbra::settings::file::parse("coarse.toml", text).unwrap();
    let a = agreement(&scene, &settings, Shadows::Volumes, (192, 144), 0);
    a.print("coarse smooth sphere, directional light, volumes");
    a.assert_mixed();
    assert!(a.fraction() >= 0.999 && a.fraction_in_shadow() >= 0.999, "{a:?}");
}

/// With the far plane at infinity, shadow-volume frames still cut at the
/// camera's far distance (a clip distance does it), as the other frames do.
#[test]
fn shadow_volume_frames_keep_the_far_plane() {
    let text = "[camera]\nposition = [0, 0, 0]\ndirection = [0, 0, -1]\nfar = 2.0\n\
                [[object]]\nshape = \"sphere\"\nradius = 0.3\ntranslate = [0, 0, -3]\n\
                [[object]]\nshape = \"box\"\ntranslate = [0, 0, -1.5]\nsize = [0.1, 0.1, 0.1]\n\
                [[light]]\nkind = \"point\"\nposition = [0, 1, 0]\nintensity = [1, 1, 1]\n";
    let (scene, settings) = umbra::settings::file::parse("far.toml", text).unwrap();
    let settings = with(settings, |s| s.size.code((64, 64)));
    let covered = |shadows: Shadows| {
        let s = with(settings.clone(), |s| s.shadows.code(shadows));
        let (_, depth) = common::with_gpu(|ctx| {
            let (renderer, plan) = common::renderer(ctx, scene.clone(), &s);
            renderer.render_with_depth(&plan.frame).unwrap()
        });
        depth.iter().filter(|&&d| d < 1.0).count()
    };
    let (none, volumes) = (covered(Shadows::None), covered(Shadows::Volumes));
    println!("covered pixels: {none} without shadows, {volumes} with volumes");
    assert!(none > 0 && none == volumes, "the box within far is drawn, the sphere past it is not, in both");
}

#[test]
fn an_open_caster_is_refused_by_name() {
    let mut scene = cornell_point_light();
    let settings = with(Settings::default(), |s| s.shadows.code(Shadows::Volumes));
    scene.objects.iter_mut().find(|o| o.name == "left wall (red)").unwrap().casts_shadows = true;
    let err = common::with_gpu(|ctx| Renderer::planned(ctx, scene, &settings).err().expect("refused").to_string());
    println!("{err}");
    assert!(err.contains("object `left wall (red)` cannot cast shadow volumes"), "{err}");
    assert!(err.contains("4 open edges"), "{err}");
}

#[test]
fn the_shadowed_teapot_golden_image_is_the_cpu_reference() {
    let (scene, settings) = common::asset("teapot-shadows.toml");
    common::golden_is_reference("teapot-shadows.png", &scene, &settings);
}

/// Point, spot and directional lights, each with its volumes, against the
/// reference's shadow rays.
#[test]
fn the_shadowed_teapot_matches_its_golden_image_under_flip() {
    let (scene, settings) = common::asset("teapot-shadows.toml");
    common::assert_matches_golden("teapot-shadows.png", &common::render(scene, &settings));
}

/// A light with `casts_shadows = false` lights every surface facing it,
/// whichever technique shadows the others.
#[test]
fn a_light_that_casts_no_shadows_reaches_everything() {
    let mut scene = cornell_point_light();
    scene.lights[0].casts_shadows = false;
    let settings = with(common::sized(128, 128), |s| s.read_hdr = true);
    let hdr = |shadows: Shadows| {
        let s = with(settings.clone(), |s| s.shadows.code(shadows));
        common::render(scene.clone(), &s).hdr.unwrap()
    };
    let none = hdr(Shadows::None);
    for shadows in [Shadows::Volumes, Shadows::Maps] {
        let with = hdr(shadows);
        let worst = none.iter().zip(&with).map(|(a, b)| (a - b).abs() / a.abs().max(1e-3)).fold(0.0, f32::max);
        println!("{}: worst relative difference from no shadows {worst:.1e}", shadows.name());
        assert!(worst < 1e-5, "{}: {worst}", shadows.name());
    }
}

/// A frame with shadow maps whose every material is blended (the Cornell
/// box's tall block alone, half transparent): nothing takes their shadows,
/// no shading pipeline reads the maps, and it still renders as the
/// reference does.
#[test]
fn shadow_maps_with_only_blended_materials_render_as_the_reference() {
    let mut scene = umbra::scene::Scene::builtin("cornell").unwrap();
    scene.objects.retain(|o| o.name == "tall block");
    scene.nodes.clear();
    let block = &mut scene.objects[0].material;
    block.alpha_mode = umbra::scene::AlphaMode::Blend;
    block.alpha = 0.5;
    let settings = common::with(common::sized(64, 64), |s| s.shadows.code(umbra::settings::Shadows::Maps));
    common::assert_matches_reference(&scene, &settings, "the tall block alone, blended, shadow maps");
}
