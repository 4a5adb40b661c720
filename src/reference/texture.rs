//! Texture sampling in f64, as Vulkan specifies it for a sampler without
//! anisotropy (the spec's "Texel Filtering" and "Wrapping Operation"): the
//! texel grid has texel centres at (i + 0.5) / size; nearest picks
//! floor(u · size), linear blends the four texels around u · size − 0.5
//! with weights from its fraction; indices wrap per the sampler's mode;
//! sRGB textures decode each texel to linear before blending.
//!
//! A slot's coordinates are its UV set's, mapped by KHR_texture_transform's
//! T · R · S built here in f64 from offset, rotation and scale
//! (`mapped_uv`), not from the matrix rows the GPU's block holds.
//!
//! Level 0 with the magnification filter only: the oracle's scenes keep
//! their textures magnified (a texel covers more than a pixel), where the
//! GPU samples level 0 with that filter too. Oracle of the forward pass's
//! texture reads; tested below on hand-computed values.

use super::color::srgb_decode;
use crate::scene::material::{Filter, UvMap, Wrap};
use crate::scene::Texture;
use glam::{DMat3, DVec2, DVec3, DVec4};

/// The coordinates a slot with `map` reads, from TEXCOORD_0 (`uv0`) and
/// TEXCOORD_1 (`uv1`): the extension's translation, rotation (its matrix
/// [[cos, sin], [−sin, cos]] in rows) and scale, multiplied T · R · S.
pub fn mapped_uv(map: &UvMap, uv0: DVec2, uv1: DVec2) -> DVec2 {
    let uv = if map.set == 1 { uv1 } else { uv0 };
    let o = map.offset.as_dvec2();
    let (sin, cos) = (map.rotation as f64).sin_cos();
    let t = DMat3::from_cols(DVec3::X, DVec3::Y, o.extend(1.0));
    let r = DMat3::from_cols(DVec3::new(cos, -sin, 0.0), DVec3::new(sin, cos, 0.0), DVec3::Z);
    let s = DMat3::from_diagonal(map.scale.as_dvec2().extend(1.0));
    (t * r * s * uv.extend(1.0)).truncate()
}

fn wrap(i: i64, size: i64, mode: Wrap) -> i64 {
    match mode {
        Wrap::Repeat => i.rem_euclid(size),
        Wrap::ClampToEdge => i.clamp(0, size - 1),
        Wrap::MirroredRepeat => {
            let period = i.rem_euclid(2 * size);
            if period < size {
                period
            } else {
                2 * size - 1 - period
            }
        }
    }
}

fn texel(t: &Texture, x: i64, y: i64, srgb: bool) -> DVec4 {
    let (w, h) = (t.width as i64, t.height as i64);
    let (x, y) = (wrap(x, w, t.sampler.wrap_u), wrap(y, h, t.sampler.wrap_v));
    let at = ((y * w + x) * 4) as usize;
    let c = |k: usize| t.rgba[at + k] as f64 / 255.0;
    let colour = |k: usize| if srgb { srgb_decode(c(k)) } else { c(k) };
    DVec4::new(colour(0), colour(1), colour(2), c(3))
}

/// The texture at `uv`, linear RGBA (`srgb`: the texels are sRGB-encoded
/// colour, decoded before filtering; alpha is always linear).
pub fn sample(t: &Texture, uv: DVec2, srgb: bool) -> DVec4 {
    let size = DVec2::new(t.width as f64, t.height as f64);
    match t.sampler.mag {
        Filter::Nearest => {
            let p = (uv * size).floor();
            texel(t, p.x as i64, p.y as i64, srgb)
        }
        Filter::Linear => linear(uv * size, |x, y| texel(t, x, y, srgb)),
    }
}

