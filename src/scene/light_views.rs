//! The views shadow maps are rendered from (lecture section 40's
//! depth-buffer shadow algorithm, with the projections of sections 7-8):
//! a spot light's perspective frustum around its cone, a point light's six
//! 90° frusta (a cube), and a directional light's orthographic boxes, one
//! per cascade of the camera's view range, each fitted around its slice of
//! the view frustum and stretched in depth to hold every caster.
//!
//! Oracle: the tests (every scene point lies inside the view that should
//! hold it; the cube's six faces see every direction; the splits follow
//! the λ scheme and end at the view range's ends).

use super::bounds::Aabb;
use super::camera::{Frustum, GL_TO_VULKAN};
use super::{Camera, Light, LightKind};
use glam::{DMat4, DVec3};

/// The widest half-angle one spot light's map covers (80°): a perspective
/// map's texels stretch without bound toward 90°.
pub const MAX_SPOT_HALF_ANGLE: f64 = 80.0 * std::f64::consts::PI / 180.0;

/// One map's world-to-Vulkan-clip matrix.
pub type LightView = DMat4;

/// The maps of one light.
#[derive(Debug, Clone, PartialEq)]
pub enum LightViews {
    /// A spot light: one perspective map.
    Spot(LightView),
    /// A point light: +x, −x, +y, −y, +z, −z.
    Cube(Box<[LightView; 6]>),
    /// A directional light: one map per cascade, and the view depth at
    /// which each cascade ends.
    Cascades { views: Vec<LightView>, ends: Vec<f64> },
}

impl LightViews {
    pub fn views(&self) -> &[LightView] {
        match self {
            LightViews::Spot(v) => std::slice::from_ref(v),
            LightViews::Cube(v) => v.as_slice(),
            LightViews::Cascades { views, .. } => views,
        }
    }
}

/// A perspective map from `eye` along `direction` holding `bounds`, with a
/// square window of half-angle `half`.
fn perspective(eye: DVec3, direction: DVec3, half: f64, bounds: &Aabb) -> LightView {
    let far = corners(bounds).iter().map(|c| c.distance(eye)).fold(0.0, f64::max).max(1e-3) * 1.01;
    let n = far / 1000.0;
    let t = n * half.tan();
    let f = Frustum { l: -t, r: t, b: -t, t, n, f: far };
    GL_TO_VULKAN * f.perspective_gl() * DMat4::look_to_rh(eye, direction, up_for(direction))
}

fn up_for(direction: DVec3) -> DVec3 {
    if direction.normalize().y.abs() > 0.99 {
        DVec3::Z
    } else {
        DVec3::Y
    }
}

