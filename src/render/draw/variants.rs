//! Pipeline variants: every batch draws with the pipelines of its
//! material's variant (alpha mode, sidedness, textures), one per stage the
//! technique has (depth pre-pass, shadow map, shading, a shadow volume's
//! lit light, G-buffer). Built per technique (`settings::Technique`), so a
//! technique change rebuilds these and not the scene's uploads.

use crate::render::shadow_maps::SHADOW_MAP_FORMAT;
use crate::render::shadow_volumes::DEPTH_STENCIL_FORMAT;
use crate::render::{Error, DEPTH_FORMAT, HDR_FORMAT};
use crate::scene::{AlphaMode, Material};
use crate::settings::{PositionSource, Technique};
use crate::vk::pipeline::{Blend, DepthState, GraphicsDesc, Pipeline, PipelineLayout, StencilState};
use crate::vk::reflect::{shaders, Shader};
use crate::vk::Context;
use ash::vk;
use std::sync::Arc;

/// The pipeline variants a batch draws with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Variant {
    pub alpha: AlphaClass,
    pub double_sided: bool,
    /// Reads textures (forward/lambert_textured.frag).
    pub textured: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AlphaClass {
    Opaque,
    Mask,
    Blend,
}

/// A variant's pipelines.
struct VariantPipelines {
    variant: Variant,
    /// The depth pre-pass (none for blended materials).
    depth: Option<Pipeline>,
    /// With shadow maps: drawing a caster into them (none for blended).
    map: Option<Pipeline>,
    /// Shading: every light of the pass's range.
    shade: Pipeline,
    /// With shadow volumes: one light added where the stencil count is
    /// zero (none for blended materials).
    lit: Option<Pipeline>,
    /// The deferred path's G-buffer pass (none for blended materials).
    gbuffer: Option<Pipeline>,
}

/// Which of a variant's pipelines a pass draws with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    Depth,
    Map,
    Shade,
    Lit,
    GBuffer,
}

pub fn variant_of(m: &Material) -> Variant {
    let alpha = match m.alpha_mode {
        AlphaMode::Opaque => AlphaClass::Opaque,
        AlphaMode::Mask { .. } => AlphaClass::Mask,
        AlphaMode::Blend => AlphaClass::Blend,
    };
    Variant { alpha, double_sided: m.double_sided, textured: m.textures().next().is_some() }
}

/// What the frame's technique asks of the variants' pipelines.
#[derive(Debug, Clone, Copy)]
struct Needs {
    depth_format: vk::Format,
    /// Shadow volumes: a pipeline adding one light where the stencil is 0.
    lit: bool,
    /// Shadow maps: their depth bias (constant, slope); shading reads them.
    maps: Option<(f32, f32)>,
    /// The deferred path: the G-buffer pass, with the position stored or not.
    gbuffer: Option<PositionSource>,
    /// Samples a pixel of the frame's attachments (not the shadow maps').
    samples: u32,
}

impl Needs {
    fn of(technique: &Technique) -> Needs {
        let volumes = technique.volumes().is_some();
        Needs {
            depth_format: depth_format(technique),
            lit: volumes,
            maps: technique.shadow_maps().map(|m| (m.bias_constant, m.bias_slope)),
            gbuffer: technique.deferred(),
            samples: technique.msaa.value,
        }
    }
}

/// The depth buffer's format: with a stencil for shadow volumes.
pub fn depth_format(technique: &Technique) -> vk::Format {
    if technique.volumes().is_some() {
        DEPTH_STENCIL_FORMAT
    } else {
        DEPTH_FORMAT
    }
}

