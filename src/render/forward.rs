//! The forward path (lecture section 41, Lambert; sections 35 and 62,
//! bounding volumes over the scene hierarchy): instances outside the view
//! frustum are culled, whole subtrees at a time (`scene::bounds::cull`),
//! and counted; a depth pre-pass draws the opaque and alpha-masked
//! objects (masked ones through the same alpha test as shading); the
//! shading pass tests LESS_OR_EQUAL against it without writing, draws the
//! opaque and masked objects, then the blended ones back to front by the
//! distance of their bounding spheres' centres. Back faces are culled
//! except for double-sided materials.
//!
//! Every vertex shader computes gl_Position by the same `clip_position()`
//! of shaders/common/draw.glsl; `invariant` would be the formal guarantee,
//! but glslang puts it on a block member, which the validation layer's
//! SPIR-V checker warns about. Shaders: `shaders/forward/`. Instancing:
//! `instances.rs`; materials and textures: `materials.rs`.

use super::instances::{block_records, runs, Batch, Run, INSTANCES_PER_BLOCK};
use super::materials::{Interned, Materials};
use super::{bytes_of_f32, Error, RenderOptions, DEPTH_FORMAT, HDR_FORMAT};
use crate::graph::{Access, BufferHandle, FrameGraph, ImageHandle, Load, Resources};
use crate::scene::bounds::{cull, node_bounds, Bounds, Frustum};
use crate::scene::{AlphaMode, LightKind, Mesh, Scene};
use crate::vk::pipeline::{Blend, DepthState, Descriptor, DescriptorSet, GraphicsDesc, Pipeline};
use crate::vk::reflect::{shaders, Shader};
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::collections::HashMap;
use std::sync::Arc;

/// `MAX_LIGHTS` in shaders/common/lights.glsl.
pub use crate::scene::MAX_LIGHTS;
/// std140 size of one `Light` and of the block's header.
const LIGHT_STRIDE: usize = 64;
const LIGHTS_HEADER: usize = 32;
const LIGHTS_SET: u32 = 0;
const INSTANCE_SET: u32 = 1;
use super::materials::MATERIAL_SET;

/// How many instances a frame drew, how many view-frustum culling skipped,
/// and in how many draw calls of the shading pass (one per run of visible
/// instances of a batch).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct DrawCounts {
    pub drawn: usize,
    pub culled: usize,
    /// Scene-tree nodes whose whole subtree one test culled.
    pub culled_subtrees: usize,
    /// Bounds tested (nodes and objects) to decide it.
    pub bound_tests: usize,
    pub draw_calls: usize,
}

/// One uploaded mesh's vertex range.
struct MeshRange {
    first_vertex: u32,
    vertex_count: u32,
}

/// The pipeline variants a batch draws with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Variant {
    alpha: AlphaClass,
    double_sided: bool,
    /// Reads textures (forward/lambert_textured.frag).
    textured: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum AlphaClass {
    Opaque,
    Mask,
    Blend,
}

/// The vertex streams, one buffer each (binding = location in the shaders).
const STREAMS: usize = 5;

