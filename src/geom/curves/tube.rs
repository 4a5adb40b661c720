//! Curves drawn as tubes: the general sweep of section 29 with a circle of
//! radius ρ as the section and the rotation-minimising frame (`frames`) as
//! the directors, along the curve flattened to the tolerance (`flatten`).
//! Each ring has enough sides that the polygon's sagitta ρ (1 - cos(π/k))
//! stays within the tolerance. Normals are exact: the tube's normal at
//! angle θ is cos θ r + sin θ s whatever the frame. An open curve gets flat
//! end caps (so every tube is closed); a closed curve (end point and
//! tangent equal to the start's) joins its last ring to its first, with the
//! frame's holonomy (the RMF's mismatch after one loop) spread evenly along
//! it. Control polygons are tubes of the same kind along each leg.
//!
//! Oracle: the tests (a straight tube's area and volume against the
//! inscribed prism's, every vertex at distance ρ from the curve, closed tubes
//! closed after welding in tests/curves.rs).

use super::flatten::parameters;
use super::frames::{perpendicular, rotation_minimising};
use super::nurbs::Nurbs;
use crate::geom::trimesh::{TessellationError, TriMesh};
use glam::{DQuat, DVec3};

/// Sides of a ring of radius ρ whose sagitta is at most `tolerance`.
pub fn sides(radius: f64, tolerance: f64) -> usize {
    let c = (1.0 - tolerance / radius).clamp(-1.0, 1.0);
    ((std::f64::consts::PI / c.acos()).ceil() as usize).clamp(6, 64)
}

