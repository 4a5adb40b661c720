//! The `Lights` uniform block of shaders/common/lights.glsl, std140: the
//! scene's ambient, hemisphere and lights as the shaders read them (the
//! renderer's shading passes and the radiosity bake's emission pass both
//! bind it). Plain bytes: nothing here knows Vulkan. Oracle: every shaded
//! golden image (tests/render.rs) and the bake's L_e (tests/radiosity.rs).

use super::{LightKind, Scene, MAX_LIGHTS};

/// std140 size of one `Light` and of the block's header.
const LIGHT_STRIDE: usize = 80;
const LIGHTS_HEADER: usize = 64;

/// Little-endian bytes of `v`.
fn floats(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// The `Lights` uniform block of shaders/common/lights.glsl, std140 (the
/// frame plan and the bake hold a scene to MAX_LIGHTS).
pub fn lights_block(scene: &Scene) -> Vec<u8> {
    let mut words: Vec<f32> = vec![0.0; (LIGHTS_HEADER + MAX_LIGHTS * LIGHT_STRIDE) / 4];
    let hemisphere = scene.sky_and_ground();
    for (i, v) in [scene.ambient, hemisphere.sky, hemisphere.ground, hemisphere.zenith].iter().enumerate() {
        words[4 * i..4 * i + 3].copy_from_slice(&v.to_array());
    }
    let mut bytes = floats(&words);
    for (i, l) in scene.lights.iter().enumerate() {
        // Kinds as LIGHT_POINT, LIGHT_SPOT, LIGHT_DIRECTIONAL in lights.glsl.
        let (kind, axis, lobe, cone) = match l.kind {
            LightKind::Point { lobe_axis: Some(a) } => (0.0, a.normalize(), 1.0, [0.0, 0.0]),
            LightKind::Point { lobe_axis: None } => (0.0, glam::Vec3::ZERO, 0.0, [0.0, 0.0]),
            LightKind::Spot { direction, inner, outer } => {
                (1.0, direction.normalize(), 0.0, [inner.cos(), outer.cos()])
            }
            LightKind::Directional { direction } => (2.0, direction.normalize(), 0.0, [0.0, 0.0]),
        };
        let light = [
            l.position.x,
            l.position.y,
            l.position.z,
            kind, //
            l.intensity.x,
            l.intensity.y,
            l.intensity.z,
            0.0, //
            axis.x,
            axis.y,
            axis.z,
            lobe, //
            cone[0],
            cone[1],
            0.0,
            0.0, //
            l.attenuation.x,
            l.attenuation.y,
            l.attenuation.z,
            0.0,
        ];
        let at = LIGHTS_HEADER + i * LIGHT_STRIDE;
        bytes[at..at + LIGHT_STRIDE].copy_from_slice(&floats(&light));
    }
    bytes
}