/// Bilinear filtering at `p` (in texels) as the GPU does it, texel
/// centres at half-integers, over `texel(x, y)`, which wraps or clamps.
pub fn linear<T>(p: DVec2, texel: impl Fn(i64, i64) -> T) -> T
where
    T: std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
{
    let p = p - 0.5;
    let base = p.floor();
    let f = p - base;
    let (x, y) = (base.x as i64, base.y as i64);
    let row = |y: i64| texel(x, y) * (1.0 - f.x) + texel(x + 1, y) * f.x;
    row(y) * (1.0 - f.y) + row(y + 1) * f.y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::material::Sampler;

    #[test]
    fn a_texture_transform_scales_rotates_then_offsets_and_picks_its_uv_set() {
        use glam::Vec2;
        let map = UvMap {
            set: 1,
            offset: Vec2::new(0.5, 0.25),
            rotation: std::f32::consts::FRAC_PI_2,
            scale: Vec2::new(2.0, 3.0),
        };
        // S: (2, 3); R: (cos 2 + sin 3, -sin 2 + cos 3) = (3, -2); T: + offset.
        let got = mapped_uv(&map, DVec2::new(9.0, 9.0), DVec2::ONE);
        assert!(got.distance(DVec2::new(3.5, -1.75)) < 1e-6, "{got}");
        assert_eq!(mapped_uv(&UvMap::IDENTITY, DVec2::new(0.3, 0.7), DVec2::ONE), DVec2::new(0.3, 0.7));
        // The GPU block's rows say the same.
        let [r0, r1] = map.rows();
        let gpu = DVec2::new((r0[0] + r0[1] + r0[2]) as f64, (r1[0] + r1[1] + r1[2]) as f64);
        assert!(gpu.distance(got) < 1e-6, "{gpu} vs {got}");
    }

    fn two_by_one(mag: Filter, wrap_u: Wrap) -> Texture {
        Texture {
            name: "t".into(),
            width: 2,
            height: 1,
            rgba: vec![0, 0, 0, 255, 255, 255, 255, 255],
            sampler: Sampler { mag, min: mag, mipmap: None, wrap_u, wrap_v: Wrap::Repeat },
        }
    }

    #[test]
    fn linear_filtering_blends_between_texel_centres_and_wraps() {
        let t = two_by_one(Filter::Linear, Wrap::Repeat);
        // u = 0.5 lies halfway between the centres 0.25 and 0.75.
        assert!((sample(&t, DVec2::new(0.5, 0.5), false).x - 0.5).abs() < 1e-12);
        assert!((sample(&t, DVec2::new(0.25, 0.5), false).x).abs() < 1e-12);
        // u = 0 lies halfway between texel 1 (wrapped) and texel 0.
        assert!((sample(&t, DVec2::new(0.0, 0.5), false).x - 0.5).abs() < 1e-12);
        let clamped = two_by_one(Filter::Linear, Wrap::ClampToEdge);
        assert!(sample(&clamped, DVec2::new(0.0, 0.5), false).x.abs() < 1e-12);
        let mirrored = two_by_one(Filter::Nearest, Wrap::MirroredRepeat);
        // u in [1, 1.5) mirrors onto texel 1, [1.5, 2) onto texel 0.
        assert_eq!(sample(&mirrored, DVec2::new(1.2, 0.5), false).x, 1.0);
        assert_eq!(sample(&mirrored, DVec2::new(1.7, 0.5), false).x, 0.0);
    }

    #[test]
    fn srgb_texels_are_decoded_before_filtering() {
        let t = two_by_one(Filter::Linear, Wrap::ClampToEdge);
        let s = sample(&t, DVec2::new(0.5, 0.5), true);
        assert!((s.x - 0.5).abs() < 1e-12, "the mean of linear 0 and 1, not of the codes");
        let mut grey = two_by_one(Filter::Nearest, Wrap::Repeat);
        grey.rgba = vec![188; 8];
        assert!((sample(&grey, DVec2::new(0.1, 0.5), true).x - 0.5029).abs() < 1e-3);
        assert!((sample(&grey, DVec2::new(0.1, 0.5), true).w - 188.0 / 255.0).abs() < 1e-12, "alpha stays linear");
    }
}
