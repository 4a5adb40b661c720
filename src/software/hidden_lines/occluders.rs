//! A fresh count of quantitative invisibility (lecture section 38): how
//! many hiding faces (front faces, and back faces of double-sided
//! materials) lie in front of a point, counted in image space: the faces'
//! projected triangles binned in a grid of cells over the frame
//! (`grid.rs`: points and triangles off the frame clamped into its border
//! cells), a face
//! hiding the point when the point lies strictly inside its image and its
//! NDC depth there (affine in the image) is nearer. A point on a face's
//! edge or at its vertex is not hidden by it, so a point of an edge is
//! never hidden by the faces along that edge. This is the seed of Appel's
//! propagation and its check, not the oracle (tests/hidden_lines.rs casts
//! rays through `reference::bvh`). The same bins give the places where a
//! drawn edge passes through a face (intersecting surfaces), which the
//! propagation follows as it follows contour crossings.
//!
//! Oracle: the tests below (a brute-force count over every face; a
//! segment through a face), and tests/hidden_lines.rs.

use super::grid::Grid;
use glam::{DVec2, DVec3};

/// A point this much nearer in NDC depth than a face is not behind it.
pub const DEPTH_EPSILON: f64 = 1e-9;
/// Barycentric weights at most this count as on a face's edge.
const INSIDE_EPSILON: f64 = 1e-9;

/// Projected hiding faces, binned.
pub struct Occluders {
    /// Each face's number (the caller's) and projected corners.
    faces: Vec<(u32, [DVec3; 3])>,
    grid: Grid,
}

/// The barycentric weights of image point `p` in the image of `t`, None
/// where the image has no area.
fn weights(t: &[DVec3; 3], p: DVec2) -> Option<[f64; 3]> {
    let [a, b, c] = t.map(|p| p.truncate());
    let area = (b - a).perp_dot(c - a);
    (area != 0.0)
        .then(|| [(c - b).perp_dot(p - b) / area, (a - c).perp_dot(p - c) / area, (b - a).perp_dot(p - a) / area])
}

/// Face `t`'s NDC depth at image point `p` (affine in the image), None
/// unless `p` lies strictly inside its image.
fn depth_inside(t: &[DVec3; 3], p: DVec2) -> Option<f64> {
    let l = weights(t, p)?;
    l.iter().all(|&w| w > INSIDE_EPSILON).then(|| l[0] * t[0].z + l[1] * t[1].z + l[2] * t[2].z)
}

impl Occluders {
    /// Faces given by a number and their projected corners (pixels, NDC
    /// depth), in a `width` × `height` frame.
    pub fn new(faces: Vec<(u32, [DVec3; 3])>, size: (u32, u32)) -> Occluders {
        let mut grid = Grid::new(size);
        for (i, (_, t)) in faces.iter().enumerate() {
            grid.insert(i as u32, &t.map(|p| p.truncate()));
        }
        Occluders { faces, grid }
    }

    /// Whether face `t` hides the projected point `q`.
    fn hides(t: &[DVec3; 3], q: DVec3) -> bool {
        depth_inside(t, q.truncate()).is_some_and(|z| z < q.z - DEPTH_EPSILON)
    }

    /// Where the projected segment from `a` to `b` passes through a face
    /// other than `skip`'s (its depth crossing the face's inside its
    /// image: surfaces that intersect): (fraction along it, +1 going
    /// behind the face, -1 coming out in front of it).
    pub fn piercings(&self, a: DVec3, b: DVec3, skip: impl Fn(u32) -> bool) -> Vec<(f64, i32)> {
        let mut out = Vec::new();
        for &i in &self.grid.along(a.truncate(), b.truncate()) {
            let (f, t) = &self.faces[i as usize];
            let Some(l) = [a, b].map(|p| weights(t, p.truncate())).into_iter().collect::<Option<Vec<_>>>() else {
                continue;
            };
            if skip(*f) {
                continue;
            }
            // The segment's depth minus the face's plane, affine along it;
            // an end on the plane (a box standing on the floor, an edge
            // lying in it) is not a piercing.
            let g = [(a, &l[0]), (b, &l[1])].map(|(p, l)| p.z - (l[0] * t[0].z + l[1] * t[1].z + l[2] * t[2].z));
            if (g[0] < 0.0) == (g[1] < 0.0) || g.iter().any(|x| x.abs() <= DEPTH_EPSILON) {
                continue;
            }
            let s = g[0] / (g[0] - g[1]);
            if s > 0.0 && s < 1.0 && depth_inside(t, a.truncate().lerp(b.truncate(), s)).is_some() {
                out.push((s, if g[1] > 0.0 { 1 } else { -1 }));
            }
        }
        out
    }

