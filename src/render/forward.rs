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
use crate::graph::{Access, FrameGraph, ImageHandle, Load, Resources};
use crate::scene::bounds::{Aabb, Frustum};
use crate::scene::{LightKind, Mesh, Object, Scene};
use crate::vk::pipeline::{DepthState, Descriptor, DescriptorSet, GraphicsDesc, Pipeline};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use glam::{Mat3, Mat4};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// `MAX_LIGHTS` in shaders/common/lights.glsl.
pub use crate::scene::MAX_LIGHTS;
/// std140 size of one `Light` and of the block's header.
const LIGHT_STRIDE: usize = 64;
const LIGHTS_HEADER: usize = 32;

/// The descriptor set of the per-instance records (`Instances` in
/// shaders/common/draw.glsl: model matrix, normal matrix as a mat4, albedo,
/// emission; std430, 160 bytes each).
const INSTANCE_SET: u32 = 1;

/// One uploaded mesh: its vertex range, and its instances' range in the
/// instance buffer (instances of a mesh are consecutive).
struct MeshRange {
    first_vertex: u32,
    vertex_count: u32,
    first_instance: u32,
    instance_count: u32,
}

/// One instanced draw.
#[derive(Debug, Clone, Copy)]
struct Run {
    first_vertex: u32,
    vertex_count: u32,
    first_instance: u32,
    instance_count: u32,
}

/// How many objects a frame drew, how many view-frustum culling skipped,
/// and in how many draw calls per pass (one per run of visible instances
/// of a mesh).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrawCounts {
    pub drawn: usize,
    pub culled: usize,
    pub draw_calls: usize,
}

