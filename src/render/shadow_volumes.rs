//! Stencil shadow volumes (lecture section 40) in the forward path. After
//! the depth pre-pass and an ambient-and-emission pass, each light has:
//!
//! 1. its volume extruded on the GPU from the casters' half-edge adjacency
//!    (`shadow_casters.rs`, `shaders/shadows/extrude.comp`): silhouette
//!    quads swept to infinity (w = 0) and the two caps, into a buffer drawn
//!    indirectly (a compute pass per light);
//! 2. a counting pass (`shaders/shadows/volume.vert`): the stencil cleared,
//!    the volume drawn with the depth test on but no depth writes, no
//!    colour, no culling and two-sided stencil, counting depth fail (Carmack's reverse: back faces
//!    behind the depth +1, front faces −1, so the camera may stand inside a
//!    volume) or depth pass (front +1, back −1 in front of the depth: the
//!    lecture's first form, wrong once the camera is inside);
//! 3. the light added where the count is zero (forward.rs's shading pass,
//!    additive).
//!
//! The frame (`declare_lit`): the depth pre-pass, then ambient and
//! emission, then per light its volume's counting pass and the light where
//! the count is zero, then the blended objects with every light (they take
//! no shadows).
//!
//! The frame's projection then has its far plane at infinity
//! (`Frustum::perspective_gl_infinite`), so that the far caps are never
//! clipped. Oracle: tests/shadows.rs, against the ray-cast shadow test of
//! `reference/shadow.rs`.

use super::draw::variants::Stage;
use super::forward::{declare_blended, shading_pass, Target};
use super::frame::Geometry;
use super::{Error, HDR_FORMAT};
use crate::graph::{Access, BufferHandle, FrameGraph, ImageHandle, Load};
use crate::scene::{LightKind, Scene};
use crate::settings::plan::Counting;
use crate::settings::OpenCasters;
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::{stencil_face, Blend, DepthState, GraphicsDesc, Pipeline, StencilState};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use glam::Vec4;
use std::sync::Arc;

/// Depth and stencil, for the frames that count volumes.
pub const DEPTH_STENCIL_FORMAT: vk::Format = vk::Format::D32_SFLOAT_S8_UINT;

/// The most vertices one caster triangle gives (shaders/shadows/extrude.comp):
/// two caps and three silhouette quads.
const VERTICES_PER_TRIANGLE: u64 = 24;
/// VkDrawIndirectCommand.
const INDIRECT_BYTES: u64 = 16;

pub struct ShadowVolumes {
    corners: Buffer,
    across: Buffer,
    triangles: u32,
    /// Per light: homogeneous position (w = 1) or direction toward it (w = 0),
    /// and whether it casts shadows (one that does not gets an empty
    /// volume: its count stays zero everywhere).
    lights: Vec<(Vec4, bool)>,
    extrude: Pipeline,
    count: Pipeline,
}

/// One light's volume, as the frame's graph holds it.
#[derive(Debug, Clone, Copy)]
pub struct Volume {
    indirect: BufferHandle,
    vertices: BufferHandle,
}

/// The two-sided stencil ops of a counting method.
fn stencil_ops(counting: Counting) -> StencilState {
    const DEC: vk::StencilOp = vk::StencilOp::DECREMENT_AND_WRAP;
    const INC: vk::StencilOp = vk::StencilOp::INCREMENT_AND_WRAP;
    const KEEP: vk::StencilOp = vk::StencilOp::KEEP;
    let face = |pass, depth_fail| stencil_face(vk::CompareOp::ALWAYS, pass, depth_fail);
    match counting {
        Counting::DepthPass => StencilState { front: face(INC, KEEP), back: face(DEC, KEEP) },
        Counting::DepthFail => StencilState { front: face(KEEP, DEC), back: face(KEEP, INC) },
    }
}

