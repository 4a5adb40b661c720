//! Oracles for Catmull–Clark and Doo–Sabin (see the module docs).

use super::topology::Topology;
use super::*;

/// The cube [-1, 1]³ as six quads, counter-clockwise from outside.
fn cube() -> PolyMesh {
    let positions = (0..8)
        .map(|i| {
            DVec3::new(
                if i & 1 == 0 { -1.0 } else { 1.0 },
                if i & 2 == 0 { -1.0 } else { 1.0 },
                if i & 4 == 0 { -1.0 } else { 1.0 },
            )
        })
        .collect();
    let faces = vec![
        vec![0, 2, 3, 1],
        vec![4, 5, 7, 6],
        vec![0, 1, 5, 4],
        vec![2, 6, 7, 3],
        vec![0, 4, 6, 2],
        vec![1, 3, 7, 5],
    ];
    PolyMesh::new(positions, faces).unwrap()
}

/// An n x n grid of unit quads in z = 0, centred on the origin.
fn grid(n: u32) -> PolyMesh {
    let h = n as f64 / 2.0;
    let positions = (0..=n).flat_map(|j| (0..=n).map(move |i| DVec3::new(i as f64 - h, j as f64 - h, 0.0))).collect();
    let at = |i: u32, j: u32| j * (n + 1) + i;
    let faces = (0..n)
        .flat_map(|j| (0..n).map(move |i| vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]))
        .collect();
    PolyMesh::new(positions, faces).unwrap()
}

fn euler(m: &PolyMesh) -> i64 {
    let t = Topology::new(m).unwrap();
    m.positions().len() as i64 - t.edge_count as i64 + m.faces().len() as i64
}

fn boundary_half_edges(m: &PolyMesh) -> Vec<u32> {
    let t = Topology::new(m).unwrap();
    (0..t.half_edge_count() as u32).filter(|&h| t.is_boundary(h)).collect()
}

/// The triangulation as a mesh of its own, checked as a closed 2-manifold
/// of genus 0 by its own topology (every half-edge twinned).
fn assert_closed_sphere(m: &PolyMesh, what: &str) {
    let tri = PolyMesh::new(m.positions().to_vec(), m.triangles().iter().map(|t| t.to_vec()).collect()).unwrap();
    assert!(boundary_half_edges(&tri).is_empty(), "{what}: the triangulation has boundary edges");
    assert_eq!(euler(&tri), 2, "{what}: triangulated");
    assert_eq!(euler(m), 2, "{what}");
}

/// Catmull–Clark's limit-position mask for every vertex of a closed quad
/// mesh (Halstead, Kass and DeRose 1993): (n² v + 4 Σ eⱼ + Σ fⱼ) / (n (n + 5)),
/// eⱼ the edge neighbours and fⱼ the opposite corners of its quads.
fn limits(m: &PolyMesh) -> Vec<DVec3> {
    let t = Topology::new(m).unwrap();
    let p = |i: u32| m.positions()[i as usize];
    (0..m.positions().len() as u32)
        .map(|v| {
            let fan = t.fan(v);
            let n = fan.len() as f64;
            let e: DVec3 = fan.iter().map(|&h| p(t.target(h))).sum();
            let f: DVec3 = fan.iter().map(|&h| p(t.target(t.next(h)))).sum();
            (n * n * p(v) + 4.0 * e + f) / (n * (n + 5.0))
        })
        .collect()
}

const CC: Scheme = Scheme::CatmullClark { crease_angle: None };

#[test]
fn catmull_clark_of_a_cube_stays_a_closed_sphere_and_its_vertices_approach_the_limit_mask() {
    let base = cube();
    let mut previous: Option<Vec<DVec3>> = None;
    let mut last_distance = f64::INFINITY;
    println!("level   V     E     F   |corner - limit|  ratio   max limit drift over all vertices");
    for level in 0..=5 {
        let m = subdivide(&base, CC, level).unwrap();
        assert_closed_sphere(&m, &format!("level {level}"));
        // The limit of the cube's corner, by symmetry on the diagonal:
        // (9 v + 4 Σe + Σf) / 24 = v / 2 for the cube [-1, 1]³.
        let limit = limits(&m);
        let corner = limit[7];
        assert!((corner - DVec3::splat(0.5)).length() < 1e-12, "level {level}: corner limit {corner}");
        let d = (m.positions()[7] - corner).length();
        // Every vertex of the previous level keeps its limit point.
        let drift = previous
            .as_ref()
            .map_or(0.0, |p| p.iter().zip(&limit).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max));
        let t = Topology::new(&m).unwrap();
        println!(
            "{level:>5} {:>5} {:>5} {:>5}   {d:.3e}      {:.3}   {drift:.1e}",
            m.positions().len(),
            t.edge_count,
            m.faces().len(),
            d / last_distance
        );
        assert!(drift < 1e-12, "level {level}: a vertex's limit moved by {drift}");
        assert!(d < last_distance, "level {level}: the corner moved away from its limit");
        last_distance = d;
        previous = Some(limit);
    }
    assert!(last_distance < 1e-3, "after five levels the corner is {last_distance} from its limit");
}

