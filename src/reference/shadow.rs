//! The shadow oracle (lecture section 40's question, answered exactly by
//! ray casting): for each pixel, the point the GPU saw there, rebuilt from
//! its depth buffer as the meeting point of the three world-space planes
//! that the pixel's NDC x, y and depth each fix through the frame's
//! world-to-clip matrix (no inverse, unlike the renderer's own
//! reconstruction in `render/aov.rs`), and a
//! shadow ray from it to a light through a BVH of the casting objects'
//! triangles, each an occluder from both sides. Lit when nothing lies
//! between. The CPU reference renderer uses the same test for the points
//! its own rays find.
//!
//! It shares the scene and the lecture's projection matrix (checked by its
//! own tests in scene/camera.rs) with the renderer, and nothing else: no
//! silhouettes, no volumes, no stencil.

use super::bvh::Bvh;
use super::raycast::kept;
use crate::scene::{Light, LightKind, Scene};
use glam::{DMat4, DVec2, DVec3, Vec4};

/// How far along a shadow ray its first possible hit lies, as a fraction
/// of the point's distance from the eye: the rebuilt point is a depth
/// buffer's rounding away from its surface (about 1e-5 of it for the test
/// scenes), and must not shadow itself.
pub const RAY_START: f64 = 1e-3;

/// The objects that cast shadows (`Object::occludes`: not the
/// blended ones), as occluders: every face blocks light from both sides,
/// but not where its alpha mask or a clip plane removes it.
pub struct Occluders {
    scene: Scene,
    clip_planes: Vec<Vec4>,
    bvh: Bvh,
}

/// `scene`'s occluders, cut by `clip_planes`.
pub fn occluders(scene: &Scene, clip_planes: &[Vec4]) -> Occluders {
    let mut casters = scene.clone();
    casters.objects.retain(|o| o.occludes());
    for o in &mut casters.objects {
        o.material.double_sided = true;
    }
    let bvh = Bvh::new(&casters);
    Occluders { scene: casters, clip_planes: clip_planes.to_vec(), bvh }
}

/// The world points seen in each pixel (rows top to bottom; None where
/// nothing was drawn), from a Vulkan depth buffer and the frame's
/// world-to-clip matrix.
pub fn points_from_depth(depth: &[f32], width: u32, height: u32, view_proj: DMat4) -> Vec<Option<DVec3>> {
    let size = DVec2::new(width as f64, height as f64);
    depth
        .iter()
        .enumerate()
        .map(|(i, &d)| {
            if d >= 1.0 {
                return None;
            }
            // The pixel's centre in Vulkan NDC (row 0 at y = −1).
            let pixel = DVec2::new((i as u32 % width) as f64, (i as u32 / width) as f64);
            let ndc = (pixel + 0.5) / size * 2.0 - 1.0;
            Some(unproject(view_proj, ndc.extend(d as f64)))
        })
        .collect()
}

/// The world point p whose clip coordinates c = M p divide to `ndc`: each
/// coordinate k says (row_k − ndc_k row_3) · (p, 1) = 0, a plane n · p = −w;
/// the three planes meet at (Cramer's rule)
/// p = (−w₀ (n₁ × n₂) − w₁ (n₂ × n₀) − w₂ (n₀ × n₁)) / (n₀ · (n₁ × n₂)).
fn unproject(m: DMat4, ndc: DVec3) -> DVec3 {
    let plane = |k: usize| m.row(k) - m.row(3) * ndc[k];
    let [a, b, c] = [plane(0), plane(1), plane(2)];
    let (na, nb, nc) = (a.truncate(), b.truncate(), c.truncate());
    (nb.cross(nc) * -a.w + nc.cross(na) * -b.w + na.cross(nb) * -c.w) / na.dot(nb.cross(nc))
}

/// Whether `light` reaches `point` (seen from `eye`) unblocked.
pub fn lit(occluders: &Occluders, light: &Light, point: DVec3, eye: DVec3) -> bool {
    let start = RAY_START * point.distance(eye);
    reaches(occluders, light, point + to_light(light, point) * start)
}

/// The unit direction from `point` toward `light`.
fn to_light(light: &Light, point: DVec3) -> DVec3 {
    match light.kind {
        LightKind::Directional { direction } => -direction.as_dvec3().normalize(),
        _ => (light.position.as_dvec3() - point).normalize(),
    }
}

/// Whether the ray from `origin` to `light` (for a directional light: on
/// forever) meets no occluder: the caller has moved `origin` off its own
/// surface.
pub fn reaches(occluders: &Occluders, light: &Light, origin: DVec3) -> bool {
    let distance = match light.kind {
        LightKind::Directional { .. } => f64::INFINITY,
        _ => light.position.as_dvec3().distance(origin),
    };
    let blocks = |h: &super::raycast::Hit| h.t < distance && kept(&occluders.scene, &occluders.clip_planes, h);
    occluders.bvh.trace(origin, to_light(light, origin), &blocks).is_none()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;

    #[test]
    fn a_point_under_a_block_is_shadowed_and_one_beside_it_lit() {
        let scene = cornell_box();
        let bvh = occluders(&scene, &[]);
        let light = Light { position: glam::Vec3::new(0.278, 0.548, 0.2795), ..scene.lights[0] };
        let eye = scene.camera.position.as_dvec3();
        // On the floor just outside the short block's footprint, where the
        // ray to the light crosses its top; and in the open.
        let under = DVec3::new(0.095, 0.0, 0.100);
        let open = DVec3::new(0.45, 0.0, 0.05);
        assert!(!lit(&bvh, &light, under, eye));
        assert!(lit(&bvh, &light, open, eye));
    }

    #[test]
    fn the_three_planes_meet_at_the_projected_point() {
        let camera = cornell_box().camera;
        for m in
            [camera.view_proj_infinite_far_f64(64, 48).unwrap(), camera.view_proj_infinite_far_f64(17, 90).unwrap()]
        {
            for world in [DVec3::new(0.3, 0.2, 0.4), DVec3::new(0.01, 0.5, -0.2), DVec3::new(0.5, 0.05, 0.3)] {
                let h = m * world.extend(1.0);
                let p = unproject(m, h.truncate() / h.w);
                assert!(p.distance(world) < 1e-12, "{p} vs {world}");
            }
        }
    }

    #[test]
    fn depth_rebuilds_the_points_the_projection_made() {
        let camera = cornell_box().camera;
        let m = camera.view_proj_infinite_far_f64(64, 48).unwrap();
        let (width, height) = (64u32, 48u32);
        let world = DVec3::new(0.3, 0.2, 0.4);
        let h = m * world.extend(1.0);
        let ndc = h.truncate() / h.w;
        let x = ((ndc.x + 1.0) / 2.0 * width as f64 - 0.5).round() as u32;
        let y = ((ndc.y + 1.0) / 2.0 * height as f64 - 0.5).round() as u32;
        let mut depth = vec![1.0f32; (width * height) as usize];
        depth[(y * width + x) as usize] = ndc.z as f32;
        let points = points_from_depth(&depth, width, height, m);
        let p = points[(y * width + x) as usize].unwrap();
        // Off by at most half a pixel across, and by the f32 depth along the ray.
        assert!(p.distance(world) < 0.01, "{p} vs {world}");
        assert_eq!(points.iter().filter(|p| p.is_some()).count(), 1);
    }
}
