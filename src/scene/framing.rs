//! A camera for a scene that gives none (lecture section 35: bounding
//! spheres; section 5: the perspective camera): looking at the world
//! bounding sphere's centre from the front-right, above (azimuth 30° from
//! +z toward +x, elevation 20°, +y up), at the distance where the sphere
//! touches the narrower pair of the view volume's side planes for the
//! image's aspect, and near/far planes hugging the sphere.
//!
//! Oracle: the tests below (the sphere lies inside all four side planes of
//! the framed camera's clip matrix and touches the nearer pair, for wide,
//! tall and square images, a flat model and a single point).

use super::bounds::Bounds;
use super::{Camera, Scene};
use glam::Vec3;

/// The framed camera's lens: the scene files' default (35 mm on a 24 mm
/// square film, a vertical field of view of about 37.8°).
pub const FOCAL_LENGTH: f64 = 0.035;
pub const FILM: f64 = 0.024;
/// Where the camera looks from, about the sphere's centre.
pub const AZIMUTH_DEG: f32 = 30.0;
pub const ELEVATION_DEG: f32 = 20.0;
/// Near and far lie this much outside the sphere (of its radius).
const MARGIN: f64 = 1.05;
/// Near is never closer than this fraction of the distance to the centre.
const MIN_NEAR: f64 = 1e-3;

/// The world bounds of every object of `scene` (None when it has no vertices).
pub fn scene_bounds(scene: &Scene) -> Option<Bounds> {
    let objects: Vec<Bounds> = scene
        .objects
        .iter()
        .filter(|o| !o.mesh.positions.is_empty())
        .map(|o| Bounds::of(&o.world_positions().collect::<Vec<_>>()))
        .collect();
    Bounds::union(&objects)
}

/// The camera that frames the sphere (`centre`, `radius`) in a `width` ×
/// `height` image. A zero radius (a single point) is framed as a sphere of
/// a thousandth of the centre's distance from the origin (at least 1 mm).
pub fn frame(centre: Vec3, radius: f32, width: u32, height: u32) -> Camera {
    let r = (radius as f64).max(1e-3 * (centre.length() as f64).max(1.0));
    let aspect = width.max(1) as f64 / height.max(1) as f64;
    let tan_vertical = FILM / (2.0 * FOCAL_LENGTH);
    // The narrower half-angle decides: the sphere touches those planes.
    let half = tan_vertical.min(tan_vertical * aspect).atan();
    let distance = r / half.sin();
    let (az, el) = (AZIMUTH_DEG.to_radians(), ELEVATION_DEG.to_radians());
    let toward_camera = Vec3::new(el.cos() * az.sin(), el.sin(), el.cos() * az.cos());
    Camera {
        position: centre + toward_camera * distance as f32,
        direction: -toward_camera,
        up: Vec3::Y,
        focal_length: FOCAL_LENGTH,
        film_width: FILM,
        film_height: FILM,
        near: (distance - r * MARGIN).max(distance * MIN_NEAR),
        far: distance + r * MARGIN,
        orthographic: None,
        window: None,
        oblique: None,
        pixel_aspect: 1.0,
    }
}

/// `camera` as a scene file's `[camera]` block (perspective, from its lens),
/// to paste into a scene file.
pub fn camera_toml(camera: &Camera) -> String {
    let v = |v: Vec3| format!("[{}, {}, {}]", v.x, v.y, v.z);
    format!(
        "[camera]\nposition = {}\ndirection = {}\nfocal_length_mm = {}\nfilm_height_mm = {}\nnear = {}\nfar = {}\n",
        v(camera.position),
        v(camera.direction),
        camera.focal_length * 1000.0,
        camera.film_height * 1000.0,
        camera.near,
        camera.far
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::bounds::Frustum;

    /// The signed distances of the sphere's centre from the four side
    /// planes of `camera`'s view volume, and from near and far.
    fn distances(camera: &Camera, centre: Vec3, w: u32, h: u32) -> [f32; 6] {
        let planes = Frustum::from_clip(camera.view_proj(w, h)).planes;
        planes.map(|p| p.truncate().dot(centre) + p.w)
    }

    fn check(centre: Vec3, radius: f32, w: u32, h: u32) {
        let camera = frame(centre, radius, w, h);
        let r = radius.max(1e-3 * centre.length().max(1.0));
        let d = distances(&camera, centre, w, h);
        let sides = &d[..4];
        // Inside every side plane by at least the radius, touching the
        // narrower pair (left/right for tall images, bottom/top otherwise).
        assert!(sides.iter().all(|&x| x >= r * (1.0 - 1e-4)), "{sides:?} r {r}");
        let touching = if w < h { [d[0], d[1]] } else { [d[2], d[3]] };
        for x in touching {
            assert!((x - r).abs() <= 1e-4 * r, "{d:?} r {r}");
        }
        // Near and far leave the whole sphere in depth.
        assert!(d[4] >= r && d[5] >= r, "{d:?} r {r}");
        assert!(camera.near > 0.0 && camera.far > camera.near);
        assert!(camera.direction.dot(centre - camera.position) > 0.0);
        assert!(camera.position.y > centre.y && camera.position.x > centre.x && camera.position.z > centre.z);
    }

    #[test]
    fn the_sphere_fills_the_view_for_every_aspect() {
        for (w, h) in [(512, 512), (800, 400), (300, 900)] {
            check(Vec3::new(1.0, -2.0, 3.0), 2.5, w, h);
            check(Vec3::ZERO, 0.01, w, h);
        }
    }

    #[test]
    fn a_flat_model_and_a_single_point_are_framed() {
        // A unit square in the xz-plane.
        let square = [Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0)];
        let b = Bounds::of(&square);
        check(b.centre, b.radius, 640, 480);
        let point = Bounds::of(&[Vec3::new(5.0, 5.0, 5.0)]);
        assert_eq!(point.radius, 0.0);
        check(point.centre, point.radius, 640, 480);
    }
}
