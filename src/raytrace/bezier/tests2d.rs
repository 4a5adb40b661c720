//! The two tests of section 60 on a sub-patch's net in the ray's frame
//! (the ray along the third axis through the origin, so a root is where
//! the first two coordinates vanish), and the sub-net itself:
//! - `excludes`: the convex-hull test, 0 ∉ conv{q̂_ij} (a bounding-box test
//!   first, then: the origin is outside the hull of the points iff all of
//!   them lie strictly on one side of, or on the far side along, the line
//!   through the origin and one of them), by more than a margin;
//! - `unique`: the uniqueness test: the cones C_u and C_v spanned by the
//!   difference families Δ_u, Δ_v are pointed (every vector non-zero and
//!   all within an angular sector narrower than π) and the sectors of C_u
//!   and ±C_v are disjoint, so p̂ is injective on the sub-domain (p̂(a) −
//!   p̂(b) = Δu·ū + Δv·v̄ with ū ∈ C_u, v̄ ∈ C_v non-zero; zero only if
//!   C_u meets ±C_v);
//! - `sub_net`: the net of [u0, u1] × [v0, v1] by de Casteljau splits.
//!
//! Oracle: the unit tests below, and the ray hits of tests/raytrace_bezier.rs.

use crate::geom::bezier::Net;
use glam::{DVec2, DVec3};
use std::f64::consts::PI;

/// The cubic segment of `c` over [a, b] ⊂ [0, 1], by two de Casteljau
/// splits (at b, then at a / b of the left part).
fn segment(c: [DVec3; 4], a: f64, b: f64) -> [DVec3; 4] {
    let left = |p: [DVec3; 4], t: f64| {
        let p1 = [p[0].lerp(p[1], t), p[1].lerp(p[2], t), p[2].lerp(p[3], t)];
        let p2 = [p1[0].lerp(p1[1], t), p1[1].lerp(p1[2], t)];
        [p[0], p1[0], p2[0], p2[0].lerp(p2[1], t)]
    };
    let right = |p: [DVec3; 4], t: f64| {
        let p1 = [p[0].lerp(p[1], t), p[1].lerp(p[2], t), p[2].lerp(p[3], t)];
        let p2 = [p1[0].lerp(p1[1], t), p1[1].lerp(p1[2], t)];
        [p2[0].lerp(p2[1], t), p2[1], p1[2], p[3]]
    };
    let l = if b < 1.0 { left(c, b) } else { c };
    if a > 0.0 {
        right(l, a / b)
    } else {
        l
    }
}

/// The net of the sub-patch over [u0, u1] × [v0, v1] (net[i][j], i along u).
pub fn sub_net(net: &Net, [u0, u1, v0, v1]: [f64; 4]) -> Net {
    let mut out = *net;
    for j in 0..4 {
        let c = segment([net[0][j], net[1][j], net[2][j], net[3][j]], u0, u1);
        for i in 0..4 {
            out[i][j] = c[i];
        }
    }
    for row in out.iter_mut() {
        *row = segment(*row, v0, v1);
    }
    out
}

fn cross(a: DVec2, b: DVec2) -> f64 {
    a.perp_dot(b)
}

