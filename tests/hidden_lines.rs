//! Hidden-line drawings (lecture section 38, `software::hidden_lines`)
//! against their oracle: every segment's visibility against ray casts
//! through `reference::bvh` at sample points along it (each nudged toward
//! the viewer, so that the faces along the edge itself do not count),
//! for the Cornell box and the teapot scene, and their completeness: a
//! visible segment near every silhouette pixel of a ray-cast object and
//! facing buffer; the SVG opened by a real SVG
//! renderer (rsvg-convert, package librsvg2-bin) and its dark pixels
//! found along the visible segments, and the Bresenham PNG likewise; the
//! command line's `--style lines` and its refusals. No Vulkan device.

mod common;

use glam::{DVec2, DVec3, Mat4, Vec3};
use std::path::{Path, PathBuf};
use std::process::Command;
use umbra::reference::bvh::Bvh;
use umbra::scene::{primitives, Material, Object, Scene};
use umbra::settings::Hidden;
use umbra::software::hidden_lines::{self, Drawing, Options, Segment};

fn teapot_scene() -> (Scene, (u32, u32)) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/teapot.toml");
    let (scene, settings) = umbra::settings::file::open(&path, |_| {}).expect("assets/teapot.toml loads");
    (scene, settings.size.value)
}

/// Whether ray casts see world point `q` (nudged toward the viewer).
fn ray_sees(bvh: &Bvh, drawing: &Drawing, q: DVec3) -> bool {
    let view = &drawing.view;
    let toward = view.toward_viewer(q);
    let nudge = 1e-4 * toward.length().max(1.0);
    let (origin, distance) = if view.eye.w != 0.0 {
        (view.eye.truncate() / view.eye.w, toward.length())
    } else {
        (q + toward.normalize() * 100.0, 100.0)
    };
    let dir = (q - origin).normalize();
    bvh.trace(origin, dir, &|_| true).is_none_or(|h| h.t >= distance - nudge)
}

/// Sample points of a segment inside the frame: one every two pixels of
/// its image, none at its ends.
fn samples(drawing: &Drawing, s: &Segment) -> Vec<DVec3> {
    let (w, h) = drawing.size();
    let n = ((s.image[1] - s.image[0]).length() / 2.0).ceil().max(1.0) as usize;
    (0..n)
        .map(|k| (k as f64 + 0.5) / n as f64)
        .map(|t| drawing.view.world_at(s.world[0], s.world[1], t))
        .filter(|&q| {
            let p = drawing.view.project(q);
            p.x >= 0.0 && p.y >= 0.0 && p.x <= w as f64 && p.y <= h as f64
        })
        .collect()
}

/// The fraction of sample points where the drawing and the ray casts agree.
fn agreement(scene: &Scene, drawing: &Drawing) -> (f64, usize) {
    let bvh = Bvh::new(scene);
    let (mut agree, mut total) = (0, 0);
    for s in &drawing.segments {
        for q in samples(drawing, s) {
            total += 1;
            agree += usize::from(ray_sees(&bvh, drawing, q) == s.visible());
        }
    }
    (agree as f64 / total as f64, total)
}

/// The fraction of silhouette pixels with a visible segment within 1.5
/// pixels of their centre, and how many there are. A ray through each
/// pixel centre (from the near plane to the far one) gives its object and
/// facing, or nothing; a silhouette pixel is one whose right or lower
/// neighbour sees another object or facing, or nothing, where one of
/// them sees something.
fn completeness(scene: &Scene, drawing: &Drawing) -> (f64, usize) {
    let bvh = Bvh::new(scene);
    let (w, h) = drawing.size();
    let unproject = drawing.view.view_proj.inverse();
    let seen: Vec<Option<(usize, bool)>> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
            let ndc = DVec2::new(2.0 * x / w as f64 - 1.0, 2.0 * y / h as f64 - 1.0);
            let [near, far] = [0.0, 1.0].map(|z| unproject.project_point3(ndc.extend(z)));
            let hit = bvh.trace(near, (far - near).normalize(), &|_| true);
            hit.filter(|hit| hit.t <= (far - near).length()).map(|hit| (hit.object, hit.front))
        })
        .collect();
    let visible: Vec<&Segment> = drawing.visible().collect();
    let (mut found, mut total) = (0, 0);
    for y in 0..h - 1 {
        for x in 0..w - 1 {
            let at = |x: u32, y: u32| seen[(y * w + x) as usize];
            let here = at(x, y);
            let edge = [at(x + 1, y), at(x, y + 1)].iter().any(|&n| n != here && (n.is_some() || here.is_some()));
            if edge {
                total += 1;
                let centre = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
                found += usize::from(visible.iter().any(|s| distance_to(s, centre) <= 1.5));
            }
        }
    }
    (found as f64 / total as f64, total)
}