    /// How many faces hide the projected point `q` (pixels, NDC depth).
    pub fn count(&self, q: DVec3) -> u32 {
        self.grid.at_point(q.truncate()).iter().filter(|&&i| Self::hides(&self.faces[i as usize].1, q)).count() as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_binned_count_is_the_brute_force_count() {
        let mut rng = crate::test_random::Lcg(7);
        let mut random_point = |spread: f64| {
            DVec3::new(rng.unit() * 140.0 - 20.0, rng.unit() * 120.0 - 10.0, rng.unit())
                * DVec3::new(spread, spread, 1.0)
        };
        let triangles: Vec<[DVec3; 3]> =
            (0..300).map(|_| [random_point(1.0), random_point(1.0), random_point(1.0)]).collect();
        let occluders = Occluders::new(triangles.iter().map(|&t| (0, t)).collect(), (100, 100));
        let mut hidden = 0;
        for _ in 0..2000 {
            let q = random_point(1.0);
            let brute = triangles.iter().filter(|t| Occluders::hides(t, q)).count() as u32;
            assert_eq!(occluders.count(q), brute, "{q}");
            hidden += brute;
        }
        assert!(hidden > 1000, "the points are hidden often enough to test: {hidden}");
    }

    #[test]
    fn a_point_on_a_faces_edge_or_corner_is_not_hidden_by_it() {
        let t = [DVec3::new(0.0, 0.0, 0.1), DVec3::new(10.0, 0.0, 0.1), DVec3::new(0.0, 10.0, 0.1)];
        let o = Occluders::new(vec![(0, t)], (16, 16));
        assert_eq!(o.count(DVec3::new(2.0, 2.0, 0.5)), 1);
        assert_eq!(o.count(DVec3::new(2.0, 2.0, 0.05)), 0, "in front");
        assert_eq!(o.count(DVec3::new(5.0, 0.0, 0.5)), 0, "on an edge");
        assert_eq!(o.count(DVec3::new(10.0, 0.0, 0.5)), 0, "at a corner");
        assert_eq!(o.count(DVec3::new(5.0, 5.0, 0.5)), 0, "on the slanted edge");
    }

    #[test]
    fn a_segment_through_a_face_pierces_it_once_and_one_on_its_plane_not_at_all() {
        let t = [DVec3::new(0.0, 0.0, 0.5), DVec3::new(10.0, 0.0, 0.5), DVec3::new(0.0, 10.0, 0.5)];
        let o = Occluders::new(vec![(3, t)], (16, 16));
        let (a, b) = (DVec3::new(1.0, 1.0, 0.2), DVec3::new(5.0, 3.0, 0.8));
        let once = |p: Vec<(f64, i32)>, delta: i32| p.len() == 1 && (p[0].0 - 0.5).abs() < 1e-12 && p[0].1 == delta;
        assert!(once(o.piercings(a, b, |_| false), 1), "going behind it");
        assert!(once(o.piercings(b, a, |_| false), -1), "coming out in front");
        assert!(o.piercings(a, b, |f| f == 3).is_empty(), "a face skipped");
        let on = DVec3::new(5.0, 3.0, 0.5);
        assert!(o.piercings(a, on, |_| false).is_empty(), "ending on its plane");
        assert!(o.piercings(DVec3::new(1.0, 1.0, 0.5), on, |_| false).is_empty(), "lying in it");
        let outside = DVec3::new(12.0, 9.0, 0.8);
        assert!(o.piercings(DVec3::new(8.0, 1.0, 0.2), outside, |_| false).is_empty(), "depths cross off its image");
    }
}
