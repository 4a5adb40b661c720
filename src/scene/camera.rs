//! Cameras and projections as the lecture builds them (sections 5, 7, 8):
//! the OpenGL perspective matrix from l, r, b, t, n, f and the orthographic
//! box, with their closed-form inverses; then the one correction to Vulkan's
//! clip space, [`GL_TO_VULKAN`], applied in exactly one place,
//! [`Camera::view_proj`].
//!
//! Oracle: the tests below (frustum corners land on the corners of Vulkan's
//! clip volume; P·P⁻¹ = I), and the CPU ray caster in `reference/`, which
//! builds its rays from the pinhole model without these matrices.

use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};

/// The lecture's view volume: x in [l, r], y in [b, t] at distance n, from
/// near n to far f (both positive, looking down -z in eye space).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    pub l: f64,
    pub r: f64,
    pub b: f64,
    pub t: f64,
    pub n: f64,
    pub f: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    Perspective(Frustum),
    Orthographic(Frustum),
    /// Oblique parallel projection (lecture section 4): the shear
    /// (x, y, z) -> (x + k (d - a) cos β, y + k (d - a) sin β, z), d = -z
    /// the depth and a the depth left undistorted (`anchor`), then the
    /// orthographic box. `shear` is (k cos β, k sin β).
    Oblique {
        volume: Frustum,
        shear: [f64; 2],
        anchor: f64,
    },
}

