//! The scene on the GPU and the draw plumbing every geometry pass shares
//! (lecture sections 7, 34, 35, 62): each distinct mesh's vertex streams
//! uploaded once, objects grouped into batches of (mesh, material) whose
//! instances fill uniform blocks (`instances.rs`), the materials
//! (`materials.rs`), the lights block and the lightmap; per frame, the
//! instances outside the view frustum culled whole subtrees at a time
//! (`scene::bounds::cull`), the visible ones drawn as runs (one instanced
//! draw each), blended ones back to front by the distance of their
//! bounding spheres' centres.
//!
//! Built once per scene (and lightmap): a technique change keeps it
//! (`render/mod.rs`). The descriptor sets are allocated from the layout of
//! the plain shading shaders; every shading pipeline defines sets 0, 1, 2,
//! 4 and 5 (the environment) identically, so they bind to all of them.
//! Oracle: tests/gltf.rs (a mesh used by N nodes is uploaded once and drawn
//! in one call), tests/render.rs (culling counts and the goldens).

pub mod constants;
pub mod instance_blocks;
pub mod variants;

use super::environment::{EnvironmentGpu, ENVIRONMENT_SET};
use super::instances::{runs, Batch, Run, INSTANCES_PER_BLOCK};
use super::lightmap::{LightmapBinding, LIGHTMAP_SET};
use super::materials::{Interned, Materials, MATERIAL_SET};
use super::shadow_maps::SHADOW_SET;
use super::Error;
use crate::graph::{Access, BufferHandle, FrameGraph, ImageHandle, PassBuilder, Resources};
use crate::scene::bounds::{cull, node_bounds, Aabb, Bounds, Frustum};
use crate::scene::lightmap::Baked;
use crate::scene::{Mesh, Scene};
use crate::settings::Technique;
use crate::vk::adapter::MAX_CLIP_PLANES;
use crate::vk::bytes::of_f32;
use crate::vk::descriptors::{Descriptor, DescriptorSet};
use crate::vk::pipeline::PipelineLayout;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context};
use ash::vk;
use glam::{Mat4, Vec3};
use gpu_allocator::MemoryLocation;
use instance_blocks::InstanceBlocks;
use std::collections::HashMap;
use std::sync::Arc;
use variants::{variant_of, AlphaClass, Pipelines, Stage, Variant};

const LIGHTS_SET: u32 = 0;
const INSTANCE_SET: u32 = 1;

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

/// The vertex streams, one buffer each (binding = location in the shaders).
const STREAMS: usize = 6;

pub struct SceneGpu {
    streams: Vec<Buffer>,
    lights: Buffer,
    lights_set: DescriptorSet,
    blocks: InstanceBlocks,
    /// The user clip planes' uniform block, bound with every instance block.
    clip: Buffer,
    meshes: Vec<MeshRange>,
    batches: Vec<Batch>,
    /// World bounds per object and per node of the scene tree.
    object_bounds: Vec<Bounds>,
    node_bounds: Vec<Option<Bounds>>,
    /// Each object's mesh's box in its own space (for bounds of new poses).
    object_boxes: Vec<Aabb>,
    /// The whole scene's bounds over its animation (None: still).
    swept: Option<Aabb>,
    /// The object in each instance slot.
    slot_objects: Vec<usize>,
    materials: Materials,
    /// The variants the batches draw with.
    pub variants: Vec<Variant>,
    /// The lightmap the shading passes read (a black one without a bake).
    lightmap: LightmapBinding,
    /// The scene's environment, precomputed (black placeholders without one).
    pub environment: EnvironmentGpu,
    /// The layout the sets were allocated with, kept while they live.
    _sets_layout: PipelineLayout,
}

/// A frame's visible runs: opaque and masked ones in batch order, blended
/// ones back to front.
pub struct FrameRuns {
    pub opaque: Vec<Run>,
    pub blended: Vec<Run>,
    pub counts: DrawCounts,
}