fn corners(b: &Aabb) -> [DVec3; 8] {
    let (lo, hi) = (b.lo.as_dvec3(), b.hi.as_dvec3());
    std::array::from_fn(|i| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// The cascades' far ends between `near` and `far`: λ of the logarithmic
/// split plus 1 − λ of the uniform one.
pub fn cascade_ends(near: f64, far: f64, count: u32, lambda: f64) -> Vec<f64> {
    (1..=count)
        .map(|i| {
            let s = i as f64 / count as f64;
            lambda * near * (far / near).powf(s) + (1.0 - lambda) * (near + (far - near) * s)
        })
        .collect()
}

/// The maps of `light` for a `width` × `height` view of `camera` over a
/// scene inside `bounds`, with `cascades` and λ for a directional light.
pub fn light_views(
    light: &Light,
    camera: &Camera,
    (width, height): (u32, u32),
    bounds: &Aabb,
    (cascades, lambda): (u32, f64),
) -> LightViews {
    let at = light.position.as_dvec3();
    match light.kind {
        // A little past the cone, so the filter's taps stay inside; a cone
        // too wide for one perspective map gets a cube, as a point light.
        LightKind::Spot { direction, outer, .. } if (outer as f64) * 1.05 <= MAX_SPOT_HALF_ANGLE => {
            LightViews::Spot(perspective(at, direction.as_dvec3(), outer as f64 * 1.05, bounds))
        }
        LightKind::Spot { .. } | LightKind::Point { .. } => {
            let axes = [DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z];
            LightViews::Cube(Box::new(axes.map(|a| perspective(at, a, std::f64::consts::FRAC_PI_4, bounds))))
        }
        LightKind::Directional { direction } => {
            directional(direction.as_dvec3(), camera, (width, height), bounds, (cascades, lambda))
        }
    }
}

fn directional(
    direction: DVec3,
    camera: &Camera,
    (width, height): (u32, u32),
    bounds: &Aabb,
    (count, lambda): (u32, f64),
) -> LightViews {
    let scene = corners(bounds);
    let centre = (bounds.lo.as_dvec3() + bounds.hi.as_dvec3()) / 2.0;
    let light_view = DMat4::look_to_rh(centre, direction, up_for(direction));
    // The camera's view range over the scene.
    let view = camera.view();
    let deepest = scene.iter().map(|c| -view.transform_point3(*c).z).fold(0.0, f64::max);
    let near = camera.near;
    let far = deepest.clamp(near * 1.001, camera.far.max(near * 1.001));
    let ends = cascade_ends(near, far, count, lambda);
    let projection = camera.projection(width, height);
    let to_world = view.inverse();
    // Depth in light space: every caster, wherever it stands.
    let depths: Vec<f64> = scene.iter().map(|c| -light_view.transform_point3(*c).z).collect();
    let (lo_depth, hi_depth) = depths.iter().fold((f64::MAX, f64::MIN), |(lo, hi), &d| (lo.min(d), hi.max(d)));
    let margin = (hi_depth - lo_depth).max(1e-3) * 0.01;
    let mut start = near;
    let views = ends
        .iter()
        .map(|&end| {
            // The slice's eight corners, in light space.
            let slice: Vec<DVec3> = [start, end]
                .iter()
                .flat_map(|&d| projection.section(d).map(|c| light_view.transform_point3(to_world.transform_point3(c))))
                .collect();
            start = end;
            let (lo, hi) = slice.iter().fold((DVec3::MAX, DVec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
            let pad = (hi - lo).truncate().max_element() * 0.02;
            let f = Frustum {
                l: lo.x - pad,
                r: hi.x + pad,
                b: lo.y - pad,
                t: hi.y + pad,
                n: lo_depth - margin,
                f: hi_depth + margin,
            };
            GL_TO_VULKAN * f.orthographic_gl() * light_view
        })
        .collect();
    LightViews::Cascades { views, ends }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::camera::project;
    use crate::scene::cornell::cornell_box;
    use glam::Vec3;

    fn inside(view: &LightView, p: DVec3) -> bool {
        let h = *view * p.extend(1.0);
        let ndc = h.truncate() / h.w;
        h.w > 0.0 && ndc.x.abs() <= 1.0 && ndc.y.abs() <= 1.0 && (0.0..=1.0).contains(&ndc.z)
    }

    fn room() -> Aabb {
        Aabb { lo: Vec3::ZERO, hi: Vec3::new(0.556, 0.549, 0.559) }
    }

    #[test]
    fn a_point_lights_cube_sees_every_direction_once_at_least() {
        let light = Light { position: Vec3::new(0.278, 0.4, 0.28), ..cornell_box().lights[0] };
        let LightViews::Cube(faces) = light_views(&light, &cornell_box().camera, (64, 64), &room(), (3, 0.75)) else {
            panic!("a cube")
        };
        for i in 0..200 {
            let t = i as f64 * 0.618;
            let d = DVec3::new(t.sin() * (3.0 * t).cos(), (2.0 * t).cos(), t.cos() * (5.0 * t).sin()).normalize();
            let p = light.position.as_dvec3() + d * 0.1;
            // The face shaders/common/shadow_maps.glsl picks: 2 axis + (negative).
            let a = d.abs();
            let axis = if a.x >= a.y && a.x >= a.z {
                0
            } else if a.y >= a.z {
                1
            } else {
                2
            };
            let face = 2 * axis + usize::from(d[axis] < 0.0);
            assert!(inside(&faces[face], p), "direction {d} is not on face {face}");
        }
    }

    /// A light of `kind` under the Cornell box's ceiling.
    fn spot(kind: LightKind) -> Light {
        let position = Vec3::new(0.278, 0.5, 0.28);
        Light {
            position,
            intensity: Vec3::ONE,
            kind,
            casts_shadows: true,
            attenuation: crate::scene::INVERSE_SQUARE,
            glow: false,
        }
    }

    #[test]
    fn a_spot_lights_map_holds_its_cone() {
        let direction = Vec3::new(0.2, -1.0, 0.1).normalize();
        let light = spot(LightKind::Spot { direction, inner: 0.3, outer: 0.5 });
        let LightViews::Spot(view) = light_views(&light, &cornell_box().camera, (64, 64), &room(), (3, 0.75)) else {
            panic!("one map")
        };
        let axis = direction.as_dvec3();
        let side = axis.cross(DVec3::X).normalize();
        for angle in [0.0, 0.25, 0.49] {
            let d = (axis * f64::cos(angle) + side * f64::sin(angle)).normalize();
            assert!(inside(&view, light.position.as_dvec3() + d * 0.3), "{angle} rad off the axis");
        }
    }

    #[test]
    fn a_spot_light_too_wide_for_one_map_gets_a_cube() {
        let light = spot(LightKind::Spot { direction: Vec3::NEG_Y, inner: 1.3, outer: 1.5 });
        let views = light_views(&light, &cornell_box().camera, (64, 64), &room(), (3, 0.75));
        assert!(matches!(views, LightViews::Cube(_)), "an 86° cone");
    }

    #[test]
    fn cascade_splits_follow_the_lambda_scheme() {
        let ends = cascade_ends(1.0, 100.0, 2, 1.0);
        assert!((ends[0] - 10.0).abs() < 1e-9 && (ends[1] - 100.0).abs() < 1e-9, "logarithmic: {ends:?}");
        let ends = cascade_ends(1.0, 100.0, 2, 0.0);
        assert!((ends[0] - 50.5).abs() < 1e-9, "uniform: {ends:?}");
        let mixed = cascade_ends(1.0, 100.0, 4, 0.5);
        assert!(mixed.windows(2).all(|w| w[0] < w[1]) && (mixed[3] - 100.0).abs() < 1e-9);
    }

    #[test]
    fn each_cascade_holds_its_slice_of_the_view_and_every_caster() {
        let camera = cornell_box().camera;
        let kind = LightKind::Directional { direction: Vec3::new(-0.3, -1.0, -0.4) };
        let light = Light {
            position: Vec3::ZERO,
            intensity: Vec3::ONE,
            kind,
            casts_shadows: true,
            attenuation: crate::scene::INVERSE_SQUARE,
            glow: false,
        };
        let views = light_views(&light, &camera, (64, 64), &room(), (3, 0.75));
        let LightViews::Cascades { views, ends } = views else { panic!("cascades") };
        assert_eq!(views.len(), 3);
        // Points of the room seen by the camera lie in the cascade of their view depth.
        let view = camera.view();
        let mut checked = 0;
        for i in 0..300 {
            let t = i as f64 * 0.377;
            let p = DVec3::new(0.278 + 0.27 * t.sin(), 0.27 + 0.27 * (2.0 * t).cos(), 0.28 + 0.27 * (3.0 * t).sin());
            let depth = -view.transform_point3(p).z;
            let c = ends.iter().position(|&e| depth <= e).unwrap_or(ends.len() - 1);
            let seen = project(&camera.projection(64, 64).vulkan(), view.transform_point3(p));
            if seen.x.abs() <= 1.0 && seen.y.abs() <= 1.0 {
                assert!(inside(&views[c], p), "{p} at depth {depth} is outside cascade {c}");
                checked += 1;
            }
        }
        assert!(checked > 200, "only {checked} of the points were in view");
        // Every corner of the scene is in every cascade's depth range.
        for v in &views {
            for c in corners(&room()) {
                let z = (project(v, c)).z;
                assert!((0.0..=1.0).contains(&z), "a caster's depth {z} is outside the map");
            }
        }
    }
}
