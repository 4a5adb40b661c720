//! Rays against bicubic Bézier patches hit directly (lecture section 60):
//! subdivision backed by Newton's method, on the patch's true surface, not
//! a tessellation.
//!
//! Per ray and patch: the net is carried to the ray's frame, q̂_ij =
//! H(p_ij − o) with H the Householder reflection taking d to σ|d|e₃, so a
//! root is where the first two coordinates of q̂(u, v) vanish and t = σ
//! z/|d|. An explicit stack of sub-domains [u0, u1] × [v0, v1] starts with
//! [0, 1]²; each popped one's sub-net (de Casteljau, `tests2d::sub_net`)
//! is dropped when the hull test excludes a root (by more than Newton's
//! tolerance) or when its t range (the hull's z's) lies before t_min or no
//! nearer than the nearest hit so far (to `PRUNE`). When the uniqueness
//! test holds, Newton runs from the sub-domain's centre on the whole net;
//! any root it finds is a hit, and one inside the sub-domain ends that
//! sub-domain's search (both judged at Newton's point clamped to the
//! domain: a root on an edge lands a rounding error outside, and on a
//! collapsed edge, such as the teapot's lid knob, v is anything). Failing
//! that, or without uniqueness, the sub-domain is halved across its longer
//! side and both halves are pushed. At `MAX_DEPTH` halvings Newton is tried
//! once without uniqueness and the sub-domain is then dropped (near
//! collapsed edges no sub-patch is injective; a ray through the very point
//! an edge collapses to visits every sub-patch along it: 4136 for the
//! teapot bottom's centre, against about 11 for a ray elsewhere).
//! The stack holds at most MAX_DEPTH + 1 entries.
//!
//! The hit's residual |q̂_xy| is the distance from p(u, v) to o + t d;
//! Newton stops `POLISH` steps after it falls below `TOLERANCE` × the
//! patch's size (at most `NEWTON_STEPS` steps). The normal is
//! p_u × p_v normalised (the teapot's nets make it point inwards; a
//! collapsed edge takes it a small step inside the patch).
//!
//! Flat layout (std430, shaders/raytrace/bezier.glsl, the f32 twin): a
//! patch is `lo` (vec4), `hi` (vec4): its net's world box; `uvec4(material,
//! 0, 0, 0)`; then its 16 control points as vec4 (xyz), net[i][j] at
//! 4 i + j, i along u: 304 bytes.
//!
//! Oracle: tests/raytrace_bezier.rs (teapot hits lie on the patch by
//! Horner's evaluation to 1e-5 of its size, and agree with a fine
//! tessellation's brute-force hits to within the tessellation's measured
//! error; rays onto collapsed edges); tests/raytrace_prims.rs (the GPU's
//! hits against these).

pub mod tests2d;

use super::slabs::box_hit;
use crate::geom::bezier::{de_casteljau, patch_partials, patch_point, Net};
use glam::{DMat4, DVec2, DVec3};

/// Halvings of a sub-domain before Newton is tried without uniqueness.
pub const MAX_DEPTH: u32 = 16;
/// Newton's steps from a sub-domain's centre.
pub const NEWTON_STEPS: u32 = 12;
/// Newton's stopping residual, relative to the patch's size.
pub const TOLERANCE: f64 = 1e-12;
/// Sub-patches whose hull starts less than this × the patch's size before
/// the nearest hit so far are dropped.
pub const PRUNE: f64 = 1e-12;
/// Newton's steps after the residual first falls below the tolerance.
pub const POLISH: u32 = 2;
/// The uniqueness test's angular margin (radians).
const MARGIN: f64 = 1e-9;

/// A patch placed in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Patch {
    pub net: Net,
    pub lo: DVec3,
    pub hi: DVec3,
    pub material: u32,
}

impl Patch {
    pub fn new(net: Net, material: u32) -> Patch {
        let points = net.iter().flatten();
        let lo = points.clone().fold(DVec3::INFINITY, |a, p| a.min(*p));
        let hi = points.fold(DVec3::NEG_INFINITY, |a, p| a.max(*p));
        Patch { net, lo, hi, material }
    }

