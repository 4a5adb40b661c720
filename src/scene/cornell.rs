//! The built-in default scene: the Cornell box as measured by the Cornell
//! Program of Computer Graphics (their published data, in millimetres,
//! converted here to metres). The walls are not exact rectangles: each is
//! triangulated from its measured corners. Every quad is oriented to face
//! into the room (walls) or out of its block (blocks).
//!
//! The light: the measured quad 343..213 x 227..332 at y = 548.8 mm is drawn
//! as an emissive surface (radiance (17, 12, 4)) 0.1 mm below the ceiling so
//! the two never fight for depth. It lights the scene as 4 x 4 point lights
//! at the centres of a grid over the quad, 1 mm below it, each with a cosine
//! lobe pointing down carrying 1/16 of the quad's radiant intensity L_e * A
//! (a Lambertian emitter of area A). Plus a small ambient radiance, since
//! this forward pass has no indirect light.

use super::{Camera, Light, LightKind, Material, Mesh, Object, Scene};
use glam::Vec3;

const MM: f32 = 0.001;

const WHITE: Vec3 = Vec3::new(0.725, 0.71, 0.68);
const RED: Vec3 = Vec3::new(0.63, 0.065, 0.05);
const GREEN: Vec3 = Vec3::new(0.14, 0.45, 0.091);
/// Emitted radiance of the light quad.
pub const LIGHT_RADIANCE: Vec3 = Vec3::new(17.0, 12.0, 4.0);
/// Reflectance of the light's diffuser.
const LIGHT_ALBEDO: Vec3 = Vec3::splat(0.78);
/// Ambient radiance standing in for indirect light.
pub const AMBIENT: Vec3 = Vec3::splat(0.04);
/// Point lights per side of the grid over the light quad.
pub const LIGHT_GRID: usize = 4;

fn p(x: f32, y: f32, z: f32) -> Vec3 {
    Vec3::new(x, y, z) * MM
}

fn quad(c: [[f32; 3]; 4]) -> [Vec3; 4] {
    c.map(|[x, y, z]| p(x, y, z))
}

const FLOOR: [[f32; 3]; 4] = [[552.8, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 559.2], [549.6, 0.0, 559.2]];
const CEILING: [[f32; 3]; 4] = [[556.0, 548.8, 0.0], [556.0, 548.8, 559.2], [0.0, 548.8, 559.2], [0.0, 548.8, 0.0]];
const BACK: [[f32; 3]; 4] = [[549.6, 0.0, 559.2], [0.0, 0.0, 559.2], [0.0, 548.8, 559.2], [556.0, 548.8, 559.2]];
const RIGHT_GREEN: [[f32; 3]; 4] = [[0.0, 0.0, 559.2], [0.0, 0.0, 0.0], [0.0, 548.8, 0.0], [0.0, 548.8, 559.2]];
const LEFT_RED: [[f32; 3]; 4] = [[552.8, 0.0, 0.0], [549.6, 0.0, 559.2], [556.0, 548.8, 559.2], [556.0, 548.8, 0.0]];
/// The light quad's corners (x, z) at y = 548.8.
const LIGHT_X: (f32, f32) = (213.0, 343.0);
const LIGHT_Z: (f32, f32) = (227.0, 332.0);
const LIGHT_Y: f32 = 548.8;

const SHORT_BLOCK: [[[f32; 3]; 4]; 5] = [
    [[130.0, 165.0, 65.0], [82.0, 165.0, 225.0], [240.0, 165.0, 272.0], [290.0, 165.0, 114.0]],
    [[290.0, 0.0, 114.0], [290.0, 165.0, 114.0], [240.0, 165.0, 272.0], [240.0, 0.0, 272.0]],
    [[130.0, 0.0, 65.0], [130.0, 165.0, 65.0], [290.0, 165.0, 114.0], [290.0, 0.0, 114.0]],
    [[82.0, 0.0, 225.0], [82.0, 165.0, 225.0], [130.0, 165.0, 65.0], [130.0, 0.0, 65.0]],
    [[240.0, 0.0, 272.0], [240.0, 165.0, 272.0], [82.0, 165.0, 225.0], [82.0, 0.0, 225.0]],
];

const TALL_BLOCK: [[[f32; 3]; 4]; 5] = [
    [[423.0, 330.0, 247.0], [265.0, 330.0, 296.0], [314.0, 330.0, 456.0], [472.0, 330.0, 406.0]],
    [[423.0, 0.0, 247.0], [423.0, 330.0, 247.0], [472.0, 330.0, 406.0], [472.0, 0.0, 406.0]],
    [[472.0, 0.0, 406.0], [472.0, 330.0, 406.0], [314.0, 330.0, 456.0], [314.0, 0.0, 456.0]],
    [[314.0, 0.0, 456.0], [314.0, 330.0, 456.0], [265.0, 330.0, 296.0], [265.0, 0.0, 296.0]],
    [[265.0, 0.0, 296.0], [265.0, 330.0, 296.0], [423.0, 330.0, 247.0], [423.0, 0.0, 247.0]],
];

fn centroid(quads: &[[Vec3; 4]]) -> Vec3 {
    let sum: Vec3 = quads.iter().flatten().copied().sum();
    sum / (quads.len() * 4) as f32
}

fn object(name: &str, quads: &[[Vec3; 4]], toward: impl Fn(Vec3) -> Vec3, albedo: Vec3, emission: Vec3) -> Object {
    let mut mesh = Mesh::default();
    for q in quads {
        let c = (q[0] + q[1] + q[2] + q[3]) / 4.0;
        mesh.push_quad(*q, toward(c));
    }
    Object::new(name, mesh, Material::lambert(albedo, emission))
}

