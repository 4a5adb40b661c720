//! What the renderer builds pipelines and passes for: the `Technique` a
//! `FramePlan` (`plan.rs`) carries, as types that hold only combinations
//! the renderer draws (the deferred path has no shadow volumes and no
//! Gouraud shading; Gouraud shading has no shadows; a lightmap shades
//! only the forward path), and the questions the passes ask of it.
//!
//! Oracle: plan.rs's tests (every shadow and shading choice plans into
//! one of these or is refused by a rule).

use super::raytrace::RayTree;
use super::{OpenCasters, PositionSource, Shading, ShadowMapSettings, Shadows, Sourced, SsaoSettings};
use crate::scene::color::Gamut;
use crate::scene::lighting::{Lighting, Model};
use glam::Vec4;

/// How the frame shades: what the renderer builds pipelines and passes for.
#[derive(Debug, Clone, PartialEq)]
pub struct Technique {
    pub path: Path,
    /// At most MAX_CLIP_PLANES, each finite with a non-zero normal.
    pub clip_planes: Vec<Vec4>,
    /// One lighting model for every material instead of their own.
    pub lighting: Option<Model>,
    pub gamut: Gamut,
    /// Bump maps take the Newton-step texture-coordinate correction where
    /// their material asks for it (lecture section 56, `scene/bump.rs`).
    pub bump_correction: bool,
    /// Glow around the scene's emitters (settings/glow.rs), when on.
    pub glow: Option<crate::settings::GlowSettings>,
    /// Samples a pixel (1: no MSAA), with where it was set, for the
    /// device's refusal (`Technique::check_device`, settings/msaa.rs).
    pub msaa: Sourced<u32>,
    /// Anisotropic filtering of material textures (where the device has it).
    pub anisotropy: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Path {
    /// Each object shaded as it is drawn; `baked`: with the lightmap in
    /// place of the ambient.
    Forward { lighting: ForwardLighting, baked: bool },
    /// A G-buffer, then one lighting pass (lecture section 52), with
    /// screen-space ambient occlusion between them if `ssao`.
    Deferred {
        shading: PixelShading,
        position: PositionSource,
        maps: Option<ShadowMapSettings>,
        ssao: Option<SsaoSettings>,
    },
    /// Whitted ray tracing in compute (`raytrace/whitted`): primary rays
    /// from the camera, the ray tree to its depth.
    Raytrace(RayTree),
    /// The progressive path tracer (`raytrace/pathtrace`), this many
    /// samples a pixel a frame.
    Pathtrace { spp: u32, true_surfaces: bool },
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForwardLighting {
    /// Lit at the vertices: no shadows (they fall inside triangles).
    Gouraud,
    /// Lit per pixel, with a shadow technique.
    PerPixel { shading: PixelShading, shadows: ForwardShadows },
}

/// Shading lit per pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PixelShading {
    Phong,
    Flat,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ForwardShadows {
    None,
    /// Stencil shadow volumes (a perspective camera, no clip planes).
    Volumes {
        counting: Counting,
        open_casters: OpenCasters,
    },
    Maps(ShadowMapSettings),
}

/// How shadow volumes count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Counting {
    /// Carmack's reverse: right with the camera inside a volume.
    DepthFail,
    /// The lecture's first form.
    DepthPass,
}

impl Technique {
    pub fn shading(&self) -> Shading {
        let pixel = |s: PixelShading| match s {
            PixelShading::Phong => Shading::Phong,
            PixelShading::Flat => Shading::Flat,
        };
        match self.path {
            Path::Forward { lighting: ForwardLighting::Gouraud, .. } => Shading::Gouraud,
            Path::Forward { lighting: ForwardLighting::PerPixel { shading, .. }, .. } => pixel(shading),
            Path::Deferred { shading, .. } => pixel(shading),
            Path::Raytrace(_) | Path::Pathtrace { .. } => Shading::Phong,
        }
    }

    /// The shadow technique, as the settings name it.
    pub fn shadows(&self) -> Shadows {
        match self.path {
            Path::Forward { lighting: ForwardLighting::PerPixel { shadows, .. }, .. } => match shadows {
                ForwardShadows::None => Shadows::None,
                ForwardShadows::Volumes { counting: Counting::DepthFail, .. } => Shadows::Volumes,
                ForwardShadows::Volumes { counting: Counting::DepthPass, .. } => Shadows::VolumesDepthPass,
                ForwardShadows::Maps(_) => Shadows::Maps,
            },
            Path::Forward { lighting: ForwardLighting::Gouraud, .. } => Shadows::None,
            Path::Deferred { maps: Some(_), .. } => Shadows::Maps,
            Path::Deferred { maps: None, .. } => Shadows::None,
            // Shadow rays, which no raster technique names.
            Path::Raytrace(_) | Path::Pathtrace { .. } => Shadows::None,
        }
    }

    /// Shadow maps' settings, on either path.
    pub fn shadow_maps(&self) -> Option<ShadowMapSettings> {
        match self.path {
            Path::Forward { lighting: ForwardLighting::PerPixel { shadows: ForwardShadows::Maps(m), .. }, .. } => {
                Some(m)
            }
            Path::Deferred { maps, .. } => maps,
            _ => None,
        }
    }

    /// Shadow volumes' counting and open-caster rule (forward only).
    pub fn volumes(&self) -> Option<(Counting, OpenCasters)> {
        match self.path {
            Path::Forward {
                lighting: ForwardLighting::PerPixel { shadows: ForwardShadows::Volumes { counting, open_casters }, .. },
                ..
            } => Some((counting, open_casters)),
            _ => None,
        }
    }

    /// The deferred path's position source (None: the forward path).
    pub fn deferred(&self) -> Option<PositionSource> {
        match self.path {
            Path::Deferred { position, .. } => Some(position),
            Path::Forward { .. } | Path::Raytrace(_) | Path::Pathtrace { .. } => None,
        }
    }

    pub fn baked(&self) -> bool {
        matches!(self.path, Path::Forward { baked: true, .. })
    }

    /// The ray tracer's tree (None: a raster path).
    pub fn ray_tree(&self) -> Option<RayTree> {
        match self.path {
            Path::Raytrace(tree) => Some(tree),
            _ => None,
        }
    }

    /// A material's lighting under this technique's override.
    pub fn lighting_of(&self, own: &Lighting) -> Lighting {
        Lighting { model: self.lighting.unwrap_or(own.model), ..*own }
    }
}

impl Default for Technique {
    /// The default settings' technique: forward, Phong, no shadows.
    fn default() -> Self {
        let lighting = ForwardLighting::PerPixel { shading: PixelShading::Phong, shadows: ForwardShadows::None };
        Technique {
            path: Path::Forward { lighting, baked: false },
            clip_planes: Vec::new(),
            lighting: None,
            gamut: Gamut::Clip,
            bump_correction: true,
            glow: None,
            msaa: Sourced::default_value(1),
            anisotropy: true,
        }
    }
}