/// The six vertex streams of the given meshes (each with its lightmap
/// positions, if baked), concatenated; the UV stream holds both sets (TEXCOORD_0
/// in xy, TEXCOORD_1 in zw); absent attributes get UV (0, 0), a
/// zero tangent (no normal mapping), white and lightmap position (0, 0).
fn stream_bytes(meshes: &[(&Arc<Mesh>, Option<&[glam::Vec2]>)]) -> [Vec<u8>; STREAMS] {
    let mut out: [Vec<u8>; STREAMS] = Default::default();
    let put = |v: &mut Vec<u8>, floats: &[f32]| v.extend(of_f32(floats));
    for (m, lightmap) in meshes {
        let n = m.positions.len();
        for i in 0..n {
            put(&mut out[0], &m.positions[i].to_array());
            put(&mut out[1], &m.normals[i].to_array());
            let uv = |set: &[glam::Vec2]| set.get(i).map_or([0.0; 2], |u| u.to_array());
            put(&mut out[2], &[uv(&m.uvs), uv(&m.uvs1)].concat());
            put(&mut out[3], &m.tangents.get(i).map_or([0.0; 4], |t| t.to_array()));
            put(&mut out[4], &m.colors.get(i).map_or([1.0; 4], |c| c.to_array()));
            put(&mut out[5], &lightmap.and_then(|l| l.get(i)).map_or([0.0; 2], |p| p.to_array()));
        }
    }
    out
}

impl SceneGpu {
    /// Upload `scene`, shading with `baked` where given, its textures
    /// filtered anisotropically where `anisotropic` (and the device can).
    pub fn new(ctx: &Arc<Context>, scene: &Scene, baked: Option<&Baked>, anisotropic: bool) -> Result<SceneGpu, Error> {
        if let Some(b) = baked.filter(|b| b.positions.len() != scene.objects.len()) {
            return Err(Error::Options(format!(
                "scene `{}` has {} objects and its lightmap positions are for {}: bake it again",
                scene.name,
                scene.objects.len(),
                b.positions.len()
            )));
        }
        // Each distinct mesh (by identity) once; batches of (mesh,
        // material). A lightmap gives every object positions of its own,
        // so then no two objects share their vertices.
        let mut unique: Vec<(&Arc<Mesh>, Option<&[glam::Vec2]>)> = Vec::new();
        let mut mesh_index: HashMap<(*const Mesh, usize), usize> = HashMap::new();
        let mut interned = Interned::default();
        let mut keyed: Vec<((usize, usize), usize)> = Vec::new(); // ((mesh, material), object)
        let mut object_meshes = Vec::new();
        for (i, o) in scene.objects.iter().enumerate() {
            let own = baked.map(|b| b.positions[i].as_slice());
            let key = (Arc::as_ptr(&o.mesh), if own.is_some() { i } else { 0 });
            let mesh = *mesh_index.entry(key).or_insert_with(|| {
                unique.push((&o.mesh, own));
                unique.len() - 1
            });
            keyed.push(((mesh, interned.index(&o.material)), i));
            object_meshes.push(mesh);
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
            transforms.push((o.transform, object));
            slot_objects.push(object);
        }
        let mut meshes = Vec::new();
        let mut first_vertex = 0;
        for (m, _) in &unique {
            let vertex_count = m.positions.len() as u32;
            meshes.push(MeshRange { first_vertex, vertex_count });
            first_vertex += vertex_count;
        }
        let names = ["positions", "normals", "uvs", "tangents", "colors", "lightmap positions"];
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
        let object_bounds: Vec<Bounds> =
            scene.objects.iter().map(|o| Bounds::of(&o.world_positions().collect::<Vec<_>>())).collect();
        let mesh_boxes: Vec<Aabb> = unique.iter().map(|(m, _)| Aabb::of(&m.positions)).collect();
        let object_boxes: Vec<Aabb> = object_meshes.iter().map(|&m| mesh_boxes[m]).collect();
        let swept = scene.animation.as_ref().and_then(|a| swept_bounds(a, &object_bounds, &object_boxes));

        let layout =
            PipelineLayout::new(ctx, "scene sets", &[&shaders::FORWARD_LAMBERT_VERT, &shaders::FORWARD_LAMBERT_FRAG])?;
        let block = crate::scene::light_block::lights_block(scene);
        let usage = vk::BufferUsageFlags::UNIFORM_BUFFER;
        let mut lights =
            Buffer::new(ctx, &format!("{} lights", scene.name), block.len() as u64, usage, MemoryLocation::CpuToGpu)?;
        lights.write(&block)?;
        let lights_set = DescriptorSet::new(ctx, "forward lights", &layout, LIGHTS_SET)?;
        lights_set.write(0, Descriptor::Buffer(lights.raw))?;
        let clip_bytes = (MAX_CLIP_PLANES as u64) * 16;
        let mut clip = Buffer::new(ctx, "clip planes", clip_bytes, usage, MemoryLocation::CpuToGpu)?;
        clip.write(&clip_block(&[]))?;
        let blocks = InstanceBlocks::new(ctx, &scene.name, &layout, &clip, transforms, scene.animation.is_some())?;
        let materials = Materials::new(ctx, scene, material_list, &layout, anisotropic)?;
        let lightmap = LightmapBinding::new(ctx, baked, &layout)?;
        let environment = EnvironmentGpu::new(ctx, scene.environment.as_ref(), &layout)?;
        let node_bounds = node_bounds(&scene.nodes, &object_bounds);
        Ok(SceneGpu {
            streams,
            lights,
            lights_set,
            blocks,
            clip,
            meshes,
            batches,
            object_bounds,
            node_bounds,
            object_boxes,
            swept,
            slot_objects,
            materials,
            variants,
            lightmap,
            environment,
            _sets_layout: layout,
        })
    }

