//! Glow's sources as billboards (lecture section 53: "render sources on
//! separate billboards, count their pixels"), made on the CPU each frame:
//! every emissive object (its own triangles, its material's `emission`;
//! an emissive texture is not read) and every light with `glow = true` (a
//! disc facing the camera, `LIGHT_BILLBOARD_RADIUS` metres across its
//! centre, of radiance I / (π r²): a sphere of that radius sending the
//! light's intensity), projected with the frame's camera into pixels of an
//! image larger than the frame by the blur's reach d on every side, so a
//! source just off screen is still drawn, counted and blurred into the
//! frame. A triangle with a vertex behind the camera or outside the depth
//! range is left out whole. `shaders/post/glow_sources.comp` reads what
//! this makes (`common/glow.glsl`'s layout). Oracle: tests/glow.rs (the
//! frame-edge source against the f64 convolution of its known pixels).

use crate::scene::{Camera, Scene};
use crate::settings::{GlowSettings, LIGHT_BILLBOARD_RADIUS, LIGHT_BILLBOARD_SEGMENTS};
use crate::vk::bytes::{f32s, of_f32, of_u32};
use glam::{DMat4, DVec3, DVec4, Vec3};

/// The bytes of the sources' two buffers.
pub struct Billboards {
    /// `GlowFrame`, then a `GlowSource` per source (its emission, the
    /// pixel rectangle its triangles cover, its vertices).
    pub sources: Vec<u8>,
    /// Each triangle's vertices: x, y in pixels of the extended image
    /// (rows down), the Vulkan depth, 0.
    pub vertices: Vec<u8>,
    pub count: usize,
}

/// Every source's world triangles and emitted radiance.
fn world_sources(scene: &Scene, camera: &Camera) -> Vec<(Vec3, Vec<DVec3>)> {
    let emitters = scene.objects.iter().filter(|o| o.material.emission.max_element() > 0.0);
    let mut sources: Vec<_> =
        emitters.map(|o| (o.material.emission, o.world_positions().map(|p| p.as_dvec3()).collect())).collect();
    let view = camera.view();
    let (right, up) = (view.row(0).truncate(), view.row(1).truncate());
    // Only point and spot lights: the plan refuses a glowing directional one.
    for light in scene.lights.iter().filter(|l| l.glow) {
        let r = LIGHT_BILLBOARD_RADIUS as f64;
        let centre = light.position.as_dvec3();
        let rim = |k: usize| {
            let a = std::f64::consts::TAU * k as f64 / LIGHT_BILLBOARD_SEGMENTS as f64;
            centre + r * (a.cos() * right + a.sin() * up)
        };
        let fan = (0..LIGHT_BILLBOARD_SEGMENTS).flat_map(|k| [centre, rim(k), rim(k + 1)]).collect();
        sources.push((light.intensity / (std::f32::consts::PI * LIGHT_BILLBOARD_RADIUS.powi(2)), fan));
    }
    sources
}

/// A world point in pixels of the extended image, with its depth; None
/// behind the camera or outside the depth range.
fn project(view_proj: DMat4, p: DVec3, (width, height): (u32, u32), margin: f64) -> Option<[f32; 4]> {
    let clip: DVec4 = view_proj * p.extend(1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.truncate() / clip.w;
    if !(0.0..=1.0).contains(&ndc.z) {
        return None;
    }
    let x = (ndc.x + 1.0) * 0.5 * width as f64 + margin;
    let y = (ndc.y + 1.0) * 0.5 * height as f64 + margin;
    Some([x as f32, y as f32, ndc.z as f32, 0.0])
}

/// The frame's billboards, seen by `camera` in a `size` frame.
pub fn billboards(scene: &Scene, camera: &Camera, glow: &GlowSettings, size: (u32, u32)) -> Billboards {
    let margin = glow.radius();
    let view_proj = camera.view_proj_f64(size.0, size.1);
    let world = world_sources(scene, camera);
    let mut sources = of_u32(&[size.0, size.1, margin, world.len() as u32]);
    sources.extend(of_f32(&[glow.intensity, 0.0, 0.0, 0.0]));
    let mut vertices = Vec::new();
    for (emission, triangles) in &world {
        let first = vertices.len() as u32 / 16;
        for t in triangles.chunks_exact(3) {
            let projected: Option<Vec<[f32; 4]>> =
                t.iter().map(|&p| project(view_proj, p, size, margin as f64)).collect();
            vertices.extend(projected.iter().flatten().flat_map(|v| of_f32(v)));
        }
        let corners = vertices[first as usize * 16..].chunks_exact(16).map(|v| f32s(&v[..8]));
        let bounds = corners.fold([f32::MAX, f32::MAX, f32::MIN, f32::MIN], |[x0, y0, x1, y1], p| {
            [x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1])]
        });
        sources.extend(of_f32(&emission.extend(0.0).to_array()));
        sources.extend(of_f32(&bounds));
        sources.extend(of_u32(&[first, vertices.len() as u32 / 16 - first, 0, 0]));
    }
    if vertices.is_empty() {
        vertices = vec![0; 16];
    }
    Billboards { sources, vertices, count: world.len() }
}