/// Every silhouette pixel drawn: measured 100% on the Cornell box (2424
/// pixels at 256 x 256) and the teapot (1483 at 512 x 384); dropping every
/// other visible segment gives 69% and 83%.
fn check_complete(name: &str, scene: &Scene, drawing: &Drawing) {
    let (fraction, total) = completeness(scene, drawing);
    println!("{name}: {:.3}% of {total} silhouette pixels have a visible segment within 1.5 px", 100.0 * fraction);
    assert!(fraction >= 0.995, "{name}: only {:.3}% of {total} silhouette pixels drawn", 100.0 * fraction);
}

fn check_against_ray_casts(name: &str, scene: &Scene, size: (u32, u32)) -> Drawing {
    let start = std::time::Instant::now();
    let drawing = hidden_lines::draw(scene, size, &Options::default()).unwrap();
    let drawn = start.elapsed();
    let (fraction, total) = agreement(scene, &drawing);
    let visible = drawing.visible().count();
    println!(
        "{name}: drawn in {:.0} ms, {} segments ({visible} visible), {total} sample points, {:.3}% agree with ray \
         casts; {:?}",
        drawn.as_secs_f64() * 1e3,
        drawing.segments.len(),
        100.0 * fraction,
        drawing.stats
    );
    assert!(fraction >= 0.995, "{name}: only {:.3}% of {total} sample points agree", 100.0 * fraction);
    assert!(visible > 10 && drawing.segments.len() > visible, "{name}: a drawing with hidden lines");
    drawing
}

#[test]
fn the_cornell_boxs_segments_agree_with_ray_casts() {
    let scene = Scene::builtin("cornell").unwrap();
    let d = check_against_ray_casts("cornell", &scene, (256, 256));
    check_complete("cornell", &scene, &d);
}

#[test]
fn an_orthographic_cornell_box_agrees_with_ray_casts_too() {
    let mut scene = Scene::builtin("cornell").unwrap();
    scene.camera.orthographic = Some(0.3);
    scene.camera.position = glam::Vec3::new(0.9, 0.75, -0.6);
    scene.camera.direction = (glam::Vec3::new(0.28, 0.27, 0.28) - scene.camera.position).normalize();
    check_against_ray_casts("cornell, orthographic", &scene, (192, 192));
}

#[test]
fn the_teapot_scenes_segments_agree_with_ray_casts() {
    let (scene, size) = teapot_scene();
    let d = check_against_ray_casts("teapot", &scene, size);
    check_complete("teapot", &scene, &d);
    // Appel's propagation alone is right: the spout passes through the
    // body (two piercings), and every edge start's fresh count agrees.
    let s = d.stats;
    assert!(s.piercings > 0 && s.disagreements == 0 && s.reseeds == 0, "{s:?}");
}

#[test]
fn a_plate_through_a_cube_is_drawn_by_following_the_piercings() {
    // A tilted plate passing through a cube: the cube's edges go behind
    // the plate inside the cube, where no contour crosses them.
    let mut scene = Scene::builtin("cornell").unwrap();
    let material = Material::lambert(Vec3::ONE, Vec3::ZERO);
    let mut plate = Object::new("plate", primitives::cuboid(Vec3::new(0.9, 0.02, 0.9)), material);
    plate.transform = Mat4::from_rotation_x(0.35) * Mat4::from_rotation_z(0.2);
    scene.objects = vec![Object::new("cube", primitives::cuboid(Vec3::splat(0.5)), material), plate];
    scene.camera.position = Vec3::new(2.0, 1.6, 3.0);
    scene.camera.direction = -scene.camera.position.normalize();
    scene.camera.up = Vec3::Y;
    scene.camera.far = 20.0;
    let d = check_against_ray_casts("plate through a cube", &scene, (200, 160));
    let s = d.stats;
    assert!(s.piercings >= 4 && s.disagreements == 0 && s.reseeds == 0, "{s:?}");
}

/// Whether some pixel within one of `p` is dark.
fn dark_near(png: &image::RgbaImage, p: DVec2) -> bool {
    let (w, h) = png.dimensions();
    (-1..=1).any(|dy| {
        (-1..=1).any(|dx| {
            let (x, y) = (p.x.floor() as i64 + dx, p.y.floor() as i64 + dy);
            x >= 0 && y >= 0 && x < w as i64 && y < h as i64 && {
                let c = png.get_pixel(x as u32, y as u32);
                let a = c[3] as f64 / 255.0;
                // Over white, as a viewer shows a transparent background.
                (c[0] as f64 * a + 255.0 * (1.0 - a)) < 128.0
            }
        })
    })
}

fn distance_to(s: &Segment, p: DVec2) -> f64 {
    let [a, b] = s.image;
    let t = ((p - a).dot(b - a) / (b - a).length_squared().max(1e-12)).clamp(0.0, 1.0);
    (a + (b - a) * t - p).length()
}

