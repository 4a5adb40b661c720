//! The shadow oracle (lecture section 40's question, answered exactly by
//! ray casting): for each pixel, the point the GPU saw there, rebuilt from
//! its depth buffer through the inverse of the frame's projection, and a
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
use glam::{DMat4, DVec3};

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
    bvh: Bvh,
}

pub fn occluders(scene: &Scene) -> Occluders {
    let mut casters = scene.clone();
    casters.objects.retain(|o| o.occludes());
    for o in &mut casters.objects {
        o.material.double_sided = true;
    }
    let bvh = Bvh::new(&casters);
    Occluders { scene: casters, bvh }
}

/// The world points seen in each pixel (rows top to bottom; None where
/// nothing was drawn), from a Vulkan depth buffer and the frame's
/// world-to-clip matrix.
pub fn points_from_depth(depth: &[f32], width: u32, height: u32, view_proj: DMat4) -> Vec<Option<DVec3>> {
    let inverse = view_proj.inverse();
    depth
        .iter()
        .enumerate()
        .map(|(i, &d)| {
            if d >= 1.0 {
                return None;
            }
            let (x, y) = ((i as u32 % width) as f64, (i as u32 / width) as f64);
            Some(crate::render::aov::reconstruct(inverse, (width, height), (x, y), d as f64))
        })
        .collect()
}

/// Whether `light` reaches `point` (seen from `eye`) unblocked.
pub fn lit(occluders: &Occluders, light: &Light, point: DVec3, eye: DVec3) -> bool {
    let (to_light, distance) = match light.kind {
        LightKind::Directional { direction } => (-direction.as_dvec3().normalize(), f64::INFINITY),
        _ => {
            let d = light.position.as_dvec3() - point;
            (d.normalize(), d.length())
        }
    };
    let start = RAY_START * point.distance(eye);
    let origin = point + to_light * start;
    let blocks = |h: &super::raycast::Hit| h.t < distance - start && kept(&occluders.scene, h);
    occluders.bvh.trace(origin, to_light, &blocks).is_none()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;

    #[test]
    fn a_point_under_a_block_is_shadowed_and_one_beside_it_lit() {
        let scene = cornell_box();
        let bvh = occluders(&scene);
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
