//! Bump mapping's material data (lecture section 56): a displacement
//! texture d read through the normal slot's UV map q (affine:
//! KHR_texture_transform's scale, rotation and offset; Dq is its linear
//! part), its height in metres per unit of d, whether the fragment shader
//! takes the lecture's Newton step on the texture coordinates, and what it
//! does when that step leaves the patch's (u, v) domain [0, 1]².
//!
//! The shading itself is shaders/common/bump.glsl; the flags reach it in
//! the model code's upper bits (`code_bits`), a flat varying, never a
//! material uniform (material.glsl says why). The built-in texture
//! `dimples` is the oracle's displacement sampled to RGBA8: its analytic
//! form `dimples_height` is what src/reference/bump.rs displaces a
//! finely tessellated teapot with (tests/bump.rs).

use super::material::{Filter, Sampler, Texture, TextureIndex, Wrap};
use glam::DVec2;

/// What the Newton step does when (u₁, v₁) leaves [0, 1]².
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outside {
    /// Keep (u₀, v₀): no correction there.
    Skip,
    /// Clamp each coordinate to [0, 1].
    Clamp,
    /// Wrap periodically (fract).
    Wrap,
}

impl Outside {
    pub const NAMES: [&'static str; 3] = ["skip", "clamp", "wrap"];
    pub const ALL: [Outside; 3] = [Outside::Skip, Outside::Clamp, Outside::Wrap];

    pub fn parse(name: &str) -> Option<Outside> {
        Self::NAMES.iter().position(|n| *n == name).map(|i| Self::ALL[i])
    }
}

/// A material's bump map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bump {
    /// The displacement d in the red channel, [0, 1].
    pub texture: TextureIndex,
    /// Metres of displacement along the normal per unit of d.
    pub scale: f32,
    /// The Newton-step texture-coordinate correction (the technique's
    /// `bump_correction` can turn it off for every material).
    pub correction: bool,
    pub outside: Outside,
}

/// Model-code bits (shaders/common/bump.glsl's BUMP_*): bump mapping on,
/// the Newton correction on, and the fallback (0 skip, 1 clamp, 2 wrap)
/// in two bits above them. Lighting codes use bits 0 to 4.
pub const BUMP_ON: u32 = 32;
pub const BUMP_CORRECTION: u32 = 64;
const BUMP_OUTSIDE_SHIFT: u32 = 7;
/// Every bit `code_bits` may set (the G-buffer stores the code without them).
pub const BUMP_BITS: u32 = 0x1e0;

/// The bits a draw with `bump` adds to its model code; `correction`: the
/// technique allows the Newton step.
pub fn code_bits(bump: Option<&Bump>, correction: bool) -> u32 {
    bump.map_or(0, |b| {
        let newton = if b.correction && correction { BUMP_CORRECTION } else { 0 };
        BUMP_ON | newton | ((b.outside as u32) << BUMP_OUTSIDE_SHIFT)
    })
}

/// The built-in displacement's name in scene files (`texture = "dimples"`).
pub const DIMPLES: &str = "dimples";

/// The built-in displacement at texture coordinates s: a dimple per unit
/// cell, ¼ (1 − cos 2πs) (1 − cos 2πt), zero on the cell borders (so it
/// is continuous across patch edges when q maps them to whole cells), one
/// in the middle. Periodic with period 1.
pub fn dimples_height(s: DVec2) -> f64 {
    let tau = std::f64::consts::TAU;
    0.25 * (1.0 - (tau * s.x).cos()) * (1.0 - (tau * s.y).cos())
}

/// `dimples_height` sampled at texel centres, `size` × `size`, grey RGBA8,
/// linear filtering with repeat (one period over the texture).
pub fn dimples(size: u32) -> Texture {
    let mut rgba = Vec::with_capacity((size * size * 4) as usize);
    for y in 0..size {
        for x in 0..size {
            let s = DVec2::new(x as f64 + 0.5, y as f64 + 0.5) / size as f64;
            let g = (dimples_height(s) * 255.0).round() as u8;
            rgba.extend_from_slice(&[g, g, g, 255]);
        }
    }
    let sampler =
        Sampler { mag: Filter::Linear, min: Filter::Linear, mipmap: None, wrap_u: Wrap::Repeat, wrap_v: Wrap::Repeat };
    Texture { name: DIMPLES.into(), width: size, height: size, rgba, sampler }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn code_bits_stay_clear_of_the_lighting_codes_and_name_the_fallback() {
        let b = Bump { texture: 0, scale: 0.01, correction: true, outside: Outside::Wrap };
        assert_eq!(code_bits(None, true), 0);
        assert_eq!(code_bits(Some(&b), true), BUMP_ON | BUMP_CORRECTION | (2 << 7));
        assert_eq!(code_bits(Some(&b), false), BUMP_ON | (2 << 7));
        let off = Bump { correction: false, outside: Outside::Skip, ..b };
        assert_eq!(code_bits(Some(&off), true), BUMP_ON);
        for o in Outside::ALL {
            let bits = code_bits(Some(&Bump { outside: o, ..b }), true);
            assert_eq!(bits & 31, 0);
            assert_eq!(bits & !BUMP_BITS, 0);
        }
    }

    #[test]
    fn the_dimples_vanish_on_cell_borders_and_peak_at_one() {
        assert_eq!(dimples_height(DVec2::new(0.0, 0.3)), 0.0);
        assert_eq!(dimples_height(DVec2::new(2.0, 0.7)), 0.0);
        assert!((dimples_height(DVec2::new(0.5, 1.5)) - 1.0).abs() < 1e-12);
        let t = dimples(16);
        assert_eq!(t.rgba.len(), 16 * 16 * 4);
        assert_eq!(t.rgba[(8 * 16 + 8) * 4 - 4], 250, "texel (7, 8): centre (7.5/16, 8.5/16)");
    }
}