impl ShadowVolumes {
    /// The volumes of `scene`'s casters, counted as `counting` says (the
    /// plan has checked the camera is perspective and there are no clip
    /// planes) in a stencil of `samples` a pixel: with MSAA each sample
    /// counts its own volumes, so a shadow's edge is anti-aliased too.
    pub fn new(
        ctx: &Arc<Context>,
        scene: &Scene,
        (counting, open_casters): (Counting, OpenCasters),
        samples: u32,
    ) -> Result<ShadowVolumes, Error> {
        let casters = super::shadow_casters::casters(scene, open_casters)?;
        let limits = unsafe { ctx.instance.get_physical_device_properties(ctx.physical) }.limits;
        let triangles = casters.triangle_count() as u64;
        let bytes = VERTICES_PER_TRIANGLE * 16 * triangles;
        let extrude = Pipeline::compute(ctx, "shadow volume extrusion", &shaders::SHADOWS_EXTRUDE_COMP)?;
        let groups = triangles.div_ceil(extrude.workgroup_size()[0] as u64);
        if bytes > limits.max_storage_buffer_range as u64 || groups > limits.max_compute_work_group_count[0] as u64 {
            return Err(Error::Options(format!(
                "scene `{}`: {triangles} caster triangles are more than this device's shadow-volume buffers hold \
                 ({} bytes a light, at most {}); use --shadows maps, or fewer casters",
                scene.name, bytes, limits.max_storage_buffer_range
            )));
        }
        let corners: Vec<f32> = casters.corners.iter().flat_map(|c| c.extend(1.0).to_array()).collect();
        let across: Vec<u32> = casters.across.iter().flat_map(|a| [a[0], a[1], a[2], 0]).collect();
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        // An empty buffer cannot be bound: a scene without casters gets one
        // unused element.
        let at_least = |mut bytes: Vec<u8>| {
            bytes.resize(bytes.len().max(16), 0);
            bytes
        };
        let corners = Buffer::with_data(ctx, "shadow casters: corners", storage, &at_least(of_f32(&corners)))?;
        let across_bytes = of_u32(&across);
        let across = Buffer::with_data(ctx, "shadow casters: across", storage, &at_least(across_bytes))?;
        let lights = scene
            .lights
            .iter()
            .map(|l| {
                let at = match l.kind {
                    LightKind::Directional { direction } => (-direction.normalize()).extend(0.0),
                    _ => l.position.extend(1.0),
                };
                (at, l.casts_shadows)
            })
            .collect();
        let count = Pipeline::graphics(
            ctx,
            &format!("shadow volume counting ({counting:?})"),
            &GraphicsDesc {
                vertex: &shaders::SHADOWS_VOLUME_VERT,
                fragment: None,
                color_formats: &[],
                depth_format: Some(DEPTH_STENCIL_FORMAT),
                depth: DepthState { test: true, write: false, compare: vk::CompareOp::LESS },
                cull: vk::CullModeFlags::NONE,
                blend: Blend::Off,
                stencil: Some(stencil_ops(counting)),
                depth_bias: None,
                samples,
            },
        )?;
        Ok(ShadowVolumes { corners, across, triangles: casters.triangle_count() as u32, lights, extrude, count })
    }

