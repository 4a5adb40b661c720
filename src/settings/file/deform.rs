//! `deform = { kind, lattice, origin, ..., moves, show_lattice }` on an
//! `[[object]]` or a `[[gltf]]` (lecture sections 69, 70 and 3,
//! `geom::ffd`, `geom::effd`): a lattice of degrees `lattice = [l, m, n]`,
//! its control points moved by `moves = [{ index = [i, j, k], by = [dx,
//! dy, dz] }, ...]`, deforms the mesh in its local space: positions by the
//! map, normals by the inverse transpose of its Jacobian, tangents by the
//! Jacobian. `kind = "ffd"`: Sederberg–Parry over the box from `origin`
//! with edges `size` (axis-aligned) or `axes` (three edge vectors).
//! `kind = "effd-sector"`: Coquillart's EFFD on a cylindrical sector about
//! the vertical axis through `origin` (`inner_radius`, `outer_radius`,
//! `height`, `angle_deg` centred on +x); points outside it stay. A
//! deformation that folds the mesh (Jacobian determinant ≤ 0 at a vertex)
//! is refused. `show_lattice = true` adds the moved lattice as thin boxes
//! along its lines, with a small cube at each control point (an object of
//! its own, dark, casting no shadows).
//!
//! Oracle: the tests below (the identity lattice leaves a mesh as it was;
//! each refusal names its line and key) and `geom::ffd`'s.

use super::{SceneFileError, Source};
use crate::geom::effd::Effd;
use crate::geom::ffd::{deformed_normal, BezierVolume, Ffd, FfdError};
use crate::scene::Mesh;
use glam::{DMat3, DVec3, Vec3};
use serde::Deserialize;
use toml::Spanned;