#[test]
fn doo_sabin_of_a_cube_stays_a_closed_sphere_and_its_faces_shrink_to_their_centroids() {
    let base = cube();
    let mut m = base.clone();
    // Follow each cube face's descendant face (V + E + f at each level).
    let mut followed: Vec<usize> = (0..6).collect();
    let centres: Vec<DVec3> = base.faces().iter().map(|f| centroid(base.positions(), f)).collect();
    let mut last = f64::INFINITY;
    println!("level   V     E     F   max |corner - centroid| of the followed faces  ratio");
    for level in 1..=5 {
        let t = Topology::new(&m).unwrap();
        let offset = m.positions().len() + t.edge_count;
        let next = subdivide(&m, Scheme::DooSabin, 1).unwrap();
        assert_eq!(next, subdivide(&base, Scheme::DooSabin, level).unwrap(), "levels compose");
        followed = followed.iter().map(|&f| offset + f).collect();
        assert_closed_sphere(&next, &format!("level {level}"));
        let mut spread: f64 = 0.0;
        for (f, c) in followed.iter().zip(&centres) {
            let face = &next.faces()[*f];
            assert_eq!(face.len(), 4);
            assert!((centroid(next.positions(), face) - *c).length() < 1e-12, "level {level}: a centroid moved");
            spread = face.iter().map(|&v| (next.positions()[v as usize] - *c).length()).fold(spread, f64::max);
        }
        let tn = Topology::new(&next).unwrap();
        println!(
            "{level:>5} {:>5} {:>5} {:>5}   {spread:.3e}   {:.3}",
            next.positions().len(),
            tn.edge_count,
            next.faces().len(),
            spread / last
        );
        assert!(spread < last);
        last = spread;
        m = next;
    }
    assert!(last < 0.05, "{last}");
}

#[test]
fn an_open_grid_keeps_a_flat_boundary_under_both_schemes() {
    let base = grid(3);
    for scheme in [CC, Scheme::DooSabin] {
        for level in 0..=3 {
            let m = subdivide(&base, scheme, level).unwrap();
            let t = Topology::new(&m).unwrap();
            let boundary = boundary_half_edges(&m);
            assert_eq!(boundary.len(), 12 << level, "{scheme:?} level {level}");
            assert_eq!(euler(&m), 1, "a disc");
            assert!(m.positions().iter().all(|p| p.z == 0.0), "flat");
            for &h in &boundary {
                let p = m.positions()[t.origin[h as usize] as usize];
                let edge = p.x.abs().max(p.y.abs());
                match scheme {
                    // The boundary's cubic B-spline: the square's sides, corners kept.
                    Scheme::CatmullClark { .. } => assert!((edge - 1.5).abs() < 1e-12, "{p} off the square"),
                    // Chaikin's cut corners: on the sides, or inside next to a corner.
                    Scheme::DooSabin => assert!(edge <= 1.5 + 1e-12 && edge > 1.0, "{p}"),
                }
            }
            if let Scheme::CatmullClark { .. } = scheme {
                assert_eq!(m.positions()[0], DVec3::new(-1.5, -1.5, 0.0), "a corner stays");
            }
        }
    }
}

#[test]
fn sharp_creases_keep_a_cube_a_cube() {
    let m = subdivide(&cube(), Scheme::CatmullClark { crease_angle: Some(60f64.to_radians()) }, 3).unwrap();
    for p in m.positions() {
        assert!((p.abs().max_element() - 1.0).abs() < 1e-12, "{p} is off the cube");
    }
    assert_closed_sphere(&m, "creased");
    // Above the 90° dihedral angle nothing is sharp: the usual rounded cube.
    let smooth = subdivide(&cube(), Scheme::CatmullClark { crease_angle: Some(100f64.to_radians()) }, 3).unwrap();
    assert_eq!(smooth, subdivide(&cube(), CC, 3).unwrap());
}

