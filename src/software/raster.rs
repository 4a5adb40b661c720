//! Triangle rasterisation in homogeneous coordinates (lecture section 17)
//! after the viewport mapping of section 6 (Vulkan's: NDC y = −1 is the
//! top row). Each scan line through pixel centres y meets an edge
//! P(t) = (1 − t) P₀ + t P₁ of clip-space vertices where Y/W = y, at
//! t = (W₀ y − Y₀) / ((Y₁ − Y₀) − (W₁ − W₀) y); along the span between
//! the two edge points P_L, P_R the pixel centre x lies at
//! s = (W_L x − X_L) / ((X_R − X_L) − (W_R − W_L) x). P = (1 − s) P_L + s P_R
//! gives the depth z = Z/W and the attributes perspective-correct (they
//! interpolate with the same t and s as the homogeneous point), with no
//! division per vertex before clipping.
//!
//! Ownership (the top-left rule, Vulkan's usual tie-break, section 16's
//! rule in a y-down frame): each edge covers the scan lines y with
//! y_top ≤ y < y_bottom, and a span the centres x_L ≤ x < x_R. An edge is
//! always walked from its upper end (the same t, the same bits, for both
//! triangles that share it), so a centre on a shared edge belongs to
//! exactly one of them: the one to its right, or below a horizontal edge.
//!
//! Oracle: the tests below (a brute-force edge-function coverage test on
//! random shared-edge meshes and exact ties; the interpolated point against
//! the f64 ray–plane intersection).

use glam::{DVec2, DVec3, DVec4};

/// A pixel rectangle [x0, x1) × [y0, y1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rect {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

/// The framebuffer: the viewport mapping between NDC and pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Viewport {
    pub width: u32,
    pub height: u32,
}

impl Viewport {
    /// The NDC x of pixel column `px`'s centre: x = 2 (px + ½) / w − 1.
    pub fn ndc_x(&self, px: u32) -> f64 {
        2.0 * (px as f64 + 0.5) / self.width as f64 - 1.0
    }

    /// The NDC y of pixel row `py`'s centre (row 0 at y = −1, the top).
    pub fn ndc_y(&self, py: u32) -> f64 {
        2.0 * (py as f64 + 0.5) / self.height as f64 - 1.0
    }

    /// Framebuffer coordinates of an NDC point: x_f = (x + 1) w / 2.
    fn pixels(&self, ndc: DVec2) -> DVec2 {
        (ndc + 1.0) * DVec2::new(self.width as f64, self.height as f64) / 2.0
    }

    pub fn full(&self) -> Rect {
        Rect { x0: 0, y0: 0, x1: self.width, y1: self.height }
    }
}

/// A homogeneous point with its attributes.
#[derive(Debug, Clone, Copy)]
struct Point {
    p: DVec4,
    a: DVec3,
}

impl Point {
    fn lerp(self, to: Point, t: f64) -> Point {
        Point { p: self.p + (to.p - self.p) * t, a: self.a + (to.a - self.a) * t }
    }
}

/// An edge, upper end first (smaller NDC y; a horizontal one is dropped).
#[derive(Debug, Clone, Copy)]
struct Edge {
    top: Point,
    bottom: Point,
    y_top: f64,
    y_bottom: f64,
}

impl Edge {
    fn new(a: (Point, DVec2), b: (Point, DVec2)) -> Option<Edge> {
        let ((top, yt), (bottom, yb)) = match a.1.y.total_cmp(&b.1.y).then(a.1.x.total_cmp(&b.1.x)) {
            std::cmp::Ordering::Less => ((a.0, a.1.y), (b.0, b.1.y)),
            _ => ((b.0, b.1.y), (a.0, a.1.y)),
        };
        (yt < yb).then_some(Edge { top, bottom, y_top: yt, y_bottom: yb })
    }

    /// Where the scan line Y/W = y meets the edge, if it covers y.
    fn at(&self, y: f64) -> Option<Point> {
        if !(self.y_top <= y && y < self.y_bottom) {
            return None;
        }
        let (p0, p1) = (self.top.p, self.bottom.p);
        let t = (p0.w * y - p0.y) / ((p1.y - p0.y) - (p1.w - p0.w) * y);
        Some(self.top.lerp(self.bottom, t))
    }
}