/// The oblique shear of eye space (its inverse with `sign` = -1).
fn shear_matrix([sx, sy]: [f64; 2], anchor: f64, sign: f64) -> DMat4 {
    let (sx, sy) = (sign * sx, sign * sy);
    rows([[1.0, 0.0, -sx, -sx * anchor], [0.0, 1.0, -sy, -sy * anchor], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
}

/// OpenGL clip space (z in [-w, w], y up) to Vulkan's (z in [0, w], y down
/// in the framebuffer): y' = -y, z' = (z + w) / 2. The only place the two
/// conventions meet.
pub const GL_TO_VULKAN: DMat4 = DMat4::from_cols_array(&[
    1.0, 0.0, 0.0, 0.0, //
    0.0, -1.0, 0.0, 0.0, //
    0.0, 0.0, 0.5, 0.0, //
    0.0, 0.0, 0.5, 1.0,
]);

/// How far short of NDC z = 1 the infinite projection puts infinity: a
/// Vulkan depth of 1 − ε/2 = 1 − 5e-7, eight f32 steps below 1.0.
pub const INFINITE_FAR_EPSILON: f64 = 1e-6;

/// Build a matrix from rows (the lecture writes matrices by rows; glam
/// stores columns).
fn rows(r: [[f64; 4]; 4]) -> DMat4 {
    DMat4::from_cols_array_2d(&r).transpose()
}

impl Frustum {
    /// The lecture's perspective matrix P (slide 21), OpenGL NDC.
    pub fn perspective_gl(&self) -> DMat4 {
        let Frustum { l, r, b, t, n, f } = *self;
        rows([
            [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
            [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
            [0.0, 0.0, (n + f) / (n - f), 2.0 * f * n / (n - f)],
            [0.0, 0.0, -1.0, 0.0],
        ])
    }

    /// P⁻¹ in closed form (slide 22).
    pub fn perspective_gl_inverse(&self) -> DMat4 {
        let Frustum { l, r, b, t, n, f } = *self;
        rows([
            [(r - l) / (2.0 * n), 0.0, 0.0, (r + l) / (2.0 * n)],
            [0.0, (t - b) / (2.0 * n), 0.0, (t + b) / (2.0 * n)],
            [0.0, 0.0, 0.0, -1.0],
            [0.0, 0.0, (n - f) / (2.0 * f * n), (n + f) / (2.0 * f * n)],
        ])
    }

    /// P with the far plane at infinity (f → ∞), OpenGL NDC, as shadow
    /// volumes need: points at infinity (w = 0) project inside the volume.
    /// The ε of Everitt and Kilgard keeps them at NDC z = 1 − ε, short of
    /// the far clip plane that f32 rounding would otherwise straddle.
    pub fn perspective_gl_infinite(&self) -> DMat4 {
        let Frustum { l, r, b, t, n, .. } = *self;
        rows([
            [2.0 * n / (r - l), 0.0, (r + l) / (r - l), 0.0],
            [0.0, 2.0 * n / (t - b), (t + b) / (t - b), 0.0],
            [0.0, 0.0, INFINITE_FAR_EPSILON - 1.0, (INFINITE_FAR_EPSILON - 2.0) * n],
            [0.0, 0.0, -1.0, 0.0],
        ])
    }

    /// The orthographic matrix of the box from (l, b, -n) to (r, t, -f)
    /// (slide 23), OpenGL NDC.
    pub fn orthographic_gl(&self) -> DMat4 {
        let Frustum { l, r, b, t, n, f } = *self;
        rows([
            [2.0 / (r - l), 0.0, 0.0, (l + r) / (l - r)],
            [0.0, 2.0 / (t - b), 0.0, (b + t) / (b - t)],
            [0.0, 0.0, 2.0 / (n - f), (n + f) / (n - f)],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }

    pub fn orthographic_gl_inverse(&self) -> DMat4 {
        let Frustum { l, r, b, t, n, f } = *self;
        rows([
            [(r - l) / 2.0, 0.0, 0.0, (l + r) / 2.0],
            [0.0, (t - b) / 2.0, 0.0, (b + t) / 2.0],
            [0.0, 0.0, (n - f) / 2.0, -(n + f) / 2.0],
            [0.0, 0.0, 0.0, 1.0],
        ])
    }
}

impl Projection {
    pub fn gl(&self) -> DMat4 {
        match self {
            Projection::Perspective(f) => f.perspective_gl(),
            Projection::Orthographic(f) => f.orthographic_gl(),
            Projection::Oblique { volume, shear, anchor } => {
                volume.orthographic_gl() * shear_matrix(*shear, *anchor, 1.0)
            }
        }
    }

    pub fn gl_inverse(&self) -> DMat4 {
        match self {
            Projection::Perspective(f) => f.perspective_gl_inverse(),
            Projection::Orthographic(f) => f.orthographic_gl_inverse(),
            Projection::Oblique { volume, shear, anchor } => {
                shear_matrix(*shear, *anchor, -1.0) * volume.orthographic_gl_inverse()
            }
        }
    }

    /// The view volume's l, r, b, t, n, f.
    pub fn volume(&self) -> Frustum {
        match *self {
            Projection::Perspective(f) | Projection::Orthographic(f) | Projection::Oblique { volume: f, .. } => f,
        }
    }

    /// The eye-space corners (l, b), (r, b), (l, t), (r, t) of the view
    /// volume's cross-section at depth `d`.
    pub fn section(&self, d: f64) -> [DVec3; 4] {
        let f = self.volume();
        let (k, [sx, sy], a) = match *self {
            Projection::Perspective(_) => (d / f.n, [0.0, 0.0], 0.0),
            Projection::Orthographic(_) => (1.0, [0.0, 0.0], 0.0),
            Projection::Oblique { shear, anchor, .. } => (1.0, shear, anchor),
        };
        [(f.l, f.b), (f.r, f.b), (f.l, f.t), (f.r, f.t)]
            .map(|(x, y)| DVec3::new(x * k - sx * (d - a), y * k - sy * (d - a), -d))
    }

    /// Eye space to Vulkan clip space.
    pub fn vulkan(&self) -> DMat4 {
        GL_TO_VULKAN * self.gl()
    }
}

/// A pinhole camera: position, viewing direction, up, and the physical
/// lens and film that give its frustum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    pub position: Vec3,
    pub direction: Vec3,
    pub up: Vec3,
    /// Focal length and film size, in metres.
    pub focal_length: f64,
    pub film_width: f64,
    pub film_height: f64,
    pub near: f64,
    pub far: f64,
    /// Orthographic instead, with this half-height of the view box (m);
    /// its width follows the image's aspect.
    pub orthographic: Option<f64>,
    /// The lecture's l, r, b, t given outright, with n = `near` and
    /// f = `far`: the window on the near plane (perspective) or the view
    /// box's sides (orthographic). The view volume is then exactly this, as
    /// in OpenGL, whatever the image's size: its pixels are square only
    /// where (r - l) : (t - b) = w : h. None: from the lens and film (or
    /// `orthographic`) and the image's aspect.
    pub window: Option<[f64; 4]>,
    /// With `orthographic`: an oblique projection instead, its receding
    /// axis (the viewing direction) drawn at length k per unit and angle β
    /// (radians) from the image's x axis, undistorted at depth a: (k, β, a).
    /// Cavalier is (1, 45°, a), cabinet (1/2, 45°, a).
    pub oblique: Option<[f64; 3]>,
    /// A pixel's width over its height, a (1: square pixels): the view
    /// volume from the lens (or `orthographic`) has (r − l) : (t − b) =
    /// a·w : h (slide 24). An explicit `window` is drawn as given.
    pub pixel_aspect: f64,
}

impl Camera {
    /// World to eye: an isometry putting the camera at the origin looking
    /// down -z with `up` as +y.
    pub fn view(&self) -> DMat4 {
        DMat4::look_to_rh(self.position.as_dvec3(), self.direction.as_dvec3(), self.up.as_dvec3())
    }

    /// The frustum for a `width` x `height` image: the film's height sets
    /// t - b; r - l follows the image's aspect and the pixels' (a), so that
    /// (r - l) : (t - b) = a·w : h (slide 24). A square film in a square
    /// image of square pixels is the film exactly.
    pub fn frustum(&self, width: u32, height: u32) -> Frustum {
        let t = self.near * self.film_height / (2.0 * self.focal_length);
        let r = t * self.pixel_aspect * width as f64 / height as f64;
        Frustum { l: -r, r, b: -t, t, n: self.near, f: self.far }
    }

    pub fn projection(&self, width: u32, height: u32) -> Projection {
        let (n, f) = (self.near, self.far);
        let volume = match (self.window, self.orthographic) {
            (Some([l, r, b, t]), _) => Frustum { l, r, b, t, n, f },
            (None, None) => self.frustum(width, height),
            (None, Some(t)) => {
                let r = t * self.pixel_aspect * width as f64 / height as f64;
                Frustum { l: -r, r, b: -t, t, n, f }
            }
        };
        match (self.orthographic, self.oblique) {
            (None, _) => Projection::Perspective(volume),
            (Some(_), None) => Projection::Orthographic(volume),
            (Some(_), Some([k, beta, anchor])) => {
                Projection::Oblique { volume, shear: [k * beta.cos(), k * beta.sin()], anchor }
            }
        }
    }

    /// World to Vulkan clip space, for shaders.
    pub fn view_proj(&self, width: u32, height: u32) -> Mat4 {
        self.view_proj_f64(width, height).as_mat4()
    }

    pub fn view_proj_f64(&self, width: u32, height: u32) -> DMat4 {
        self.projection(width, height).vulkan() * self.view()
    }

    /// The centre of projection of a world-to-clip matrix, homogeneous:
    /// the point every pixel's ray passes through, (eye, 1) for a
    /// perspective and (toward the viewer, 0) for a parallel projection,
    /// oblique ones included. It is the null vector of the matrix's x, y
    /// and w rows (the points that map to clip (0, 0, ·, 0)); `forward`,
    /// where the camera looks, picks the parallel case's sign.
    pub fn centre_of_projection(view_proj: DMat4, forward: glam::DVec3) -> glam::DVec4 {
        let rows = [view_proj.row(0), view_proj.row(1), view_proj.row(3)];
        // The generalised cross product: E_i = (-1)^i det(rows without column i).
        let minor = |skip: usize| {
            let cols: Vec<glam::DVec3> =
                (0..4).filter(|&c| c != skip).map(|c| glam::DVec3::new(rows[0][c], rows[1][c], rows[2][c])).collect();
            glam::DMat3::from_cols(cols[0], cols[1], cols[2]).determinant()
        };
        let e = glam::DVec4::new(minor(0), -minor(1), minor(2), -minor(3));
        if e.w.abs() > 1e-9 * e.truncate().length() {
            e / e.w
        } else {
            let d = e.truncate().normalize();
            (if d.dot(forward) > 0.0 { -d } else { d }).extend(0.0)
        }
    }

    /// The same with the far plane at infinity (shadow volumes); None for
    /// an orthographic camera, which has no such form.
    pub fn view_proj_infinite_far(&self, width: u32, height: u32) -> Option<Mat4> {
        self.view_proj_infinite_far_f64(width, height).map(|m| m.as_mat4())
    }

    /// In f64, for oracles that invert it.
    pub fn view_proj_infinite_far_f64(&self, width: u32, height: u32) -> Option<DMat4> {
        match self.projection(width, height) {
            Projection::Perspective(f) => Some(GL_TO_VULKAN * f.perspective_gl_infinite() * self.view()),
            Projection::Orthographic(_) | Projection::Oblique { .. } => None,
        }
    }
}

/// Homogeneous divide.
pub fn project(m: &DMat4, p: DVec3) -> DVec3 {
    let h: DVec4 = *m * p.extend(1.0);
    h.truncate() / h.w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_view_volume_honours_the_pixel_aspect() {
        for orthographic in [None, Some(0.4)] {
            let camera = Camera { pixel_aspect: 2.0, orthographic, ..crate::scene::cornell::cornell_box().camera };
            let f = camera.projection(100, 50).volume();
            // (r - l) : (t - b) = a w : h = 2 * 100 : 50.
            assert!(((f.r - f.l) / (f.t - f.b) - 4.0).abs() < 1e-12, "{f:?}");
        }
    }

    #[test]
    fn the_centre_of_projection_is_the_eye_or_the_direction_rays_come_from() {
        let mut camera = crate::scene::cornell::cornell_box().camera;
        let forward = camera.direction.as_dvec3();
        let e = Camera::centre_of_projection(camera.view_proj_f64(64, 48), forward);
        assert!(close(e.truncate(), camera.position.as_dvec3()) && e.w == 1.0, "{e}");
        camera.orthographic = Some(0.3);
        let e = Camera::centre_of_projection(camera.view_proj_f64(64, 48), forward);
        assert!(close(e.truncate(), -forward.normalize()) && e.w == 0.0, "{e}");
        // Oblique: the rays run along the sheared direction, and points on
        // one of them share a pixel.
        camera.oblique = Some([0.5, 45.0, 1.0]);
        let m = camera.view_proj_f64(64, 48);
        let e = Camera::centre_of_projection(m, forward);
        let p = DVec3::new(0.2, 0.3, 0.1);
        let (a, b) = (m * p.extend(1.0), m * (p + e.truncate() * 0.7).extend(1.0));
        assert!((a.x / a.w - b.x / b.w).abs() < 1e-9 && (a.y / a.w - b.y / b.w).abs() < 1e-9);
        assert!(e.truncate().dot(forward) < 0.0);
    }

    const FRUSTA: [Frustum; 3] = [
        Frustum { l: -0.5, r: 0.5, b: -0.5, t: 0.5, n: 1.0, f: 10.0 },
        Frustum { l: -0.2, r: 0.7, b: -0.1, t: 0.4, n: 0.3, f: 50.0 },
        Frustum { l: -3.0, r: 1.0, b: -2.0, t: 2.5, n: 2.0, f: 4.0 },
    ];

    fn close(a: DVec3, b: DVec3) -> bool {
        (a - b).abs().max_element() < 1e-9
    }

    fn identity_error(m: DMat4) -> f64 {
        (m - DMat4::IDENTITY).to_cols_array().iter().map(|x| x.abs()).fold(0.0, f64::max)
    }

    #[test]
    fn perspective_frustum_corners_go_to_the_corners_of_vulkan_clip_space() {
        for fr in FRUSTA {
            let m = Projection::Perspective(fr).vulkan();
            let k = fr.f / fr.n;
            // Vulkan NDC: x right, y down, z in [0, 1].
            let cases = [
                (DVec3::new(fr.l, fr.b, -fr.n), DVec3::new(-1.0, 1.0, 0.0)),
                (DVec3::new(fr.r, fr.t, -fr.n), DVec3::new(1.0, -1.0, 0.0)),
                (DVec3::new(fr.l, fr.t, -fr.n), DVec3::new(-1.0, -1.0, 0.0)),
                (DVec3::new(fr.r * k, fr.b * k, -fr.f), DVec3::new(1.0, 1.0, 1.0)),
                (DVec3::new(fr.l * k, fr.t * k, -fr.f), DVec3::new(-1.0, -1.0, 1.0)),
            ];
            for (eye, ndc) in cases {
                assert!(close(project(&m, eye), ndc), "{fr:?}: {eye} -> {} not {ndc}", project(&m, eye));
            }
            // And the lecture's own OpenGL test vectors (DIGEST section 7).
            let gl = fr.perspective_gl();
            assert!(close(project(&gl, DVec3::new(fr.l, fr.b, -fr.n)), DVec3::new(-1.0, -1.0, -1.0)));
            assert!(close(project(&gl, DVec3::new(fr.r * k, fr.t * k, -fr.f)), DVec3::ONE));
        }
    }

    #[test]
    fn perspective_times_its_inverse_is_the_identity() {
        for fr in FRUSTA {
            assert!(identity_error(fr.perspective_gl() * fr.perspective_gl_inverse()) < 1e-12);
            assert!(identity_error(fr.perspective_gl_inverse() * fr.perspective_gl()) < 1e-12);
            // The closed form agrees with a numerical inverse.
            let numeric = fr.perspective_gl().inverse();
            let diff =
                (numeric - fr.perspective_gl_inverse()).to_cols_array().iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert!(diff < 1e-9);
        }
    }

    #[test]
    fn an_oblique_projection_draws_the_receding_axis_at_k_and_beta() {
        let volume = Frustum { l: -2.0, r: 2.0, b: -1.0, t: 1.0, n: 0.5, f: 10.0 };
        for (k, beta) in [(1.0f64, 45f64.to_radians()), (0.5, 63.4f64.to_radians())] {
            let p = Projection::Oblique { volume, shear: [k * beta.cos(), k * beta.sin()], anchor: 1.5 };
            let m = p.gl();
            // The anchor's depth is drawn as orthographic would.
            let ortho = Projection::Orthographic(volume).gl();
            let at = DVec3::new(0.3, 0.2, -1.5);
            assert!((project(&m, at) - project(&ortho, at)).length() < 1e-12);
            // One unit deeper moves the image by k at angle beta (NDC back to eye units).
            let a = project(&m, DVec3::new(0.3, 0.2, -1.0));
            let b = project(&m, DVec3::new(0.3, 0.2, -2.0));
            let moved =
                DVec3::new((b.x - a.x) * (volume.r - volume.l) / 2.0, (b.y - a.y) * (volume.t - volume.b) / 2.0, 0.0);
            assert!((moved.length() - k).abs() < 1e-12 && (moved.y.atan2(moved.x) - beta).abs() < 1e-12, "{moved}");
            assert!(identity_error(p.gl() * p.gl_inverse()) < 1e-12 && identity_error(p.gl_inverse() * p.gl()) < 1e-12);
            // The section at depth d is what lands on the window's corners.
            for (corner, ndc) in p.section(3.0).iter().zip([(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]) {
                let q = project(&m, *corner);
                assert!((q.x - ndc.0).abs() < 1e-12 && (q.y - ndc.1).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_infinite_far_plane_keeps_the_near_plane_and_puts_infinity_just_inside() {
        for fr in FRUSTA {
            let m = GL_TO_VULKAN * fr.perspective_gl_infinite();
            assert!(close(project(&m, DVec3::new(fr.l, fr.b, -fr.n)), DVec3::new(-1.0, 1.0, 0.0)));
            assert!(close(project(&m, DVec3::new(fr.r, fr.t, -fr.n)), DVec3::new(1.0, -1.0, 0.0)));
            // A direction (w = 0) along the view axis, and one toward a corner.
            for d in [DVec3::new(0.0, 0.0, -1.0), DVec3::new(fr.r, fr.b, -fr.n)] {
                let h = m * d.extend(0.0);
                let depth = (h.z / h.w) as f32;
                assert!(depth < 1.0 && depth > 0.999_999, "infinity at depth {depth}");
            }
            // Depth grows with distance and stays below 1 however far.
            let depth = |z: f64| project(&m, DVec3::new(0.0, 0.0, -z)).z;
            assert!(depth(fr.n * 2.0) < depth(fr.n * 1e3) && depth(fr.n * 1e9) < 1.0);
        }
    }

    #[test]
    fn a_window_given_outright_is_the_view_volume_whatever_the_image() {
        let lens = crate::scene::cornell::cornell_box().camera;
        let Projection::Perspective(f) = lens.projection(300, 200) else { panic!("perspective") };
        let given = Camera { window: Some([f.l, f.r, f.b, f.t]), ..lens };
        assert_eq!(given.projection(300, 200), lens.projection(300, 200), "the lens's own window");
        assert_eq!(given.projection(64, 640), lens.projection(300, 200), "not refitted to the image");
        let boxed = Camera { orthographic: Some(0.5), window: Some([-1.0, 3.0, -0.5, 0.5]), ..lens };
        let expected = Frustum { l: -1.0, r: 3.0, b: -0.5, t: 0.5, n: lens.near, f: lens.far };
        assert_eq!(boxed.projection(10, 10), Projection::Orthographic(expected));
    }

    #[test]
    fn orthographic_box_corners_go_to_the_corners_of_vulkan_clip_space() {
        for fr in FRUSTA {
            let m = Projection::Orthographic(fr).vulkan();
            let cases = [
                (DVec3::new(fr.l, fr.b, -fr.n), DVec3::new(-1.0, 1.0, 0.0)),
                (DVec3::new(fr.r, fr.t, -fr.f), DVec3::new(1.0, -1.0, 1.0)),
                (DVec3::new(fr.l, fr.t, -fr.f), DVec3::new(-1.0, -1.0, 1.0)),
                (DVec3::new(fr.r, fr.b, -fr.n), DVec3::new(1.0, 1.0, 0.0)),
            ];
            for (eye, ndc) in cases {
                assert!(close(project(&m, eye), ndc), "{fr:?}: {eye} -> {}", project(&m, eye));
            }
            assert!(identity_error(fr.orthographic_gl() * fr.orthographic_gl_inverse()) < 1e-12);
            assert!(identity_error(fr.orthographic_gl_inverse() * fr.orthographic_gl()) < 1e-12);
        }
    }

    #[test]
    fn the_image_aspect_sets_the_frustum_aspect() {
        let cam = super::super::cornell::cornell_box().camera;
        let f = cam.frustum(640, 320);
        assert!(((f.r - f.l) / (f.t - f.b) - 2.0).abs() < 1e-12);
        let sq = cam.frustum(512, 512);
        // 25 mm film at 35 mm focal length: t / n = 12.5 / 35.
        assert!((sq.t / sq.n - 12.5 / 35.0).abs() < 1e-12);
    }

    #[test]
    fn the_view_matrix_puts_the_camera_at_the_origin_looking_down_minus_z() {
        let cam = super::super::cornell::cornell_box().camera;
        let v = cam.view();
        assert!(close(project(&v, cam.position.as_dvec3()), DVec3::ZERO));
        let ahead = cam.position.as_dvec3() + cam.direction.as_dvec3();
        assert!(close(project(&v, ahead), DVec3::new(0.0, 0.0, -1.0)));
    }
}