#[test]
fn triangles_merge_into_quads_and_triangle_meshes_subdivide() {
    let c = cube();
    let tris = c.triangles();
    let merged = PolyMesh::from_triangles(c.positions().to_vec(), &tris).unwrap();
    assert_eq!(merged.faces().len(), 6);
    assert!(merged.faces().iter().all(|f| f.len() == 4));
    assert_eq!(subdivide(&merged, CC, 2).unwrap().positions().len(), subdivide(&c, CC, 2).unwrap().positions().len());
    // A tetrahedron: no coplanar pairs, triangles throughout.
    let tet = PolyMesh::from_triangles(
        vec![DVec3::new(1., 1., 1.), DVec3::new(-1., -1., 1.), DVec3::new(-1., 1., -1.), DVec3::new(1., -1., -1.)],
        &[[0, 1, 3], [0, 2, 1], [0, 3, 2], [1, 2, 3]],
    )
    .unwrap();
    assert_eq!(tet.faces().len(), 4);
    for scheme in [CC, Scheme::DooSabin] {
        for level in 0..=3 {
            assert_closed_sphere(&subdivide(&tet, scheme, level).unwrap(), &format!("{scheme:?} tetrahedron {level}"));
        }
    }
}

#[test]
fn predicted_triangle_counts_match_the_built_meshes() {
    let tet = PolyMesh::new(
        vec![DVec3::new(1., 1., 1.), DVec3::new(-1., -1., 1.), DVec3::new(-1., 1., -1.), DVec3::new(1., -1., -1.)],
        vec![vec![0, 1, 3], vec![0, 2, 1], vec![0, 3, 2], vec![1, 2, 3]],
    )
    .unwrap();
    for mesh in [cube(), grid(3), tet] {
        for scheme in [CC, Scheme::DooSabin] {
            for level in 0..=3 {
                let built = subdivide(&mesh, scheme, level).unwrap().triangles().len() as u64;
                assert_eq!(predicted_triangles(&mesh, scheme, level).unwrap(), built, "{scheme:?} level {level}");
            }
        }
    }
}

#[test]
fn meshes_the_schemes_cannot_subdivide_are_refused_by_name() {
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    let quad = vec![
        p(0., 0., 0.),
        p(1., 0., 0.),
        p(1., 1., 0.),
        p(0., 1., 0.),
        p(0.5, 0.5, 1.),
        p(0.5, 0.5, -1.),
        p(2., 0., 0.),
    ];
    let refuse = |faces: Vec<Vec<u32>>| subdivide(&PolyMesh::new(quad.clone(), faces)?, CC, 1).map(|_| ());
    assert!(matches!(refuse(vec![vec![0, 1, 7]]), Err(SubdivisionError::IndexOutOfRange { vertex: 7, .. })));
    assert!(matches!(refuse(vec![vec![0, 1, 1, 2]]), Err(SubdivisionError::DegenerateFace { distinct: 3, .. })));
    // Three faces on the edge 0-1 (a fin), and two faces of opposite orientation.
    assert!(matches!(
        refuse(vec![vec![0, 1, 4], vec![1, 0, 5], vec![0, 1, 2]]),
        Err(SubdivisionError::NonManifoldEdge { .. })
    ));
    assert!(matches!(refuse(vec![vec![0, 1, 2], vec![0, 1, 4]]), Err(SubdivisionError::NonManifoldEdge { .. })));
    // Two triangles meeting only at vertex 1 (a bow tie) and a pillow of two faces.
    let bowtie = refuse(vec![vec![0, 1, 3], vec![1, 6, 2]]);
    assert!(matches!(bowtie, Err(SubdivisionError::NonManifoldVertex { .. })), "{bowtie:?}");
    assert!(matches!(refuse(vec![vec![0, 1, 2], vec![0, 2, 1]]), Err(SubdivisionError::SharedEdges { .. })));
    let message = refuse(vec![vec![0, 1, 4], vec![1, 0, 5], vec![0, 1, 2]]).unwrap_err().to_string();
    assert!(message.contains("2-manifold"), "{message}");
}
