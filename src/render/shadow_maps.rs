//! Shadow maps (lecture section 40, the depth-buffer shadow algorithm), on
//! the forward and the deferred path: each frame, every light's maps (a spot light's one, a
//! point light's six cube faces, a directional light's cascades; views
//! from `scene/light_views.rs`) are tiles of one depth atlas, rendered by
//! one frame-graph pass from the casting objects with slope-scaled depth
//! bias and no culling; a transfer pass writes the views and tiles for the
//! shaders (`shaders/common/shadow_maps.glsl`), and the shading pass weighs
//! each light by the lit fraction of its PCF taps.
//!
//! Oracle: tests/shadows.rs, against `reference/shadow.rs`, outside a band
//! of two pixels around the shadows' edges (where a map's texels, the bias
//! and the filter blur them by design).

use super::draw::constants::DrawConstants;
use super::draw::variants::Stage;
use super::frame::Geometry;
use super::Error;
use crate::graph::{Access, Bind, BufferHandle, FrameGraph, ImageHandle, Load, PassBuilder, Resources};
use crate::scene::bounds::Aabb;
use crate::scene::light_views::{light_views, LightViews};
use crate::scene::{Camera, Scene};
use crate::settings::{Shading, ShadowMapSettings};
use crate::vk::bytes::of_f32;
use crate::vk::descriptors::{Descriptor, DescriptorSet};
use crate::vk::pipeline::PipelineLayout;
use crate::vk::pipeline::Sampler;
use crate::vk::{Context, ImageDesc};
use ash::vk;
use glam::DMat4;
use std::sync::Arc;

pub const SHADOW_MAP_FORMAT: vk::Format = vk::Format::D32_SFLOAT;
/// The descriptor set of shaders/common/shadow_maps.glsl.
pub const SHADOW_SET: u32 = 3;
/// The atlas's largest side: the tiles shrink to fit many lights.
const MAX_ATLAS: u32 = 4096;
/// std430 sizes in shaders/common/shadow_maps.glsl.
const HEADER_BYTES: usize = 48;
const LIGHT_BYTES: usize = 32 + 6 * 80;

/// A frame's shadow maps, as its graph holds them.
#[derive(Clone, Copy)]
pub struct FrameMaps<'a> {
    maps: &'a ShadowMaps,
    pub atlas: ImageHandle,
    pub data: BufferHandle,
}

pub struct ShadowMaps {
    sampler: Sampler,
    settings: ShadowMapSettings,
    /// The whole scene's bounds: every map's depth range holds them.
    bounds: Aabb,
}

/// One frame's maps.
pub struct Atlas {
    pub width: u32,
    pub height: u32,
    /// Per light, its views (None for a light that casts no shadows).
    pub lights: Vec<Option<LightViews>>,
    /// Every map: its view and its tile (x, y, side) in texels, light by
    /// light in order.
    pub tiles: Vec<(DMat4, [u32; 3])>,
}

impl<'a> FrameMaps<'a> {
    /// Declare a shading pass's reads of the maps.
    pub fn declare_reads(&self, p: &mut PassBuilder<'_, '_>) {
        p.read(self.atlas, Access::SampledFragment);
        p.read(self.data, Access::StorageReadFragment);
    }

    /// The maps as a pass binding in declared order reads them
    /// (`graph/bindings.rs`): the views, the atlas, the comparison sampler.
    pub fn binds(&self) -> [Bind; 3] {
        [Bind::read(self.data), Bind::read(self.atlas), Bind::sampler(self.maps.sampler.raw)]
    }

    /// The frame's set SHADOW_SET for a pipeline of `layout` (one that
    /// includes shaders/common/shadow_maps.glsl). Failures are bugs (the
    /// bindings come from the reflection).
    pub fn descriptor_set(&self, res: &Resources, layout: &PipelineLayout) -> DescriptorSet {
        let set = res.descriptor_set("shadow maps", layout, SHADOW_SET).expect("shadow map set");
        let sampled = Access::SampledFragment.info().layout;
        set.write(0, Descriptor::Buffer(res.buffer(self.data))).expect("binding 0: the views");
        set.write(1, Descriptor::Image(res.sampled_view(self.atlas), sampled)).expect("binding 1: the atlas");
        set.write(2, Descriptor::Sampler(self.maps.sampler.raw)).expect("binding 2: the comparison sampler");
        set
    }
}

impl ShadowMaps {
    /// Shadow maps made as `settings` say, for a scene within `bounds`
    /// (None for an empty one).
    pub fn new(ctx: &Arc<Context>, bounds: Option<Aabb>, settings: ShadowMapSettings) -> Result<ShadowMaps, Error> {
        let info = Sampler::nearest_info().compare_enable(true).compare_op(vk::CompareOp::LESS_OR_EQUAL);
        let sampler = Sampler::new(ctx, "shadow map comparison sampler", &info)?;
        let bounds = bounds.unwrap_or(Aabb { lo: glam::Vec3::ZERO, hi: glam::Vec3::ONE });
        Ok(ShadowMaps { sampler, settings, bounds })
    }

