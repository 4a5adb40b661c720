//! The front end of the lecture's pipeline (sections 5–7, 21, 37): each
//! object's world mesh (`Object::world_mesh`, mirrored instances already
//! turned back to counter-clockwise), its vertices to homogeneous clip
//! space by the camera's world-to-clip matrix as the GPU path builds it
//! (`Camera::view_proj_f64`, the lecture's projection corrected to Vulkan's
//! clip space in its one place), clipping against the view volume and the
//! user planes (`clip.rs`), and back-face culling as the GPU pipeline does
//! it: by the sign of the clipped polygon's area in framebuffer
//! coordinates (counter-clockwise is front, y down), double-sided
//! materials keeping both sides.
//!
//! Oracle: tests/software.rs (coverage against the Vulkan forward path).

use super::clip::{self, Vertex};
use crate::reference::raycast::WorldTriangle;
use glam::{DMat4, DVec3, DVec4};
use rayon::prelude::*;

/// A convex polygon of one source triangle, clipped, facing the camera
/// (or double-sided), with clip coordinates W > 0.
#[derive(Debug, Clone)]
pub struct Piece {
    /// Index into the scene's world triangles.
    pub triangle: usize,
    /// Whether its front face is seen.
    pub front: bool,
    pub polygon: Vec<Vertex>,
}

/// Every triangle's vertices in clip space.
pub fn transform(triangles: &[WorldTriangle], view_proj: DMat4) -> Vec<[DVec4; 3]> {
    triangles.par_iter().map(|t| t.v.map(|p| view_proj * p.extend(1.0))).collect()
}

/// The source triangle's vertices as polygon vertices.
pub fn vertices(triangle: &WorldTriangle, clip: [DVec4; 3]) -> [Vertex; 3] {
    [0, 1, 2].map(|k| Vertex { clip: clip[k], world: triangle.v[k], bary: [DVec3::X, DVec3::Y, DVec3::Z][k] })
}

/// Twice the signed area of a polygon in NDC x, y (negative for a
/// counter-clockwise one in Vulkan's framebuffer, whose y points down).
fn ndc_area(polygon: &[Vertex]) -> f64 {
    let ndc = |v: &Vertex| v.clip.truncate().truncate() / v.clip.w;
    let n = polygon.len();
    (0..n).map(|i| ndc(&polygon[i]).perp_dot(ndc(&polygon[(i + 1) % n]))).sum()
}

/// A world-space polygon of triangle `triangle` through clipping and
/// culling: None where nothing is left to draw.
pub fn assemble(polygon: Vec<Vertex>, triangle: usize, double_sided: bool, user_planes: &[DVec4]) -> Option<Piece> {
    let polygon = clip::clip_convex(polygon, user_planes);
    if polygon.is_empty() {
        return None;
    }
    let area = ndc_area(&polygon);
    let front = area < 0.0;
    (area != 0.0 && (front || double_sided)).then_some(Piece { triangle, front, polygon })
}

/// The pieces of every triangle that `which` takes, in triangle order.
pub fn pieces(
    triangles: &[WorldTriangle],
    clip: &[[DVec4; 3]],
    user_planes: &[DVec4],
    which: &(dyn Fn(&WorldTriangle) -> bool + Sync),
) -> Vec<Piece> {
    (0..triangles.len())
        .into_par_iter()
        .filter(|&i| which(&triangles[i]))
        .filter_map(|i| {
            let t = &triangles[i];
            assemble(vertices(t, clip[i]).to_vec(), i, t.double_sided, user_planes)
        })
        .collect()
}
