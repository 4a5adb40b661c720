//! Clipping in homogeneous coordinates (lecture sections 19 and 21):
//! Sutherland–Hodgman against one half-space at a time, the view volume's
//! six (Vulkan's: −W ≤ X, Y ≤ W, 0 ≤ Z ≤ W) and the user clip planes
//! (world space, kept where a x + b y + c z + d ≥ 0). A vertex carries its
//! clip coordinates, its world position and its barycentric weights in the
//! source triangle (every other attribute is linear in those), all three
//! interpolated by the signed distances d_s / (d_s − d_p) along an edge
//! (the clipper is generic over [`Lerp`]: the hidden-line drawings clip
//! bare world positions with it).
//! A triangle leaves as a convex polygon of at most 9 + k vertices (3, plus
//! one per plane that cuts it).
//!
//! The intersection along an edge is always computed from its inside end
//! toward its outside end, so the two triangles sharing an edge get the
//! same new vertex to the last bit and the rasteriser's top-left rule
//! still covers each pixel once along the cut.
//!
//! Oracle: the tests below (analytic plane intersections, the vertex bound
//! on random triangles, a shared edge cut to the same point from both
//! sides).

use glam::{DVec3, DVec4};

/// A polygon vertex on its way through the pipeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vertex {
    pub clip: DVec4,
    pub world: DVec3,
    /// Weights of the source triangle's three vertices.
    pub bary: DVec3,
}

/// What a polygon clipped by Sutherland–Hodgman is made of: anything
/// that interpolates along an edge.
pub trait Lerp: Copy {
    /// The point a fraction `t` of the way from `self` to `to`.
    fn lerp(self, to: Self, t: f64) -> Self;
}

impl Lerp for Vertex {
    fn lerp(self, to: Vertex, t: f64) -> Vertex {
        Vertex {
            clip: self.clip + (to.clip - self.clip) * t,
            world: self.world + (to.world - self.world) * t,
            bary: self.bary + (to.bary - self.bary) * t,
        }
    }
}

/// A bare world position (the hidden-line drawings' meshes).
impl Lerp for DVec3 {
    fn lerp(self, to: DVec3, t: f64) -> DVec3 {
        self + (to - self) * t
    }
}

/// The view volume's six half-spaces as homogeneous distances.
const VIEW_VOLUME: [fn(DVec4) -> f64; 6] =
    [|c| c.w + c.x, |c| c.w - c.x, |c| c.w + c.y, |c| c.w - c.y, |c| c.z, |c| c.w - c.z];

/// The largest polygon one triangle can become against the view volume
/// and `user_planes` planes.
pub fn max_vertices(user_planes: usize) -> usize {
    9 + user_planes
}

/// The part of `polygon` where `distance` ≥ 0 (Sutherland–Hodgman, one
/// half-space). A vertex exactly on the plane is kept.
pub fn clip_polygon<V: Lerp>(polygon: &[V], distance: impl Fn(&V) -> f64) -> Vec<V> {
    split(polygon, distance).0
}

/// `polygon` cut by the plane `distance` = 0: the part where it is ≥ 0
/// and the part where it is < 0 (either may be empty; painter's and BSP
/// splitting).
pub fn split<V: Lerp>(polygon: &[V], distance: impl Fn(&V) -> f64) -> (Vec<V>, Vec<V>) {
    let (mut inside, mut outside) = (Vec::new(), Vec::new());
    let Some(&last) = polygon.last() else { return (inside, outside) };
    let (mut s, mut ds) = (last, distance(&last));
    for &p in polygon {
        let dp = distance(&p);
        if (ds >= 0.0) != (dp >= 0.0) {
            // From the inside end toward the outside one, whichever way
            // the polygon walks the edge.
            let (a, da, b, db) = if ds >= 0.0 { (s, ds, p, dp) } else { (p, dp, s, ds) };
            let x = a.lerp(b, da / (da - db));
            inside.push(x);
            outside.push(x);
        }
        if dp >= 0.0 {
            inside.push(p);
        } else {
            outside.push(p);
        }
        (s, ds) = (p, dp);
    }
    let degenerate = |v: &Vec<V>| v.len() < 3;
    if degenerate(&inside) {
        inside.clear();
    }
    if degenerate(&outside) {
        outside.clear();
    }
    (inside, outside)
}

