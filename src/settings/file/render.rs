//! A scene file's `[render]` table into `Settings` (settings/mod.rs): each
//! value with its origin, the file's line and key, so the plan's refusals
//! name them. Names are checked here (`x` is not one of ...); ranges and
//! combinations are the plan's (settings/plan.rs).

use super::{SceneFileError, Source};
use crate::scene::color::Gamut;
use crate::scene::lighting::Model;
use crate::settings::{
    Choice, GlowSettings, OpenCasters, Origin, PositionSource, RenderPath, Settings, Shading, ShadowMapSettings,
    Shadows, SsaoSettings, Visibility,
};
use glam::Vec4;
use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RenderSpec {
    size: Option<Spanned<[u32; 2]>>,
    exposure: Option<Spanned<f32>>,
    shadows: Option<Spanned<String>>,
    open_casters: Option<Spanned<String>>,
    shadow_maps: Option<Spanned<ShadowMapSpec>>,
    /// clip or desaturate: how colours outside the sRGB gamut are shown.
    gamut: Option<Spanned<String>>,
    /// phong, gouraud or flat.
    shading: Option<Spanned<String>>,
    /// User clip planes [a, b, c, d]: kept where a x + b y + c z + d >= 0.
    clip: Option<Spanned<Vec<[f32; 4]>>>,
    /// forward, deferred or software.
    path: Option<Spanned<String>>,
    /// zbuffer, painter, bsp or scanline: the software path's visibility.
    visibility: Option<Spanned<String>>,
    /// depth or stored: the deferred path's world positions.
    position: Option<Spanned<String>>,
    /// A lighting model for every material (overriding theirs).
    lighting: Option<Spanned<String>>,
    /// Glow around emitters: `[render.glow]` with on, sigma, intensity.
    glow: Option<Spanned<GlowSpec>>,
    /// Screen-space ambient occlusion (on unless `on = false`).
    ssao: Option<Spanned<SsaoSpec>>,
    /// Samples a pixel (MSAA; 1: off).
    msaa: Option<Spanned<u32>>,
    /// Anisotropic texture filtering (default true, where the device has it).
    anisotropy: Option<Spanned<bool>>,
    /// The ray tracer's deepest ray (`raytrace::ray_tree::DEPTHS`).
    ray_depth: Option<Spanned<u32>>,
    /// The path tracer's samples a pixel a frame (`raytrace::pathtrace::SPP`).
    spp: Option<Spanned<u32>>,
    /// The Whitted tracer's photons (0: off; `settings/photons.rs`).
    photons: Option<Spanned<u32>>,
    /// The photon map's search radius in metres.
    photon_radius: Option<Spanned<f32>>,
    /// Whether the tracers hit the teapot's Bézier patches, not its
    /// tessellation (default true).
    true_surfaces: Option<Spanned<bool>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GlowSpec {
    on: Option<bool>,
    sigma: Option<f32>,
    intensity: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SsaoSpec {
    on: Option<bool>,
    radius: Option<f32>,
    directions: Option<u32>,
    strength: Option<f32>,
    bounce: Option<f32>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShadowMapSpec {
    size: Option<u32>,
    bias: Option<[f32; 2]>,
    pcf: Option<u32>,
    cascades: Option<u32>,
    cascade_lambda: Option<f32>,
}

impl Source<'_> {
    /// Where a value of `[render]` came from.
    pub(super) fn origin<T>(&self, span: &Spanned<T>, key: &str) -> Origin {
        Origin::File { path: self.path.into(), line: self.line(span.span().start), key: key.into() }
    }

    /// A named choice, or its refusal listing the names.
    fn choice<T: Choice>(&self, value: &Spanned<String>, key: &str) -> Result<T, SceneFileError> {
        let name = value.get_ref();
        T::parse(name).ok_or_else(|| self.error(value, key, format!("`{name}` is not one of: {}", T::names())))
    }
}

/// The `[render]` table's settings over the defaults.
pub(super) fn settings(src: &Source, spec: &RenderSpec) -> Result<Settings, SceneFileError> {
    let mut s = Settings::default();
    if let Some(v) = &spec.size {
        let [w, h] = *v.get_ref();
        s.size.set((w, h), src.origin(v, "render.size"));
    }
    if let Some(v) = &spec.exposure {
        s.exposure.set(*v.get_ref(), src.origin(v, "render.exposure"));
    }
    macro_rules! choose {
        ($field:ident, $key:literal, $ty:ty) => {
            if let Some(v) = &spec.$field {
                let value = src.choice::<$ty>(v, $key)?;
                s.$field.set(value, src.origin(v, $key));
            }
        };
    }
    choose!(shadows, "render.shadows", Shadows);
    choose!(open_casters, "render.open_casters", OpenCasters);
    choose!(shading, "render.shading", Shading);
    choose!(path, "render.path", RenderPath);
    choose!(visibility, "render.visibility", Visibility);
    choose!(position, "render.position", PositionSource);
    choose!(gamut, "render.gamut", Gamut);
    if let Some(v) = &spec.msaa {
        s.msaa.set(*v.get_ref(), src.origin(v, "render.msaa"));
    }
    if let Some(v) = &spec.anisotropy {
        s.anisotropy.set(*v.get_ref(), src.origin(v, "render.anisotropy"));
    }
    if let Some(v) = &spec.ray_depth {
        s.ray_depth.set(*v.get_ref(), src.origin(v, "render.ray_depth"));
    }
    if let Some(v) = &spec.spp {
        s.spp.set(*v.get_ref(), src.origin(v, "render.spp"));
    }
    if let Some(v) = &spec.photons {
        s.photons.set(*v.get_ref(), src.origin(v, "render.photons"));
    }
    if let Some(v) = &spec.photon_radius {
        s.photon_radius.set(Some(*v.get_ref()), src.origin(v, "render.photon_radius"));
    }
    if let Some(v) = &spec.true_surfaces {
        s.true_surfaces.set(*v.get_ref(), src.origin(v, "render.true_surfaces"));
    }
    if let Some(v) = &spec.lighting {
        let model = src.choice::<Model>(v, "render.lighting")?;
        s.lighting.set(Some(model), src.origin(v, "render.lighting"));
    }
    if let Some(v) = &spec.clip {
        let planes = v.get_ref().iter().map(|p| Vec4::from_array(*p)).collect();
        s.clip_planes.set(planes, src.origin(v, "render.clip"));
    }
    if let Some(m) = &spec.shadow_maps {
        let (spec, d) = (m.get_ref(), ShadowMapSettings::default());
        let maps = ShadowMapSettings {
            size: spec.size.unwrap_or(d.size),
            bias_constant: spec.bias.map_or(d.bias_constant, |b| b[0]),
            bias_slope: spec.bias.map_or(d.bias_slope, |b| b[1]),
            pcf: spec.pcf.unwrap_or(d.pcf),
            cascades: spec.cascades.unwrap_or(d.cascades),
            cascade_lambda: spec.cascade_lambda.unwrap_or(d.cascade_lambda),
        };
        s.shadow_maps.set(maps, src.origin(m, "render.shadow_maps"));
    }
    if let Some(g) = &spec.glow {
        let (spec, d) = (g.get_ref(), GlowSettings::default());
        let glow = GlowSettings {
            on: spec.on.unwrap_or(true),
            sigma: spec.sigma.unwrap_or(d.sigma),
            intensity: spec.intensity.unwrap_or(d.intensity),
        };
        s.glow.set(glow, src.origin(g, "render.glow"));
    }
    if let Some(t) = &spec.ssao {
        let (spec, d) = (t.get_ref(), SsaoSettings::default());
        let params = SsaoSettings {
            radius: spec.radius.unwrap_or(d.radius),
            directions: spec.directions.unwrap_or(d.directions),
            strength: spec.strength.unwrap_or(d.strength),
            bounce: spec.bounce.unwrap_or(d.bounce),
        };
        s.ssao_params.set(params, src.origin(t, "render.ssao"));
        s.ssao.set(spec.on.unwrap_or(true), src.origin(t, "render.ssao"));
    }
    Ok(s)
}
