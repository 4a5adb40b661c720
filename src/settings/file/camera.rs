//! A scene file's `[camera]`: the lens or the lecture's view volume, the
//! named parallel views (lecture section 4), and the stereo rig (section 9).

use super::{finite, SceneFileError, Source};
use crate::scene::stereo::{Stereo, StereoOutput, StereoRig};
use crate::scene::Camera;
use glam::Vec3;
use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CameraSpec {
    position: [f32; 3],
    look_at: Option<[f32; 3]>,
    direction: Option<[f32; 3]>,
    #[serde(default = "default_up")]
    up: [f32; 3],
    focal_length_mm: Option<f64>,
    film_height_mm: Option<f64>,
    near: Option<f64>,
    far: Option<f64>,
    /// Orthographic, with a view box this tall (m).
    ortho_height: Option<f64>,
    /// The lecture's perspective view volume [l, r, b, t, n, f].
    frustum: Option<[f64; 6]>,
    /// The lecture's orthographic view box [l, r, b, t, n, f].
    ortho_box: Option<[f64; 6]>,
    pub(super) stereo: Option<StereoSpec>,
    /// A named parallel view: isometric, dimetric, cavalier or cabinet.
    axonometric: Option<String>,
    /// An oblique view [k, beta_deg] (with ortho_height or ortho_box).
    oblique: Option<[f64; 2]>,
    /// A pixel's width over its height (1: square pixels).
    pixel_aspect: Option<f64>,
}

/// A stereo pair from physical viewing parameters (millimetres).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StereoSpec {
    eye_separation_mm: Option<f64>,
    screen_distance_mm: Option<f64>,
    screen_width_mm: Option<f64>,
    screen_height_mm: Option<f64>,
    output: Option<String>,
}

fn default_up() -> [f32; 3] {
    [0.0, 1.0, 0.0]
}

pub(super) fn stereo(src: &Source, c: &Spanned<CameraSpec>, s: &StereoSpec) -> Result<Stereo, SceneFileError> {
    let d = StereoRig::default();
    let metres = |mm: Option<f64>, default: f64| mm.map_or(default, |x| x / 1000.0);
    let rig = StereoRig {
        eye_separation: metres(s.eye_separation_mm, d.eye_separation),
        screen_distance: metres(s.screen_distance_mm, d.screen_distance),
        screen_width: metres(s.screen_width_mm, d.screen_width),
        screen_height: metres(s.screen_height_mm, d.screen_height),
    };
    let all = [rig.eye_separation, rig.screen_distance, rig.screen_width, rig.screen_height];
    if !all.iter().all(|x| x.is_finite() && *x > 0.0 && *x < 1e3) {
        return Err(src.error(
            c,
            "camera.stereo",
            "the eye separation and the screen's distance, width and height must lie in (0, 1e6) mm",
        ));
    }
    let camera = c.get_ref();
    if camera.ortho_height.is_some() || camera.ortho_box.is_some() || camera.axonometric.is_some() {
        return Err(src.error(c, "camera.stereo", "a stereo pair is two perspective views: remove the parallel view"));
    }
    if camera.frustum.is_some() {
        return Err(src.error(
            c,
            "camera.stereo",
            "a stereo pair makes its own frusta from the screen: remove `frustum` (keep near and far as n, f)",
        ));
    }
    let output = match s.output.as_deref() {
        None => StereoOutput::Anaglyph,
        Some(name) => StereoOutput::parse(name).ok_or_else(|| {
            let names = <StereoOutput as crate::settings::Choice>::names();
            src.error(c, "camera.stereo.output", format!("`{name}` is not one of: {names}"))
        })?,
    };
    Ok(Stereo { rig, output })
}