    /// The frame's views (from `camera`) and their tiles.
    pub fn atlas(&self, scene: &Scene, camera: &Camera, width: u32, height: u32) -> Atlas {
        let s = self.settings;
        let lights: Vec<Option<LightViews>> = scene
            .lights
            .iter()
            .map(|l| {
                let settings = (s.cascades, s.cascade_lambda as f64);
                l.casts_shadows.then(|| light_views(l, camera, (width, height), &self.bounds, settings))
            })
            .collect();
        let count = lights.iter().flatten().map(|l| l.views().len()).sum::<usize>().max(1) as u32;
        let columns = (count as f64).sqrt().ceil() as u32;
        let rows = count.div_ceil(columns);
        let side = s.size.min(MAX_ATLAS / columns.max(rows));
        let views = lights.iter().flatten().flat_map(|l| l.views().iter().copied());
        let tiles =
            views.enumerate().map(|(i, v)| (v, [i as u32 % columns * side, i as u32 / columns * side, side])).collect();
        Atlas { width: columns * side, height: rows * side, lights, tiles }
    }

    /// The bytes of the shaders' `ShadowData` for `atlas`.
    pub fn data(camera: &Camera, atlas: &Atlas) -> Vec<u8> {
        let mut words: Vec<f32> = Vec::with_capacity((HEADER_BYTES + atlas.lights.len() * LIGHT_BYTES) / 4);
        words.extend(camera.position.extend(1.0).to_array());
        words.extend(camera.direction.normalize().extend(0.0).to_array());
        words.extend([1.0 / atlas.width as f32, 1.0 / atlas.height as f32, 0.0, 0.0]);
        let mut tiles = atlas.tiles.iter();
        for views in &atlas.lights {
            let (kind, ends) = match views {
                None | Some(LightViews::Spot(_)) => (0.0, Vec::new()),
                Some(LightViews::Cube(_)) => (1.0, Vec::new()),
                Some(LightViews::Cascades { ends, .. }) => (2.0, ends.clone()),
            };
            let n = views.as_ref().map_or(0, |v| v.views().len());
            words.extend([n as f32, kind, 0.0, 0.0]);
            let mut e = [f32::MAX; 4];
            for (slot, end) in e.iter_mut().zip(&ends) {
                *slot = *end as f32;
            }
            words.extend(e);
            for k in 0..6 {
                match (k < n).then(|| tiles.next()).flatten() {
                    Some((view, [x, y, side])) => {
                        words.extend(view.as_mat4().to_cols_array());
                        let (w, h) = (atlas.width as f32, atlas.height as f32);
                        words.extend([*x as f32 / w, *y as f32 / h, *side as f32 / w, *side as f32 / h]);
                    }
                    None => words.extend([0.0; 20]),
                }
            }
        }
        of_f32(&words)
    }

    /// Declare the frame's shadow maps: the views for the shaders, and one
    /// pass drawing every casting instance into each map's tile of the
    /// atlas (no view-frustum culling: casters out of view still shadow).
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, geometry: &Geometry<'a>) -> FrameMaps<'a> {
        let scene = geometry.scene;
        let (w, h) = geometry.extent;
        let atlas = self.atlas(scene, &geometry.camera, w, h);
        let data = Self::declare_data(graph, Self::data(&geometry.camera, &atlas));
        let casters = geometry.draws.scene.caster_runs(scene);
        let draws = geometry.draws;
        let masked = draws.masked(&casters);
        let tiles: Vec<(Vec<u8>, [u32; 3])> = (atlas.tiles.iter())
            .map(|(view, tile)| {
                let constants = DrawConstants {
                    view_proj: view.as_mat4(),
                    eye: glam::Vec4::ZERO,
                    lights: (0, 0),
                    base: false,
                    pcf_radius: 0,
                    depth_limit: f32::MAX,
                    shading: Shading::Phong,
                    baked: false,
                };
                (constants.bytes(), *tile)
            })
            .collect();
        let inputs = geometry.inputs.clone();
        let image = graph.add_pass("shadow maps", |p| {
            let image = p.create_image("shadow atlas", ImageDesc::new(atlas.width, atlas.height, SHADOW_MAP_FORMAT));
            p.depth(image, Load::ClearDepth(1.0));
            inputs.declare(p, false, masked);
            p.raster(move |cmd, res| {
                draws.bind_streams(cmd, res, &inputs);
                for (push, [x, y, side]) in &tiles {
                    let (x, y, side) = (*x, *y, *side);
                    let viewport = vk::Viewport {
                        x: x as f32,
                        y: y as f32,
                        width: side as f32,
                        height: side as f32,
                        min_depth: 0.0,
                        max_depth: 1.0,
                    };
                    let extent = vk::Extent2D { width: side, height: side };
                    let scissor = vk::Rect2D { offset: vk::Offset2D { x: x as i32, y: y as i32 }, extent };
                    unsafe {
                        res.device().cmd_set_viewport(cmd, 0, &[viewport]);
                        res.device().cmd_set_scissor(cmd, 0, &[scissor]);
                    }
                    draws.draw_runs(cmd, res, push, (&casters, Stage::Map), None);
                }
            });
            image
        });
        FrameMaps { maps: self, atlas: image, data }
    }

    /// Declare the transfer pass writing `data` into a buffer for the
    /// frame; returns the buffer.
    fn declare_data(graph: &mut FrameGraph<'_>, data: Vec<u8>) -> BufferHandle {
        graph.add_pass("shadow maps: views", move |p| {
            let buffer = p.create_buffer("shadow map views", data.len() as u64);
            p.write(buffer, Access::TransferDst);
            p.transfer(move |cmd, res| unsafe { res.device().cmd_update_buffer(cmd, res.buffer(buffer), 0, &data) });
            buffer
        })
    }
}