/// Dark along every visible segment inside the frame, light away from all of them.
fn check_picture(what: &str, png: &image::RgbaImage, drawing: &Drawing) {
    let (w, h) = drawing.size();
    assert_eq!(png.dimensions(), (w, h), "{what}");
    let inside = |p: DVec2| p.x >= 1.0 && p.y >= 1.0 && p.x < w as f64 - 1.0 && p.y < h as f64 - 1.0;
    let mut checked = 0;
    for s in drawing.visible() {
        let middle = (s.image[0] + s.image[1]) / 2.0;
        if inside(middle) && (s.image[1] - s.image[0]).length() >= 2.0 {
            assert!(dark_near(png, middle), "{what}: no dark pixel near {middle} on {s:?}");
            checked += 1;
        }
    }
    assert!(checked > 10, "{what}: {checked} segments checked");
    let mut light = 0;
    for y in (0..h).step_by(3) {
        for x in (0..w).step_by(3) {
            let p = DVec2::new(x as f64 + 0.5, y as f64 + 0.5);
            if drawing.segments.iter().all(|s| distance_to(s, p) > 3.0) {
                assert!(!dark_near(png, p), "{what}: dark at {p}, far from every line");
                light += 1;
            }
        }
    }
    assert!(light > 100, "{what}: {light} pixels away from the lines");
}

fn out_dir(name: &str) -> PathBuf {
    common::fresh_dir(&format!("hidden-lines-{name}"))
}

#[test]
fn the_svg_opens_in_rsvg_convert_with_the_lines_where_the_segments_are() {
    let scene = Scene::builtin("cornell").unwrap();
    let drawing = hidden_lines::draw(&scene, (200, 160), &Options::default()).unwrap();
    let dir = out_dir("svg");
    let (svg, png) = (dir.join("cornell.svg"), dir.join("cornell.svg.png"));
    hidden_lines::write(&drawing, Hidden::Dashed, &svg).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<title>cornell") && text.contains(r#"viewBox="0 0 200 160""#), "{text}");
    assert!(text.contains(r#"class="silhouette""#) && text.contains(r#"class="hidden-crease""#));
    let run = Command::new("rsvg-convert").arg(&svg).arg("-o").arg(&png).output();
    let run = run.unwrap_or_else(|e| {
        panic!("rsvg-convert could not run ({e}): install it (Debian package librsvg2-bin, as .ci/run does)")
    });
    assert!(run.status.success(), "rsvg-convert failed: {}", String::from_utf8_lossy(&run.stderr));
    let picture = image::open(&png).unwrap().to_rgba8();
    check_picture("rsvg-convert's rendering", &picture, &drawing);
}

#[test]
fn the_png_has_bresenhams_lines_where_the_segments_are() {
    let scene = Scene::builtin("cornell").unwrap();
    let drawing = hidden_lines::draw(&scene, (200, 160), &Options::default()).unwrap();
    let path = out_dir("png").join("cornell.png");
    hidden_lines::write(&drawing, Hidden::None, &path).unwrap();
    check_picture("the PNG", &image::open(&path).unwrap().to_rgba8(), &drawing);
}

fn umbra(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_umbra")).args(args).current_dir(dir).output().expect("umbra runs")
}

#[test]
fn render_style_lines_writes_svg_and_png_and_refuses_what_makes_no_sense() {
    let dir = out_dir("cli");
    let teapot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/teapot.toml");
    let teapot = teapot.to_str().unwrap();
    for out in ["drawing.svg", "drawing.png"] {
        let o = umbra(
            &dir,
            &["render", teapot, "--style", "lines", "--hidden", "dashed", "--crease-angle", "40", "--out", out],
        );
        let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        assert!(o.status.success(), "{stdout}\n{stderr}");
        assert!(stdout.contains(&format!("wrote {out} (512x384")), "{stdout}");
        assert!(dir.join(out).is_file());
    }
    let refused = |args: &[&str], mentions: &str| {
        let o = umbra(&dir, args);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && stderr.contains(mentions), "{args:?}: {stderr}");
    };
    refused(&["render", "--style", "lines", "--out", "x.exr"], "x.exr: a hidden-line drawing is written as .svg");
    refused(&["render", "--style", "lines", "--out", "x.svg", "--shadows", "maps"], "--shadows");
    refused(&["render", "--out", "x.svg"], "x.svg");
    refused(&["render", "--hidden", "dashed", "--out", "x.png"], "--hidden needs --style lines");
    refused(&["render", "--style", "lines", "--crease-angle", "200", "--out", "x.svg"], "--crease-angle 200");
    assert!(!dir.join("x.svg").exists() && !dir.join("x.exr").exists());
}