/// The camera with its named parallel view, if any (lecture section 4):
/// isometric and dimetric look along fixed directions at `look_at` (from
/// the given distance); cavalier and cabinet are oblique projections along
/// the viewing direction, its receding axis at 45° and full or half length.
pub(super) fn camera(src: &Source, c: &Spanned<CameraSpec>) -> Result<Camera, SceneFileError> {
    let s = c.get_ref();
    let mut camera = camera_lens(src, c)?;
    let parallel = camera.orthographic.is_some();
    // Oblique views leave the plane through look_at undistorted.
    let anchor = s.look_at.map_or(0.0, |t| camera.position.distance(Vec3::from_array(t)) as f64);
    let needs_parallel =
        || src.error(c, "camera", "axonometric and oblique views are parallel: give ortho_height or ortho_box");
    if let Some(name) = &s.axonometric {
        if !parallel {
            return Err(needs_parallel());
        }
        let direction = match name.as_str() {
            // All three axes foreshortened alike, by sqrt(2/3).
            "isometric" => Some(Vec3::splat(-1.0)),
            // x and y by sqrt(8/9), the depth axis z by half that (DIN 5).
            "dimetric" => Some(-Vec3::new(1.0, 1.0, 7f32.sqrt())),
            "cavalier" | "cabinet" => None,
            other => {
                return Err(src.error(
                    c,
                    "camera.axonometric",
                    format!("`{other}` is not one of: isometric, dimetric, cavalier, cabinet"),
                ))
            }
        };
        match direction {
            Some(d) => {
                let Some(target) = s.look_at.map(Vec3::from_array) else {
                    return Err(src.error(c, "camera.axonometric", "isometric and dimetric views need look_at"));
                };
                let distance = camera.position.distance(target);
                camera.direction = d.normalize();
                camera.position = target - camera.direction * distance;
                camera.up = Vec3::Y;
            }
            None => {
                let k = if name == "cavalier" { 1.0 } else { 0.5 };
                camera.oblique = Some([k, std::f64::consts::FRAC_PI_4, anchor]);
            }
        }
    }
    if let Some([k, beta_deg]) = s.oblique {
        if !parallel || s.axonometric.is_some() {
            return Err(src.error(c, "camera.oblique", "needs ortho_height or ortho_box, and no axonometric"));
        }
        if !(k.is_finite() && k > 0.0 && k <= 2.0 && beta_deg.is_finite()) {
            return Err(src.error(c, "camera.oblique", "[k, beta_deg] needs 0 < k <= 2 and a finite angle"));
        }
        camera.oblique = Some([k, beta_deg.to_radians(), anchor]);
    }
    Ok(camera)
}

