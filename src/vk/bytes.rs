//! Little-endian bytes for GPU buffers, uniforms and push constants, and
//! back: the one place the render and radiosity passes convert.

use glam::DVec3;

pub fn of_f32(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

pub fn of_u32(values: &[u32]) -> Vec<u8> {
    values.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// The f32s of little-endian bytes.
pub fn f32s(bytes: &[u8]) -> Vec<f32> {
    bytes.chunks_exact(4).map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
}

/// The `i`-th 32-bit word.
pub fn word(bytes: &[u8], i: usize) -> u32 {
    u32::from_le_bytes([bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]])
}

/// RGB vectors as vec4s (std430), and back.
pub fn of_vec3s(v: &[DVec3]) -> Vec<u8> {
    v.iter().flat_map(|c| [c.x as f32, c.y as f32, c.z as f32, 0.0]).flat_map(f32::to_le_bytes).collect()
}

pub fn vec3s(bytes: &[u8]) -> Vec<DVec3> {
    (0..bytes.len() / 16)
        .map(|k| {
            let f = |c: usize| f32::from_bits(word(bytes, 4 * k + c)) as f64;
            DVec3::new(f(0), f(1), f(2))
        })
        .collect()
}