    /// Its net's box diagonal: the scale of its tolerances.
    pub fn size(&self) -> f64 {
        (self.hi - self.lo).length()
    }
}

/// A ray's hit on a patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BezierHit {
    pub t: f64,
    pub u: f64,
    pub v: f64,
    /// p_u × p_v, normalised.
    pub normal: DVec3,
    pub patch: u32,
    pub material: u32,
}

/// What one ray cost: sub-patches popped and Newton runs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Work {
    pub popped: u32,
    pub newton: u32,
}

/// Patches and the rays' queries over them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Patches {
    pub patches: Vec<Patch>,
}

impl Patches {
    /// `nets` placed by `to_world`, all showing `material`.
    pub fn new(nets: &[Net], to_world: DMat4, material: u32) -> Patches {
        let place = |net: &Net| net.map(|row| row.map(|p| to_world.transform_point3(p)));
        Patches { patches: nets.iter().map(|n| Patch::new(place(n), material)).collect() }
    }

    /// The nearest hit with t_min < t < t_max, and the work it took.
    pub fn closest_hit(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> (Option<BezierHit>, Work) {
        let mut work = Work::default();
        let mut best: Option<BezierHit> = None;
        for (k, p) in self.patches.iter().enumerate() {
            let limit = best.map_or(t_max, |b| b.t);
            if !box_hit(p.lo, p.hi, o, d, t_min, limit) {
                continue;
            }
            if let Some((t, u, v)) = hit_patch(p, o, d, t_min, limit, &mut work) {
                best = Some(BezierHit { t, u, v, normal: normal(&p.net, u, v), patch: k as u32, material: p.material });
            }
        }
        (best, work)
    }

    /// The std430 buffer, in binding order from BEZIER_BINDING.
    pub fn gpu_buffers(&self) -> Vec<(&'static str, Vec<u8>)> {
        let f = |x: f64| (x as f32).to_bits();
        let words: Vec<u32> = (self.patches.iter())
            .flat_map(|p| {
                let head =
                    [f(p.lo.x), f(p.lo.y), f(p.lo.z), 0, f(p.hi.x), f(p.hi.y), f(p.hi.z), 0, p.material, 0, 0, 0];
                let points = p.net.iter().flatten().flat_map(move |q| [f(q.x), f(q.y), f(q.z), 0]);
                head.into_iter().chain(points)
            })
            .collect();
        vec![("bezier patches", words.into_iter().flat_map(u32::to_le_bytes).collect())]
    }
}

/// The Householder reflection H = I − 2 w wᵀ / wᵀw taking the unit
/// vector `d` to σ e₃ (w = d + sign(d_z) e₃, no cancellation), and σ.
fn householder(d: DVec3) -> (impl Fn(DVec3) -> DVec3, f64) {
    let s = if d.z >= 0.0 { 1.0 } else { -1.0 };
    let w = d + DVec3::Z * s;
    let k = 2.0 / w.length_squared();
    (move |p: DVec3| p - w * (k * w.dot(p)), -s)
}

/// Section 60's subdivision and Newton on one patch: (t, u, v).
pub fn hit_patch(
    patch: &Patch,
    o: DVec3,
    d: DVec3,
    t_min: f64,
    t_max: f64,
    work: &mut Work,
) -> Option<(f64, f64, f64)> {
    let length = d.length();
    let (h, sigma) = householder(d / length);
    let frame: Net = patch.net.map(|row| row.map(|p| h(p - o)));
    let t_of = |z: f64| sigma * z / length;
    let tolerance = TOLERANCE * patch.size();
    let mut best: Option<(f64, f64, f64)> = None;
    let mut stack = vec![([0.0, 1.0, 0.0, 1.0], 0u32)];
    while let Some((dom, depth)) = stack.pop() {
        work.popped += 1;
        let sub = sub_net_flat(&frame, dom);
        let limit = best.map_or(t_max, |b| b.0);
        let (t0, t1) =
            sub.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(t_of(p.z)), b.max(t_of(p.z))));
        let q: [DVec2; 16] = sub.map(|p| p.truncate());
        // A sub-patch no nearer than the best hit to rounding (a ray onto a
        // collapsed edge meets every sub-patch along it at one t) is dropped.
        if t1 <= t_min || t0 >= limit - PRUNE * patch.size() || tests2d::excludes(&q, tolerance) {
            continue;
        }
        let unique = tests2d::unique(&q, MARGIN);
        if unique || depth == MAX_DEPTH {
            work.newton += 1;
            if let Some((u, v)) = newton(&frame, dom, tolerance) {
                // Any root of the patch is a hit, and the sub-domain's own
                // root (uniqueness: it has no other) ends its search. Both
                // are tested at Newton's point clamped to the domain: a
                // root on an edge lands a rounding error outside, and on a
                // collapsed edge v is anything.
                let root = |[u0, u1, v0, v1]: [f64; 4]| {
                    let (u, v) = (u.clamp(u0, u1), v.clamp(v0, v1));
                    let p = patch_point(&frame, u, v, de_casteljau);
                    (p.truncate().length() < tolerance).then_some((t_of(p.z), u, v))
                };
                if let Some(hit) = root([0.0, 1.0, 0.0, 1.0]).filter(|h| h.0 > t_min && h.0 < limit) {
                    best = Some(hit);
                    if root(dom).is_some() {
                        continue;
                    }
                }
            }
            if depth == MAX_DEPTH {
                continue;
            }
        }
        let [u0, u1, v0, v1] = dom;
        let halves = if u1 - u0 >= v1 - v0 {
            let m = 0.5 * (u0 + u1);
            [[u0, m, v0, v1], [m, u1, v0, v1]]
        } else {
            let m = 0.5 * (v0 + v1);
            [[u0, u1, v0, m], [u0, u1, m, v1]]
        };
        stack.extend(halves.map(|h| (h, depth + 1)));
    }
    best
}

