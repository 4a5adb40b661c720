//! Scene files: the Cornell box from `assets/cornell.toml` renders exactly
//! as the built-in scene; `assets/teapot.toml` (primitives, the teapot,
//! transforms, point, spot and directional lights) matches its CPU
//! reference through the golden image and in linear radiance; and every
//! file of the malformed corpus in tests/corpus/scenes/ is refused with an
//! error naming the file (and, past syntax, the line and the key or
//! object), by the library and by the command line, which writes nothing.

mod common;

use common::with;
use std::path::{Path, PathBuf};
use umbra::render::RenderOptions;
use umbra::settings::file;

#[test]
fn the_cornell_file_renders_exactly_as_the_built_in_scene() {
    let (scene, settings) = common::asset("cornell.toml");
    assert_eq!(common::plan(&scene, &settings).frame, RenderOptions::default());
    let from_file = common::render(scene, &settings);
    let builtin = common::render(umbra::scene::Scene::builtin("cornell").unwrap(), &settings);
    assert!(from_file.ldr == builtin.ldr, "the file's Cornell box differs from the built-in one");
}

/// The lecture's view volumes given outright: an off-centre frustum whose
/// window is wider than the image (non-square pixels, as OpenGL draws
/// them) and an orthographic box, each against the CPU reference, whose
/// rays come from the window's l, r, b, t, not from the matrices.
#[test]
fn explicit_view_volumes_match_the_cpu_reference() {
    // Each with the (r - l) : (t - b) its window gives.
    for (label, volume, expected) in [
        ("off-centre frustum", "frustum = [-0.002, 0.006, -0.0035, 0.0025, 0.01, 3.0]", 0.008 / 0.006),
        ("orthographic box", "ortho_box = [-0.2, 0.35, -0.25, 0.2, 0.01, 3.0]", 0.55 / 0.45),
        // Pixels twice as wide as tall: (r - l) : (t - b) = a w : h.
        ("the lens with pixel aspect 2", "focal_length_mm = 35\npixel_aspect = 2.0", 2.0 * 160.0 / 96.0),
    ] {
        let text = format!(
            "builtin = \"cornell\"\n[camera]\nposition = [0.278, 0.273, -0.8]\ndirection = [0, 0, 1]\n{volume}\n"
        );
        let (scene, settings) = file::parse("volume.toml", &text).unwrap();
        let f = scene.camera.projection(160, 96).volume();
        let ratio = (f.r - f.l) / (f.t - f.b);
        assert!((ratio - expected).abs() < 1e-12, "{label}: (r - l) : (t - b) = {ratio}");
        common::assert_matches_reference(&scene, &with(settings, |s| s.size.code((160, 96))), label);
    }
}

/// The lecture's parallel views (section 4) against the CPU reference,
/// whose oblique rays keep x + k d cos β fixed as the depth d grows.
#[test]
fn isometric_dimetric_cavalier_and_cabinet_views_match_the_cpu_reference() {
    for view in ["isometric", "dimetric", "cavalier", "cabinet"] {
        let text = format!(
            "builtin = \"cornell\"\n[camera]\nposition = [0.278, 0.273, -0.8]\nlook_at = [0.278, 0.273, 0.28]\n\
             ortho_height = 0.9\nnear = 0.01\nfar = 5.0\naxonometric = \"{view}\"\n"
        );
        let (scene, settings) = file::parse("parallel.toml", &text).unwrap();
        common::assert_matches_reference(&scene, &with(settings, |s| s.size.code((128, 128))), view);
    }
}

#[test]
fn the_teapot_golden_image_is_the_cpu_reference() {
    let (scene, settings) = common::asset("teapot.toml");
    common::golden_is_reference("teapot.png", &scene, &settings);
}

#[test]
fn the_teapot_scene_matches_its_golden_image_under_flip() {
    let (scene, settings) = common::asset("teapot.toml");
    let frame = common::render(scene, &settings);
    common::assert_matches_golden("teapot.png", &frame);
}

#[test]
fn the_teapot_scene_radiance_matches_the_reference() {
    let (scene, settings) = common::asset("teapot.toml");
    let (worst, compared) = common::hdr_error(&scene, &with(settings, |s| s.size.code((160, 120))));
    println!("teapot radiance: {compared} interior pixels, worst relative error {worst:.2e}");
    assert!(compared > 160 * 120 / 2, "too few pixels compared: {compared}");
    // Interpolated normals in f32 against f64: measured 8.2e-5 on lavapipe.
    assert!(worst < 5e-4, "worst relative error {worst}");
}

fn corpus() -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/scenes");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            let expect = text.lines().next().and_then(|l| l.strip_prefix("# expect: ")).expect("an # expect: line");
            (p.clone(), expect.to_string())
        })
        .collect()
}

#[test]
fn every_malformed_scene_file_is_refused_by_name_without_a_panic() {
    common::assert_refused_by_name(&corpus(), file::load);
}

