//! The Utah teapot from Newell's 32 bicubic Bézier patches
//! (`assets/teapot.bpt`, public domain), tessellated to a requested density
//! by de Casteljau evaluation (lecture sections 22, 26). Normals are the
//! normalised cross product of the partial derivatives, never averaged from
//! triangles; where a patch edge collapses to a point (the lid's knob, the
//! bottom's centre) the partials are taken a small step inside the patch.
//!
//! The data is z-up; the mesh is y-up (x, z, -y) in the data's units
//! (the body is 3 units tall with the lid), scaled by `scale`.
//!
//! Oracle: the tests check de Casteljau against Horner at sampled (u, v)
//! on every patch, the winding against the normals, and the size.

use super::Mesh;
use crate::geom::bezier::{de_casteljau, patch_partials, patch_point, Net};
use glam::{DVec3, Vec2, Vec3};

const DATA: &str = include_str!("../../assets/teapot.bpt");

/// The 32 control nets, in the data's z-up frame.
pub fn patches() -> Vec<Net> {
    let mut lines = DATA.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#'));
    let mut next = || lines.next().expect("assets/teapot.bpt is complete");
    let count: usize = next().parse().expect("patch count");
    let indices: Vec<Vec<usize>> = (0..count)
        .map(|_| next().split(',').map(|i| i.trim().parse::<usize>().expect("index") - 1).collect())
        .collect();
    let points: usize = next().parse().expect("point count");
    let verts: Vec<DVec3> = (0..points)
        .map(|_| {
            let c: Vec<f64> = next().split(',').map(|x| x.trim().parse().expect("coordinate")).collect();
            DVec3::new(c[0], c[1], c[2])
        })
        .collect();
    indices
        .iter()
        .map(|ix| {
            let mut net = [[DVec3::ZERO; 4]; 4];
            for (k, &i) in ix.iter().enumerate() {
                net[k / 4][k % 4] = verts[i];
            }
            net
        })
        .collect()
}

/// The data's z-up frame to the mesh's y-up one.
pub fn y_up(p: DVec3) -> DVec3 {
    DVec3::new(p.x, p.z, -p.y)
}

/// The 32 control nets in the mesh's y-up frame (`teapot`'s at scale 1):
/// a rotation of the data's, so the surface is the same Bézier surface
/// and p_u × p_v still points inwards.
pub fn mesh_patches() -> Vec<Net> {
    patches().iter().map(|net| net.map(|row| row.map(y_up))).collect()
}

/// The outward unit normal at (u, v): p_v × p_u (the data's nets are
/// ordered so that p_u × p_v points inwards).
pub fn normal(net: &Net, u: f64, v: f64) -> DVec3 {
    let (pu, pv) = patch_partials(net, u, v);
    let n = pv.cross(pu);
    if n.length() > 1e-9 {
        return n.normalize();
    }
    // A collapsed edge: step towards the patch's centre.
    let step = |x: f64| x + (0.5 - x) * 1e-3;
    let (pu, pv) = patch_partials(net, step(u), step(v));
    pv.cross(pu).normalize()
}

/// The teapot with `density` x `density` quads per patch, two triangles
/// each, counter-clockwise from outside; TEXCOORD_0 is each patch's own
/// (u, v) in [0, 1]² (bump mapping's domain, `scene/bump.rs`).
pub fn teapot(density: u32, scale: f32) -> Mesh {
    tessellate(&mesh_patches(), density, scale)
}

/// `nets` (whose p_u × p_v points inwards, as the teapot's) with `density`
/// x `density` quads per patch, positions times `scale`, two triangles
/// each, counter-clockwise around the outward normal p_v × p_u; the
/// slivers of collapsed patch edges left out.
pub fn tessellate(nets: &[Net], density: u32, scale: f32) -> Mesh {
    let n = density.max(1) as usize;
    let mut mesh = Mesh::default();
    for net in nets {
        let grid: Vec<Vec<(Vec3, Vec3, Vec2)>> = (0..=n)
            .map(|i| {
                (0..=n)
                    .map(|j| {
                        let (u, v) = (i as f64 / n as f64, j as f64 / n as f64);
                        let p = patch_point(net, u, v, de_casteljau) * scale as f64;
                        (p.as_vec3(), normal(net, u, v).as_vec3(), Vec2::new(u as f32, v as f32))
                    })
                    .collect()
            })
            .collect();
        for i in 0..n {
            for j in 0..n {
                let (a, b, c, d) = (grid[i][j], grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]);
                for tri in [[a, d, c], [a, c, b]] {
                    // Skip the slivers of collapsed patch edges.
                    let area = (tri[1].0 - tri[0].0).cross(tri[2].0 - tri[0].0).length();
                    if area > 1e-12 {
                        mesh.positions.extend(tri.iter().map(|v| v.0));
                        mesh.normals.extend(tri.iter().map(|v| v.1));
                        mesh.uvs.extend(tri.iter().map(|v| v.2));
                    }
                }
            }
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::bezier::horner;

    #[test]
    fn there_are_32_patches_of_the_published_size() {
        let p = patches();
        assert_eq!(p.len(), 32);
        let all = p.iter().flatten().flatten();
        let (lo, hi) = all.fold((DVec3::MAX, DVec3::MIN), |(lo, hi), q| (lo.min(*q), hi.max(*q)));
        assert_eq!((lo.z, hi.z), (0.0, 3.15), "from the bottom to the knob");
        assert_eq!((lo.x, hi.x), (-3.0, 3.525), "from the handle to the spout");
    }

    #[test]
    fn de_casteljau_and_horner_agree_to_1e_6_on_every_patch() {
        let mut worst = 0.0f64;
        for net in patches() {
            for a in 0..=8 {
                for b in 0..=8 {
                    let (u, v) = (a as f64 / 8.0, b as f64 / 8.0);
                    let d = patch_point(&net, u, v, de_casteljau) - patch_point(&net, u, v, horner);
                    worst = worst.max(d.length());
                }
            }
        }
        assert!(worst < 1e-6, "worst difference {worst}");
    }

    #[test]
    fn triangles_wind_counter_clockwise_around_their_outward_normals() {
        let mesh = teapot(6, 1.0);
        assert!(mesh.triangle_count() > 32 * 6 * 6 * 2 - 200);
        let mut disagree = 0;
        for (t, n) in mesh.positions.chunks(3).zip(mesh.normals.chunks(3)) {
            let g = (t[1] - t[0]).cross(t[2] - t[0]);
            let avg = n[0] + n[1] + n[2];
            if g.dot(avg) <= 0.0 {
                disagree += 1;
            }
            assert!(n.iter().all(|v| (v.length() - 1.0).abs() < 1e-4), "normals are unit");
        }
        assert_eq!(disagree, 0);
        // Outward: on the body's patches (5 to 12 in the data) the normal
        // points away from the axis.
        for net in &patches()[4..12] {
            let p = patch_point(net, 0.5, 0.5, de_casteljau);
            let n = normal(net, 0.5, 0.5);
            assert!(DVec3::new(p.x, p.y, 0.0).dot(n) > 0.0);
        }
    }
}
