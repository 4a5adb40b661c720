//! The forward path: objects whose world AABBs lie outside the view
//! frustum are culled (and counted), then a depth pre-pass, then Lambert
//! shading (lecture section 41) of every visible object from the scene's
//! point, spot and directional lights plus ambient, testing depth
//! LESS_OR_EQUAL against the pre-pass without writing it. Both vertex
//! shaders compute gl_Position by the same `clip_position()` of
//! shaders/common/draw.glsl; `invariant` would be the formal guarantee, but
//! glslang puts it on a block member, which the validation layer's SPIR-V
//! checker warns about. Shaders: `shaders/forward/`.

use super::{bytes_of_f32, Error, RenderOptions, DEPTH_FORMAT, HDR_FORMAT};
use crate::graph::{Access, FrameGraph, ImageHandle, Load};
use crate::scene::bounds::{Aabb, Frustum};
use crate::scene::{LightKind, Scene};
use crate::vk::pipeline::{DepthState, Descriptor, DescriptorSet, GraphicsDesc, Pipeline};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// `MAX_LIGHTS` in shaders/common/lights.glsl.
pub use crate::scene::MAX_LIGHTS;
/// std140 size of one `Light` and of the block's header.
const LIGHT_STRIDE: usize = 64;
const LIGHTS_HEADER: usize = 32;

/// One object's vertex range, material and world bounds.
struct Draw {
    first: u32,
    count: u32,
    albedo: [f32; 4],
    emission: [f32; 4],
    bounds: Aabb,
}

/// How many objects a frame drew and how many view-frustum culling skipped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrawCounts {
    pub drawn: usize,
    pub culled: usize,
}

pub struct Forward {
    positions: Buffer,
    normals: Buffer,
    lights: Buffer,
    draws: Vec<Draw>,
    depth_pipeline: Pipeline,
    lambert_pipeline: Pipeline,
    lights_set: DescriptorSet,
}

/// The `Lights` uniform block of shaders/common/lights.glsl, std140.
fn lights_block(scene: &Scene) -> Result<Vec<u8>, Error> {
    if scene.lights.len() > MAX_LIGHTS {
        return Err(Error::TooManyLights { scene: scene.name.clone(), count: scene.lights.len(), max: MAX_LIGHTS });
    }
    let mut words: Vec<f32> = vec![0.0; (LIGHTS_HEADER + MAX_LIGHTS * LIGHT_STRIDE) / 4];
    words[..3].copy_from_slice(&scene.ambient.to_array());
    let mut bytes = bytes_of_f32(&words);
    bytes[16..20].copy_from_slice(&(scene.lights.len() as u32).to_le_bytes());
    for (i, l) in scene.lights.iter().enumerate() {
        // Kinds as LIGHT_POINT, LIGHT_SPOT, LIGHT_DIRECTIONAL in lights.glsl.
        let (kind, axis, lobe, cone) = match l.kind {
            LightKind::Point { lobe_axis: Some(a) } => (0.0, a.normalize(), 1.0, [0.0, 0.0]),
            LightKind::Point { lobe_axis: None } => (0.0, glam::Vec3::ZERO, 0.0, [0.0, 0.0]),
            LightKind::Spot { direction, inner, outer } => {
                (1.0, direction.normalize(), 0.0, [inner.cos(), outer.cos()])
            }
            LightKind::Directional { direction } => (2.0, direction.normalize(), 0.0, [0.0, 0.0]),
        };
        let light = [
            l.position.x,
            l.position.y,
            l.position.z,
            kind, //
            l.intensity.x,
            l.intensity.y,
            l.intensity.z,
            0.0, //
            axis.x,
            axis.y,
            axis.z,
            lobe, //
            cone[0],
            cone[1],
            0.0,
            0.0,
        ];
        let at = LIGHTS_HEADER + i * LIGHT_STRIDE;
        bytes[at..at + LIGHT_STRIDE].copy_from_slice(&bytes_of_f32(&light));
    }
    Ok(bytes)
}

fn stream(values: impl Iterator<Item = glam::Vec3>) -> Vec<u8> {
    values.flat_map(|v| v.to_array()).flat_map(f32::to_le_bytes).collect()
}