#[test]
fn the_command_line_refuses_a_malformed_file_and_writes_nothing() {
    let dir = common::fresh_dir("scene-file-refused");
    for (path, expect) in corpus().iter().take(8) {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_umbra"))
            .args(["render", path.to_str().unwrap(), "--out", "x.png"])
            .current_dir(&dir)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(expect.as_str()) && !err.contains("panicked"), "{err}");
        assert!(!Path::new(&dir.join("x.png")).exists());
    }
}

#[test]
fn an_object_behind_the_camera_is_culled_and_counted() {
    let (mut scene, settings) = common::asset("teapot.toml");
    let everything = scene.objects.len();
    let behind = scene.camera.position - scene.camera.direction * 2.0;
    let mut ball = umbra::scene::primitives::sphere(0.1, 12);
    for p in &mut ball.positions {
        *p += behind;
    }
    let material = umbra::scene::Material::lambert(glam::Vec3::ONE, glam::Vec3::ZERO);
    scene.objects.push(umbra::scene::Object::new("behind", ball, material));
    let frame = common::render(scene, &with(settings, |s| s.size.code((64, 48))));
    assert_eq!((frame.counts.drawn, frame.counts.culled), (everything, 1));
}

/// Five spheres of one shape (one mesh, five instances at different places
/// and scales; two share the default albedo) and a box.
const INSTANCED: &str = r#"
[camera]
position = [0.0, 0.6, 2.0]
look_at = [0.0, 0.2, 0.0]
[render]
size = [160, 120]
exposure = 2.0
[[light]]
kind = "point"
position = [0.5, 1.5, 1.0]
intensity = [2.0, 2.0, 2.0]
[[object]]
shape = "box"
size = [3.0, 0.1, 3.0]
translate = [0.0, -0.05, 0.0]
[[object]]
shape = "sphere"
radius = 0.15
translate = [-0.6, 0.15, 0.0]
albedo = [0.8, 0.2, 0.2]
[[object]]
shape = "sphere"
radius = 0.15
translate = [-0.3, 0.15, -0.3]
scale = [1.0, 2.0, 1.0]
[[object]]
shape = "sphere"
radius = 0.15
translate = [0.0, 0.15, 0.0]
rotate_deg = [30, 45, 0]
albedo = [0.2, 0.8, 0.2]
[[object]]
shape = "sphere"
radius = 0.15
translate = [0.3, 0.15, -0.3]
scale = [1.5, 1.5, 1.5]
[[object]]
shape = "sphere"
radius = 0.15
translate = [0.6, 0.15, 0.0]
albedo = [0.2, 0.2, 0.8]
"#;

#[test]
fn objects_of_one_shape_share_one_upload_and_one_instanced_draw() {
    let (scene, settings) = file::parse("instanced.toml", INSTANCED).unwrap();
    let (meshes, frame) = common::with_gpu(|ctx| {
        let (renderer, plan) = common::renderer(ctx, scene.clone(), &settings);
        let (meshes, bytes, _) = renderer.uploaded();
        ((meshes, bytes), renderer.render(&plan.frame).unwrap())
    });
    let sphere_vertices = scene.objects[1].mesh.positions.len() as u64;
    let box_vertices = scene.objects[0].mesh.positions.len() as u64;
    assert_eq!(meshes, (2, 12 * (sphere_vertices + box_vertices)), "the sphere's vertices are uploaded once");
    // Instances of one mesh and one material are one draw: the box, the
    // two spheres of the default albedo, and one per coloured sphere.
    assert_eq!((frame.counts.drawn, frame.counts.draw_calls), (6, 5), "one instanced draw per mesh and material");
    // And each instance is where, and as big, as its transform says.
    let (worst, compared) = common::hdr_error(&scene, &settings);
    println!("instanced radiance: {compared} interior pixels, worst relative error {worst:.2e}");
    // Measured 1.1e-4 on lavapipe (f32 transforms and interpolation).
    assert!(compared > 160 * 120 / 2 && worst < 5e-4, "worst relative error {worst} over {compared} pixels");
}

/// What lies nearer than the near plane is clipped away, on the GPU and in
/// the reference alike, and what is behind it shows.
#[test]
fn the_near_plane_cuts_in_the_reference_as_on_the_gpu() {
    let text = "[camera]\nposition = [0, 0, 0]\ndirection = [0, 0, -1]\northo_box = [-1, 1, -1, 1, 2, 10]\n\
                [[object]]\nname = \"before near\"\nshape = \"box\"\nsize = [1, 1, 0.2]\ntranslate = [0, 0, -1]\nalbedo = [0.9, 0.1, 0.1]\n\
                [[object]]\nname = \"beyond\"\nshape = \"box\"\nsize = [1.5, 1.5, 0.2]\ntranslate = [0, 0, -5]\nalbedo = [0.1, 0.9, 0.1]\n\
                [[light]]\nkind = \"directional\"\ndirection = [0, 0, -1]\nintensity = [1, 1, 1]\n";
    let (scene, settings) = file::parse("near.toml", text).unwrap();
    let settings = with(settings, |s| s.size.code((64, 64)));
    let reference = common::reference(&scene, &settings);
    let seen = reference.object[32 * 64 + 32].map(|o| scene.objects[o].name.as_str());
    assert_eq!(seen, Some("beyond"), "the box before the near plane is clipped");
    common::assert_matches_reference(&scene, &settings, "near plane");
}