fn variant_pipelines(ctx: &Arc<Context>, v: Variant, needs: Needs) -> Result<VariantPipelines, Error> {
    let cull = if v.double_sided { vk::CullModeFlags::NONE } else { vk::CullModeFlags::BACK };
    let sided = if v.double_sided { "double-sided" } else { "single-sided" };
    let blended = v.alpha == AlphaClass::Blend;
    let shadowed = needs.maps.is_some() && !blended;
    let (fragment, textured) = match (v.textured, shadowed) {
        (false, false) => (&shaders::FORWARD_LAMBERT_FRAG, "untextured"),
        (true, false) => (&shaders::FORWARD_LAMBERT_TEXTURED_FRAG, "textured"),
        (false, true) => (&shaders::FORWARD_LAMBERT_SHADOWED_FRAG, "untextured shadowed"),
        (true, true) => (&shaders::FORWARD_LAMBERT_TEXTURED_SHADOWED_FRAG, "textured shadowed"),
    };
    let depth_shaders: Option<(&Shader, Option<&Shader>)> = match v.alpha {
        AlphaClass::Opaque => Some((&shaders::FORWARD_DEPTH_VERT, None)),
        AlphaClass::Mask => Some((&shaders::FORWARD_DEPTH_MASK_VERT, Some(&shaders::FORWARD_DEPTH_MASK_FRAG))),
        AlphaClass::Blend => None,
    };
    let depth_only = |name: &str, (format, samples): (vk::Format, u32), cull, depth_bias: Option<(f32, f32)>| {
        depth_shaders
            .map(|(vertex, fragment)| {
                Pipeline::graphics(
                    ctx,
                    &format!("{name} {:?} {sided} {textured}", v.alpha),
                    &GraphicsDesc {
                        vertex,
                        fragment,
                        color_formats: &[],
                        depth_format: Some(format),
                        depth: DepthState { test: true, write: true, compare: vk::CompareOp::LESS },
                        cull,
                        blend: Blend::Off,
                        stencil: None,
                        depth_bias,
                        samples,
                    },
                )
            })
            .transpose()
    };
    let depth = depth_only("depth pre-pass", (needs.depth_format, needs.samples), cull, None)?;
    // Every face occludes, whichever way it faces the light (as in the oracle).
    let map = match needs.maps {
        Some(bias) => depth_only("shadow map", (SHADOW_MAP_FORMAT, 1), vk::CullModeFlags::NONE, Some(bias))?,
        None => None,
    };
    let shading = |name: &str, blend: Blend, stencil: Option<StencilState>| {
        Pipeline::graphics(
            ctx,
            &format!("{name} {:?} {sided} {textured}", v.alpha),
            &GraphicsDesc {
                vertex: &shaders::FORWARD_LAMBERT_VERT,
                fragment: Some(fragment),
                color_formats: &[HDR_FORMAT],
                depth_format: Some(needs.depth_format),
                depth: DepthState { test: true, write: false, compare: vk::CompareOp::LESS_OR_EQUAL },
                cull,
                blend,
                stencil,
                depth_bias: None,
                samples: needs.samples,
            },
        )
    };
    let shade = shading("forward lambert", if blended { Blend::Alpha } else { Blend::Off }, None)?;
    let unshadowed = StencilState::both(vk::CompareOp::EQUAL, vk::StencilOp::KEEP, vk::StencilOp::KEEP);
    let lit =
        (needs.lit && !blended).then(|| shading("forward lit light", Blend::Add, Some(unshadowed))).transpose()?;
    let gbuffer = match needs.gbuffer.filter(|_| !blended) {
        Some(position) => {
            use PositionSource::{Depth, Stored};
            let fragment = match (v.textured, position) {
                (false, Depth) => &shaders::DEFERRED_GBUFFER_FRAG,
                (true, Depth) => &shaders::DEFERRED_GBUFFER_TEXTURED_FRAG,
                (false, Stored) => &shaders::DEFERRED_GBUFFER_STORED_FRAG,
                (true, Stored) => &shaders::DEFERRED_GBUFFER_TEXTURED_STORED_FRAG,
            };
            let formats = crate::render::deferred::color_formats(position);
            let pipeline = Pipeline::graphics(
                ctx,
                &format!("g-buffer {:?} {sided} {textured}", v.alpha),
                &GraphicsDesc {
                    vertex: &shaders::FORWARD_LAMBERT_VERT,
                    fragment: Some(fragment),
                    color_formats: &formats,
                    depth_format: Some(needs.depth_format),
                    depth: DepthState { test: true, write: true, compare: vk::CompareOp::LESS },
                    cull,
                    blend: Blend::Off,
                    stencil: None,
                    depth_bias: None,
                    samples: needs.samples,
                },
            )?;
            Some(pipeline)
        }
        None => None,
    };
    Ok(VariantPipelines { variant: v, depth, map, shade, lit, gbuffer })
}

/// Every variant's pipelines for one technique.
pub struct Pipelines {
    variants: Vec<VariantPipelines>,
    /// The environment's background, drawn by the forward paths
    /// (`environment/background.rs`).
    background: Option<Pipeline>,
}

impl Pipelines {
    /// The pipelines of `variants` (those the scene's batches use) for `technique`.
    pub fn new(ctx: &Arc<Context>, variants: &[Variant], technique: &Technique) -> Result<Pipelines, Error> {
        let needs = Needs::of(technique);
        let variants = variants.iter().map(|&v| variant_pipelines(ctx, v, needs)).collect::<Result<_, _>>()?;
        let background = match needs.gbuffer {
            None => Some(crate::render::environment::background::pipeline(ctx, needs.depth_format, needs.samples)?),
            Some(_) => None,
        };
        Ok(Pipelines { variants, background })
    }

    /// The pipeline `variant` draws `stage` with. Failures are bugs: the
    /// passes draw blended runs only with `Stage::Shade`, and each stage
    /// only in the techniques that build it.
    pub fn get(&self, variant: Variant, stage: Stage) -> &Pipeline {
        let p = self.variants.iter().find(|p| p.variant == variant).expect("pipelines for every variant in use");
        match stage {
            Stage::Depth => p.depth.as_ref().expect("blended runs have no depth pass"),
            Stage::Map => p.map.as_ref().expect("only shadow-map frames draw maps, with no blended runs"),
            Stage::Shade => &p.shade,
            Stage::Lit => p.lit.as_ref().expect("lit passes draw no blended runs"),
            Stage::GBuffer => p.gbuffer.as_ref().expect("the g-buffer pass draws no blended runs"),
        }
    }

    /// The forward paths' background pipeline.
    pub fn background(&self) -> &Pipeline {
        self.background.as_ref().expect("forward techniques build the background")
    }

    /// A shading pipeline's layout that declares `set`.
    pub fn shading_layout_with(&self, set: u32) -> Option<&PipelineLayout> {
        self.variants.iter().map(|p| &p.shade.layout).find(|l| l.bindings.contains_key(&(set, 0)))
    }
}