/// The light quad, `drop` millimetres below the ceiling.
fn light_quad(drop: f32) -> [Vec3; 4] {
    let y = LIGHT_Y - drop;
    [p(LIGHT_X.1, y, LIGHT_Z.0), p(LIGHT_X.1, y, LIGHT_Z.1), p(LIGHT_X.0, y, LIGHT_Z.1), p(LIGHT_X.0, y, LIGHT_Z.0)]
}

/// The light quad sampled as a grid of cosine-lobe point lights.
fn light_samples() -> Vec<Light> {
    let area = (LIGHT_X.1 - LIGHT_X.0) * (LIGHT_Z.1 - LIGHT_Z.0) * MM * MM;
    let n = LIGHT_GRID;
    let intensity = LIGHT_RADIANCE * area / (n * n) as f32;
    let mut lights = Vec::with_capacity(n * n);
    for i in 0..n {
        for j in 0..n {
            let x = LIGHT_X.0 + (LIGHT_X.1 - LIGHT_X.0) * (i as f32 + 0.5) / n as f32;
            let z = LIGHT_Z.0 + (LIGHT_Z.1 - LIGHT_Z.0) * (j as f32 + 0.5) / n as f32;
            let kind = LightKind::Point { lobe_axis: Some(Vec3::NEG_Y) };
            lights.push(Light {
                position: p(x, LIGHT_Y - 1.0, z),
                intensity,
                kind,
                casts_shadows: true,
                attenuation: crate::scene::INVERSE_SQUARE,
                glow: false,
            });
        }
    }
    lights
}

pub fn cornell_box() -> Scene {
    let room_centre = p(278.0, 274.4, 279.6);
    let inward = |_c: Vec3| room_centre;
    let walls = [
        ("floor", FLOOR, WHITE),
        ("ceiling", CEILING, WHITE),
        ("back wall", BACK, WHITE),
        ("right wall (green)", RIGHT_GREEN, GREEN),
        ("left wall (red)", LEFT_RED, RED),
    ];
    // The walls and the light quad cast no shadows: every point of the room
    // lies on the lit side of each of their planes.
    let not_casting = |o: Object| Object { casts_shadows: false, ..o };
    let mut objects: Vec<Object> = walls
        .iter()
        .map(|(name, q, albedo)| not_casting(object(name, &[quad(*q)], inward, *albedo, Vec3::ZERO)))
        .collect();
    for (name, faces) in [("short block", SHORT_BLOCK), ("tall block", TALL_BLOCK)] {
        let mut quads: Vec<[Vec3; 4]> = faces.iter().map(|q| quad(*q)).collect();
        // The published data has no bottoms; one on the floor (facing it,
        // so never seen) closes each block, as shadow volumes need.
        let base: Vec<Vec3> = quads[1..].iter().map(|q| q[0]).collect();
        quads.push([base[0], base[1], base[2], base[3]]);
        let c = centroid(&quads);
        objects.push(object(name, &quads, move |face| face + (face - c), WHITE, Vec3::ZERO));
    }
    let below = p(278.0, 0.0, 279.5);
    objects.push(not_casting(object("light", &[light_quad(0.1)], move |_| below, LIGHT_ALBEDO, LIGHT_RADIANCE)));
    let camera = Camera {
        position: p(278.0, 273.0, -800.0),
        direction: Vec3::Z,
        up: Vec3::Y,
        focal_length: 0.035,
        film_width: 0.025,
        film_height: 0.025,
        near: 0.01,
        far: 3.0,
        orthographic: None,
        window: None,
        oblique: None,
        pixel_aspect: 1.0,
    };
    Scene {
        objects,
        lights: light_samples(),
        ambient: AMBIENT,
        lights_stand_for_emitters: true,
        ..Scene::empty("cornell", camera)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_face_is_counter_clockwise_towards_the_inside_of_the_room_or_outside_its_block() {
        let scene = cornell_box();
        let room_centre = p(278.0, 274.4, 279.6);
        for o in scene.objects.iter().filter(|o| !o.name.contains("block")) {
            for (t, n) in o.mesh.positions.chunks(3).zip(o.mesh.normals.chunks(3)) {
                let geometric = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
                assert!(geometric.dot(n[0]) > 0.999, "{}: stored normal disagrees with the winding", o.name);
                assert!(geometric.dot(room_centre - t[0]) > 0.0, "{} faces away from the room", o.name);
            }
        }
        for name in ["short block", "tall block"] {
            let o = scene.objects.iter().find(|o| o.name == name).unwrap();
            let centre: Vec3 = o.mesh.positions.iter().copied().sum::<Vec3>() / o.mesh.positions.len() as f32;
            for (t, n) in o.mesh.positions.chunks(3).zip(o.mesh.normals.chunks(3)) {
                let geometric = (t[1] - t[0]).cross(t[2] - t[0]).normalize();
                assert!(geometric.dot(n[0]) > 0.999, "{name}: stored normal disagrees with the winding");
                assert!(geometric.dot(t[0] - centre) > 0.0, "{name}: a face points into the block");
            }
        }
    }

    #[test]
    fn the_light_samples_carry_the_quads_radiant_intensity() {
        let lights = light_samples();
        assert_eq!(lights.len(), LIGHT_GRID * LIGHT_GRID);
        let total: Vec3 = lights.iter().map(|l| l.intensity).sum();
        let area = 0.130 * 0.105;
        assert!((total - LIGHT_RADIANCE * area).abs().max_element() < 1e-5);
    }
}
