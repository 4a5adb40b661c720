//! An object's bump map in a scene file (lecture section 56,
//! `scene/bump.rs`): `bump = { texture, scale, correction, outside,
//! uv_scale, uv_offset }` on a `shape = "teapot"` object (the one whose
//! TEXCOORD_0 is its patches' (u, v)). `texture` is a grey image file
//! (PNG or JPEG, relative to the scene file; its red channel is d) or
//! "dimples", the built-in one; `scale` the height in metres per unit of
//! d; `correction` the Newton-step texture-coordinate correction (default
//! true); `outside` what it does outside the patch's domain: "skip",
//! "clamp" (default) or "wrap"; `uv_scale` and `uv_offset` the affine map
//! q from (u, v) to texture coordinates (default [1, 1] and [0, 0]).
//! Oracle: tests/bump.rs (assets/bump.toml renders against the displaced
//! teapot; malformed tables refused by name in tests/corpus).

use super::{finite, SceneFileError, Source};
use crate::scene::bump::{dimples, Bump, Outside, DIMPLES};
use crate::scene::material::{Sampler, Texture, UvMap};
use glam::Vec2;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

/// Texels a side of the built-in displacement.
const DIMPLES_SIZE: u32 = 256;
/// The largest |scale|, metres: bump mapping is for small displacements.
const MAX_HEIGHT: f32 = 1.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BumpSpec {
    texture: String,
    scale: f32,
    #[serde(default = "yes")]
    correction: bool,
    outside: Option<String>,
    uv_scale: Option<[f32; 2]>,
    uv_offset: Option<[f32; 2]>,
}

fn yes() -> bool {
    true
}

/// The bump map `b` of the object `label`, its texture appended to
/// `textures`; `base`: the scene file's folder.
pub(super) fn bump(
    src: &Source,
    base: &Path,
    label: &str,
    b: &Spanned<BumpSpec>,
    textures: &mut Vec<Texture>,
) -> Result<(Bump, UvMap), SceneFileError> {
    let s = b.get_ref();
    let what = |key: &str| format!("{label}: bump.{key}");
    if !s.scale.is_finite() || s.scale == 0.0 || s.scale.abs() > MAX_HEIGHT {
        return Err(src.error(
            b,
            what("scale"),
            format!("{} must be finite, non-zero and at most {MAX_HEIGHT} m in size", s.scale),
        ));
    }
    let outside = match &s.outside {
        None => Outside::Clamp,
        Some(name) => Outside::parse(name).ok_or_else(|| {
            src.error(b, what("outside"), format!("unknown {name:?}: use one of {}", Outside::NAMES.join(", ")))
        })?,
    };
    let (scale, offset) = (s.uv_scale.unwrap_or([1.0; 2]), s.uv_offset.unwrap_or([0.0; 2]));
    if !finite(&scale) || scale.contains(&0.0) {
        return Err(src.error(b, what("uv_scale"), "uv_scale must be finite and non-zero"));
    }
    if !finite(&offset) {
        return Err(src.error(b, what("uv_offset"), "uv_offset must be finite"));
    }
    let texture = if s.texture == DIMPLES {
        dimples(DIMPLES_SIZE)
    } else {
        let file = base.join(&s.texture);
        let img = image::open(&file).map_err(|e| {
            src.error(
                b,
                what("texture"),
                format!("cannot read {}: {e} (a grey PNG or JPEG, or \"{DIMPLES}\")", file.display()),
            )
        })?;
        let grey = img.to_rgba8();
        let name = s.texture.clone();
        Texture { name, width: grey.width(), height: grey.height(), rgba: grey.into_raw(), sampler: Sampler::default() }
    };
    textures.push(texture);
    let map = UvMap { offset: Vec2::from_array(offset), scale: Vec2::from_array(scale), ..UvMap::IDENTITY };
    Ok((Bump { texture: textures.len() - 1, scale: s.scale, correction: s.correction, outside }, map))
}
