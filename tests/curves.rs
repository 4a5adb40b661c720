//! Curves, patches and sweeps from scene files (issue 19, items 1-3):
//! assets/curves.toml and assets/surfaces.toml load; every closed result
//! (tubes, the NURBS sphere and torus, the spherical product) welds into a
//! closed 2-manifold (no boundary edges: the tessellation has no cracks)
//! with Euler characteristic 2 (0 for the torus); the NURBS sphere's
//! vertices lie at its radius; and bad control nets are refused with the
//! file, line and key.

use std::path::PathBuf;
use umbra::scene::halfedge::HalfEdgeMesh;
use umbra::scene::Scene;
use umbra::settings::file;

fn asset(name: &str) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets").join(name);
    file::load(&path).unwrap_or_else(|e| panic!("{e}")).0
}

/// The closed objects and their Euler characteristics: a tube along an
/// open curve is a sphere (2), along a closed one a torus (0), and each leg
/// of a control polygon is one more sphere.
const CLOSED: [(&str, i64); 6] = [
    ("bezier", 2 + 3 * 2),
    ("b-spline", 2 + 6 * 2),
    ("nurbs circle", 6 * 2),
    ("nurbs sphere", 2),
    ("nurbs torus", 0),
    ("spherical product", 2),
];

#[test]
fn the_assets_load_and_closed_results_have_no_boundary_edges() {
    println!("{:>20} {:>9} {:>6} {:>6} {:>5}", "object", "triangles", "open", "bad", "V-E+F");
    for name in ["curves.toml", "surfaces.toml"] {
        let scene = asset(name);
        for o in scene.objects.iter().filter(|o| o.name != "floor") {
            let mesh = o.world_mesh();
            assert!(mesh.triangle_count() > 0, "{}", o.name);
            let he = HalfEdgeMesh::from_triangles(&mesh.positions, 1e-6);
            println!(
                "{:>20} {:>9} {:>6} {:>6} {:>5}",
                o.name,
                mesh.triangle_count(),
                he.open_edges.len(),
                he.non_manifold_edges.len(),
                he.euler_characteristic()
            );
            if let Some((_, chi)) = CLOSED.iter().find(|(n, _)| *n == o.name) {
                assert!(he.is_closed_manifold(), "{}: {:?}", o.name, &he.open_edges[..he.open_edges.len().min(4)]);
                assert_eq!(he.euler_characteristic(), *chi, "{}", o.name);
            }
            assert!(he.non_manifold_edges.is_empty(), "{}: {:?}", o.name, he.non_manifold_edges);
            for (t, n) in mesh.positions.chunks(3).zip(mesh.normals.chunks(3)) {
                let g = (t[1] - t[0]).cross(t[2] - t[0]);
                assert!(g.dot(n[0] + n[1] + n[2]) > 0.0, "{}: winding against the normals at {t:?}", o.name);
            }
        }
    }
}

#[test]
fn the_sphere_from_a_file_lies_at_its_radius() {
    let text = "[[object]]\nshape = \"patch\"\npatch = { preset = \"sphere\", radius = 0.7, tolerance = 0.001 }\n";
    let (scene, _) = file::parse("sphere.toml", text).unwrap();
    let mesh = scene.objects[0].world_mesh();
    let worst = mesh.positions.iter().map(|p| (p.length() - 0.7).abs()).fold(0.0f32, f32::max);
    let normal =
        mesh.positions.iter().zip(&mesh.normals).map(|(p, n)| 1.0 - p.normalize().dot(*n)).fold(0.0f32, f32::max);
    println!("NURBS sphere r = 0.7 from a file: {} triangles, worst radius error {worst:.1e} (f32), worst normal error {normal:.1e}", mesh.triangle_count());
    assert!(worst < 1e-6 && normal < 1e-5);
}