    /// Write the technique's clip planes (the caller makes sure no frame
    /// in flight reads them).
    pub fn set_clip_planes(&mut self, technique: &Technique) -> Result<(), Error> {
        Ok(self.clip.write(&clip_block(&technique.clip_planes))?)
    }

    /// The whole scene's bounds (None for an empty scene); for an
    /// animated one, over its animation.
    pub fn bounds(&self) -> Option<Aabb> {
        self.swept.or_else(|| Bounds::union(&self.object_bounds).map(|b| b.aabb))
    }

    /// Give objects new world transforms (an animation's pose) in the
    /// instance blocks and the culling bounds; an error for a scene without
    /// an animation. The caller has waited for the frame before the last one
    /// drawn (`instance_blocks.rs`).
    pub fn set_object_transforms(
        &mut self,
        nodes: &[crate::scene::Node],
        transforms: &[(usize, Mat4)],
    ) -> Result<(), Error> {
        self.blocks.set_transforms(transforms)?;
        for &(object, m) in transforms {
            self.object_bounds[object] = posed_bounds(&self.object_boxes[object], m);
        }
        self.node_bounds = node_bounds(nodes, &self.object_bounds);
        Ok(())
    }

    /// Filter the material textures anisotropically or not from now on:
    /// the materials uploaded again with their new samplers (the caller
    /// waits for the GPU first: frames in flight bind the old sets).
    pub fn set_anisotropy(&mut self, ctx: &Arc<Context>, scene: &Scene, anisotropic: bool) -> Result<(), Error> {
        let list = self.materials.list.clone();
        self.materials = Materials::new(ctx, scene, list, &self._sets_layout, anisotropic)?;
        Ok(())
    }

    /// How many distinct meshes were uploaded (objects sharing a mesh share
    /// its vertices), the bytes of their positions, and the textures
    /// uploaded (with the two 1×1 defaults).
    pub fn uploaded(&self) -> (usize, u64, usize) {
        (self.meshes.len(), self.streams[0].size, self.materials.images.len())
    }

    /// The pipelines a batch draws with.
    fn variant(&self, batch: usize) -> Variant {
        variant_of(&self.materials.list[self.batches[batch].material])
    }

    /// Whether any of `runs` is alpha-masked.
    fn masked(&self, runs: &[Run]) -> bool {
        runs.iter().any(|r| self.variant(r.batch).alpha == AlphaClass::Mask)
    }

