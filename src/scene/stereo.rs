//! Stereoscopy (lecture section 9): two perspective views from four
//! physical quantities, expressed in the world's units (metres; the
//! world-to-eye map is an isometry, so they agree): the eye separation e,
//! the viewer's distance to the screen D, and the screen's width W and
//! height H. The eyes sit at ∓e/2 along the camera's right; both frusta
//! share b, t, n, f and differ only in l, r (off-axis):
//! t = −b = n H / (2D), and for the left eye l = n/D (−W/2 + e/2),
//! r = n/D (W/2 + e/2), for the right eye l = n/D (−W/2 − e/2),
//! r = n/D (W/2 − e/2). The screen plane is where both views coincide.
//! An image whose w : h differs from W : H gets non-square pixels of aspect
//! a with (r − l) : (t − b) = a w : h, as the lecture has it.
//!
//! Oracle: the tests (the frusta for given inputs; the two windows meet on
//! the screen plane).

use super::camera::Frustum;
use super::Camera;

/// Physical viewing parameters, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StereoRig {
    pub eye_separation: f64,
    pub screen_distance: f64,
    pub screen_width: f64,
    pub screen_height: f64,
}

impl Default for StereoRig {
    /// A 24-inch 16:10 monitor at 60 cm, an adult's 65 mm eye separation.
    fn default() -> Self {
        StereoRig { eye_separation: 0.065, screen_distance: 0.6, screen_width: 0.518, screen_height: 0.324 }
    }
}

/// How the pair is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StereoOutput {
    /// Left view on the left, right on the right, in one image twice as wide.
    SideBySide,
    /// Red from the left view, green and blue from the right (red-cyan
    /// glasses).
    Anaglyph,
}

impl StereoOutput {
    pub const ALL: [StereoOutput; 2] = [StereoOutput::SideBySide, StereoOutput::Anaglyph];

    pub fn name(self) -> &'static str {
        match self {
            StereoOutput::SideBySide => "side-by-side",
            StereoOutput::Anaglyph => "anaglyph",
        }
    }

    pub fn parse(s: &str) -> Option<StereoOutput> {
        StereoOutput::ALL.into_iter().find(|v| v.name() == s)
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stereo {
    pub rig: StereoRig,
    pub output: StereoOutput,
}

impl StereoRig {
    /// The (left, right) frusta with near and far planes `n`, `f`.
    pub fn frusta(&self, n: f64, f: f64) -> [Frustum; 2] {
        let StereoRig { eye_separation: e, screen_distance: d, screen_width: w, screen_height: h } = *self;
        let t = n * h / (2.0 * d);
        let k = n / d;
        let left = Frustum { l: k * (-w / 2.0 + e / 2.0), r: k * (w / 2.0 + e / 2.0), b: -t, t, n, f };
        let right = Frustum { l: k * (-w / 2.0 - e / 2.0), r: k * (w / 2.0 - e / 2.0), b: -t, t, n, f };
        [left, right]
    }

    /// The (left, right) cameras of `centre`: moved ∓e/2 along its right,
    /// each with its window; the lens settings of `centre` are unused.
    pub fn cameras(&self, centre: &Camera) -> [Camera; 2] {
        let right = centre.direction.cross(centre.up).normalize();
        let frusta = self.frusta(centre.near, centre.far);
        let half = (self.eye_separation / 2.0) as f32;
        [(-half, frusta[0]), (half, frusta[1])].map(|(offset, f)| Camera {
            position: centre.position + right * offset,
            window: Some([f.l, f.r, f.b, f.t]),
            orthographic: None,
            ..*centre
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::cornell::cornell_box;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn the_frusta_follow_the_lectures_construction() {
        // e = 64 mm, D = 500 mm, W = 400 mm, H = 300 mm, n = 0.1, f = 10.
        let rig = StereoRig { eye_separation: 0.064, screen_distance: 0.5, screen_width: 0.4, screen_height: 0.3 };
        let [l, r] = rig.frusta(0.1, 10.0);
        // t = n H / 2D = 0.1 * 0.3 / 1.0; n / D = 0.2.
        for f in [l, r] {
            assert!(close(f.t, 0.03) && close(f.b, -0.03) && f.n == 0.1 && f.f == 10.0, "{f:?}");
        }
        assert!(close(l.l, 0.2 * (-0.2 + 0.032)) && close(l.r, 0.2 * (0.2 + 0.032)), "{l:?}");
        assert!(close(r.l, 0.2 * (-0.2 - 0.032)) && close(r.r, 0.2 * (0.2 - 0.032)), "{r:?}");
        // Both windows have the screen's width at the screen's distance.
        assert!(close((l.r - l.l) * rig.screen_distance / l.n, rig.screen_width));
    }

    #[test]
    fn the_two_views_meet_on_the_screen_plane() {
        let rig = StereoRig::default();
        let centre = Camera { near: 0.05, ..cornell_box().camera };
        let [left, right] = rig.cameras(&centre);
        assert!((left.position.distance(right.position) as f64 - rig.eye_separation).abs() < 1e-6);
        // A point on the screen plane, straight ahead of the centre, lands
        // on the same pixel in both views; one nearer does not.
        let ahead = |d: f64| centre.position.as_dvec3() + centre.direction.as_dvec3() * d;
        let pixel = |c: &Camera, p: glam::DVec3| {
            let m = c.projection(64, 40).vulkan() * c.view();
            crate::scene::camera::project(&m, p).truncate()
        };
        let on_screen = ahead(rig.screen_distance);
        // (The cameras are f32: their NDC agree to f32 precision.)
        assert!(pixel(&left, on_screen).distance(pixel(&right, on_screen)) < 1e-5);
        let nearer = ahead(rig.screen_distance / 2.0);
        assert!(pixel(&left, nearer).distance(pixel(&right, nearer)) > 0.01);
    }
}