#[test]
fn bad_nets_are_refused_by_line_and_key() {
    let obj = |table: &str| format!("# a comment\n[[object]]\nname = \"it\"\n{table}\n");
    let curve = |t: &str| obj(&format!("shape = \"curve\"\ncurve = {{ {t} }}"));
    let patch = |t: &str| obj(&format!("shape = \"patch\"\npatch = {{ {t} }}"));
    let sweep = |t: &str| obj(&format!("shape = \"sweep\"\nsweep = {{ {t} }}"));
    let p4 = "points = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1]]";
    let net = "points = [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 1]]]";
    let profile = "profile = { kind = \"bspline\", points = [[0, 0], [1, 0], [1, 1]] }";
    let err = file::parse("bad.toml", &obj("shape = \"curve\"")).map(|_| ()).unwrap_err().to_string();
    assert!(err.starts_with("bad.toml:2: object `it`: curve: shape = \"curve\" needs its table"), "{err}");
    let cases: Vec<(String, &str)> = vec![
        (curve(&format!("kind = \"bspline\", {p4}")), "`it`: curve.tube_radius"),
        (curve(&format!("kind = \"bspline\", {p4}, tube_radius = -1")), "`it`: curve.tube_radius"),
        (curve(&format!("kind = \"bspline\", {p4}, tube_radius = 0.1, tolerance = 0")), "`it`: curve.tolerance: 0 must be a positive"),
        (curve(&format!("kind = \"bspline\", degree = 2, knots = [0, 0, 0, 1, 1, 1], {p4}, tube_radius = 0.1")), "`it`: curve.knots: 6 knots for 4 points of degree 2: give points + degree + 1 = 7"),
        (curve(&format!("kind = \"bspline\", degree = 2, knots = [0, 0, 0, 2, 1, 1, 1], {p4}, tube_radius = 0.1")), "`it`: curve.knots: knots must be finite and non-decreasing"),
        (curve(&format!("kind = \"bspline\", degree = 11, {p4}, tube_radius = 0.1")), "`it`: curve.degree: degree 11 is out of range"),
        (curve(&format!("kind = \"bspline\", degree = 4, {p4}, tube_radius = 0.1")), "`it`: curve.points: 4 control points are too few for degree 4"),
        (curve(&format!("kind = \"nurbs\", weights = [1, 0, 1, 1], {p4}, tube_radius = 0.1")), "`it`: curve.weights: weight 1 is 0: weights must be positive"),
        (curve(&format!("kind = \"nurbs\", weights = [1, 1], {p4}, tube_radius = 0.1")), "`it`: curve.weights: 2 weights for 4 points"),
        (curve(&format!("kind = \"nurbs\", {p4}, tube_radius = 0.1")), "`it`: curve.weights: a NURBS curve needs one weight per point"),
        (curve(&format!("kind = \"bezier\", degree = 2, {p4}, tube_radius = 0.1")), "`it`: curve.degree: a Bézier curve of 4 points has degree 3"),
        (curve("kind = \"bezier\", points = [[0, 0], [1, 1]], tube_radius = 0.1"), "`it`: curve.points: point 0 must be 3 finite numbers"),
        (curve(&format!("kind = \"bezier\", {p4}, tube_radius = 0.1, tolerance = 1e-9")), "`it`: curve.tolerance: the tessellation would make more than"),
        (patch(&format!("kind = \"bspline\", {net}, knots_u = [0, 0, 1], degree = [1, 1]")), "`it`: patch.knots_u: 3 knots for 2 points of degree 1"),
        (patch(&format!("kind = \"bspline\", {net}, knots_v = [0, 0, 1, 0.5], degree = [1, 1]")), "`it`: patch.knots_v: knots must be finite and non-decreasing"),
        (patch(&format!("kind = \"nurbs\", {net}, weights = [[1, 1], [1, -2]]")), "`it`: patch.weights: weight 3 is -2"),
        (patch("kind = \"bezier\", points = [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0]]]"), "`it`: patch.points: row 1 has 1 points, row 0 has 2"),
        (patch("kind = \"bezier\", points = [[[0, 0, 0], [0, 0, 0]], [[0, 0, 0], [0, 0, 0]]]"), "`it`: patch.points: the control net is degenerate"),
        (patch("preset = \"sphere\", radius = 1, tolerance = 1e-9"), "`it`: patch.tolerance: the tessellation would make more than"),
        (patch("preset = \"torus\", major_radius = 0.1, minor_radius = 0.2"), "`it`: patch.minor_radius: must be less than major_radius"),
        (patch(&format!("kind = \"bezier\", preset = \"sphere\", {net}")), "`it`: patch.kind: give exactly one of kind"),
        (patch(&format!("kind = \"bspline\", {net}, degree = [0, 1]")), "`it`: patch.degree: degree 0 is out of range"),
        (sweep("kind = \"revolution\""), "`it`: sweep.profile: kind = \"revolution\" needs profile"),
        (sweep(&format!("kind = \"loft\", {profile}")), "`it`: sweep.profile: kind = \"loft\" takes sections, not profile"),
        (sweep("kind = \"revolution\", profile = { kind = \"bspline\", points = [[-1, 0], [1, 0], [1, 1]] }"), "`it`: sweep.profile: points are [distance from the axis, height]"),
        (sweep("kind = \"revolution\", profile = { kind = \"bspline\", points = [[0, 0], [1, 0]], tube_radius = 1 }"), "`it`: sweep.profile.tube_radius: tube_radius, tolerance and control_polygon belong to shape = \"curve\""),
        (sweep(&format!("kind = \"revolution\", {profile}, tolerance = -1")), "`it`: sweep.tolerance: -1 must be a positive"),
        (sweep("kind = \"loft\", sections = [{ kind = \"bspline\", points = [[0, 0, 0], [1, 0, 0]] }]"), "`it`: sweep.sections: a loft needs at least two"),
        (sweep("kind = \"loft\", sections = [{ kind = \"bspline\", points = [[0, 0, 0], [1, 0, 0]] }, { kind = \"bspline\", points = [[0, 0, 1], [1, 0]] }]"), "`it`: sweep.sections[1].points: point 1 must be 3 finite numbers"),
    ];
    for (text, expect) in &cases {
        let err = match file::parse("bad.toml", text) {
            Ok(_) => panic!("loaded:\n{text}"),
            Err(e) => e.to_string(),
        };
        // The table is on line 5 (the comment is line 1).
        assert!(err.starts_with("bad.toml:5: "), "not named by line: {err}");
        assert!(err.contains(expect), "expected `{expect}` in:\n{err}");
    }
    println!("{} malformed curve, patch and sweep tables refused by line and key", cases.len());
}
