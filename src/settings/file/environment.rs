//! A scene file's `[environment]` table (docs/scene-files.md) into
//! `Scene::environment` (scene/environment.rs): the source (`sky`,
//! `uniform:R,G,B` or an image's path relative to the scene file), its
//! intensity and rotation, the diffuse method and an optional background
//! colour; each refusal names the file's line and the key. Oracle:
//! tests/scene_files.rs (the table read; its bad values refused by line).

use super::{finite, SceneFileError, Source};
use crate::scene::environment::{DiffuseMethod, Environment, Radiance};
use glam::Vec3;
use serde::Deserialize;
use std::path::Path;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct EnvironmentSpec {
    /// sky, uniform:R,G,B or PATH.hdr / PATH.exr [default: sky].
    source: Option<Spanned<String>>,
    intensity: Option<Spanned<f32>>,
    rotate_deg: Option<Spanned<f32>>,
    /// quadrature or polynomial.
    diffuse: Option<Spanned<String>>,
    background: Option<Spanned<[f32; 3]>>,
}

/// The environment `spec` describes; image paths are relative to `base`
/// (the scene file's folder).
pub(super) fn environment(
    src: &Source,
    base: &Path,
    spec: &Spanned<EnvironmentSpec>,
) -> Result<Environment, SceneFileError> {
    let s = spec.get_ref();
    let mut env = Environment::default();
    if let Some(v) = &s.source {
        env.radiance =
            Radiance::parse(v.get_ref(), base).map_err(|e| src.error(v, "environment.source", e.to_string()))?;
    }
    if let Some(v) = &s.intensity {
        if !(v.get_ref().is_finite() && *v.get_ref() >= 0.0) {
            return Err(src.error(v, "environment.intensity", "must be a finite, non-negative number"));
        }
        env.intensity = *v.get_ref();
    }
    if let Some(v) = &s.rotate_deg {
        if !v.get_ref().is_finite() {
            return Err(src.error(v, "environment.rotate_deg", "must be a finite number of degrees"));
        }
        env.rotation_deg = *v.get_ref();
    }
    if let Some(v) = &s.diffuse {
        env.diffuse = DiffuseMethod::parse(v.get_ref()).ok_or_else(|| {
            src.error(v, "environment.diffuse", format!("`{}` is not one of: {}", v.get_ref(), DiffuseMethod::NAMES))
        })?;
    }
    if let Some(v) = &s.background {
        if !finite(v.get_ref()) || v.get_ref().iter().any(|&x| x < 0.0) {
            return Err(src.error(v, "environment.background", "must be three finite, non-negative numbers"));
        }
        env.background = Some(Vec3::from_array(*v.get_ref()));
    }
    Ok(env)
}