fn sub_net_flat(frame: &Net, dom: [f64; 4]) -> [DVec3; 16] {
    let sub = tests2d::sub_net(frame, dom);
    std::array::from_fn(|k| sub[k / 4][k % 4])
}

/// Newton on q̂_xy(u, v) = 0 from the centre of `dom` over the whole net
/// in the ray's frame: (u, v) at a residual below `tolerance`. Once the
/// residual is below it, `POLISH` more steps run and the iterate of least
/// residual is kept: near a collapsed edge v is poorly determined (p_v →
/// 0) when the residual first passes the tolerance.
fn newton(frame: &Net, dom: [f64; 4], tolerance: f64) -> Option<(f64, f64)> {
    let (mut u, mut v) = (0.5 * (dom[0] + dom[1]), 0.5 * (dom[2] + dom[3]));
    let mut best: Option<(f64, (f64, f64))> = None;
    let mut polish = POLISH;
    for _ in 0..NEWTON_STEPS {
        let p = patch_point(frame, u, v, de_casteljau);
        let residual = p.truncate().length();
        if residual < tolerance {
            if best.is_none_or(|b| residual < b.0) {
                best = Some((residual, (u, v)));
            }
            if polish == 0 {
                break;
            }
            polish -= 1;
        }
        let (pu, pv) = patch_partials(frame, u, v);
        let det = pu.x * pv.y - pu.y * pv.x;
        if det == 0.0 || !det.is_finite() {
            break;
        }
        u -= (pv.y * p.x - pv.x * p.y) / det;
        v -= (pu.x * p.y - pu.y * p.x) / det;
        if !(-0.5..=1.5).contains(&u) || !(-0.5..=1.5).contains(&v) {
            break;
        }
    }
    best.map(|b| b.1)
}

/// p_u × p_v at (u, v), normalised; at a collapsed edge, a small step
/// towards the patch's centre.
pub fn normal(net: &Net, u: f64, v: f64) -> DVec3 {
    let (pu, pv) = patch_partials(net, u, v);
    let n = pu.cross(pv);
    if n.length() > 1e-9 * (pu.length() + pv.length()).max(1e-300) {
        return n.normalize();
    }
    let step = |x: f64| x + (0.5 - x) * 1e-3;
    let (pu, pv) = patch_partials(net, step(u), step(v));
    pu.cross(pv).normalize()
}
