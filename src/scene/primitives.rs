//! Built-in objects: box, sphere, cylinder, cone and torus, centred on the
//! origin with y up, as triangle lists counter-clockwise from outside.
//! Curved surfaces carry analytic (smooth) normals; flat faces and caps
//! carry their face normal. `segments` is the number of divisions around
//! the y axis (and, for the sphere and torus, half or all of that along the
//! other direction).
//!
//! Oracle: the tests weld each into a half-edge mesh and require a closed
//! 2-manifold of the right Euler characteristic (2, or 0 for the torus),
//! winding that agrees with the normals, and points on the analytic surface.

use super::Mesh;
use glam::Vec3;
use std::f32::consts::TAU;

/// Append a triangle whose corners carry their own normals.
fn tri(m: &mut Mesh, p: [Vec3; 3], n: [Vec3; 3]) {
    m.positions.extend_from_slice(&p);
    m.normals.extend_from_slice(&n);
}

/// A quad a b c d (counter-clockwise from outside) as two triangles.
fn quad(m: &mut Mesh, p: [Vec3; 4], n: [Vec3; 4]) {
    tri(m, [p[0], p[1], p[2]], [n[0], n[1], n[2]]);
    tri(m, [p[0], p[2], p[3]], [n[0], n[2], n[3]]);
}

fn ring(angle: f32) -> Vec3 {
    Vec3::new(angle.cos(), 0.0, -angle.sin())
}

/// An axis-aligned box with the given half extents.
pub fn cuboid(half: Vec3) -> Mesh {
    let mut m = Mesh::default();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            // e_{axis+1} x e_{axis+2} = e_axis; swapped on the negative side.
            let (mut e1, mut e2) = (Vec3::ZERO, Vec3::ZERO);
            e1[(axis + 1) % 3] = 1.0;
            e2[(axis + 2) % 3] = 1.0;
            if sign < 0.0 {
                std::mem::swap(&mut e1, &mut e2);
            }
            let (c, u, v) = (n * half, e1 * half, e2 * half);
            quad(&mut m, [c - u - v, c + u - v, c + u + v, c - u + v], [n; 4]);
        }
    }
    m
}

/// A UV sphere: `segments` around, `segments / 2` from pole to pole.
pub fn sphere(radius: f32, segments: u32) -> Mesh {
    let around = segments.max(3);
    let rings = (segments / 2).max(2);
    let point = |i: u32, j: u32| {
        let theta = std::f32::consts::PI * j as f32 / rings as f32; // from the north pole
        let dir = ring(TAU * i as f32 / around as f32) * theta.sin() + Vec3::Y * theta.cos();
        (dir * radius, dir)
    };
    let mut m = Mesh::default();
    for j in 0..rings {
        for i in 0..around {
            let (a, b, c, d) = (point(i, j), point(i, j + 1), point(i + 1, j + 1), point(i + 1, j));
            if j != 0 {
                tri(&mut m, [a.0, b.0, d.0], [a.1, b.1, d.1]);
            }
            if j != rings - 1 {
                tri(&mut m, [b.0, c.0, d.0], [b.1, c.1, d.1]);
            }
        }
    }
    m
}

/// A disc cap at height `y`, facing up (`up`) or down.
fn cap(m: &mut Mesh, y: f32, radius: f32, around: u32, up: bool) {
    let n = if up { Vec3::Y } else { Vec3::NEG_Y };
    let centre = Vec3::Y * y;
    for i in 0..around {
        let a = centre + ring(TAU * i as f32 / around as f32) * radius;
        let b = centre + ring(TAU * (i + 1) as f32 / around as f32) * radius;
        let p = if up { [centre, a, b] } else { [centre, b, a] };
        tri(m, p, [n; 3]);
    }
}

/// A capped cylinder of the given radius and height.
pub fn cylinder(radius: f32, height: f32, segments: u32) -> Mesh {
    let around = segments.max(3);
    let h = height / 2.0;
    let mut m = Mesh::default();
    for i in 0..around {
        let (ra, rb) = (ring(TAU * i as f32 / around as f32), ring(TAU * (i + 1) as f32 / around as f32));
        let y = Vec3::Y * h;
        quad(&mut m, [ra * radius - y, rb * radius - y, rb * radius + y, ra * radius + y], [ra, rb, rb, ra]);
    }
    cap(&mut m, h, radius, around, true);
    cap(&mut m, -h, radius, around, false);
    m
}