/// The highest degree a lattice may have along an axis.
pub const MAX_DEGREE: usize = 12;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DeformSpec {
    /// `ffd` or `effd-sector`.
    kind: String,
    lattice: [usize; 3],
    origin: [f64; 3],
    /// FFD: the box.
    size: Option<[f64; 3]>,
    axes: Option<[[f64; 3]; 3]>,
    /// EFFD sector: the radii, the height along y and the angle about it.
    inner_radius: Option<f64>,
    outer_radius: Option<f64>,
    height: Option<f64>,
    angle_deg: Option<f64>,
    #[serde(default)]
    moves: Vec<Spanned<MoveSpec>>,
    #[serde(default)]
    show_lattice: bool,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MoveSpec {
    index: [usize; 3],
    by: [f64; 3],
}

/// `mesh` deformed as `spec` says, and the lattice drawn when asked (its
/// triangles charged to `budget`).
pub(super) fn apply(
    src: &Source,
    label: &str,
    spec: &Spanned<DeformSpec>,
    mesh: &Mesh,
    budget: &mut usize,
) -> Result<(Mesh, Option<Mesh>), SceneFileError> {
    let s = spec.get_ref();
    let err = |key: &str, message: String| src.error(spec, format!("{label}: deform.{key}"), message);
    if s.lattice.iter().any(|&d| !(1..=MAX_DEGREE).contains(&d)) {
        return Err(err("lattice", format!("{:?}: each degree must lie in 1..={MAX_DEGREE}", s.lattice)));
    }
    let origin = DVec3::from_array(s.origin);
    let sector = [s.inner_radius, s.outer_radius, s.height, s.angle_deg];
    let mut lattice = match s.kind.as_str() {
        "ffd" => {
            if sector.iter().any(Option::is_some) {
                return Err(err(
                    "kind",
                    "inner_radius, outer_radius, height and angle_deg belong to effd-sector".into(),
                ));
            }
            let axes = match (s.size, s.axes) {
                (Some(size), None) => [DVec3::X * size[0], DVec3::Y * size[1], DVec3::Z * size[2]],
                (None, Some(a)) => a.map(DVec3::from_array),
                _ => {
                    return Err(err(
                        "size",
                        "give exactly one of size (an axis-aligned box) and axes (three edge vectors)".into(),
                    ))
                }
            };
            Lattice::Box(
                Ffd::new(origin, axes, s.lattice)
                    .map_err(|e| err(if s.size.is_some() { "size" } else { "axes" }, e.to_string()))?,
            )
        }
        "effd-sector" => {
            let [Some(inner), Some(outer), Some(height), Some(angle)] = sector else {
                return Err(err("kind", "effd-sector needs inner_radius, outer_radius, height and angle_deg".into()));
            };
            if s.size.is_some() || s.axes.is_some() {
                return Err(err(
                    "size",
                    "size and axes belong to ffd; effd-sector takes radii, height and angle_deg".into(),
                ));
            }
            let e = Effd::sector(origin, [inner, outer], height, angle.to_radians(), s.lattice).map_err(|_| {
                err(
                    "kind",
                    "effd-sector needs 0 < inner_radius < outer_radius, height > 0 and 0 < angle_deg < 360".into(),
                )
            })?;
            Lattice::Sector(e)
        }
        other => return Err(err("kind", format!("`{other}` is not one of: ffd, effd-sector"))),
    };
    for m in &s.moves {
        let mv = m.get_ref();
        lattice
            .displace(mv.index, DVec3::from_array(mv.by))
            .map_err(|e| src.error(m, format!("{label}: deform.moves"), e.to_string()))?;
    }
    let mut out = Mesh { positions: Vec::with_capacity(mesh.positions.len()), normals: Vec::new(), ..mesh.clone() };
    out.normals.clear();
    out.tangents.clear();
    for (i, p) in mesh.positions.iter().enumerate() {
        let (q, j) = lattice.apply_with_jacobian(p.as_dvec3());
        let folded = || {
            err(
                "moves",
                format!("the deformation folds the mesh near {p} (its Jacobian's determinant is not positive there): move the control points less far"),
            )
        };
        if !(j.determinant() > 0.0 && q.is_finite() && q.as_vec3().is_finite()) {
            return Err(folded());
        }
        out.positions.push(q.as_vec3());
        if let Some(n) = mesh.normals.get(i) {
            out.normals.push(deformed_normal(j, n.as_dvec3()).ok_or_else(folded)?.as_vec3());
        }
        if let Some(t) = mesh.tangents.get(i) {
            out.tangents.push((j * t.truncate().as_dvec3()).normalize_or_zero().as_vec3().extend(t.w));
        }
    }
    let lattice = s.show_lattice.then(|| lattice_mesh(lattice.volume()));
    let extra = lattice.as_ref().map_or(0, Mesh::triangle_count);
    if extra > *budget {
        return Err(err("show_lattice", "the lattice's boxes would go over the file's triangle budget".into()));
    }
    *budget -= extra;
    Ok((out, lattice))
}

/// A box lattice or a sector's.
enum Lattice {
    Box(Ffd),
    Sector(Effd),
}

impl Lattice {
    fn volume(&self) -> &BezierVolume {
        match self {
            Lattice::Box(f) => f.volume(),
            Lattice::Sector(e) => e.volume(),
        }
    }

    fn displace(&mut self, ijk: [usize; 3], by: DVec3) -> Result<(), FfdError> {
        match self {
            Lattice::Box(f) => f.displace(ijk, by),
            Lattice::Sector(e) => e.displace(ijk, by),
        }
    }

    /// The deformed point and the Jacobian; a point outside a sector stays.
    fn apply_with_jacobian(&self, p: DVec3) -> (DVec3, DMat3) {
        match self {
            Lattice::Box(f) => f.apply_with_jacobian(p),
            Lattice::Sector(e) => e.apply_with_jacobian(p).unwrap_or((p, DMat3::IDENTITY)),
        }
    }
}

/// The lattice as thin boxes along its lines (stopping short of the
/// control points) and a cube at each control point, each a closed box.
fn lattice_mesh(volume: &BezierVolume) -> Mesh {
    let (lo, hi) =
        volume.points().iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
    let w = (hi - lo).length() * 0.003;
    let mut m = Mesh::default();
    for (a, b) in volume.lattice_edges() {
        let d = (b - a).normalize_or_zero();
        if (b - a).length() > 6.0 * w {
            push_box(&mut m, a + d * 2.5 * w, b - d * 2.5 * w, w);
        }
    }
    for p in volume.points() {
        push_box(&mut m, *p - DVec3::X * 2.0 * w, *p + DVec3::X * 2.0 * w, 2.0 * w);
    }
    m
}

/// A box from `a` to `b`, `half` wide either side of the segment.
fn push_box(m: &mut Mesh, a: DVec3, b: DVec3, half: f64) {
    let d = (b - a).normalize_or_zero();
    let u = d.any_orthonormal_vector() * half;
    let v = d.cross(u);
    let corner = |end: DVec3, su: f64, sv: f64| (end + u * su + v * sv).as_vec3();
    let centre = ((a + b) / 2.0).as_vec3();
    let mut quad = |q: [Vec3; 4]| {
        let mid = (q[0] + q[2]) / 2.0;
        m.push_quad(q, mid + (mid - centre));
    };
    for (su, sv, tu, tv) in
        [(1.0, 1.0, -1.0, 1.0), (-1.0, 1.0, -1.0, -1.0), (-1.0, -1.0, 1.0, -1.0), (1.0, -1.0, 1.0, 1.0)]
    {
        quad([corner(a, su, sv), corner(b, su, sv), corner(b, tu, tv), corner(a, tu, tv)]);
    }
    for end in [a, b] {
        quad([corner(end, 1.0, 1.0), corner(end, -1.0, 1.0), corner(end, -1.0, -1.0), corner(end, 1.0, -1.0)]);
    }
}

#[cfg(test)]
mod tests {
    use crate::scene::halfedge::HalfEdgeMesh;

    fn deformed_box(deform: &str) -> String {
        format!("[[object]]\nshape = \"box\"\nsize = [1, 1, 1]\ndeform = {{ {deform} }}\n")
    }

    #[test]
    fn an_undisplaced_lattice_leaves_the_mesh_and_a_moved_one_bends_it() {
        let (plain, _) = super::super::parse("d.toml", "[[object]]\nshape = \"box\"\n").unwrap();
        let box_ = "kind = \"ffd\", lattice = [2, 3, 1], origin = [-0.5, -0.5, -0.5], size = [1, 1, 1]";
        let (same, _) = super::super::parse("d.toml", &deformed_box(box_)).unwrap();
        let (a, b) = (&plain.objects[0].mesh, &same.objects[0].mesh);
        let worst = a.positions.iter().zip(&b.positions).map(|(p, q)| (*p - *q).length()).fold(0.0, f32::max);
        let turn = a.normals.iter().zip(&b.normals).map(|(p, q)| (*p - *q).length()).fold(0.0, f32::max);
        println!("identity lattice on the box: max position change {worst:.1e}, max normal change {turn:.1e}");
        assert!(worst < 1e-6 && turn < 1e-6);
        let moved = format!("{box_}, moves = [{{ index = [2, 3, 1], by = [0.3, 0.2, 0] }}], show_lattice = true");
        let (bent, _) = super::super::parse("d.toml", &deformed_box(&moved)).unwrap();
        assert_eq!(bent.objects.len(), 2, "the object and its lattice");
        let lattice = &bent.objects[1].mesh;
        // 3·4·2 control points and 2·4·2 + 3·3·2 + 3·4·1 lattice lines, one box each.
        assert_eq!(lattice.triangle_count(), 12 * (24 + 16 + 18 + 12));
        assert!(HalfEdgeMesh::from_triangles(&bent.objects[0].mesh.positions, 1e-6).is_closed_manifold());
        let top = bent.objects[0].mesh.positions.iter().filter(|p| p.y > 0.49).map(|p| p.x).fold(f32::MIN, f32::max);
        assert!(top > 0.55, "the top moved right: {top}");
        // An undisplaced sector around part of the box leaves it too.
        let sector = "kind = \"effd-sector\", lattice = [2, 1, 3], origin = [0, -1, 0], inner_radius = 0.2, outer_radius = 1, height = 2, angle_deg = 90";
        let (same, _) = super::super::parse("d.toml", &deformed_box(sector)).unwrap();
        let worst = a
            .positions
            .iter()
            .zip(&same.objects[0].mesh.positions)
            .map(|(p, q)| (*p - *q).length())
            .fold(0.0, f32::max);
        assert!(worst < 1e-6, "{worst}");
        // Lifting an inner control point moves the vertices inside it (a
        // box subdivided with sharp edges, so its faces have inner vertices).
        let creased = "[[object]]\nshape = \"box\"\nsubdivide = { scheme = \"catmull-clark\", levels = 2, crease_angle_deg = 60 }\n";
        let (flat, _) = super::super::parse("d.toml", creased).unwrap();
        let lifted = format!("{creased}deform = {{ {sector}, moves = [{{ index = [1, 1, 1], by = [0, 0.3, 0] }}] }}\n");
        let (bent, _) = super::super::parse("d.toml", &lifted).unwrap();
        let pairs = || flat.objects[0].mesh.positions.iter().zip(&bent.objects[0].mesh.positions);
        let moved = pairs().filter(|(p, q)| (**p - **q).length() > 1e-3).count();
        let outside = pairs().filter(|(p, _)| p.x < 0.0).all(|(p, q)| p == q);
        assert!(moved > 0 && outside, "{moved} moved; the half x < 0 is outside the sector and stays");
    }

    #[test]
    fn bad_deformations_are_refused_by_line_and_key() {
        let ok = "lattice = [1, 1, 1], origin = [-1, -1, -1]";
        for (options, key, says) in [
            (format!("kind = \"twist\", {ok}, size = [2, 2, 2]"), "deform.kind", "not one of"),
            (
                format!("kind = \"effd-sector\", {ok}, inner_radius = 1, height = 1, angle_deg = 90"),
                "deform.kind",
                "needs",
            ),
            (
                format!(
                    "kind = \"effd-sector\", {ok}, inner_radius = 1, outer_radius = 0.5, height = 1, angle_deg = 90"
                ),
                "deform.kind",
                "0 < inner_radius",
            ),
            (format!("kind = \"ffd\", {ok}"), "deform.size", "exactly one"),
            (format!("kind = \"ffd\", {ok}, size = [2, 0, 2]"), "deform.size", "degenerate"),
            (
                "kind = \"ffd\", lattice = [1, 0, 1], origin = [0, 0, 0], size = [1, 1, 1]".into(),
                "deform.lattice",
                "1..=12",
            ),
            (
                format!("kind = \"ffd\", {ok}, size = [2, 2, 2], moves = [{{ index = [2, 0, 0], by = [0, 0, 0] }}]"),
                "deform.moves",
                "out of range",
            ),
            (
                format!("kind = \"ffd\", {ok}, size = [2, 2, 2], moves = [{{ index = [1, 1, 1], by = [-9, -9, -9] }}]"),
                "deform.moves",
                "folds",
            ),
        ] {
            let e = super::super::parse("d.toml", &deformed_box(&options)).unwrap_err().to_string();
            assert!(e.starts_with("d.toml:4: object `object 1`: ") && e.contains(key) && e.contains(says), "{e}");
        }
    }
}