fn camera_lens(src: &Source, c: &Spanned<CameraSpec>) -> Result<Camera, SceneFileError> {
    let s = c.get_ref();
    let position = Vec3::from_array(s.position);
    let direction = match (s.look_at, s.direction) {
        (Some(t), None) => Vec3::from_array(t) - position,
        (None, Some(d)) => Vec3::from_array(d),
        _ => return Err(src.error(c, "camera", "give exactly one of `look_at` and `direction`")),
    };
    let up = Vec3::from_array(s.up);
    if !finite(&s.position) || !direction.is_finite() || direction.length() < 1e-9 {
        return Err(src.error(c, "camera", "position and look_at/direction must be finite and distinct"));
    }
    if !up.is_finite() || up.length() < 1e-9 || direction.normalize().cross(up.normalize()).length() < 1e-6 {
        return Err(src.error(c, "camera.up", "must be finite, non-zero and not parallel to the viewing direction"));
    }
    let sane = |x: f64| x.is_finite() && x > 0.0 && x < 1e6;
    let lens = [s.focal_length_mm, s.film_height_mm, s.near, s.far, s.ortho_height];
    let given = [s.frustum, s.ortho_box];
    let volume = match given {
        [Some(v), None] | [None, Some(v)] if lens.iter().all(Option::is_none) => Some(v),
        [None, None] => None,
        _ => {
            return Err(src.error(
                c,
                "camera",
                "give the view volume one way: `frustum` or `ortho_box` (each [l, r, b, t, n, f]) alone, \
                 or the lens keys (focal_length_mm, film_height_mm, near, far, ortho_height)",
            ))
        }
    };
    let mut camera = Camera {
        position,
        direction: direction.normalize(),
        up: up.normalize(),
        focal_length: s.focal_length_mm.unwrap_or(35.0) / 1000.0,
        film_width: s.film_height_mm.unwrap_or(24.0) / 1000.0,
        film_height: s.film_height_mm.unwrap_or(24.0) / 1000.0,
        near: s.near.unwrap_or(0.01),
        far: s.far.unwrap_or(100.0),
        orthographic: s.ortho_height.map(|h| h / 2.0),
        window: None,
        oblique: None,
        pixel_aspect: s.pixel_aspect.unwrap_or(1.0),
    };
    if !(camera.pixel_aspect.is_finite() && (0.1..=10.0).contains(&camera.pixel_aspect)) {
        return Err(src.error(c, "camera: pixel_aspect", "must lie in [0.1, 10] (a pixel's width over its height)"));
    }
    if let Some([l, r, b, t, n, f]) = volume {
        let key = if s.frustum.is_some() { "camera.frustum" } else { "camera.ortho_box" };
        let finite = [l, r, b, t].iter().all(|x| x.is_finite() && x.abs() < 1e6);
        if !(finite && l < r && b < t && sane(n) && sane(f) && n < f) {
            return Err(src.error(c, key, "[l, r, b, t, n, f] needs l < r, b < t and 0 < n < f < 1e6, all finite"));
        }
        camera.window = Some([l, r, b, t]);
        (camera.near, camera.far) = (n, f);
        camera.orthographic = s.ortho_box.map(|_| (t - b) / 2.0);
        return Ok(camera);
    }
    if s.ortho_height.is_some_and(|h| !sane(h)) {
        return Err(src.error(c, "camera: ortho_height", "must lie in (0, 1e6) metres"));
    }
    let millimetres = [s.focal_length_mm, s.film_height_mm].map(|x| x.unwrap_or(1.0));
    if !(millimetres.into_iter().all(sane) && sane(camera.near) && sane(camera.far)) || camera.far <= camera.near {
        return Err(src.error(
            c,
            "camera",
            "needs focal_length_mm and film_height_mm in (0, 1e6) and 0 < near < far < 1e6",
        ));
    }
    Ok(camera)
}

#[cfg(test)]
mod tests {
    use super::super::parse;
    use glam::Vec3;

    /// How long the world's unit axes look in the view's image plane.
    fn foreshortening(view: &str) -> [f32; 3] {
        let text = format!(
            "[camera]\nposition = [3, 3, 3]\nlook_at = [0, 0, 0]\northo_height = 2\naxonometric = \"{view}\"\n\
             [[object]]\nshape = \"sphere\"\n"
        );
        let (scene, _) = parse("axonometric.toml", &text).unwrap();
        let v = scene.camera.view().as_mat4();
        [Vec3::X, Vec3::Y, Vec3::Z].map(|a| v.transform_vector3(a).truncate().length())
    }

    #[test]
    fn isometric_foreshortens_all_three_axes_alike_and_dimetric_halves_the_depth_axis() {
        let [x, y, z] = foreshortening("isometric");
        let iso = (2.0f32 / 3.0).sqrt();
        assert!((x - iso).abs() < 1e-6 && (y - iso).abs() < 1e-6 && (z - iso).abs() < 1e-6, "{x} {y} {z}");
        let [x, y, z] = foreshortening("dimetric");
        assert!((x - y).abs() < 1e-6 && (z - x / 2.0).abs() < 1e-6, "{x} {y} {z}");
    }

    #[test]
    fn the_framed_cameras_printed_block_reads_back_as_the_same_camera() {
        use crate::scene::framing;
        let camera = framing::frame(Vec3::new(0.0, 1.0, 0.0), 1.0, 400, 300);
        let text = format!("{}[[object]]\nshape = \"sphere\"\n", framing::camera_toml(&camera));
        let (scene, _) = parse("framed.toml", &text).unwrap();
        let got = scene.camera;
        assert!(got.position.distance(camera.position) < 1e-6 && got.direction.distance(camera.direction) < 1e-6);
        assert_eq!(
            [got.focal_length, got.film_height, got.near, got.far],
            [camera.focal_length, camera.film_height, camera.near, camera.far]
        );
    }
}