pub struct Forward {
    positions: Buffer,
    normals: Buffer,
    instances: Buffer,
    lights: Buffer,
    meshes: Vec<MeshRange>,
    /// World bounds per instance, in instance-buffer order.
    bounds: Vec<Aabb>,
    depth_pipeline: Pipeline,
    lambert_pipeline: Pipeline,
    lights_set: DescriptorSet,
    instance_set: DescriptorSet,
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
        // Each distinct mesh (by identity) once, its instances together.
        let mut unique: Vec<(&Arc<Mesh>, Vec<&Object>)> = Vec::new();
        for o in &scene.objects {
            match unique.iter_mut().find(|(m, _)| Arc::ptr_eq(m, &o.mesh)) {
                Some((_, users)) => users.push(o),
                None => unique.push((&o.mesh, vec![o])),
            }
        }
        let (mut meshes, mut bounds, mut records) = (Vec::new(), Vec::new(), Vec::new());
        let (mut first_vertex, mut first_instance) = (0, 0);
        for (mesh, users) in &unique {
            let vertex_count = mesh.positions.len() as u32;
            meshes.push(MeshRange { first_vertex, vertex_count, first_instance, instance_count: users.len() as u32 });
            for o in users {
                bounds.push(Aabb::of(&o.world_positions().collect::<Vec<_>>()));
                let normal = Mat4::from_mat3(Mat3::from_mat4(o.transform).inverse().transpose());
                records.extend_from_slice(&o.transform.to_cols_array());
                records.extend_from_slice(&normal.to_cols_array());
                records.extend_from_slice(&o.material.albedo.extend(1.0).to_array());
                records.extend_from_slice(&o.material.emission.extend(1.0).to_array());
            }
            first_vertex += vertex_count;
            first_instance += users.len() as u32;
        }
        let vertex_usage = vk::BufferUsageFlags::VERTEX_BUFFER;
        let positions = stream(unique.iter().flat_map(|(m, _)| m.positions.iter().copied()));
        let normals = stream(unique.iter().flat_map(|(m, _)| m.normals.iter().copied()));
        let positions = Buffer::with_data(ctx, &format!("{} positions", scene.name), vertex_usage, &positions)?;
        let normals = Buffer::with_data(ctx, &format!("{} normals", scene.name), vertex_usage, &normals)?;
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let instances = Buffer::with_data(ctx, &format!("{} instances", scene.name), storage, &bytes_of_f32(&records))?;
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
        // Allocated from the shading pipeline's layout; the depth pipeline's
        // set 1 is defined identically, so the set is bound to both.
        let instance_set = DescriptorSet::new(ctx, "forward instances", &lambert_pipeline.layout, INSTANCE_SET)?;
        instance_set.write(0, Descriptor::Buffer(instances.raw))?;
        Ok(Forward {
            positions,
            normals,
            instances,
            lights,
            meshes,
            bounds,
            depth_pipeline,
            lambert_pipeline,
            lights_set,
            instance_set,
        })
    }

    /// How many distinct meshes were uploaded (objects sharing a mesh share
    /// its vertices) and the bytes of their positions.
    pub fn uploaded(&self) -> (usize, u64) {
        (self.meshes.len(), self.positions.size)
    }

    /// Runs of consecutive visible instances of each mesh, one draw each.
    fn runs(&self, visible: &[bool]) -> Vec<Run> {
        let mut runs = Vec::new();
        for m in &self.meshes {
            let mut i = m.first_instance;
            let end = m.first_instance + m.instance_count;
            while i < end {
                if !visible[i as usize] {
                    i += 1;
                    continue;
                }
                let start = i;
                while i < end && visible[i as usize] {
                    i += 1;
                }
                runs.push(Run {
                    first_vertex: m.first_vertex,
                    vertex_count: m.vertex_count,
                    first_instance: start,
                    instance_count: i - start,
                });
            }
        }
        runs
    }

    /// Bind the instances and the pass's vertex streams, and draw the runs.
    fn draw(
        &self,
        pipeline: &Pipeline,
        cmd: vk::CommandBuffer,
        res: &Resources,
        streams: &[vk::Buffer],
        view_proj: &[f32; 16],
        runs: &[Run],
    ) {
        let device = res.device();
        pipeline.bind(cmd);
        pipeline.bind_set(cmd, INSTANCE_SET, &self.instance_set);
        pipeline.layout.push(cmd, &bytes_of_f32(view_proj));
        let offsets = vec![0; streams.len()];
        unsafe {
            device.cmd_bind_vertex_buffers(cmd, 0, streams, &offsets);
            for r in runs {
                device.cmd_draw(cmd, r.vertex_count, r.instance_count, r.first_vertex, r.first_instance);
            }
        }
    }

    /// Declare the depth pre-pass and the Lambert pass.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, scene: &Scene, options: &RenderOptions) -> ForwardImages {
        let (w, h) = (options.width, options.height);
        let clip = scene.camera.view_proj(w, h);
        let view_proj = clip.to_cols_array();
        let frustum = Frustum::from_clip(clip);
        let visible: Vec<bool> = self.bounds.iter().map(|b| frustum.intersects(b)).collect();
        let runs = self.runs(&visible);
        let drawn = visible.iter().filter(|&&v| v).count();
        let counts = DrawCounts { drawn, culled: visible.len() - drawn, draw_calls: runs.len() };
        let runs_in_shading = runs.clone();
        let positions = graph.import_buffer(&self.positions, Some(Access::TransferDst), None);
        let normals = graph.import_buffer(&self.normals, Some(Access::TransferDst), None);
        let instances = graph.import_buffer(&self.instances, Some(Access::TransferDst), None);
        let lights = graph.import_buffer(&self.lights, Some(Access::HostWrite), None);

        let depth = graph.add_pass("depth pre-pass", |p| {
            let depth = p.create_image("depth", ImageDesc::new(w, h, DEPTH_FORMAT));
            p.depth(depth, Load::ClearDepth(1.0));
            p.read(positions, Access::VertexRead);
            p.read(instances, Access::StorageReadVertex);
            p.raster(move |cmd, res| {
                self.draw(&self.depth_pipeline, cmd, res, &[res.buffer(positions)], &view_proj, &runs);
            });
            depth
        });

        let radiance = graph.add_pass("forward lambert", |p| {
            let hdr = p.create_image("radiance", ImageDesc::new(w, h, HDR_FORMAT));
            p.color(hdr, Load::Clear([0.0, 0.0, 0.0, 1.0]));
            p.depth_read(depth);
            p.read(positions, Access::VertexRead);
            p.read(normals, Access::VertexRead);
            p.read(instances, Access::StorageReadVertex);
            p.read(lights, Access::UniformRead);
            p.raster(move |cmd, res| {
                let streams = [res.buffer(positions), res.buffer(normals)];
                self.lambert_pipeline.bind(cmd);
                self.lambert_pipeline.bind_set(cmd, 0, &self.lights_set);
                self.draw(&self.lambert_pipeline, cmd, res, &streams, &view_proj, &runs_in_shading);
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