    /// The frame's visible runs of `scene` from `eye` through `frustum`.
    pub fn frame_runs(&self, scene: &Scene, frustum: &Frustum, eye: glam::Vec3) -> FrameRuns {
        let culling = cull(frustum, &scene.nodes, &self.node_bounds, &self.object_bounds);
        let visible: Vec<bool> = self.slot_objects.iter().map(|&o| culling.visible[o]).collect();
        let all = runs(&self.batches, &visible);
        let blended = |r: &Run| self.variant(r.batch).alpha == AlphaClass::Blend;
        let opaque: Vec<Run> = all.iter().copied().filter(|r| !blended(r)).collect();
        // Blended instances one by one, farthest first.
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
        let blended: Vec<Run> = back_to_front.into_iter().map(|(_, r)| r).collect();
        let drawn = visible.iter().filter(|&&v| v).count();
        let counts = DrawCounts {
            drawn,
            culled: visible.len() - drawn,
            culled_subtrees: culling.culled_subtrees,
            bound_tests: culling.tests,
            draw_calls: opaque.len() + blended.len(),
        };
        FrameRuns { opaque, blended, counts }
    }

    /// The runs of every instance that casts shadows (no view-frustum
    /// culling: casters out of view still shadow).
    pub fn caster_runs(&self, scene: &Scene) -> Vec<Run> {
        let casting: Vec<bool> = self.slot_objects.iter().map(|&o| scene.objects[o].occludes()).collect();
        runs(&self.batches, &casting)
    }

    /// The scene's buffers and textures, imported into `graph`.
    pub fn import(&self, graph: &mut FrameGraph<'_>) -> Inputs {
        let uploaded = |graph: &mut FrameGraph<'_>, b: &Buffer| graph.import_buffer(b, Some(Access::TransferDst), None);
        // The instance blocks and the clip planes bound with them.
        let mut blocks = self.blocks.import(graph);
        blocks.push(graph.import_buffer(&self.clip, Some(Access::HostWrite), None));
        Inputs {
            streams: self.streams.iter().map(|s| uploaded(graph, s)).collect(),
            blocks,
            lights: graph.import_buffer(&self.lights, Some(Access::HostWrite), None),
            material_blocks: self.materials.blocks.iter().map(|b| uploaded(graph, b)).collect(),
            // Left sampled-ready by their upload (render/texture_upload.rs); the
            // lightmap with them.
            textures: (self.materials.images.iter().chain([&self.lightmap.image]))
                .map(|i| graph.import_image(i, Some(Access::SampledFragment), None))
                .collect(),
            environment: self.environment.import(graph),
        }
    }
}

/// The bounds of a mesh with box `b` under `m`: its eight corners'.
fn posed_bounds(b: &Aabb, m: Mat4) -> Bounds {
    let corners: Vec<Vec3> = (0..8)
        .map(|k| m.transform_point3(Vec3::select(glam::BVec3::new(k & 1 != 0, k & 2 != 0, k & 4 != 0), b.hi, b.lo)))
        .collect();
    Bounds::of(&corners)
}

/// The scene's box over its animation: the rest pose's, and each pose at
/// 30 Hz over the longest channel (at most 1,000 of them; motion between
/// samples may reach past it, which only the shadow maps' depth ranges see).
fn swept_bounds(animation: &crate::scene::animation::SceneAnimation, rest: &[Bounds], boxes: &[Aabb]) -> Option<Aabb> {
    let mut all = Bounds::union(rest)?;
    let samples = ((animation.duration() * 30.0).ceil() as usize).clamp(1, 1000);
    for k in 0..=samples {
        let t = animation.duration() * k as f32 / samples as f32;
        let posed: Vec<Bounds> = animation.pose(t).iter().map(|&(o, m)| posed_bounds(&boxes[o], m)).collect();
        all = Bounds::union(&[&[all][..], &posed].concat())?;
    }
    Some(all.aabb)
}

/// The clip planes' uniform block: unused slots keep everything (w = 1).
fn clip_block(planes: &[glam::Vec4]) -> Vec<u8> {
    let mut all = [glam::Vec4::W; MAX_CLIP_PLANES as usize];
    all[..planes.len()].copy_from_slice(planes);
    of_f32(&all.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>())
}

/// What the geometry passes read, as the frame's graph holds it.
#[derive(Clone)]
pub struct Inputs {
    streams: Vec<BufferHandle>,
    blocks: Vec<BufferHandle>,
    pub lights: BufferHandle,
    material_blocks: Vec<BufferHandle>,
    textures: Vec<ImageHandle>,
    pub environment: super::environment::EnvironmentInputs,
}

