//! A scene-file object's `mirror` and `glass` keys: the ray tracer's
//! perfect mirror and clear dielectric (`scene::Optics`, lecture sections
//! 47 and 57). `mirror = true` reflects everything, `mirror = [r, g, b]`
//! that fraction per channel; `glass = { ior = 1.5, tint = [r, g, b] }`
//! (both keys optional: 1.5 and white). The raster paths shade such an
//! object by its BRDF alone.

use super::{finite, SceneFileError, Source};
use crate::scene::Optics;
use glam::Vec3;
use serde::Deserialize;
use toml::Spanned;

/// `mirror = true | false | [r, g, b]`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum MirrorSpec {
    On(bool),
    Reflectance([f32; 3]),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GlassSpec {
    ior: Option<f32>,
    tint: Option<[f32; 3]>,
}

/// The most refractive glass a file may give (diamond is 2.42).
const MAX_IOR: f32 = 4.0;

/// The optics of object `label` from its `mirror` and `glass` keys.
pub(super) fn optics(
    src: &Source,
    label: &str,
    mirror: Option<&Spanned<MirrorSpec>>,
    glass: Option<&Spanned<GlassSpec>>,
) -> Result<Optics, SceneFileError> {
    let unit = |c: [f32; 3]| finite(&c) && c.iter().all(|x| (0.0..=1.0).contains(x));
    match (mirror, glass) {
        (Some(m), Some(_)) if !matches!(m.get_ref(), MirrorSpec::On(false)) => Err(src.error(
            m,
            format!("{label}: mirror, glass"),
            "a surface is a mirror or glass, not both: remove one of the keys",
        )),
        (_, Some(g)) => {
            let GlassSpec { ior, tint } = g.get_ref();
            let (ior, tint) = (ior.unwrap_or(1.5), tint.unwrap_or([1.0; 3]));
            if !(ior.is_finite() && (1.0..=MAX_IOR).contains(&ior)) {
                return Err(src.error(
                    g,
                    format!("{label}: glass.ior"),
                    format!("{ior} is out of range: an index of refraction in air is 1 to {MAX_IOR} (glass 1.5)"),
                ));
            }
            if !unit(tint) {
                return Err(src.error(g, format!("{label}: glass.tint"), "must be three numbers in [0, 1]"));
            }
            Ok(Optics::Glass { ior, tint: Vec3::from_array(tint) })
        }
        (Some(m), None) => match *m.get_ref() {
            MirrorSpec::On(false) => Ok(Optics::Opaque),
            MirrorSpec::On(true) => Ok(Optics::Mirror { reflectance: Vec3::ONE }),
            MirrorSpec::Reflectance(c) if unit(c) => Ok(Optics::Mirror { reflectance: Vec3::from_array(c) }),
            MirrorSpec::Reflectance(_) => Err(src.error(
                m,
                format!("{label}: mirror"),
                "a mirror's reflectance must be three numbers in [0, 1] (or mirror = true)",
            )),
        },
        (None, None) => Ok(Optics::Opaque),
    }
}