impl Forward {
    pub fn new(ctx: &Arc<Context>, scene: &Scene) -> Result<Forward, Error> {
        let mut draws = Vec::new();
        let mut first = 0;
        for o in &scene.objects {
            let count = o.mesh.positions.len() as u32;
            let m = o.material;
            draws.push(Draw {
                first,
                count,
                albedo: m.albedo.extend(1.0).to_array(),
                emission: m.emission.extend(1.0).to_array(),
                bounds: Aabb::of(&o.mesh.positions),
            });
            first += count;
        }
        let vertex_usage = vk::BufferUsageFlags::VERTEX_BUFFER;
        let positions = stream(scene.objects.iter().flat_map(|o| o.mesh.positions.iter().copied()));
        let normals = stream(scene.objects.iter().flat_map(|o| o.mesh.normals.iter().copied()));
        let positions = Buffer::with_data(ctx, &format!("{} positions", scene.name), vertex_usage, &positions)?;
        let normals = Buffer::with_data(ctx, &format!("{} normals", scene.name), vertex_usage, &normals)?;
        let block = lights_block(scene)?;
        let mut lights = Buffer::new(
            ctx,
            &format!("{} lights", scene.name),
            block.len() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        lights.write(&block)?;

        let depth_pipeline = Pipeline::graphics(
            ctx,
            "depth pre-pass",
            &GraphicsDesc {
                vertex: &shaders::FORWARD_DEPTH_VERT,
                fragment: None,
                color_formats: &[],
                depth_format: Some(DEPTH_FORMAT),
                depth: DepthState { test: true, write: true, compare: vk::CompareOp::LESS },
                cull: vk::CullModeFlags::BACK,
            },
        )?;
        let lambert_pipeline = Pipeline::graphics(
            ctx,
            "forward lambert",
            &GraphicsDesc {
                vertex: &shaders::FORWARD_LAMBERT_VERT,
                fragment: Some(&shaders::FORWARD_LAMBERT_FRAG),
                color_formats: &[HDR_FORMAT],
                depth_format: Some(DEPTH_FORMAT),
                depth: DepthState { test: true, write: false, compare: vk::CompareOp::LESS_OR_EQUAL },
                cull: vk::CullModeFlags::BACK,
            },
        )?;
        let lights_set = DescriptorSet::new(ctx, "forward lights", &lambert_pipeline.layout, 0)?;
        lights_set.write(0, Descriptor::Buffer(lights.raw))?;
        Ok(Forward { positions, normals, lights, draws, depth_pipeline, lambert_pipeline, lights_set })
    }

    fn push(&self, pipeline: &Pipeline, cmd: vk::CommandBuffer, view_proj: &[f32; 16], d: &Draw) {
        let mut data = view_proj.to_vec();
        data.extend_from_slice(&d.albedo);
        data.extend_from_slice(&d.emission);
        pipeline.layout.push(cmd, &bytes_of_f32(&data));
    }

    /// Declare the depth pre-pass and the Lambert pass.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, scene: &Scene, options: &RenderOptions) -> ForwardImages {
        let (w, h) = (options.width, options.height);
        let clip = scene.camera.view_proj(w, h);
        let view_proj = clip.to_cols_array();
        let frustum = Frustum::from_clip(clip);
        let visible: Vec<usize> =
            (0..self.draws.len()).filter(|&i| frustum.intersects(&self.draws[i].bounds)).collect();
        let counts = DrawCounts { drawn: visible.len(), culled: self.draws.len() - visible.len() };
        let visible_in_shading = visible.clone();
        let positions = graph.import_buffer(&self.positions, Some(Access::TransferDst), None);
        let normals = graph.import_buffer(&self.normals, Some(Access::TransferDst), None);
        let lights = graph.import_buffer(&self.lights, Some(Access::HostWrite), None);

        let depth = graph.add_pass("depth pre-pass", |p| {
            let depth = p.create_image("depth", ImageDesc::new(w, h, DEPTH_FORMAT));
            p.depth(depth, Load::ClearDepth(1.0));
            p.read(positions, Access::VertexRead);
            p.raster(move |cmd, res| {
                let device = res.device();
                self.depth_pipeline.bind(cmd);
                unsafe { device.cmd_bind_vertex_buffers(cmd, 0, &[res.buffer(positions)], &[0]) };
                for d in visible.iter().map(|&i| &self.draws[i]) {
                    self.push(&self.depth_pipeline, cmd, &view_proj, d);
                    unsafe { device.cmd_draw(cmd, d.count, 1, d.first, 0) };
                }
            });
            depth
        });

        let radiance = graph.add_pass("forward lambert", |p| {
            let hdr = p.create_image("radiance", ImageDesc::new(w, h, HDR_FORMAT));
            p.color(hdr, Load::Clear([0.0, 0.0, 0.0, 1.0]));
            p.depth_read(depth);
            p.read(positions, Access::VertexRead);
            p.read(normals, Access::VertexRead);
            p.read(lights, Access::UniformRead);
            p.raster(move |cmd, res| {
                let device = res.device();
                self.lambert_pipeline.bind(cmd);
                self.lambert_pipeline.bind_set(cmd, 0, &self.lights_set);
                unsafe {
                    device.cmd_bind_vertex_buffers(cmd, 0, &[res.buffer(positions), res.buffer(normals)], &[0, 0])
                };
                for d in visible_in_shading.iter().map(|&i| &self.draws[i]) {
                    self.push(&self.lambert_pipeline, cmd, &view_proj, d);
                    unsafe { device.cmd_draw(cmd, d.count, 1, d.first, 0) };
                }
            });
            hdr
        });
        ForwardImages { depth, radiance, counts }
    }
}

/// What the forward passes produce.
pub struct ForwardImages {
    /// Depth of the pre-pass (DEPTH_FORMAT).
    pub depth: ImageHandle,
    /// Linear radiance (HDR_FORMAT).
    pub radiance: ImageHandle,
    pub counts: DrawCounts,
}