/// A tube through the samples `points` with unit `tangents`.
pub fn sweep_circle(points: &[DVec3], tangents: &[DVec3], radius: f64, sides: usize, closed: bool) -> TriMesh {
    let mut r = rotation_minimising(points, tangents, perpendicular(tangents[0]));
    let rings = if closed { points.len() - 1 } else { points.len() };
    if closed {
        // The angle taking the last frame to the first, about the tangent.
        let (last, t0) = (r[r.len() - 1], tangents[0]);
        let angle = last.cross(r[0]).dot(t0).atan2(last.dot(r[0]));
        let lengths: Vec<f64> = std::iter::once(0.0)
            .chain(points.windows(2).scan(0.0, |s, w| {
                *s += (w[1] - w[0]).length();
                Some(*s)
            }))
            .collect();
        let total = lengths[lengths.len() - 1];
        for (i, ri) in r.iter_mut().enumerate() {
            *ri = DQuat::from_axis_angle(tangents[i], angle * lengths[i] / total) * *ri;
        }
    }
    let mut mesh = TriMesh::default();
    for i in 0..rings {
        let s = tangents[i].cross(r[i]);
        for j in 0..sides {
            let (sn, cs) = (std::f64::consts::TAU * j as f64 / sides as f64).sin_cos();
            let n = r[i] * cs + s * sn;
            mesh.vertex(points[i] + n * radius, n);
        }
    }
    let at = |i: usize, j: usize| ((i % rings) * sides + j % sides) as u32;
    let segments = if closed { rings } else { rings - 1 };
    for i in 0..segments {
        for j in 0..sides {
            let (a, b, c, d) = (at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
            mesh.triangles.extend([[a, b, c], [a, c, d]]);
        }
    }
    if !closed {
        for (i, toward) in [(0, -1.0), (rings - 1, 1.0)] {
            let n = tangents[i] * toward;
            let centre = mesh.vertex(points[i], n);
            let rim: Vec<u32> = (0..sides).map(|j| mesh.vertex(mesh.positions[at(i, j) as usize], n)).collect();
            for j in 0..sides {
                let (a, b) = (rim[j], rim[(j + 1) % sides]);
                // Counter-clockwise about the outward n: the ring runs
                // counter-clockwise about +t.
                mesh.triangles.push(if toward > 0.0 { [centre, a, b] } else { [centre, b, a] });
            }
        }
    }
    mesh
}

/// Whether the curve ends where it starts, in the same direction.
fn is_closed(c: &Nurbs) -> bool {
    let (a, b) = c.domain();
    let ((p0, d0), (p1, d1)) = (c.point_and_derivative(a), c.point_and_derivative(b));
    let scale = c.control_points().iter().fold(0.0f64, |m, p| m.max(p.length())).max(1.0);
    (p0 - p1).length() <= 1e-9 * scale && d0.normalize().dot(d1.normalize()) > 1.0 - 1e-9
}

/// The curve as a tube of radius ρ, flattened to `tolerance`, refused
/// before it is built if it would make more than `max_triangles`.
pub fn curve_tube(c: &Nurbs, radius: f64, tolerance: f64, max_triangles: usize) -> Result<TriMesh, TessellationError> {
    let t = parameters(c, tolerance);
    let k = sides(radius, tolerance);
    if 2 * k * (t.len() + 1) > max_triangles {
        return Err(TessellationError::Budget(max_triangles));
    }
    let (mut points, mut tangents): (Vec<DVec3>, Vec<DVec3>) = t.iter().map(|&t| c.point_and_derivative(t)).unzip();
    // A vanishing derivative (a cusp, repeated control points) borrows the
    // chord's direction.
    for i in 0..tangents.len() {
        if tangents[i].length() < 1e-12 {
            let (a, b) = (points[i.saturating_sub(1)], points[(i + 1).min(points.len() - 1)]);
            tangents[i] = b - a;
        }
        tangents[i] = tangents[i].normalize_or(DVec3::X);
    }
    let closed = is_closed(c);
    if closed {
        let last = points.len() - 1;
        points[last] = points[0];
        tangents[last] = tangents[0];
    }
    Ok(sweep_circle(&points, &tangents, radius, k, closed))
}

/// The control polygon's legs as thin closed tubes, each pulled back by
/// its radius at both ends, so that neighbouring legs never touch (the
/// mesh stays a union of disjoint closed pieces).
pub fn polygon_tubes(points: &[DVec3], radius: f64, tolerance: f64) -> TriMesh {
    let mut mesh = TriMesh::default();
    for w in points.windows(2) {
        let d = w[1] - w[0];
        if d.length() > 4.0 * radius {
            let t = d.normalize();
            let ends = [w[0] + t * radius, w[1] - t * radius];
            mesh.append(&sweep_circle(&ends, &[t, t], radius, sides(radius, tolerance), false));
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::curves::bspline::BSpline;

    #[test]
    fn a_straight_tube_is_a_capped_prism_at_radius_rho() {
        let points = [DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0), DVec3::new(2.0, 2.0, 0.0)];
        let c = Nurbs::from_homogeneous(
            BSpline::clamped_uniform(2, points.iter().map(|p| p.extend(1.0)).collect()).unwrap(),
        );
        let (rho, tol) = (0.1, 1e-3);
        let m = curve_tube(&c, rho, tol, 100_000).unwrap();
        let k = sides(rho, tol) as f64;
        let len = 8f64.sqrt();
        // A k-gon prism inscribed in the circle of radius ρ.
        let side_area = k * 2.0 * rho * (std::f64::consts::PI / k).sin() * len;
        let cap = k / 2.0 * rho * rho * (std::f64::consts::TAU / k).sin();
        println!("straight tube: {k} sides, area {:.9} against {:.9}", m.area(), side_area + 2.0 * cap);
        assert!((m.area() - side_area - 2.0 * cap).abs() < 1e-9);
        assert!((m.volume() - cap * len).abs() < 1e-9, "outward winding: volume {}", m.volume());
    }

    #[test]
    fn tube_vertices_lie_at_the_radius_from_the_curve_and_normals_point_out() {
        let c = crate::geom::curves::arcs::circle(DVec3::ZERO, 1.0);
        let m = curve_tube(&c, 0.2, 1e-3, 100_000).unwrap();
        assert_eq!(curve_tube(&c, 0.2, 1e-3, 1000), Err(TessellationError::Budget(1000)));
        for (p, n) in m.positions.iter().zip(&m.normals) {
            let on_axis = DVec3::new(p.x, p.y, 0.0).normalize();
            assert!(((*p - on_axis).length() - 0.2).abs() < 1e-12);
            assert!((*p - on_axis).normalize().dot(*n) > 1.0 - 1e-12);
        }
        // A torus: 2π R · 2π ρ, less the polygons' shortfall.
        let exact = 4.0 * std::f64::consts::PI.powi(2) * 0.2;
        assert!((m.area() - exact).abs() / exact < 0.02 && m.volume() > 0.0);
    }
}