pub struct Forward {
    streams: Vec<Buffer>,
    lights: Buffer,
    lights_set: DescriptorSet,
    blocks: Vec<(Buffer, DescriptorSet)>,
    meshes: Vec<MeshRange>,
    batches: Vec<Batch>,
    /// World bounds per object and per node of the scene tree.
    object_bounds: Vec<Bounds>,
    node_bounds: Vec<Option<Bounds>>,
    /// The object in each instance slot.
    slot_objects: Vec<usize>,
    materials: Materials,
    /// (variant, depth pipeline or None for blended, shading pipeline).
    pipelines: Vec<(Variant, Option<Pipeline>, Pipeline)>,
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

/// The five vertex streams of the given meshes, concatenated; absent
/// attributes get UV (0, 0), a zero tangent (no normal mapping) and white.
fn stream_bytes(meshes: &[&Arc<Mesh>]) -> [Vec<u8>; STREAMS] {
    let mut out: [Vec<u8>; STREAMS] = Default::default();
    let put = |v: &mut Vec<u8>, floats: &[f32]| v.extend(floats.iter().flat_map(|x| x.to_le_bytes()));
    for m in meshes {
        let n = m.positions.len();
        for i in 0..n {
            put(&mut out[0], &m.positions[i].to_array());
            put(&mut out[1], &m.normals[i].to_array());
            put(&mut out[2], &m.uvs.get(i).map_or([0.0; 2], |u| u.to_array()));
            put(&mut out[3], &m.tangents.get(i).map_or([0.0; 4], |t| t.to_array()));
            put(&mut out[4], &m.colors.get(i).map_or([1.0; 4], |c| c.to_array()));
        }
    }
    out
}

fn variant_of(m: &crate::scene::Material) -> Variant {
    let alpha = match m.alpha_mode {
        AlphaMode::Opaque => AlphaClass::Opaque,
        AlphaMode::Mask { .. } => AlphaClass::Mask,
        AlphaMode::Blend => AlphaClass::Blend,
    };
    Variant { alpha, double_sided: m.double_sided, textured: m.textures().next().is_some() }
}

fn variant_pipelines(ctx: &Arc<Context>, v: Variant) -> Result<(Option<Pipeline>, Pipeline), Error> {
    let cull = if v.double_sided { vk::CullModeFlags::NONE } else { vk::CullModeFlags::BACK };
    let sided = if v.double_sided { "double-sided" } else { "single-sided" };
    let (fragment, textured) = if v.textured {
        (&shaders::FORWARD_LAMBERT_TEXTURED_FRAG, "textured")
    } else {
        (&shaders::FORWARD_LAMBERT_FRAG, "untextured")
    };
    let depth_shaders: Option<(&Shader, Option<&Shader>)> = match v.alpha {
        AlphaClass::Opaque => Some((&shaders::FORWARD_DEPTH_VERT, None)),
        AlphaClass::Mask => Some((&shaders::FORWARD_DEPTH_MASK_VERT, Some(&shaders::FORWARD_DEPTH_MASK_FRAG))),
        AlphaClass::Blend => None,
    };
    let depth = depth_shaders
        .map(|(vertex, fragment)| {
            Pipeline::graphics(
                ctx,
                &format!("depth pre-pass {:?} {sided} {textured}", v.alpha),
                &GraphicsDesc {
                    vertex,
                    fragment,
                    color_formats: &[],
                    depth_format: Some(DEPTH_FORMAT),
                    depth: DepthState { test: true, write: true, compare: vk::CompareOp::LESS },
                    cull,
                    blend: Blend::Off,
                    stencil: None,
                },
            )
        })
        .transpose()?;
    let shade = Pipeline::graphics(
        ctx,
        &format!("forward lambert {:?} {sided} {textured}", v.alpha),
        &GraphicsDesc {
            vertex: &shaders::FORWARD_LAMBERT_VERT,
            fragment: Some(fragment),
            color_formats: &[HDR_FORMAT],
            depth_format: Some(DEPTH_FORMAT),
            depth: DepthState { test: true, write: false, compare: vk::CompareOp::LESS_OR_EQUAL },
            cull,
            blend: if v.alpha == AlphaClass::Blend { Blend::Alpha } else { Blend::Off },
            stencil: None,
        },
    )?;
    Ok((depth, shade))
}

impl Forward {
    pub fn new(ctx: &Arc<Context>, scene: &Scene) -> Result<Forward, Error> {
        // Each distinct mesh (by identity) once; batches of (mesh, material).
        let mut unique: Vec<&Arc<Mesh>> = Vec::new();
        let mut mesh_index: HashMap<*const Mesh, usize> = HashMap::new();
        let mut interned = Interned::default();
        let mut keyed: Vec<((usize, usize), usize)> = Vec::new(); // ((mesh, material), object)
        for (i, o) in scene.objects.iter().enumerate() {
            let mesh = *mesh_index.entry(Arc::as_ptr(&o.mesh)).or_insert_with(|| {
                unique.push(&o.mesh);
                unique.len() - 1
            });
            keyed.push(((mesh, interned.index(&o.material)), i));
        }
        let material_list = interned.list;
        keyed.sort_by_key(|(k, _)| *k);
        let mut batches: Vec<Batch> = Vec::new();
        let mut transforms = Vec::new();
        let mut slot_objects = Vec::new();
        for ((mesh, material), object) in keyed {
            let o = &scene.objects[object];
            match batches.last_mut() {
                Some(b) if (b.mesh, b.material) == (mesh, material) => b.count += 1,
                _ => batches.push(Batch { mesh, material, first: transforms.len(), count: 1 }),
            }
            transforms.push(o.transform);
            slot_objects.push(object);
        }
        let mut meshes = Vec::new();
        let mut first_vertex = 0;
        for m in &unique {
            let vertex_count = m.positions.len() as u32;
            meshes.push(MeshRange { first_vertex, vertex_count });
            first_vertex += vertex_count;
        }
        let names = ["positions", "normals", "uvs", "tangents", "colors"];
        // An empty scene still binds valid (one-vertex) streams.
        let streams = stream_bytes(&unique)
            .into_iter()
            .zip(names)
            .map(|(mut bytes, n)| {
                if bytes.is_empty() {
                    bytes = vec![0; 16];
                }
                Buffer::with_data(ctx, &format!("{} {n}", scene.name), vk::BufferUsageFlags::VERTEX_BUFFER, &bytes)
            })
            .collect::<Result<Vec<_>, _>>()?;

        let mut variants: Vec<Variant> = batches.iter().map(|b| variant_of(&material_list[b.material])).collect();
        variants.sort_by_key(|v| (v.alpha as u8, v.double_sided, v.textured));
        variants.dedup();
        if variants.is_empty() {
            // An empty scene still needs a layout for its sets.
            variants.push(Variant { alpha: AlphaClass::Opaque, double_sided: false, textured: false });
        }
        let pipelines = variants
            .into_iter()
            .map(|v| variant_pipelines(ctx, v).map(|(d, s)| (v, d, s)))
            .collect::<Result<Vec<_>, _>>()?;
        let layout = &pipelines[0].2.layout;

        let block = lights_block(scene)?;
        let mut lights = Buffer::new(
            ctx,
            &format!("{} lights", scene.name),
            block.len() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        lights.write(&block)?;
        let lights_set = DescriptorSet::new(ctx, "forward lights", layout, LIGHTS_SET)?;
        lights_set.write(0, Descriptor::Buffer(lights.raw))?;
        // Sets are allocated from one shading layout; every pipeline's sets
        // 1 and 2 are defined identically, so they bind to all of them.
        let mut blocks = Vec::new();
        for (i, chunk) in transforms.chunks(INSTANCES_PER_BLOCK).enumerate() {
            let name = format!("{} instances {i}", scene.name);
            let records = bytes_of_f32(&block_records(chunk));
            let buffer = Buffer::with_data(ctx, &name, vk::BufferUsageFlags::UNIFORM_BUFFER, &records)?;
            let set = DescriptorSet::new(ctx, &name, layout, INSTANCE_SET)?;
            set.write(0, Descriptor::Buffer(buffer.raw))?;
            blocks.push((buffer, set));
        }
        let materials = Materials::new(ctx, scene, material_list, layout)?;
        let object_bounds: Vec<Bounds> =
            scene.objects.iter().map(|o| Bounds::of(&o.world_positions().collect::<Vec<_>>())).collect();
        let node_bounds = node_bounds(&scene.nodes, &object_bounds);
        Ok(Forward {
            streams,
            lights,
            lights_set,
            blocks,
            meshes,
            batches,
            object_bounds,
            node_bounds,
            slot_objects,
            materials,
            pipelines,
        })
    }

    /// How many distinct meshes were uploaded (objects sharing a mesh share
    /// its vertices), the bytes of their positions, and the textures
    /// uploaded (with the two 1×1 defaults).
    pub fn uploaded(&self) -> (usize, u64, usize) {
        (self.meshes.len(), self.streams[0].size, self.materials.images.len())
    }

    /// The pipelines a batch draws with.
    fn variant(&self, batch: &Batch) -> Variant {
        variant_of(&self.materials.list[batch.material])
    }

    fn pipeline(&self, v: Variant) -> &(Variant, Option<Pipeline>, Pipeline) {
        self.pipelines.iter().find(|p| p.0 == v).expect("a pipeline for every variant in use")
    }

    /// Draw `runs` in order, binding a pipeline or set only when it changes;
    /// `depth` picks the pre-pass pipelines.
    fn draw_runs(&self, cmd: vk::CommandBuffer, res: &Resources, view_proj: &[f32; 16], runs: &[Run], depth: bool) {
        let device = res.device();
        let (mut bound_pipeline, mut bound_block, mut bound_material) = (None, None, None);
        for r in runs {
            let batch = &self.batches[r.batch];
            let variant = self.variant(batch);
            let (_, depth_pipeline, shade) = self.pipeline(variant);
            let pipeline =
                if depth { depth_pipeline.as_ref().expect("blended runs have no depth pass") } else { shade };
            if bound_pipeline != Some(pipeline.raw) {
                pipeline.bind(cmd);
                if !depth {
                    pipeline.bind_set(cmd, LIGHTS_SET, &self.lights_set);
                }
                pipeline.layout.push(cmd, &bytes_of_f32(view_proj));
                (bound_pipeline, bound_block, bound_material) = (Some(pipeline.raw), None, None);
            }
            if bound_block != Some(r.block) {
                pipeline.bind_set(cmd, INSTANCE_SET, &self.blocks[r.block].1);
                bound_block = Some(r.block);
            }
            let needs_material = !depth || variant.alpha == AlphaClass::Mask;
            if needs_material && bound_material != Some(batch.material) {
                pipeline.bind_set(cmd, MATERIAL_SET, &self.materials.sets[batch.material]);
                bound_material = Some(batch.material);
            }
            let m = &self.meshes[batch.mesh];
            unsafe { device.cmd_draw(cmd, m.vertex_count, r.count, m.first_vertex, r.first_in_block) };
        }
    }

    fn bind_streams(&self, cmd: vk::CommandBuffer, res: &Resources, streams: &[BufferHandle]) {
        let buffers: Vec<vk::Buffer> = streams.iter().map(|&s| res.buffer(s)).collect();
        unsafe { res.device().cmd_bind_vertex_buffers(cmd, 0, &buffers, &[0; STREAMS]) };
    }

    /// Declare the depth pre-pass and the Lambert pass.
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, scene: &Scene, options: &RenderOptions) -> ForwardImages {
        let (w, h) = (options.width, options.height);
        let clip = scene.camera.view_proj(w, h);
        let view_proj = clip.to_cols_array();
        let frustum = Frustum::from_clip(clip);
        let culling = cull(&frustum, &scene.nodes, &self.node_bounds, &self.object_bounds);
        let visible: Vec<bool> = self.slot_objects.iter().map(|&o| culling.visible[o]).collect();
        let all = runs(&self.batches, &visible);
        let blended = |r: &Run| self.variant(&self.batches[r.batch]).alpha == AlphaClass::Blend;
        let depth_runs: Vec<Run> = all.iter().copied().filter(|r| !blended(r)).collect();
        // Blended instances one by one, farthest first.
        let eye = scene.camera.position;
        let mut back_to_front: Vec<(f32, Run)> = Vec::new();
        for r in all.iter().filter(|r| blended(r)) {
            for i in 0..r.count {
                let slot = r.block * INSTANCES_PER_BLOCK + (r.first_in_block + i) as usize;
                let one = Run { first_in_block: r.first_in_block + i, count: 1, ..*r };
                let centre = self.object_bounds[self.slot_objects[slot]].centre;
                back_to_front.push((centre.distance_squared(eye), one));
            }
        }
        back_to_front.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut shading_runs = depth_runs.clone();
        shading_runs.extend(back_to_front.into_iter().map(|(_, r)| r));
        let drawn = visible.iter().filter(|&&v| v).count();
        let counts = DrawCounts {
            drawn,
            culled: visible.len() - drawn,
            culled_subtrees: culling.culled_subtrees,
            bound_tests: culling.tests,
            draw_calls: shading_runs.len(),
        };

        let streams: Vec<BufferHandle> =
            self.streams.iter().map(|s| graph.import_buffer(s, Some(Access::TransferDst), None)).collect();
        let blocks: Vec<BufferHandle> =
            self.blocks.iter().map(|(b, _)| graph.import_buffer(b, Some(Access::TransferDst), None)).collect();
        let lights = graph.import_buffer(&self.lights, Some(Access::HostWrite), None);
        // Material blocks and textures: uploaded once, the textures left
        // sampled-ready by their upload (vk/texture.rs).
        let material_blocks: Vec<BufferHandle> =
            (self.materials.blocks.iter()).map(|b| graph.import_buffer(b, Some(Access::TransferDst), None)).collect();
        let textures: Vec<ImageHandle> = (self.materials.images.iter())
            .map(|i| graph.import_image(i, Some(Access::SampledFragment), None))
            .collect();
        let masked = depth_runs.iter().any(|r| self.variant(&self.batches[r.batch]).alpha == AlphaClass::Mask);
        let (depth_streams, shade_streams) = (streams.clone(), streams.clone());
        let shade_blocks = blocks.clone();
        let material_reads = |p: &mut crate::graph::PassBuilder<'_, 'a>| {
            for &b in &material_blocks {
                p.read(b, Access::UniformRead);
            }
            for &t in &textures {
                p.read(t, Access::SampledFragment);
            }
        };

        let depth = graph.add_pass("depth pre-pass", |p| {
            let depth = p.create_image("depth", ImageDesc::new(w, h, DEPTH_FORMAT));
            p.depth(depth, Load::ClearDepth(1.0));
            for &s in &depth_streams {
                p.read(s, Access::VertexRead);
            }
            for &b in &blocks {
                p.read(b, Access::UniformRead);
            }
            if masked {
                material_reads(p);
            }
            p.raster(move |cmd, res| {
                self.bind_streams(cmd, res, &depth_streams);
                self.draw_runs(cmd, res, &view_proj, &depth_runs, true);
            });
            depth
        });

        let radiance = graph.add_pass("forward lambert", |p| {
            let hdr = p.create_image("radiance", ImageDesc::new(w, h, HDR_FORMAT));
            p.color(hdr, Load::Clear([0.0, 0.0, 0.0, 1.0]));
            p.depth_read(depth);
            for &s in &shade_streams {
                p.read(s, Access::VertexRead);
            }
            for &b in &shade_blocks {
                p.read(b, Access::UniformRead);
            }
            p.read(lights, Access::UniformRead);
            material_reads(p);
            p.raster(move |cmd, res| {
                self.bind_streams(cmd, res, &shade_streams);
                self.draw_runs(cmd, res, &view_proj, &shading_runs, false);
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
