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
//! rays through `reference::bvh`).
//!
//! Oracle: the test below (a brute-force count over every face), and
//! tests/hidden_lines.rs.

use super::grid::Grid;
use glam::DVec3;

/// A point this much nearer in NDC depth than a face is not behind it.
pub const DEPTH_EPSILON: f64 = 1e-9;
/// Barycentric weights at most this count as on a face's edge.
const INSIDE_EPSILON: f64 = 1e-9;

/// Projected hiding faces, binned.
pub struct Occluders {
    triangles: Vec<[DVec3; 3]>,
    grid: Grid,
}

impl Occluders {
    /// Faces given by their projected corners (pixels, NDC depth), in a
    /// `width` × `height` frame.
    pub fn new(triangles: Vec<[DVec3; 3]>, size: (u32, u32)) -> Occluders {
        let mut grid = Grid::new(size);
        for (i, t) in triangles.iter().enumerate() {
            grid.insert(i as u32, &t.map(|p| p.truncate()));
        }
        Occluders { triangles, grid }
    }

    /// Whether face `t` hides the projected point `q`.
    fn hides(t: &[DVec3; 3], q: DVec3) -> bool {
        let [a, b, c] = t.map(|p| p.truncate());
        let area = (b - a).perp_dot(c - a);
        if area == 0.0 {
            return false;
        }
        let p = q.truncate();
        let l = [(c - b).perp_dot(p - b) / area, (a - c).perp_dot(p - c) / area, (b - a).perp_dot(p - a) / area];
        l.iter().all(|&w| w > INSIDE_EPSILON) && l[0] * t[0].z + l[1] * t[1].z + l[2] * t[2].z < q.z - DEPTH_EPSILON
    }

    /// How many faces hide the projected point `q` (pixels, NDC depth).
    pub fn count(&self, q: DVec3) -> u32 {
        self.grid.at_point(q.truncate()).iter().filter(|&&i| Self::hides(&self.triangles[i as usize], q)).count() as u32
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
        let occluders = Occluders::new(triangles.clone(), (100, 100));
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
        let o = Occluders::new(vec![t], (16, 16));
        assert_eq!(o.count(DVec3::new(2.0, 2.0, 0.5)), 1);
        assert_eq!(o.count(DVec3::new(2.0, 2.0, 0.05)), 0, "in front");
        assert_eq!(o.count(DVec3::new(5.0, 0.0, 0.5)), 0, "on an edge");
        assert_eq!(o.count(DVec3::new(10.0, 0.0, 0.5)), 0, "at a corner");
        assert_eq!(o.count(DVec3::new(5.0, 5.0, 0.5)), 0, "on the slanted edge");
    }
}
