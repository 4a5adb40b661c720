//! `subdivide = { scheme, levels, crease_angle_deg }` on an `[[object]]` or
//! a `[[gltf]]` (lecture section 28, `geom::subdivision`): the mesh is
//! welded by position (to 1e-5 of its size; attributes other than positions
//! are dropped), coplanar triangle pairs sharing their longest edge become
//! quads, and the result is subdivided and triangulated, with normals
//! averaged over the faces at each vertex (`attributes::crease_normals`,
//! sharp across the creases when `crease_angle_deg` is given).
//!
//! The triangle count is predicted from the mesh's counts before anything
//! is built and charged to the file's budget. Levels: 0..=MAX_LEVELS.
//!
//! Oracle: the tests below (a cube from a scene file stays a closed
//! 2-manifold of Euler characteristic 2 in `HalfEdgeMesh`; each refusal
//! names its line and key) and `geom::subdivision`'s.

use super::{SceneFileError, Source};
use crate::geom::subdivision::{predicted_triangles, subdivide, PolyMesh, Scheme};
use crate::scene::{attributes::crease_normals, halfedge::HalfEdgeMesh, Mesh};
use glam::{DVec3, Vec3};
use serde::Deserialize;
use toml::Spanned;

/// The most levels a file may ask for (each multiplies the faces by about 4).
pub const MAX_LEVELS: u32 = 6;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SubdivideSpec {
    /// `catmull-clark` or `doo-sabin`.
    scheme: String,
    levels: u32,
    /// Catmull–Clark only: edges whose faces' normals differ by more are sharp.
    crease_angle_deg: Option<f64>,
}

/// `mesh` subdivided as `spec` says, its triangles charged to `budget`.
pub(super) fn apply(
    src: &Source,
    label: &str,
    spec: &Spanned<SubdivideSpec>,
    mesh: &Mesh,
    budget: &mut usize,
) -> Result<Mesh, SceneFileError> {
    let s = spec.get_ref();
    let err = |key: &str, message: String| src.error(spec, format!("{label}: subdivide.{key}"), message);
    if let Some(a) = s.crease_angle_deg {
        if !(a.is_finite() && 0.0 < a && a < 180.0) {
            return Err(err("crease_angle_deg", format!("{a} must lie strictly between 0 and 180 degrees")));
        }
    }
    let scheme = match s.scheme.as_str() {
        "catmull-clark" => Scheme::CatmullClark { crease_angle: s.crease_angle_deg.map(f64::to_radians) },
        "doo-sabin" if s.crease_angle_deg.is_some() => {
            return Err(err(
                "crease_angle_deg",
                "Doo–Sabin has no creases here: remove it, or use catmull-clark".into(),
            ))
        }
        "doo-sabin" => Scheme::DooSabin,
        other => return Err(err("scheme", format!("`{other}` is not one of: catmull-clark, doo-sabin"))),
    };
    if s.levels > MAX_LEVELS {
        return Err(err("levels", format!("{} is out of range 0..={MAX_LEVELS}", s.levels)));
    }
    let refuse = |e: crate::geom::subdivision::SubdivisionError| {
        src.error(spec, format!("{label}: subdivide"), format!("cannot subdivide its mesh: {e}"))
    };
    let poly = welded(mesh).map_err(refuse)?;
    let triangles = predicted_triangles(&poly, scheme, s.levels).map_err(refuse)?;
    if triangles > *budget as u64 {
        return Err(err(
            "levels",
            format!(
                "{} levels would make {triangles} triangles, more than the {budget} left of the file's {} (lower levels)",
                s.levels,
                super::objects::TRIANGLE_BUDGET
            ),
        ));
    }
    *budget -= triangles as usize;
    let out = subdivide(&poly, scheme, s.levels).map_err(refuse)?;
    let positions: Vec<Vec3> =
        out.triangles().iter().flatten().map(|&v| out.positions()[v as usize].as_vec3()).collect();
    let normals = crease_normals(&positions, s.crease_angle_deg.map_or(180.0, |a| a as f32));
    Ok(Mesh { positions, normals, ..Mesh::default() })
}

/// The triangle list welded to 1e-5 of its largest extent, as a polygon
/// mesh with coplanar pairs merged.
fn welded(mesh: &Mesh) -> Result<PolyMesh, crate::geom::subdivision::SubdivisionError> {
    let (lo, hi) =
        mesh.positions.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let tolerance = ((hi - lo).max_element() * 1e-5).max(f32::MIN_POSITIVE);
    let h = HalfEdgeMesh::from_triangles(&mesh.positions, tolerance);
    let positions: Vec<DVec3> = h.positions.iter().map(|p| p.as_dvec3()).collect();
    let triangles: Vec<[u32; 3]> =
        h.half_edges.chunks_exact(3).map(|t| [t[0].origin, t[1].origin, t[2].origin]).collect();
    PolyMesh::from_triangles(positions, &triangles)
}

#[cfg(test)]
mod tests {
    use crate::scene::halfedge::HalfEdgeMesh;

    fn cube(options: &str) -> String {
        format!("[[object]]\nshape = \"box\"\nsize = [2, 2, 2]\nsubdivide = {{ {options} }}\n")
    }

    #[test]
    fn a_subdivided_box_is_a_closed_two_manifold_at_every_level() {
        for scheme in ["catmull-clark", "doo-sabin"] {
            for levels in 0..=3 {
                let (scene, _) =
                    super::super::parse("s.toml", &cube(&format!("scheme = \"{scheme}\", levels = {levels}"))).unwrap();
                let mesh = &scene.objects[0].mesh;
                let h = HalfEdgeMesh::from_triangles(&mesh.positions, 1e-6);
                println!(
                    "{scheme} level {levels}: {} triangles, V - E + F = {}",
                    mesh.triangle_count(),
                    h.euler_characteristic()
                );
                assert!(h.is_closed_manifold(), "{scheme} {levels}");
                assert_eq!(h.euler_characteristic(), 2);
                assert_eq!(mesh.normals.len(), mesh.positions.len());
                // The box's six faces were merged into quads: 6·4^levels quads for Catmull–Clark.
                if scheme == "catmull-clark" && levels > 0 {
                    assert_eq!(mesh.triangle_count(), 12 * 4usize.pow(levels));
                }
            }
        }
    }

    #[test]
    fn bad_subdivisions_are_refused_by_line_and_key() {
        for (options, key, says) in [
            ("scheme = \"loop\", levels = 1", "subdivide.scheme", "not one of"),
            ("scheme = \"doo-sabin\", levels = 9", "subdivide.levels", "out of range"),
            ("scheme = \"doo-sabin\", levels = 1, crease_angle_deg = 30", "subdivide.crease_angle_deg", "no creases"),
            ("scheme = \"catmull-clark\", levels = 1, crease_angle_deg = 0", "subdivide.crease_angle_deg", "between"),
        ] {
            let e = super::super::parse("s.toml", &cube(options)).unwrap_err().to_string();
            assert!(e.starts_with("s.toml:4: object `object 1`: ") && e.contains(key) && e.contains(says), "{e}");
        }
        // Over the budget: six levels of a 64-segment sphere (25 million triangles).
        let text =
            "[[object]]\nshape = \"sphere\"\nsegments = 64\nsubdivide = { scheme = \"catmull-clark\", levels = 6 }\n";
        let e = super::super::parse("s.toml", text).unwrap_err().to_string();
        assert!(e.contains("subdivide.levels") && e.contains("triangles"), "{e}");
    }
}
