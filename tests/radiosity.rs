//! Radiosity (issue: radiosity; lecture section 51): the hemicube's form
//! factors against closed forms. Rows of G come from
//! `reference::form_factors::hemicube_row` (a ray per pixel centre, the
//! exact Lambert weights of `radiosity::hemicube`), are assembled into
//! F = (1/A) Σ Aᵢ Σⱼ Gᵢⱼ / π over the elements of the lightmap
//! (`radiosity::atlas`, `radiosity::elements`), and compared with:
//! two parallel, directly opposed unit squares at distance 1 (0.199825),
//! two perpendicular unit squares sharing an edge (0.200044), a
//! differential element under a coaxial parallel disc of radius r = h
//! (0.5). The table over hemicube sizes is printed; the lecture's 36 must
//! be within 2%.

use glam::Vec3;
use umbra::radiosity::atlas;
use umbra::radiosity::elements::elements;
use umbra::radiosity::hemicube::Hemicube;
use umbra::reference::form_factors::{assembled, parallel_rectangles, perpendicular_rectangles, point_to_disc};
use umbra::scene::{Material, Mesh, Object, Scene};

fn quad(name: &str, corners: [[f32; 3]; 4], toward: [f32; 3]) -> Object {
    let mut mesh = Mesh::default();
    mesh.push_quad(corners.map(Vec3::from_array), Vec3::from_array(toward));
    Object::new(name, mesh, Material::lambert(Vec3::splat(0.5), Vec3::ZERO))
}

fn disc(radius: f32, height: f32, segments: usize) -> Object {
    let mut mesh = Mesh::default();
    let centre = Vec3::new(0.0, height, 0.0);
    for k in 0..segments {
        let at = |k: usize| {
            let a = k as f32 / segments as f32 * std::f32::consts::TAU;
            centre + Vec3::new(radius * a.cos(), 0.0, radius * a.sin())
        };
        // Counter-clockwise seen from below (facing -y).
        mesh.positions.extend_from_slice(&[centre, at(k), at(k + 1)]);
        mesh.normals.extend_from_slice(&[Vec3::NEG_Y; 3]);
    }
    Object::new("disc", mesh, Material::lambert(Vec3::splat(0.5), Vec3::ZERO))
}

/// F from object 0 to object 1 of a two-object scene at `texel` m.
fn form_factor(objects: Vec<Object>, texel: f64, resolution: u32) -> f64 {
    let mut scene = Scene::empty("plates", Scene::builtin("cornell").unwrap().camera);
    scene.objects = objects;
    let atlas = atlas::build(&scene, texel).unwrap();
    let e = elements(&scene, &atlas, 1);
    let object = |i: usize| atlas.triangles[e.elements[i].triangle].object;
    let from: Vec<usize> = (0..e.elements.len()).filter(|&i| object(i) == 0).collect();
    let mut to: Vec<usize> =
        (0..e.elements.len()).filter(|&i| object(i) == 1).map(|i| e.elements[i].macroelement).collect();
    to.sort();
    to.dedup();
    assembled(&atlas, &e, &Hemicube::new(resolution), &from, &to)
}

#[test]
fn hemicube_form_factors_match_the_closed_forms_within_two_percent() {
    let parallel = || {
        vec![
            quad("a", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]], [0.5, 1.0, 0.5]),
            quad("b", [[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]], [0.5, 0.0, 0.5]),
        ]
    };
    let perpendicular = || {
        vec![
            quad("floor", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]], [0.5, 1.0, 0.5]),
            quad("wall", [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]], [0.5, 0.5, 1.0]),
        ]
    };
    let point = || {
        let e = 0.005;
        vec![
            quad("point", [[-e, 0.0, -e], [e, 0.0, -e], [e, 0.0, e], [-e, 0.0, e]], [0.0, 1.0, 0.0]),
            disc(1.0, 1.0, 256),
        ]
    };
    type Case<'a> = (&'a str, &'a dyn Fn() -> Vec<Object>, f64, f64);
    let cases: [Case; 3] = [
        ("parallel unit squares, distance 1", &parallel, 0.1, parallel_rectangles(1.0, 1.0, 1.0)),
        ("perpendicular unit squares, shared edge", &perpendicular, 0.1, perpendicular_rectangles(1.0, 1.0, 1.0)),
        ("element under a disc, r = h = 1", &point, 0.01, point_to_disc(1.0, 1.0)),
    ];
    println!("| case | closed form | N = 8 | N = 16 | N = 36 | N = 72 |");
    println!("| --- | --- | --- | --- | --- | --- |");
    for (label, objects, texel, exact) in cases {
        let errors: Vec<f64> =
            [8, 16, 36, 72].iter().map(|&n| (form_factor(objects(), texel, n) - exact) / exact).collect();
        let cells: Vec<String> = errors.iter().map(|e| format!("{:+.2}%", 100.0 * e)).collect();
        println!("| {label} | {exact:.6} | {} |", cells.join(" | "));
        assert!(errors[2].abs() < 0.02, "{label}: {:.2}% at the default size", 100.0 * errors[2]);
        // Pixel-centre sampling aliases, so the error is not monotone; the
        // largest cube's error is below the two smallest ones' worst (it
        // levels off at the elements' own collocation error).
        let (small, large) = (errors[0].abs().max(errors[1].abs()), errors[3].abs());
        assert!(large < small, "{label}: no better at 72 than at 8 and 16: {errors:?}");
    }
}