/// A convex polygon (a triangle, or a BSP or painter's piece of one)
/// clipped to the view volume and the user planes (world space), stopping
/// as soon as nothing is left.
pub fn clip_convex(mut polygon: Vec<Vertex>, user_planes: &[DVec4]) -> Vec<Vertex> {
    // Entirely inside every plane: nothing to do (the common case).
    let inside = |v: &Vertex| {
        VIEW_VOLUME.iter().all(|d| d(v.clip) >= 0.0) && user_planes.iter().all(|p| p.dot(v.world.extend(1.0)) >= 0.0)
    };
    if polygon.iter().all(inside) {
        return polygon;
    }
    for d in VIEW_VOLUME {
        polygon = clip_polygon(&polygon, |v| d(v.clip));
        if polygon.is_empty() {
            return polygon;
        }
    }
    for p in user_planes {
        polygon = clip_polygon(&polygon, |v| p.dot(v.world.extend(1.0)));
        if polygon.is_empty() {
            return polygon;
        }
    }
    polygon
}

/// A convex polygon fanned into triangles from its first vertex.
pub fn fan(polygon: &[Vertex]) -> impl Iterator<Item = [Vertex; 3]> + '_ {
    (1..polygon.len().saturating_sub(1)).map(move |i| [polygon[0], polygon[i], polygon[i + 1]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_random::Lcg;

    fn signed(rng: &mut Lcg) -> f64 {
        rng.unit() * 2.0 - 1.0
    }

    fn vertex(clip: DVec4, bary: DVec3) -> Vertex {
        Vertex { clip, world: clip.truncate() / clip.w, bary }
    }

    #[test]
    fn an_edge_is_cut_where_the_plane_meets_it_with_its_attributes() {
        // x = w cuts the edge from (0, 0, .5, 1) to (3, 0, .5, 1) at x = 1,
        // a third of the way: weights (2/3, 1/3, 0).
        let a = vertex(DVec4::new(0.0, 0.0, 0.5, 1.0), DVec3::X);
        let b = vertex(DVec4::new(3.0, 0.0, 0.5, 1.0), DVec3::Y);
        let c = vertex(DVec4::new(0.0, 0.5, 0.5, 1.0), DVec3::Z);
        let out = clip_convex(vec![a, b, c], &[]);
        assert_eq!(out.len(), 4);
        let cut: Vec<&Vertex> = out.iter().filter(|v| (v.clip.x - v.clip.w).abs() < 1e-12).collect();
        assert_eq!(cut.len(), 2);
        let on_ab = cut.iter().find(|v| v.clip.y.abs() < 1e-12).unwrap();
        assert!((on_ab.bary - DVec3::new(2.0 / 3.0, 1.0 / 3.0, 0.0)).length() < 1e-12);
        // On b–c at x = 1: b + (c − b) t with 3 − 3t = 1, t = 2/3, y = 1/3.
        let on_bc = cut.iter().find(|v| v.clip.y.abs() > 1e-12).unwrap();
        assert!((on_bc.clip.y - 1.0 / 3.0).abs() < 1e-12);
        assert!((on_bc.bary - DVec3::new(0.0, 1.0 / 3.0, 2.0 / 3.0)).length() < 1e-12);
    }

    #[test]
    fn a_user_plane_cuts_in_world_space_and_the_near_plane_in_homogeneous_space() {
        // The near plane Z = 0 between W = 1 and W = 3: the cut has Z = 0.
        let a = vertex(DVec4::new(0.0, 0.0, -1.0, 1.0), DVec3::X);
        let b = vertex(DVec4::new(0.0, 0.2, 1.0, 3.0), DVec3::Y);
        let c = vertex(DVec4::new(0.2, 0.0, 1.0, 3.0), DVec3::Z);
        let out = clip_convex(vec![a, b, c], &[]);
        assert!(out.iter().all(|v| v.clip.z >= -1e-15));
        assert_eq!(out.iter().filter(|v| v.clip.z.abs() < 1e-12).count(), 2);
        let plane = DVec4::new(0.0, -1.0, 0.0, 0.04); // keeps world y <= 0.04
        let cut = clip_convex(vec![b, c, a], &[plane]);
        assert!(cut.iter().all(|v| v.world.y <= 0.04 + 1e-12), "{cut:?}");
        assert!(cut.iter().any(|v| (v.world.y - 0.04).abs() < 1e-12));
    }

    #[test]
    fn random_triangles_become_at_most_nine_plus_k_vertices_all_inside() {
        let mut rng = Lcg(7);
        let mut most = 0;
        for _ in 0..20000 {
            let k = rng.below(4) as usize;
            let planes: Vec<DVec4> = (0..k)
                .map(|_| DVec4::new(signed(&mut rng), signed(&mut rng), signed(&mut rng), signed(&mut rng) * 0.3))
                .collect();
            let v = |rng: &mut Lcg, b: DVec3| {
                let clip = DVec4::new(signed(rng) * 3.0, signed(rng) * 3.0, signed(rng) * 3.0, 0.2 + rng.unit() * 2.0);
                Vertex { clip, world: DVec3::new(signed(rng), signed(rng), signed(rng)), bary: b }
            };
            let tri = [v(&mut rng, DVec3::X), v(&mut rng, DVec3::Y), v(&mut rng, DVec3::Z)];
            let out = clip_convex(tri.to_vec(), &planes);
            assert!(out.len() <= max_vertices(k), "{} vertices with {k} planes", out.len());
            most = most.max(out.len());
            for p in &out {
                let c = p.clip;
                let eps = 1e-9 * c.w.abs().max(1.0);
                assert!(c.x.abs() <= c.w + eps && c.y.abs() <= c.w + eps && c.z >= -eps && c.z <= c.w + eps);
                assert!(planes.iter().all(|q| q.dot(p.world.extend(1.0)) >= -1e-9));
                assert!((p.bary.element_sum() - 1.0).abs() < 1e-9);
            }
        }
        println!("most vertices after clipping: {most}");
        assert!(most >= 8, "the random cases never cut many corners: {most}");
    }

    #[test]
    fn two_polygons_sharing_an_edge_get_the_same_cut_point_to_the_last_bit() {
        // The edge walked a → b by one polygon and b → a by the other: the
        // point is interpolated from the inside end both times.
        let mut rng = Lcg(3);
        let point = |rng: &mut Lcg| DVec3::new(signed(rng), signed(rng), signed(rng));
        let mut cut = 0;
        for _ in 0..2000 {
            let (a, b, c, d) = (point(&mut rng), point(&mut rng), point(&mut rng), point(&mut rng));
            let k = DVec4::new(signed(&mut rng), signed(&mut rng), signed(&mut rng), signed(&mut rng) * 0.3);
            let distance = |p: &DVec3| k.dot(p.extend(1.0));
            let (da, db) = (distance(&a), distance(&b));
            if (da >= 0.0) == (db >= 0.0) {
                continue;
            }
            let on_plane = |polygon: Vec<DVec3>| -> Vec<DVec3> {
                let kept = clip_polygon(&polygon, distance);
                kept.into_iter().filter(|p| !polygon.contains(p)).collect()
            };
            let (one, other) = (on_plane(vec![a, b, c]), on_plane(vec![b, a, d]));
            // The new point on a–b is the one both have.
            let shared: Vec<_> = one.iter().filter(|p| other.contains(p)).collect();
            assert_eq!(shared.len(), 1, "{one:?} {other:?}");
            cut += 1;
        }
        assert!(cut > 500, "{cut} shared edges cut");
    }
}
