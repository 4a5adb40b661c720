//! The colour pipeline in f64 (lecture section 65): the whole-image
//! desaturation that brings out-of-gamut colours in, the same exposure and
//! Reinhard operator as shaders/common/color.glsl, and the exact sRGB
//! transfer function, 12.92 x below 0.0031308, else 1.055 x^(1/2.4) - 0.055.

use glam::DVec3;

pub fn srgb_encode(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    if x < 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}

/// The inverse transfer function: an sRGB-encoded value in [0, 1] to
/// linear, as Vulkan's `_SRGB` formats decode texels before filtering.
pub fn srgb_decode(x: f64) -> f64 {
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

/// Relative luminance Y of linear sRGB (the XYZ matrix's middle row
/// inverted: the Y of the sRGB primaries).
pub fn luminance(c: DVec3) -> f64 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// The lecture's desaturation of a whole image (section 65): the largest
/// s <= 1 such that Y + s (c - Y) has no negative channel in any pixel.
/// Pixels of non-positive luminance cannot be helped and are left to the
/// clip.
pub fn desaturation_factor(image: &[DVec3]) -> f64 {
    image
        .iter()
        .filter(|c| luminance(**c) > 0.0)
        .flat_map(|c| {
            let y = luminance(*c);
            c.to_array().into_iter().filter(|&x| x < 0.0).map(move |x| y / (y - x))
        })
        .fold(1.0, f64::min)
}

pub fn desaturate(c: DVec3, s: f64) -> DVec3 {
    let y = luminance(c);
    DVec3::splat(y) + (c - DVec3::splat(y)) * s
}

pub fn reinhard(radiance: f64, exposure: f64) -> f64 {
    let x = (radiance * exposure).max(0.0);
    x / (1.0 + x)
}

/// Linear radiance to an 8-bit display value, rounded to nearest as a
/// UNORM store does.
pub fn display_u8(radiance: f64, exposure: f64) -> u8 {
    (srgb_encode(reinhard(radiance, exposure)) * 255.0).round() as u8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_transfer_function_is_continuous_at_its_threshold_and_fixes_the_ends() {
        let below = 12.92 * 0.0031308;
        let above = 1.055 * 0.0031308f64.powf(1.0 / 2.4) - 0.055;
        assert!((below - above).abs() < 1e-6, "{below} vs {above}");
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-12);
        // Middle grey: the standard value.
        assert!((srgb_encode(0.18) - 0.461356).abs() < 1e-5);
        assert!((srgb_encode(0.5) - 0.735357).abs() < 1e-5);
    }

    #[test]
    fn reinhard_maps_zero_to_zero_and_never_reaches_one() {
        assert_eq!(reinhard(0.0, 1.0), 0.0);
        assert!((reinhard(1.0, 1.0) - 0.5).abs() < 1e-12);
        assert!(reinhard(1e9, 1.0) < 1.0);
        assert_eq!(display_u8(0.0, 2.0), 0);
        assert_eq!(display_u8(1e12, 2.0), 255);
    }
}
