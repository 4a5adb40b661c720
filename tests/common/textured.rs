//! The Cornell box textured for the ray tracers' texture tests
//! (tests/raytrace.rs, tests/pathtrace.rs): the floor reads a linear,
//! repeat × mirrored-repeat checker through TEXCOORD_1 under a
//! KHR_texture_transform (scaled, rotated, offset, so the texture wraps
//! both ways); the short block a nearest, clamped one through TEXCOORD_0;
//! the back wall is tinted by vertex colours. UVs are the vertices'
//! positions in the room's plan and elevation.

use glam::{Vec2, Vec3, Vec4};
use umbra::scene::material::{Filter, Sampler, Wrap};
use umbra::scene::{Scene, Slot, Texture, UvMap};

/// An n × n checker of two sRGB colours, `sampler`'s.
fn checker(name: &str, n: u32, a: [u8; 3], b: [u8; 3], sampler: Sampler) -> Texture {
    let rgba = (0..n * n)
        .flat_map(|i| {
            let c = if (i % n + i / n).is_multiple_of(2) { a } else { b };
            [c[0], c[1], c[2], 255]
        })
        .collect();
    Texture { name: name.into(), width: n, height: n, rgba, sampler }
}

/// The floor's texture transform (what the test that ignores it changes).
pub const FLOOR_MAP: UvMap = UvMap { set: 1, offset: Vec2::new(0.1, -0.3), rotation: 0.6, scale: Vec2::new(1.5, 2.5) };

pub fn textured_cornell_box() -> Scene {
    let mut scene = umbra::scene::cornell::cornell_box();
    scene.name = "textured Cornell box".into();
    let sampler = |mag, wrap_u, wrap_v| Sampler { mag, min: mag, mipmap: None, wrap_u, wrap_v };
    scene.textures = vec![
        checker(
            "floor checker",
            4,
            [230, 200, 60],
            [40, 90, 200],
            sampler(Filter::Linear, Wrap::Repeat, Wrap::MirroredRepeat),
        ),
        checker(
            "block checker",
            3,
            [250, 250, 250],
            [200, 30, 30],
            sampler(Filter::Nearest, Wrap::ClampToEdge, Wrap::ClampToEdge),
        ),
    ];
    let plan = |p: &Vec3| Vec2::new(p.x, p.z) / 0.56;
    for o in &mut scene.objects {
        let mesh = std::sync::Arc::make_mut(&mut o.mesh);
        match o.name.as_str() {
            "floor" => {
                mesh.uvs = vec![Vec2::ZERO; mesh.positions.len()];
                mesh.uvs1 = mesh.positions.iter().map(plan).collect();
                o.material.base_color_texture = Some(0);
                o.material.uv_maps[Slot::BaseColor as usize] = FLOOR_MAP;
            }
            "short block" => {
                // Clamped past [0, 1]: the block's sides read the edge texels.
                mesh.uvs = mesh.positions.iter().map(|p| (Vec2::new(p.x, p.y + p.z) - 0.1) / 0.4).collect();
                o.material.base_color_texture = Some(1);
            }
            "back wall" => {
                mesh.colors = mesh.positions.iter().map(|p| Vec4::new(p.x / 0.56, p.y / 0.55, 0.4, 1.0)).collect();
            }
            _ => {}
        }
    }
    scene
}
