//! Colorimetry (lecture sections 64-65): CIE XYZ to linear sRGB by the
//! lecture's matrix, for lights given in XYZ (`intensity_xyz`). A colour
//! outside the sRGB triangle comes out with a negative channel; the
//! display pass then clips it or desaturates the whole image toward the
//! white point (`Gamut`), as the lecture advises.
//!
//! Oracle: the tests (D65 white goes to (1, 1, 1); the sRGB primaries'
//! XYZ coordinates go to the unit vectors).

use glam::{Mat3, Vec3};

/// The lecture's XYZ → linear sRGB matrix (D65 white), by rows.
const XYZ_TO_SRGB: [[f32; 3]; 3] = [[3.2406, -1.5372, -0.4986], [-0.9689, 1.8758, 0.0415], [0.0557, -0.2040, 1.0570]];

pub fn xyz_to_linear_srgb(xyz: Vec3) -> Vec3 {
    Mat3::from_cols_array_2d(&XYZ_TO_SRGB).transpose() * xyz
}

/// How the display pass brings colours outside the sRGB gamut (a negative
/// channel) into it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Gamut {
    /// Each negative channel to 0: hue shifts, but nothing else changes.
    #[default]
    Clip,
    /// The whole image toward its pixels' luminance Y by one factor s,
    /// c' = Y + s (c - Y), the largest s <= 1 that leaves no channel
    /// negative (the eye is least sensitive to saturation).
    Desaturate,
}

impl Gamut {
    pub const ALL: [Gamut; 2] = [Gamut::Clip, Gamut::Desaturate];

    pub fn parse(s: &str) -> Option<Gamut> {
        Gamut::ALL.into_iter().find(|g| g.name() == s)
    }

    pub fn name(self) -> &'static str {
        match self {
            Gamut::Clip => "clip",
            Gamut::Desaturate => "desaturate",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_white_and_the_srgb_primaries_land_where_they_should() {
        let white = xyz_to_linear_srgb(Vec3::new(0.9505, 1.0, 1.0890));
        assert!((white - Vec3::ONE).abs().max_element() < 1e-3, "{white}");
        // The sRGB primaries in XYZ (IEC 61966-2-1).
        let primaries =
            [Vec3::new(0.4124, 0.2126, 0.0193), Vec3::new(0.3576, 0.7152, 0.1192), Vec3::new(0.1805, 0.0722, 0.9505)];
        for (p, unit) in primaries.iter().zip([Vec3::X, Vec3::Y, Vec3::Z]) {
            assert!((xyz_to_linear_srgb(*p) - unit).abs().max_element() < 1e-3, "{p}");
        }
        // A spectral green lies outside the triangle: a negative channel.
        assert!(xyz_to_linear_srgb(Vec3::new(0.06, 0.71, 0.08)).min_element() < 0.0);
    }
}
