//! A baked irradiance lightmap in the forward pass (lecture section 51.6,
//! the final image): each vertex carries its lightmap position (a sixth
//! vertex stream), the fragment shader filters the lightmap bilinearly and
//! adds c/π times its irradiance to the emission, in place of the ambient
//! term; direct lights that the bake does not hold are added on top (none
//! for the Cornell box, whose point lights stand for its emissive quad).
//! Shaders: shaders/common/lightmap.glsl. Oracle: the CPU reference shades
//! through the same lightmap (`reference::raycast::render_baked`).

use super::Error;
use crate::render::texture_upload::upload_texture;
use crate::scene::lightmap::Baked;
use crate::vk::descriptors::{Descriptor, DescriptorSet};
use crate::vk::pipeline::{PipelineLayout, Sampler};
use crate::vk::{Context, Image};
use ash::vk;
use std::sync::Arc;

/// The lightmap's descriptor set (shaders/common/lightmap.glsl).
pub const LIGHTMAP_SET: u32 = 4;

/// The lightmap on the GPU with its set; a black 1×1 one without a bake.
pub struct LightmapBinding {
    pub image: Image,
    _sampler: Sampler,
    pub set: DescriptorSet,
}

impl LightmapBinding {
    pub fn new(ctx: &Arc<Context>, baked: Option<&Baked>, layout: &PipelineLayout) -> Result<LightmapBinding, Error> {
        let image = match baked {
            Some(b) => upload_texture(ctx, "lightmap", b.width, b.height, false, &b.texels)?,
            None => upload_texture(ctx, "no lightmap", 1, 1, false, &[[0.0; 4]])?,
        };
        let info = Sampler::nearest_info().mag_filter(vk::Filter::LINEAR).min_filter(vk::Filter::LINEAR);
        let sampler = Sampler::new(ctx, "lightmap sampler", &info)?;
        let set = DescriptorSet::new(ctx, "lightmap", layout, LIGHTMAP_SET)?;
        set.write(0, Descriptor::Image(image.view, crate::graph::Access::SampledFragment.info().layout))?;
        set.write(1, Descriptor::Sampler(sampler.raw))?;
        Ok(LightmapBinding { image, _sampler: sampler, set })
    }
}
