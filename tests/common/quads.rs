//! Test scenes of quads for the radiosity tests (tests/radiosity.rs,
//! tests/radiosity_bake.rs): a Lambertian quad, a scene of objects, and the
//! closed unit box whose balance and row sums the tests check.

use glam::Vec3;
use umbra::scene::{Material, Mesh, Object, Scene};

/// A grey Lambertian quad of `corners`, its front toward `toward`.
pub fn quad(name: &str, corners: [[f32; 3]; 4], toward: [f32; 3]) -> Object {
    let mut mesh = Mesh::default();
    mesh.push_quad(corners.map(Vec3::from_array), Vec3::from_array(toward));
    Object::new(name, mesh, Material::lambert(Vec3::splat(0.5), Vec3::ZERO))
}

/// A scene of `objects` under the Cornell box's camera.
pub fn scene_of(objects: Vec<Object>) -> Scene {
    let mut scene = Scene::empty("test", Scene::builtin("cornell").unwrap().camera);
    scene.objects = objects;
    scene
}

/// A unit cube seen from inside, six quads facing its centre; face 0 (the
/// floor) emits `emission`, every face reflects `albedo`.
pub fn closed_box(albedo: f32, emission: f32) -> Scene {
    let c = [0.5, 0.5, 0.5];
    let faces = [
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]],
        [[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]],
        [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [0.0, 0.0, 1.0]],
        [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 1.0], [1.0, 0.0, 1.0]],
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]],
        [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]],
    ];
    scene_of(
        faces
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let mut o = quad(&format!("face {k}"), *f, c);
                let e = if k == 0 { emission } else { 0.0 };
                o.material = Material::lambert(Vec3::splat(albedo), Vec3::splat(e));
                o
            })
            .collect(),
    )
}