/// Whether the origin lies outside the convex hull of `q`'s points by
/// more than `margin` (a root within the tolerance of the hull's edge is
/// kept: in f32 a ray onto a collapsed edge lands a rounding error outside).
pub fn excludes(q: &[DVec2; 16], margin: f64) -> bool {
    let (lo, hi) = q.iter().fold((q[0], q[0]), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    if lo.x > margin || lo.y > margin || hi.x < -margin || hi.y < -margin {
        return true;
    }
    q.iter().any(|&a| {
        // All left of the line 0→a by more than the margin, or within it
        // of the line and beyond the margin from 0 on a's side.
        let length = a.length();
        let side = |sign: f64| {
            q.iter().all(|&b| {
                let c = sign * cross(a, b);
                c > margin * length || (c.abs() <= margin * length && a.dot(b) > margin * length)
            })
        };
        length > margin && (side(1.0) || side(-1.0))
    })
}

/// The sector (centre angle, half width) holding every vector of
/// `family`, if all are non-zero and it is narrower than π less `margin`.
fn sector(family: &[DVec2], margin: f64) -> Option<(f64, f64)> {
    let sum: DVec2 = family.iter().copied().sum();
    let scale = family.iter().map(|v| v.length()).fold(0.0, f64::max);
    if family.iter().any(|v| v.length() <= 1e-12 * scale) || sum.length() <= 1e-12 * scale {
        return None;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in family {
        let a = cross(sum, *v).atan2(sum.dot(*v));
        lo = lo.min(a);
        hi = hi.max(a);
    }
    (hi - lo < PI - margin).then(|| (sum.y.atan2(sum.x) + (lo + hi) / 2.0, (hi - lo) / 2.0))
}

/// Section 60's uniqueness test on the 2D net `q` (q[4 i + j]), with an
/// angular `margin` against rounding.
pub fn unique(q: &[DVec2; 16], margin: f64) -> bool {
    let du: Vec<DVec2> = (0..12).map(|k| q[k + 4] - q[k]).collect();
    let dv: Vec<DVec2> = (0..16).filter(|k| k % 4 != 3).map(|k| q[k + 1] - q[k]).collect();
    let (Some((cu, hu)), Some((cv, hv))) = (sector(&du, margin), sector(&dv, margin)) else { return false };
    let apart = (cu - cv).rem_euclid(2.0 * PI);
    let apart = apart.min(2.0 * PI - apart);
    hu + hv + margin < apart && apart + hu + hv + margin < PI
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(f: impl Fn(f64, f64) -> DVec2) -> [DVec2; 16] {
        std::array::from_fn(|k| f((k / 4) as f64 / 3.0, (k % 4) as f64 / 3.0))
    }

    #[test]
    fn an_affine_net_is_unique_and_its_hull_holds_the_origin_only_when_it_should() {
        let q = grid(|u, v| DVec2::new(u - 0.3, v - 0.6));
        assert!(unique(&q, 1e-9) && !excludes(&q, 0.0));
        let away = grid(|u, v| DVec2::new(u + 0.1, v - 0.6));
        assert!(excludes(&away, 0.0) && !excludes(&away, 0.2));
        // Bounding box holds the origin, the hull does not: a thin diagonal strip.
        let strip = grid(|u, v| DVec2::new(u + 0.05 * v - 0.5, u - 0.5 + 0.3 + 0.05 * v));
        assert!(excludes(&strip, 0.0));
        // The origin on the hull's corner is kept.
        let corner = grid(DVec2::new);
        assert!(!excludes(&corner, 0.0) && !excludes(&corner, 1e-9));
    }

    #[test]
    fn a_folded_net_is_not_unique() {
        // x = (u - 1/2)², y = v: p̂ maps u and 1 - u to the same point.
        let q = grid(|u, v| DVec2::new((u - 0.5) * (u - 0.5), v));
        assert!(!unique(&q, 1e-9));
    }

    #[test]
    fn a_sub_net_reproduces_its_part_of_the_patch() {
        let mut net = [[DVec3::ZERO; 4]; 4];
        for (i, row) in net.iter_mut().enumerate() {
            for (j, p) in row.iter_mut().enumerate() {
                *p = DVec3::new(i as f64, j as f64, ((i * 7 + j * 3) % 5) as f64);
            }
        }
        let sub = sub_net(&net, [0.25, 0.75, 0.5, 1.0]);
        let eval = crate::geom::bezier::de_casteljau::<DVec3>;
        for (s, t) in [(0.0, 0.0), (0.3, 0.8), (1.0, 0.5)] {
            let a = crate::geom::bezier::patch_point(&sub, s, t, eval);
            let b = crate::geom::bezier::patch_point(&net, 0.25 + 0.5 * s, 0.5 + 0.5 * t, eval);
            assert!((a - b).length() < 1e-12, "{a} vs {b}");
        }
    }
}