/// A triangle set up for rasterisation: clip-space vertices (W > 0, as
/// clipping leaves them) with their attributes.
#[derive(Debug, Clone)]
pub struct Triangle {
    edges: Vec<Edge>,
    /// The pixels that may hold its centres (clamped to the viewport).
    pub bounds: Rect,
}

/// The part of a scan line inside a triangle.
#[derive(Debug, Clone, Copy)]
pub struct Span {
    left: Point,
    right: Point,
    x_left: f64,
    x_right: f64,
}

/// A covered pixel centre: its depth z = Z/W and the attributes there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    pub x: u32,
    pub y: u32,
    pub z: f64,
    pub attributes: DVec3,
}

impl Triangle {
    /// None for a triangle that covers no pixel centre for certain (zero
    /// area on screen, or outside the viewport).
    pub fn new(clip: [DVec4; 3], attributes: [DVec3; 3], viewport: Viewport) -> Option<Triangle> {
        let ndc = clip.map(|c| DVec2::new(c.x / c.w, c.y / c.w));
        let area = (ndc[1] - ndc[0]).perp_dot(ndc[2] - ndc[0]);
        // Zero, or NaN from a degenerate projection.
        if area.is_nan() || area == 0.0 {
            return None;
        }
        let v = [0, 1, 2].map(|k| (Point { p: clip[k], a: attributes[k] }, ndc[k]));
        let edges: Vec<Edge> = [(0, 1), (1, 2), (2, 0)].iter().filter_map(|&(i, j)| Edge::new(v[i], v[j])).collect();
        let px = ndc.map(|n| viewport.pixels(n));
        let lo = px.iter().fold(DVec2::MAX, |a, b| a.min(*b));
        let hi = px.iter().fold(DVec2::MIN, |a, b| a.max(*b));
        // Centres at k + ½ inside [lo, hi], one pixel of slack each way.
        let first = |x: f64| (x - 1.5).floor().max(0.0) as u32;
        let last = |x: f64, n: u32| ((x + 1.5).ceil().max(0.0) as u32).min(n);
        let bounds =
            Rect { x0: first(lo.x), y0: first(lo.y), x1: last(hi.x, viewport.width), y1: last(hi.y, viewport.height) };
        (bounds.x0 < bounds.x1 && bounds.y0 < bounds.y1).then_some(Triangle { edges, bounds })
    }

    /// Scan line `row`'s span, where the triangle covers it.
    pub fn span(&self, row: u32, viewport: Viewport) -> Option<Span> {
        let y = viewport.ndc_y(row);
        let mut hits = self.edges.iter().filter_map(|e| e.at(y));
        let (a, b) = (hits.next()?, hits.next()?);
        let x = |p: &Point| p.p.x / p.p.w;
        let ((left, x_left), (right, x_right)) =
            if x(&a) <= x(&b) { ((a, x(&a)), (b, x(&b))) } else { ((b, x(&b)), (a, x(&a))) };
        (x_left < x_right).then_some(Span { left, right, x_left, x_right })
    }

    /// Every covered pixel centre in `rect`, row by row.
    pub fn samples(&self, rect: Rect, viewport: Viewport, mut sample: impl FnMut(Sample)) {
        let (y0, y1) = (rect.y0.max(self.bounds.y0), rect.y1.min(self.bounds.y1));
        let (x0, x1) = (rect.x0.max(self.bounds.x0), rect.x1.min(self.bounds.x1));
        for row in y0..y1 {
            if let Some(span) = self.span(row, viewport) {
                span.samples(row, x0, x1, viewport, &mut sample);
            }
        }
    }
}