/// A cone with its base (capped) at -height/2 and its apex at +height/2.
/// The apex is one vertex per segment, each with the normal of its side.
pub fn cone(radius: f32, height: f32, segments: u32) -> Mesh {
    let around = segments.max(3);
    let h = height / 2.0;
    let apex = Vec3::Y * h;
    // The side's normal tilts up by atan(radius / height).
    let side = |dir: Vec3| (dir * height + Vec3::Y * radius).normalize();
    let mut m = Mesh::default();
    for i in 0..around {
        let (ta, tb) = (TAU * i as f32 / around as f32, TAU * (i + 1) as f32 / around as f32);
        let (ra, rb) = (ring(ta), ring(tb));
        let mid = side(ring((ta + tb) / 2.0));
        tri(&mut m, [ra * radius - apex, rb * radius - apex, apex], [side(ra), side(rb), mid]);
    }
    cap(&mut m, -h, radius, around, false);
    m
}

/// A torus about the y axis: `major` from the axis to the tube's centre,
/// `minor` the tube's radius; `segments` around both circles.
pub fn torus(major: f32, minor: f32, segments: u32) -> Mesh {
    let n = segments.max(3);
    let point = |i: u32, j: u32| {
        let r = ring(TAU * i as f32 / n as f32);
        let phi = TAU * j as f32 / n as f32;
        let normal = r * phi.cos() + Vec3::Y * phi.sin();
        (r * major + normal * minor, normal)
    };
    let mut m = Mesh::default();
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (point(i, j), point(i + 1, j), point(i + 1, j + 1), point(i, j + 1));
            quad(&mut m, [a.0, b.0, c.0, d.0], [a.1, b.1, c.1, d.1]);
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::halfedge::HalfEdgeMesh;

    fn check_closed(name: &str, m: &Mesh, euler: i64) {
        let he = HalfEdgeMesh::from_triangles(&m.positions, 1e-5);
        assert!(he.is_closed_manifold(), "{name}: open {:?} non-manifold {:?}", he.open_edges, he.non_manifold_edges);
        assert_eq!(he.euler_characteristic(), euler, "{name}");
        assert_eq!(he.degenerate_triangles, 0, "{name}");
        for (t, n) in m.positions.chunks(3).zip(m.normals.chunks(3)) {
            let g = (t[1] - t[0]).cross(t[2] - t[0]);
            assert!(g.dot(n[0] + n[1] + n[2]) > 0.0, "{name}: a triangle winds against its normals");
            assert!(n.iter().all(|v| (v.length() - 1.0).abs() < 1e-5), "{name}: normals are unit");
        }
    }

    #[test]
    fn every_primitive_is_a_closed_2_manifold_wound_with_its_normals() {
        check_closed("box", &cuboid(Vec3::new(1.0, 0.5, 2.0)), 2);
        check_closed("sphere", &sphere(1.0, 16), 2);
        check_closed("cylinder", &cylinder(0.5, 2.0, 12), 2);
        check_closed("cone", &cone(0.5, 1.0, 12), 2);
        check_closed("torus", &torus(1.0, 0.25, 12), 0);
    }

    #[test]
    fn points_lie_on_the_analytic_surfaces() {
        assert!(sphere(2.0, 12).positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
        for p in torus(1.0, 0.25, 10).positions {
            let tube = Vec3::new(p.x, 0.0, p.z).normalize() * 1.0;
            assert!(((p - tube).length() - 0.25).abs() < 1e-5);
        }
        let b = cuboid(Vec3::new(1.0, 0.5, 2.0));
        assert!(b.positions.iter().all(|p| (p.x.abs() - 1.0).abs() < 1e-6
            || (p.y.abs() - 0.5).abs() < 1e-6
            || (p.z.abs() - 2.0).abs() < 1e-6));
        assert_eq!(b.triangle_count(), 12);
    }
}