/// `[environment]`: every key read, the image path taken from the scene
/// file's folder; no table, no environment.
#[test]
fn the_environment_table_is_read_with_its_image_relative_to_the_file() {
    use umbra::scene::environment::{DiffuseMethod, Radiance};
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets");
    let body = "[camera]\nposition = [0, 1, 3]\nlook_at = [0, 0, 0]\n[[object]]\nshape = \"sphere\"\n";
    let text = format!(
        "{body}[environment]\nsource = \"environments/studio.hdr\"\nintensity = 0.5\nrotate_deg = -30\n\
         diffuse = \"polynomial\"\nbackground = [0.1, 0.2, 0.3]\n"
    );
    let (scene, _) = file::parse(dir.join("env.toml").to_str().unwrap(), &text).unwrap();
    let env = scene.environment.unwrap();
    let Radiance::Image(image) = &env.radiance else { panic!("{:?}", env.radiance) };
    assert_eq!((image.width, image.height), (512, 256));
    assert_eq!((env.intensity, env.rotation_deg, env.diffuse), (0.5, -30.0, DiffuseMethod::Polynomial));
    assert_eq!(env.background, Some(glam::Vec3::new(0.1, 0.2, 0.3)));
    let (scene, _) =
        file::parse("uniform.toml", &format!("{body}[environment]\nsource = \"uniform:1,0.5,0\"\n")).unwrap();
    assert_eq!(scene.environment.unwrap().radiance, Radiance::Uniform(glam::Vec3::new(1.0, 0.5, 0.0)));
    let (scene, _) = file::parse("sky.toml", &format!("{body}[environment]\n")).unwrap();
    assert_eq!(scene.environment, Some(Default::default()));
    // Without the table a lit scene has none (an unlit one gets the sky).
    let lit = format!("{body}[[light]]\nkind = \"point\"\nposition = [0, 5, 0]\nintensity = [1, 1, 1]\n");
    assert_eq!(file::parse("none.toml", &lit).unwrap().0.environment, None);
}

/// A scene file without a camera (and no camera in its glTF files) is
/// framed: its objects' bounding sphere lies inside the view volume, and,
/// with nothing lighting it, it gets the built-in sky.
#[test]
fn a_scene_file_without_a_camera_is_framed_and_lit_by_the_sky() {
    let text = "[render]\nsize = [300, 200]\n[[object]]\nshape = \"sphere\"\nradius = 0.5\ntranslate = [1, 2, 3]\n";
    let (scene, settings) = file::parse("framed.toml", text).unwrap();
    let b = umbra::scene::framing::scene_bounds(&scene).unwrap();
    let (w, h) = settings.size.value;
    let planes = umbra::scene::bounds::Frustum::from_clip(scene.camera.view_proj(w, h)).planes;
    let d = planes.map(|p| p.truncate().dot(b.centre) + p.w);
    assert!(d.iter().all(|&x| x >= b.radius * 0.999), "{d:?} radius {}", b.radius);
    assert!((d[2] - b.radius).abs() < 1e-3 * b.radius, "the sphere touches the top and bottom: {d:?}");
    assert_eq!(scene.environment, Some(umbra::scene::environment::Environment::default()));
    // A light, or ambient light, is lighting enough.
    let lit = format!("{text}[[light]]\nkind = \"point\"\nposition = [0, 5, 0]\nintensity = [1, 1, 1]\n");
    assert_eq!(file::parse("lit.toml", &lit).unwrap().0.environment, None);
    let ambient = format!("ambient = [0.1, 0.1, 0.1]\n{text}");
    assert_eq!(file::parse("ambient.toml", &ambient).unwrap().0.environment, None);
}

/// `umbra render FILE.gltf` is the one-line scene file `[[gltf]] path =
/// "FILE.gltf"` beside it; a broken glTF given directly is refused by the
/// glTF loader's own error, naming the file.
#[test]
fn a_gltf_file_opens_as_its_one_line_scene_file() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/textured");
    let (direct, direct_settings) = file::open(&dir.join("scene.gltf"), |_| {}).unwrap();
    let wrapper = dir.join("scene.toml").display().to_string();
    let (mut wrapped, wrapped_settings) = file::parse(&wrapper, "[[gltf]]\npath = \"scene.gltf\"\n").unwrap();
    wrapped.name = direct.name.clone();
    assert_eq!(format!("{direct:?}"), format!("{wrapped:?}"));
    assert_eq!(format!("{direct_settings:?}"), format!("{wrapped_settings:?}"));
    let corpus = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/gltf");
    for (name, expect) in [("08-lines.gltf", "mode Lines is not supported"), ("22-glb-truncated.glb", "not a valid")] {
        let path = corpus.join(name);
        let err = file::open(&path, |_| {}).unwrap_err().to_string();
        assert!(err.starts_with(&format!("{}: ", path.display())) && err.contains(expect), "{err}");
    }
}