impl Span {
    /// The covered centres of columns x0..x1: x_L ≤ x < x_R.
    pub fn samples(&self, row: u32, x0: u32, x1: u32, viewport: Viewport, sample: &mut impl FnMut(Sample)) {
        let (l, r) = (self.left.p, self.right.p);
        for column in x0..x1 {
            let x = viewport.ndc_x(column);
            if x < self.x_left {
                continue;
            }
            if x >= self.x_right {
                break;
            }
            let s = (l.w * x - l.x) / ((r.x - l.x) - (r.w - l.w) * x);
            let p = self.left.lerp(self.right, s);
            sample(Sample { x: column, y: row, z: p.p.z / p.p.w, attributes: p.a });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_random::Lcg;

    // Powers of two: pixel centres and half-pixel vertices are exact in NDC.
    const VP: Viewport = Viewport { width: 32, height: 16 };

    fn covered(tri: &Triangle) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        tri.samples(VP.full(), VP, |s| out.push((s.x, s.y)));
        out
    }

    /// Section 16's ownership rule, brute force, in framebuffer
    /// coordinates (y down): the centre is inside, or on the boundary with
    /// the points just right of it (just below, on a horizontal edge)
    /// inside: the point nudged by (ε, ε²) is strictly inside.
    fn owns(px: [DVec2; 3], c: DVec2) -> bool {
        let (e, e2) = (2f64.powi(-20), 2f64.powi(-40));
        let p = c + DVec2::new(e, e2);
        let orient = (px[1] - px[0]).perp_dot(px[2] - px[0]).signum();
        (0..3).all(|k| {
            let (a, b) = (px[k], px[(k + 1) % 3]);
            orient * (b - a).perp_dot(p - a) > 0.0
        })
    }

    fn centre(x: u32, y: u32) -> DVec2 {
        DVec2::new(x as f64 + 0.5, y as f64 + 0.5)
    }

    /// A jittered grid over the whole of NDC (border vertices on its
    /// sides), each cell two triangles, each vertex with its own W.
    fn mesh(rng: &mut Lcg, n: usize, jitter: f64, w_spread: f64) -> Vec<[DVec4; 3]> {
        let mut grid = vec![vec![DVec4::ZERO; n + 1]; n + 1];
        for (i, row) in grid.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                let inner = |k: usize| k > 0 && k < n;
                let jx = if inner(j) { (rng.unit() - 0.5) * jitter } else { 0.0 };
                let jy = if inner(i) { (rng.unit() - 0.5) * jitter } else { 0.0 };
                let x = -1.0 + 2.0 * (j as f64 + jx) / n as f64;
                let y = -1.0 + 2.0 * (i as f64 + jy) / n as f64;
                let w = 1.0 + rng.unit() * w_spread;
                *v = DVec4::new(x * w, y * w, 0.5 * w, w);
            }
        }
        let mut out = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let (a, b, c, d) = (grid[i][j], grid[i][j + 1], grid[i + 1][j + 1], grid[i + 1][j]);
                if rng.below(2) == 0 {
                    out.extend([[a, b, c], [a, c, d]]);
                } else {
                    out.extend([[a, b, d], [b, c, d]]);
                }
            }
        }
        out
    }

    fn to_pixels(clip: [DVec4; 3]) -> [DVec2; 3] {
        clip.map(|c| VP.pixels(DVec2::new(c.x / c.w, c.y / c.w)))
    }

    #[test]
    fn every_pixel_centre_of_a_shared_edge_mesh_is_covered_once_as_the_edge_functions_say() {
        let mut rng = Lcg(20);
        let (mut disagreements_off_ties, mut meshes) = (0, 0);
        for round in 0..40 {
            // Coarse and fine meshes, some with vertices near pixel centres.
            let n = 2 + round % 9;
            let tris = mesh(&mut rng, n, 0.6, 3.0);
            // A jittered quad split along the wrong diagonal folds over:
            // such a mesh is no partition, draw another.
            let orientation = |c: &[DVec4; 3]| {
                let p = to_pixels(*c);
                (p[1] - p[0]).perp_dot(p[2] - p[0]) > 0.0
            };
            if tris.iter().any(|t| orientation(t) != orientation(&tris[0])) {
                continue;
            }
            meshes += 1;
            let mut count = vec![0u32; (VP.width * VP.height) as usize];
            for clip in &tris {
                let Some(tri) = Triangle::new(*clip, [DVec3::X, DVec3::Y, DVec3::Z], VP) else { continue };
                let px = to_pixels(*clip);
                let mine = covered(&tri);
                for &(x, y) in &mine {
                    count[(y * VP.width + x) as usize] += 1;
                }
                // Against the brute-force edge functions wherever the centre
                // is not within rounding of an edge.
                for y in 0..VP.height {
                    for x in 0..VP.width {
                        let c = centre(x, y);
                        let near_edge = (0..3).any(|k| {
                            let (a, b) = (px[k], px[(k + 1) % 3]);
                            (b - a).perp_dot(c - a).abs() < 1e-9 * (b - a).length()
                        });
                        if !near_edge && owns(px, c) != mine.contains(&(x, y)) {
                            disagreements_off_ties += 1;
                        }
                    }
                }
            }
            assert!(count.iter().all(|&c| c == 1), "round {round}: coverage counts {:?}", {
                let mut bad: Vec<_> = count.iter().enumerate().filter(|(_, &c)| c != 1).take(5).collect();
                bad.truncate(5);
                bad
            });
        }
        assert_eq!(disagreements_off_ties, 0);
        assert!(meshes >= 20, "only {meshes} meshes drawn");
    }

    #[test]
    fn centres_exactly_on_edges_and_vertices_follow_the_top_left_rule() {
        // Vertices on pixel centres and pixel corners (exact in binary), W = 1:
        // every tie is exact, and the brute-force rule decides it.
        let mut rng = Lcg(3);
        let ndc =
            |x: f64, y: f64| DVec4::new(2.0 * x / VP.width as f64 - 1.0, 2.0 * y / VP.height as f64 - 1.0, 0.5, 1.0);
        let mut ties = 0;
        for _ in 0..400 {
            let mut v = || {
                ndc(
                    (rng.below(2 * VP.width as u64 + 1)) as f64 / 2.0,
                    (rng.below(2 * VP.height as u64 + 1)) as f64 / 2.0,
                )
            };
            let clip = [v(), v(), v()];
            let px = to_pixels(clip);
            let mine = Triangle::new(clip, [DVec3::X, DVec3::Y, DVec3::Z], VP).map_or(Vec::new(), |t| covered(&t));
            for y in 0..VP.height {
                for x in 0..VP.width {
                    let c = centre(x, y);
                    let on_edge = (0..3).any(|k| (px[(k + 1) % 3] - px[k]).perp_dot(c - px[k]) == 0.0);
                    let degenerate = (px[1] - px[0]).perp_dot(px[2] - px[0]) == 0.0;
                    if degenerate {
                        continue;
                    }
                    ties += usize::from(on_edge && owns(px, c));
                    assert_eq!(owns(px, c), mine.contains(&(x, y)), "{px:?} at {c}");
                }
            }
        }
        assert!(ties > 200, "too few exact ties: {ties}");
    }

    #[test]
    fn interpolation_is_perspective_correct_against_the_ray_plane_intersection() {
        // A triangle in eye space, through the lecture's perspective matrix
        // (Vulkan form: z in [0, 1], y down).
        let camera = crate::scene::cornell::cornell_box().camera;
        let projection = camera.projection(VP.width, VP.height);
        let m = projection.vulkan();
        let eye = [DVec3::new(-0.8, -0.6, -1.0), DVec3::new(1.0, -0.4, -3.0), DVec3::new(0.2, 1.0, -6.0)];
        let clip = eye.map(|p| m * p.extend(1.0));
        let tri = Triangle::new(clip, [DVec3::X, DVec3::Y, DVec3::Z], VP).unwrap();
        let normal = (eye[1] - eye[0]).cross(eye[2] - eye[0]);
        let inverse = m.inverse();
        let mut worst: f64 = 0.0;
        let mut n = 0;
        tri.samples(VP.full(), VP, |s| {
            let point = eye[0] * s.attributes.x + eye[1] * s.attributes.y + eye[2] * s.attributes.z;
            // The ray from the eye through the pixel centre's point on the near plane.
            let near = inverse * DVec4::new(VP.ndc_x(s.x), VP.ndc_y(s.y), 0.0, 1.0);
            let dir = near.truncate() / near.w;
            let t = normal.dot(eye[0]) / normal.dot(dir);
            worst = worst.max((dir * t - point).length());
            // z = Z/W of the hit.
            let h = m * (dir * t).extend(1.0);
            worst = worst.max((h.z / h.w - s.z).abs());
            n += 1;
        });
        println!("{n} samples, worst distance to the ray-plane point {worst:.1e}");
        assert!(n > 50 && worst < 1e-12, "{n} {worst}");
    }
}