impl Inputs {
    /// Declare the reads of a pass: always the vertex streams and instance
    /// blocks; the lights when it shades; the materials when it shades or
    /// tests alpha masks.
    pub fn declare(&self, p: &mut PassBuilder<'_, '_>, shades: bool, materials: bool) {
        for &s in &self.streams {
            p.read(s, Access::VertexRead);
        }
        for &b in &self.blocks {
            p.read(b, Access::UniformRead);
        }
        if shades {
            p.read(self.lights, Access::UniformRead);
            self.environment.declare_reads(p);
        }
        if materials {
            for &b in &self.material_blocks {
                p.read(b, Access::UniformRead);
            }
            for &t in &self.textures {
                p.read(t, Access::SampledFragment);
            }
        }
    }
}

/// A frame's draws: the scene's uploads with the technique's pipelines.
#[derive(Clone, Copy)]
pub struct Draws<'a> {
    pub scene: &'a SceneGpu,
    pub pipelines: &'a Pipelines,
    pub technique: &'a Technique,
}

impl<'a> Draws<'a> {
    /// Whether any of `runs` is alpha-masked (its depth-only draws then
    /// read materials).
    pub fn masked(&self, runs: &[Run]) -> bool {
        self.scene.masked(runs)
    }

    pub fn bind_streams(&self, cmd: vk::CommandBuffer, res: &Resources, inputs: &Inputs) {
        let buffers: Vec<vk::Buffer> = inputs.streams.iter().map(|&s| res.buffer(s)).collect();
        unsafe { res.device().cmd_bind_vertex_buffers(cmd, 0, &buffers, &[0; STREAMS]) };
    }

    /// Draw `runs` in order with `stage`'s pipelines, binding a pipeline or
    /// set only when it changes. `maps_set`: the frame's shadow-map set,
    /// bound to the pipelines that read it.
    pub fn draw_runs(
        &self,
        cmd: vk::CommandBuffer,
        res: &Resources,
        push: &[u8],
        (runs, stage): (&[Run], Stage),
        maps_set: Option<&DescriptorSet>,
    ) {
        let device = res.device();
        let gpu = self.scene;
        let (mut bound_pipeline, mut bound_block, mut bound_material) = (None, None, None);
        for r in runs {
            let batch = &gpu.batches[r.batch];
            let variant = gpu.variant(r.batch);
            let pipeline = self.pipelines.get(variant, stage);
            if bound_pipeline != Some(pipeline.raw) {
                pipeline.bind(cmd);
                if !matches!(stage, Stage::Depth | Stage::Map) {
                    pipeline.bind_set(cmd, LIGHTS_SET, &gpu.lights_set);
                }
                if let Some(set) = maps_set.filter(|_| pipeline.layout.bindings.contains_key(&(SHADOW_SET, 0))) {
                    pipeline.bind_set(cmd, SHADOW_SET, set);
                }
                if pipeline.layout.bindings.contains_key(&(LIGHTMAP_SET, 0)) {
                    pipeline.bind_set(cmd, LIGHTMAP_SET, &gpu.lightmap.set);
                }
                if pipeline.layout.bindings.contains_key(&(ENVIRONMENT_SET, 0)) {
                    pipeline.bind_set(cmd, ENVIRONMENT_SET, &gpu.environment.set);
                }
                (bound_pipeline, bound_block, bound_material) = (Some(pipeline.raw), None, None);
            }
            if bound_block != Some(r.block) {
                pipeline.bind_set(cmd, INSTANCE_SET, gpu.blocks.set(r.block));
                bound_block = Some(r.block);
            }
            let needs_material = !matches!(stage, Stage::Depth | Stage::Map) || variant.alpha == AlphaClass::Mask;
            if bound_material != Some(batch.material) {
                if needs_material {
                    pipeline.bind_set(cmd, MATERIAL_SET, &gpu.materials.sets[batch.material]);
                }
                let material = &gpu.materials.list[batch.material];
                let bump = crate::scene::bump::code_bits(material.bump.as_ref(), self.technique.bump_correction);
                let code = self.technique.lighting_of(&material.lighting).code() | bump;
                pipeline.layout.push(cmd, &constants::with_model_code(push, code));
                bound_material = Some(batch.material);
            }
            let m = &gpu.meshes[batch.mesh];
            unsafe { device.cmd_draw(cmd, m.vertex_count, r.count, m.first_vertex, r.first_in_block) };
        }
    }
}