    /// Declare the shading of a frame over the pre-pass's `depth`: ambient
    /// and emission, then per light its volume counted and the light added
    /// where the count is zero, then the blended objects; returns the
    /// radiance.
    pub fn declare_lit<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        geometry: &Geometry<'a>,
        depth: ImageHandle,
    ) -> ImageHandle {
        let (w, h) = geometry.extent;
        let radiance = graph.create_image("radiance", ImageDesc::new(w, h, HDR_FORMAT).with_samples(geometry.samples));
        let opaque = &geometry.runs.opaque;
        let background = geometry.draws.pipelines.background();
        let load = super::environment::background::declare(graph, geometry, background, (radiance, depth));
        let base_target = Target { radiance, load, depth };
        let base = (opaque.clone(), Stage::Shade);
        shading_pass(
            graph,
            "forward ambient and emission",
            geometry,
            base_target,
            base,
            geometry.push((0, 0), true),
            None,
        );
        let camera = &geometry.camera;
        let (eye, near) = (camera.position, camera.near as f32);
        let keep = Target { radiance, load: Load::Keep, depth };
        let view_proj = geometry.constants.view_proj.to_cols_array();
        for (i, volume) in self.declare_extrusion(graph, eye, near).into_iter().enumerate() {
            self.declare_count(graph, i, volume, depth, view_proj);
            let lit = (opaque.clone(), Stage::Lit);
            shading_pass(graph, &format!("light {i}: lit"), geometry, keep, lit, geometry.push((i, 1), false), None);
        }
        declare_blended(graph, geometry, keep);
        radiance
    }

    /// The bytes of one light's volume: at most 24 vertices a triangle.
    fn capacity(&self) -> u64 {
        (VERTICES_PER_TRIANGLE * self.triangles as u64).max(1) * 16
    }

    /// Declare the extrusion of every light's volume seen from `eye` with
    /// its `near` plane distance (a transfer pass setting the indirect draws
    /// to (0, 1, 0, 0), then a compute pass per light).
    fn declare_extrusion<'a>(&'a self, graph: &mut FrameGraph<'a>, eye: glam::Vec3, near: f32) -> Vec<Volume> {
        let capacity = self.capacity();
        let corners = graph.import_buffer(&self.corners, Some(Access::TransferDst), None);
        let across = graph.import_buffer(&self.across, Some(Access::TransferDst), None);
        // A light that casts no shadows gets an empty volume.
        let volumes: Vec<Volume> = (self.lights.iter().enumerate())
            .map(|(i, (_, casts))| Volume {
                indirect: graph.create_buffer(&format!("light {i} volume draw"), INDIRECT_BYTES),
                vertices: graph.create_buffer(&format!("light {i} volume"), if *casts { capacity } else { 16 }),
            })
            .collect();
        let reset = volumes.clone();
        graph.add_pass("shadow volumes: reset draws", |p| {
            for v in &reset {
                p.write(v.indirect, Access::TransferDst);
            }
            p.transfer(move |cmd, res| {
                let empty = of_u32(&[0, 1, 0, 0]);
                for v in &reset {
                    unsafe { res.device().cmd_update_buffer(cmd, res.buffer(v.indirect), 0, &empty) };
                }
            });
        });
        for (i, (v, (light, casts))) in volumes.iter().zip(&self.lights).enumerate() {
            // A light that casts none runs no invocation: its draw stays empty.
            let triangles = if *casts { self.triangles } else { 0 };
            let mut push = of_f32(&light.to_array());
            push.extend(of_f32(&eye.extend(near).to_array()));
            push.extend(of_u32(&[triangles, 0, 0, 0]));
            (graph.compute_pass(&format!("light {i}: extrude shadow volume"), &self.extrude))
                .read(corners)
                .read(across)
                .read_write(v.indirect)
                .write(v.vertices)
                .constants(&push)
                .dispatch([triangles, 1, 1]);
        }
        volumes
    }

    /// Declare light `light`'s counting pass into `depth`'s stencil, with
    /// `view_proj` the frame's infinite-far world-to-clip matrix.
    fn declare_count<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        light: usize,
        volume: Volume,
        depth: ImageHandle,
        view_proj: [f32; 16],
    ) {
        graph.add_pass(&format!("light {light}: count shadow volume"), |p| {
            p.depth(depth, Load::Keep);
            p.read(volume.indirect, Access::IndirectRead);
            p.read(volume.vertices, Access::VertexRead);
            p.raster(move |cmd, res| {
                let device = res.device();
                let extent = res.extent(depth);
                let clear = vk::ClearAttachment {
                    aspect_mask: vk::ImageAspectFlags::STENCIL,
                    color_attachment: 0,
                    clear_value: vk::ClearValue {
                        depth_stencil: vk::ClearDepthStencilValue { depth: 1.0, stencil: 0 },
                    },
                };
                let rect = vk::ClearRect {
                    rect: vk::Rect2D { offset: vk::Offset2D::default(), extent },
                    base_array_layer: 0,
                    layer_count: 1,
                };
                self.count.bind(cmd);
                self.count.layout.push(cmd, &of_f32(&view_proj));
                unsafe {
                    device.cmd_clear_attachments(cmd, &[clear], &[rect]);
                    device.cmd_bind_vertex_buffers(cmd, 0, &[res.buffer(volume.vertices)], &[0]);
                    device.cmd_draw_indirect(cmd, res.buffer(volume.indirect), 0, 1, INDIRECT_BYTES as u32);
                }
            });
        });
    }
}
