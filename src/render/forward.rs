//! The forward path (lecture sections 41-46, the lighting models of
//! shaders/common/brdf.glsl; sections 35 and 62,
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

use super::deferred::{DeferredLighting, GBuffer, LightingParams};
use super::instances::{block_records, runs, Batch, Run, INSTANCES_PER_BLOCK};
use super::lightmap::{Baked, LightmapBinding, LIGHTMAP_SET};
use super::materials::{Interned, Materials};
use super::shadow_maps::{MapInputs, ShadowMaps, SHADOW_MAP_FORMAT, SHADOW_SET};
use super::shadow_volumes::{ShadowVolumes, DEPTH_STENCIL_FORMAT};
use super::{Error, RenderOptions, DEPTH_FORMAT, HDR_FORMAT};
use crate::graph::{Access, BufferHandle, FrameGraph, ImageHandle, Load, Resources};
use crate::scene::bounds::{cull, node_bounds, Bounds, Frustum};
use crate::scene::{AlphaMode, Camera, LightKind, Mesh, RenderPath, Scene, Shading, MAX_CLIP_PLANES};
use crate::vk::bytes::{of_f32, of_u32};
use crate::vk::pipeline::{Blend, DepthState, Descriptor, DescriptorSet, GraphicsDesc, Pipeline, StencilState};
use crate::vk::reflect::{shaders, Shader};
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::collections::HashMap;
use std::sync::Arc;

/// `MAX_LIGHTS` in shaders/common/lights.glsl.
pub use crate::scene::MAX_LIGHTS;
/// std140 size of one `Light` and of the block's header.
const LIGHT_STRIDE: usize = 80;
const LIGHTS_HEADER: usize = 64;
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
const STREAMS: usize = 6;

pub struct Forward {
    streams: Vec<Buffer>,
    lights: Buffer,
    lights_set: DescriptorSet,
    blocks: Vec<(Buffer, DescriptorSet)>,
    /// The user clip planes' uniform block, bound with every instance block.
    clip: Buffer,
    meshes: Vec<MeshRange>,
    batches: Vec<Batch>,
    /// World bounds per object and per node of the scene tree.
    object_bounds: Vec<Bounds>,
    node_bounds: Vec<Option<Bounds>>,
    /// The object in each instance slot.
    slot_objects: Vec<usize>,
    materials: Materials,
    pipelines: Vec<VariantPipelines>,
    /// Stencil shadow volumes, when the scene asks for them.
    volumes: Option<ShadowVolumes>,
    /// Shadow maps, when the scene asks for them.
    maps: Option<ShadowMaps>,
    /// The deferred path's lighting pass, when the scene takes that path.
    deferred: Option<DeferredLighting>,
    /// The lightmap the shading passes read (a black one without a bake).
    lightmap: LightmapBinding,
    baked: bool,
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
enum Stage {
    Depth,
    Map,
    Shade,
    Lit,
    GBuffer,
}

/// The push constants of shaders/common/draw.glsl.
#[derive(Debug, Clone, Copy)]
pub(crate) struct DrawConstants {
    pub view_proj: glam::Mat4,
    /// The centre of projection, homogeneous (`Camera::centre_of_projection`).
    pub eye: glam::Vec4,
    /// The pass's lights: `first..first + count`.
    pub lights: (usize, usize),
    /// Whether to add emission and ambient.
    pub base: bool,
    /// The shadow maps' filter radius.
    pub pcf_radius: u32,
    /// The farthest eye depth drawn.
    pub depth_limit: f32,
    pub shading: Shading,
    /// Shade with the lightmap instead of the ambient.
    pub baked: bool,
}

/// Where `frame.z`, the model code, lies in the bytes.
const MODEL_CODE_OFFSET: usize = 64 + 16 + 8;

/// `push` with the model code of the batch's material.
fn with_model_code(push: &[u8], code: u32) -> Vec<u8> {
    let mut bytes = push.to_vec();
    bytes[MODEL_CODE_OFFSET..MODEL_CODE_OFFSET + 4].copy_from_slice(&(code as f32).to_le_bytes());
    bytes
}

impl DrawConstants {
    pub fn bytes(&self) -> Vec<u8> {
        let mut bytes = of_f32(&self.view_proj.to_cols_array());
        let (first, count) = self.lights;
        let words = [first as u32, count as u32, u32::from(self.base), self.pcf_radius];
        bytes.extend(of_u32(&words));
        // SHADING_* in shaders/forward/lambert.vert.
        let method = match self.shading {
            Shading::Phong => 0.0,
            Shading::Gouraud => 1.0,
            Shading::Flat => 2.0,
        };
        // z: the model code, patched per batch (`with_model_code`).
        bytes.extend(of_f32(&[self.depth_limit, method, 0.0, f32::from(u8::from(self.baked))]));
        bytes.extend(of_f32(&self.eye.to_array()));
        bytes
    }
}

/// The `Lights` uniform block of shaders/common/lights.glsl, std140.
pub(crate) fn lights_block(scene: &Scene) -> Result<Vec<u8>, Error> {
    if scene.lights.len() > MAX_LIGHTS {
        return Err(Error::TooManyLights { scene: scene.name.clone(), count: scene.lights.len(), max: MAX_LIGHTS });
    }
    let mut words: Vec<f32> = vec![0.0; (LIGHTS_HEADER + MAX_LIGHTS * LIGHT_STRIDE) / 4];
    let hemisphere = scene.sky_and_ground();
    for (i, v) in [scene.ambient, hemisphere.sky, hemisphere.ground, hemisphere.zenith].iter().enumerate() {
        words[4 * i..4 * i + 3].copy_from_slice(&v.to_array());
    }
    let mut bytes = of_f32(&words);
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
            0.0, //
            l.attenuation.x,
            l.attenuation.y,
            l.attenuation.z,
            0.0,
        ];
        let at = LIGHTS_HEADER + i * LIGHT_STRIDE;
        bytes[at..at + LIGHT_STRIDE].copy_from_slice(&of_f32(&light));
    }
    Ok(bytes)
}

/// The six vertex streams of the given meshes (each with its lightmap
/// positions, if baked), concatenated; absent attributes get UV (0, 0), a
/// zero tangent (no normal mapping), white and lightmap position (0, 0).
fn stream_bytes(meshes: &[(&Arc<Mesh>, Option<&[glam::Vec2]>)]) -> [Vec<u8>; STREAMS] {
    let mut out: [Vec<u8>; STREAMS] = Default::default();
    let put = |v: &mut Vec<u8>, floats: &[f32]| v.extend(of_f32(floats));
    for (m, lightmap) in meshes {
        let n = m.positions.len();
        for i in 0..n {
            put(&mut out[0], &m.positions[i].to_array());
            put(&mut out[1], &m.normals[i].to_array());
            put(&mut out[2], &m.uvs.get(i).map_or([0.0; 2], |u| u.to_array()));
            put(&mut out[3], &m.tangents.get(i).map_or([0.0; 4], |t| t.to_array()));
            put(&mut out[4], &m.colors.get(i).map_or([1.0; 4], |c| c.to_array()));
            put(&mut out[5], &lightmap.and_then(|l| l.get(i)).map_or([0.0; 2], |p| p.to_array()));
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

/// What the frame's shadow technique asks of the variants' pipelines.
#[derive(Debug, Clone, Copy)]
struct Needs {
    depth_format: vk::Format,
    /// Shadow volumes: a pipeline adding one light where the stencil is 0.
    lit: bool,
    /// Shadow maps: their depth bias (constant, slope); shading reads them.
    maps: Option<(f32, f32)>,
    /// The deferred path: the G-buffer pass, with the position stored or not.
    gbuffer: Option<crate::scene::PositionSource>,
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
    let depth_only = |name: &str, format: vk::Format, cull: vk::CullModeFlags, depth_bias: Option<(f32, f32)>| {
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
                    },
                )
            })
            .transpose()
    };
    let depth = depth_only("depth pre-pass", needs.depth_format, cull, None)?;
    // Every face occludes, whichever way it faces the light (as in the oracle).
    let map = match needs.maps {
        Some(bias) => depth_only("shadow map", SHADOW_MAP_FORMAT, vk::CullModeFlags::NONE, Some(bias))?,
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
            },
        )
    };
    let shade = shading("forward lambert", if blended { Blend::Alpha } else { Blend::Off }, None)?;
    let unshadowed = StencilState::both(vk::CompareOp::EQUAL, vk::StencilOp::KEEP, vk::StencilOp::KEEP);
    let lit =
        (needs.lit && !blended).then(|| shading("forward lit light", Blend::Add, Some(unshadowed))).transpose()?;
    let gbuffer = match needs.gbuffer.filter(|_| !blended) {
        Some(position) => {
            use crate::scene::PositionSource::{Depth, Stored};
            let fragment = match (v.textured, position) {
                (false, Depth) => &shaders::DEFERRED_GBUFFER_FRAG,
                (true, Depth) => &shaders::DEFERRED_GBUFFER_TEXTURED_FRAG,
                (false, Stored) => &shaders::DEFERRED_GBUFFER_STORED_FRAG,
                (true, Stored) => &shaders::DEFERRED_GBUFFER_TEXTURED_STORED_FRAG,
            };
            let formats = super::deferred::color_formats(position);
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
                },
            )?;
            Some(pipeline)
        }
        None => None,
    };
    Ok(VariantPipelines { variant: v, depth, map, shade, lit, gbuffer })
}

impl Forward {
    /// The forward passes for `scene`, shading with `baked` where given.
    pub fn new(ctx: &Arc<Context>, scene: &Scene, baked: Option<&Baked>) -> Result<Forward, Error> {
        if let Some(b) = baked.filter(|b| b.positions.len() != scene.objects.len()) {
            return Err(Error::Options(format!(
                "scene `{}` has {} objects and its lightmap positions are for {}: bake it again",
                scene.name,
                scene.objects.len(),
                b.positions.len()
            )));
        }
        if baked.is_some() && scene.path == RenderPath::Deferred {
            return Err(Error::Options(format!(
                "scene `{}`: a lightmap renders through the forward path: use path = \"forward\"",
                scene.name
            )));
        }
        // Each distinct mesh (by identity) once; batches of (mesh,
        // material). A lightmap gives every object positions of its own,
        // so then no two objects share their vertices.
        let mut unique: Vec<(&Arc<Mesh>, Option<&[glam::Vec2]>)> = Vec::new();
        let mut mesh_index: HashMap<(*const Mesh, usize), usize> = HashMap::new();
        let mut interned = Interned::default();
        let mut keyed: Vec<((usize, usize), usize)> = Vec::new(); // ((mesh, material), object)
        for (i, o) in scene.objects.iter().enumerate() {
            let own = baked.map(|b| b.positions[i].as_slice());
            let key = (Arc::as_ptr(&o.mesh), if own.is_some() { i } else { 0 });
            let mesh = *mesh_index.entry(key).or_insert_with(|| {
                unique.push((&o.mesh, own));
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
        if variants.is_empty() {
            // An empty scene still needs a layout for its sets.
            variants.push(Variant { alpha: AlphaClass::Opaque, double_sided: false, textured: false });
        }
        if scene.shading == Shading::Gouraud && scene.shadows != crate::scene::Shadows::None {
            return Err(Error::Options(format!(
                "scene `{}`: Gouraud shading lights the vertices, and shadows fall inside triangles: \
                 use phong or flat shading with shadows",
                scene.name
            )));
        }
        if scene.path == RenderPath::Deferred && scene.shadows.volumes() {
            return Err(Error::Options(format!(
                "scene `{}`: the deferred path takes shadow maps, not shadow volumes: use shadows = \"maps\", or \
                 path = \"forward\" for volumes",
                scene.name
            )));
        }
        if scene.path == RenderPath::Deferred && scene.shading == Shading::Gouraud {
            return Err(Error::Options(format!(
                "scene `{}`: Gouraud shading lights the vertices, and the deferred path lights pixels: use phong or \
                 flat shading, or path = \"forward\"",
                scene.name
            )));
        }
        if scene.shading == Shading::Gouraud {
            use crate::scene::lighting::Model;
            let glossy = scene
                .objects
                .iter()
                .find(|o| !matches!(o.material.lighting.model, Model::Lambert | Model::Hemispherical));
            if let Some(o) = glossy {
                return Err(Error::Options(format!(
                    "scene `{}`: object `{}` uses the {} model, and Gouraud shading interpolates irradiance, which \
                     only a Lambertian material can use: use phong or flat shading, or the lambert model",
                    scene.name,
                    o.name,
                    o.material.lighting.model.name()
                )));
            }
        }
        let volumes = ShadowVolumes::new(ctx, scene)?;
        let object_bounds: Vec<Bounds> =
            scene.objects.iter().map(|o| Bounds::of(&o.world_positions().collect::<Vec<_>>())).collect();
        let maps = ShadowMaps::new(ctx, scene, Bounds::union(&object_bounds).map(|b| b.aabb))?;
        let m = scene.shadow_maps;
        let deferred = scene.path == RenderPath::Deferred;
        let needs = Needs {
            depth_format: if volumes.is_some() { DEPTH_STENCIL_FORMAT } else { DEPTH_FORMAT },
            lit: volumes.is_some(),
            maps: maps.as_ref().map(|_| (m.bias_constant, m.bias_slope)),
            gbuffer: deferred.then_some(scene.position),
        };
        let pipelines =
            variants.into_iter().map(|v| variant_pipelines(ctx, v, needs)).collect::<Result<Vec<_>, _>>()?;
        let layout = &pipelines[0].shade.layout;

        let block = lights_block(scene)?;
        let mut lights = Buffer::new(
            ctx,
            &format!("{} lights", scene.name),
            block.len() as u64,
            vk::BufferUsageFlags::UNIFORM_BUFFER,
            MemoryLocation::CpuToGpu,
        )?;
        lights.write(&block)?;
        let deferred = deferred.then(|| DeferredLighting::new(ctx, scene, &lights)).transpose()?;
        let lights_set = DescriptorSet::new(ctx, "forward lights", layout, LIGHTS_SET)?;
        lights_set.write(0, Descriptor::Buffer(lights.raw))?;
        // Sets are allocated from one shading layout; every pipeline's sets
        // 1 and 2 are defined identically, so they bind to all of them.
        if scene.clip_planes.len() > MAX_CLIP_PLANES {
            return Err(Error::Options(format!(
                "scene `{}` has {} clip planes; at most {MAX_CLIP_PLANES}",
                scene.name,
                scene.clip_planes.len()
            )));
        }
        let mut planes = [glam::Vec4::W; MAX_CLIP_PLANES];
        planes[..scene.clip_planes.len()].copy_from_slice(&scene.clip_planes);
        let clip_bytes = of_f32(&planes.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>());
        let clip = Buffer::with_data(ctx, "clip planes", vk::BufferUsageFlags::UNIFORM_BUFFER, &clip_bytes)?;
        let mut blocks = Vec::new();
        for (i, chunk) in transforms.chunks(INSTANCES_PER_BLOCK).enumerate() {
            let name = format!("{} instances {i}", scene.name);
            let records = of_f32(&block_records(chunk));
            let buffer = Buffer::with_data(ctx, &name, vk::BufferUsageFlags::UNIFORM_BUFFER, &records)?;
            let set = DescriptorSet::new(ctx, &name, layout, INSTANCE_SET)?;
            set.write(0, Descriptor::Buffer(buffer.raw))?;
            set.write(1, Descriptor::Buffer(clip.raw))?;
            blocks.push((buffer, set));
        }
        let materials = Materials::new(ctx, scene, material_list, layout)?;
        let lightmap = LightmapBinding::new(ctx, baked, layout)?;
        let node_bounds = node_bounds(&scene.nodes, &object_bounds);
        Ok(Forward {
            streams,
            lights,
            lights_set,
            blocks,
            clip,
            meshes,
            batches,
            object_bounds,
            node_bounds,
            slot_objects,
            materials,
            pipelines,
            volumes,
            maps,
            deferred,
            lightmap,
            baked: baked.is_some(),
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

    fn pipelines(&self, v: Variant) -> &VariantPipelines {
        self.pipelines.iter().find(|p| p.variant == v).expect("pipelines for every variant in use")
    }

    /// Draw `runs` in order with `stage`'s pipelines, binding a pipeline or
    /// set only when it changes.
    /// `maps_set`: the frame's shadow-map set, bound to the pipelines that
    /// read it.
    fn draw_runs(
        &self,
        cmd: vk::CommandBuffer,
        res: &Resources,
        push: &[u8],
        (runs, stage): (&[Run], Stage),
        maps_set: Option<&DescriptorSet>,
    ) {
        let device = res.device();
        let (mut bound_pipeline, mut bound_block, mut bound_material) = (None, None, None);
        for r in runs {
            let batch = &self.batches[r.batch];
            let variant = self.variant(batch);
            let p = self.pipelines(variant);
            let pipeline = match stage {
                Stage::Depth => p.depth.as_ref().expect("blended runs have no depth pass"),
                Stage::Map => p.map.as_ref().expect("only shadow-map frames draw maps, with no blended runs"),
                Stage::Shade => &p.shade,
                Stage::Lit => p.lit.as_ref().expect("lit passes draw no blended runs"),
                Stage::GBuffer => p.gbuffer.as_ref().expect("the g-buffer pass draws no blended runs"),
            };
            if bound_pipeline != Some(pipeline.raw) {
                pipeline.bind(cmd);
                if !matches!(stage, Stage::Depth | Stage::Map) {
                    pipeline.bind_set(cmd, LIGHTS_SET, &self.lights_set);
                }
                if let Some(set) = maps_set.filter(|_| pipeline.layout.bindings.contains_key(&(SHADOW_SET, 0))) {
                    pipeline.bind_set(cmd, SHADOW_SET, set);
                }
                if pipeline.layout.bindings.contains_key(&(LIGHTMAP_SET, 0)) {
                    pipeline.bind_set(cmd, LIGHTMAP_SET, &self.lightmap.set);
                }
                (bound_pipeline, bound_block, bound_material) = (Some(pipeline.raw), None, None);
            }
            if bound_block != Some(r.block) {
                pipeline.bind_set(cmd, INSTANCE_SET, &self.blocks[r.block].1);
                bound_block = Some(r.block);
            }
            let needs_material = !matches!(stage, Stage::Depth | Stage::Map) || variant.alpha == AlphaClass::Mask;
            if bound_material != Some(batch.material) {
                if needs_material {
                    pipeline.bind_set(cmd, MATERIAL_SET, &self.materials.sets[batch.material]);
                }
                let code = self.materials.list[batch.material].lighting.code();
                pipeline.layout.push(cmd, &with_model_code(push, code));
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

    /// Declare the depth pre-pass and the shading passes: one shading pass
    /// with every light (or, on the deferred path, the G-buffer and lighting
    /// passes: `declare_deferred`); or, with shadow volumes, the ambient and emission,
    /// then per light its volume's counting pass and the light where the
    /// count is zero, then the blended objects with every light (they take
    /// no shadows).
    pub fn declare<'a>(&'a self, graph: &mut FrameGraph<'a>, scene: &Scene, options: &RenderOptions) -> ForwardImages {
        let (w, h) = (options.width, options.height);
        // Shadow volumes draw with the far plane at infinity, and cut at the
        // camera's far distance by a clip distance instead; culling takes
        // the finite volume.
        let finite = scene.camera.view_proj(w, h);
        let (clip, depth_limit) = match self.volumes {
            Some(_) => (
                scene.camera.view_proj_infinite_far(w, h).expect("ShadowVolumes::new refuses orthographic cameras"),
                scene.camera.far as f32,
            ),
            None => (finite, f32::MAX),
        };
        let view_proj = clip.to_cols_array();
        let frustum = Frustum::from_clip(finite);
        let culling = cull(&frustum, &scene.nodes, &self.node_bounds, &self.object_bounds);
        let visible: Vec<bool> = self.slot_objects.iter().map(|&o| culling.visible[o]).collect();
        let all = runs(&self.batches, &visible);
        let blended = |r: &Run| self.variant(&self.batches[r.batch]).alpha == AlphaClass::Blend;
        let opaque_runs: Vec<Run> = all.iter().copied().filter(|r| !blended(r)).collect();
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
        let blended_runs: Vec<Run> = back_to_front.into_iter().map(|(_, r)| r).collect();
        let drawn = visible.iter().filter(|&&v| v).count();
        let counts = DrawCounts {
            drawn,
            culled: visible.len() - drawn,
            culled_subtrees: culling.culled_subtrees,
            bound_tests: culling.tests,
            draw_calls: opaque_runs.len() + blended_runs.len(),
        };
        let inputs = self.import_inputs(graph);
        let masked = opaque_runs.iter().any(|r| self.variant(&self.batches[r.batch]).alpha == AlphaClass::Mask);
        let depth_format = if self.volumes.is_some() { DEPTH_STENCIL_FORMAT } else { DEPTH_FORMAT };
        let constants = DrawConstants {
            view_proj: clip,
            eye: Camera::centre_of_projection(finite.as_dmat4(), scene.camera.direction.as_dvec3()).as_vec4(),
            lights: (0, 0),
            base: false,
            pcf_radius: (scene.shadow_maps.pcf.max(1) - 1) / 2,
            depth_limit,
            shading: scene.shading,
            baked: self.baked,
        };
        let push = |lights: (usize, usize), base: bool| DrawConstants { lights, base, ..constants }.bytes();
        let every_light = push((0, scene.lights.len()), true);

        if let Some(lighting) = &self.deferred {
            let runs = (opaque_runs, blended_runs);
            let (gbuffer, radiance) = self.declare_deferred(graph, lighting, scene, options, &inputs, runs, constants);
            return ForwardImages { depth: gbuffer.depth, radiance, counts, gbuffer: Some(gbuffer) };
        }
        let depth_inputs = inputs.clone();
        let depth_runs = opaque_runs.clone();
        let depth_push = every_light.clone();
        let depth = graph.add_pass("depth pre-pass", |p| {
            let depth = p.create_image("depth", ImageDesc::new(w, h, depth_format));
            p.depth(depth, Load::ClearDepth(1.0));
            depth_inputs.declare(p, false, masked);
            p.raster(move |cmd, res| {
                self.bind_streams(cmd, res, &depth_inputs.streams);
                self.draw_runs(cmd, res, &depth_push, (&depth_runs, Stage::Depth), None);
            });
            depth
        });
        let maps = self.maps.as_ref().map(|m| self.declare_maps(graph, m, scene, options, &inputs));
        let radiance = graph.create_image("radiance", ImageDesc::new(w, h, HDR_FORMAT));
        let clear = Load::Clear([0.0, 0.0, 0.0, 1.0]);
        let Some(volumes) = &self.volumes else {
            let mut shading_runs = opaque_runs;
            shading_runs.extend(blended_runs);
            let target = (radiance, clear, depth);
            self.shading_pass(
                graph,
                "forward lambert",
                target,
                &inputs,
                (shading_runs, Stage::Shade),
                every_light,
                maps,
            );
            return ForwardImages { depth, radiance, counts, gbuffer: None };
        };
        let target = (radiance, clear, depth);
        let base = (opaque_runs.clone(), Stage::Shade);
        self.shading_pass(graph, "forward ambient and emission", target, &inputs, base, push((0, 0), true), None);
        let (eye, near) = (scene.camera.position, scene.camera.near as f32);
        for (i, volume) in volumes.declare_extrusion(graph, eye, near).into_iter().enumerate() {
            volumes.declare_count(graph, i, volume, depth, view_proj);
            let target = (radiance, Load::Keep, depth);
            let lit = (opaque_runs.clone(), Stage::Lit);
            self.shading_pass(graph, &format!("light {i}: lit"), target, &inputs, lit, push((i, 1), false), None);
        }
        if !blended_runs.is_empty() {
            let target = (radiance, Load::Keep, depth);
            let blended = (blended_runs, Stage::Shade);
            self.shading_pass(graph, "forward blended", target, &inputs, blended, every_light, None);
        }
        ForwardImages { depth, radiance, counts, gbuffer: None }
    }

    /// The deferred path: the G-buffer pass over the opaque and masked
    /// runs, the shadow maps if any, the lighting pass, then the blended
    /// runs forward on top.
    #[allow(clippy::too_many_arguments)]
    fn declare_deferred<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        lighting: &'a DeferredLighting,
        scene: &Scene,
        options: &RenderOptions,
        inputs: &Inputs,
        (opaque_runs, blended_runs): (Vec<Run>, Vec<Run>),
        constants: DrawConstants,
    ) -> (GBuffer, ImageHandle) {
        let every_light = DrawConstants { lights: (0, scene.lights.len()), base: true, ..constants }.bytes();
        let g_inputs = inputs.clone();
        let g_push = every_light.clone();
        let size = (options.width, options.height);
        let gbuffer = graph.add_pass("g-buffer", |p| {
            let g = GBuffer::create(p, size, scene.position);
            g_inputs.declare(p, true, true);
            p.raster(move |cmd, res| {
                self.bind_streams(cmd, res, &g_inputs.streams);
                self.draw_runs(cmd, res, &g_push, (&opaque_runs, Stage::GBuffer), None);
            });
            g
        });
        let maps = self.maps.as_ref().map(|m| (m, self.declare_maps(graph, m, scene, options, inputs)));
        let params = LightingParams {
            clip_to_world: constants.view_proj.inverse(),
            eye: constants.eye,
            extent: size,
            light_count: scene.lights.len(),
            pcf_radius: constants.pcf_radius,
        };
        let radiance = lighting.declare(graph, &gbuffer, inputs.lights, maps, params);
        if !blended_runs.is_empty() {
            let target = (radiance, Load::Keep, gbuffer.depth);
            let blended = (blended_runs, Stage::Shade);
            self.shading_pass(graph, "forward blended", target, inputs, blended, every_light, None);
        }
        (gbuffer, radiance)
    }

    /// The scene's buffers and textures, imported into `graph`.
    fn import_inputs(&self, graph: &mut FrameGraph<'_>) -> Inputs {
        let uploaded = |graph: &mut FrameGraph<'_>, b: &Buffer| graph.import_buffer(b, Some(Access::TransferDst), None);
        Inputs {
            streams: self.streams.iter().map(|s| uploaded(graph, s)).collect(),
            // The instance blocks and the clip planes bound with them.
            blocks: self.blocks.iter().map(|(b, _)| b).chain([&self.clip]).map(|b| uploaded(graph, b)).collect(),
            lights: graph.import_buffer(&self.lights, Some(Access::HostWrite), None),
            material_blocks: self.materials.blocks.iter().map(|b| uploaded(graph, b)).collect(),
            // Left sampled-ready by their upload (vk/texture.rs); the
            // lightmap with them.
            textures: (self.materials.images.iter().chain([&self.lightmap.image]))
                .map(|i| graph.import_image(i, Some(Access::SampledFragment), None))
                .collect(),
        }
    }

    /// A pass drawing `runs` with `stage`'s pipelines into `target`'s
    /// (radiance, how it loads, depth tested but not written), reading the
    /// frame's shadow maps where it has them.
    #[allow(clippy::too_many_arguments)]
    fn shading_pass<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        name: &str,
        target: (ImageHandle, Load, ImageHandle),
        inputs: &Inputs,
        (runs, stage): (Vec<Run>, Stage),
        push: Vec<u8>,
        maps: Option<MapInputs>,
    ) {
        let (radiance, load, depth) = target;
        let inputs = inputs.clone();
        graph.add_pass(name, |p| {
            p.color(radiance, load);
            p.depth_read(depth);
            inputs.declare(p, true, true);
            if let Some(m) = maps {
                p.read(m.atlas, Access::SampledFragment);
                p.read(m.data, Access::StorageReadFragment);
            }
            p.raster(move |cmd, res| {
                let set = maps.map(|m| self.maps_set(res, m));
                self.bind_streams(cmd, res, &inputs.streams);
                self.draw_runs(cmd, res, &push, (&runs, stage), set.as_ref());
            });
        });
    }

    /// The frame's shadow-map descriptor set, from a shading layout.
    fn maps_set(&self, res: &Resources, m: MapInputs) -> DescriptorSet {
        let maps = self.maps.as_ref().expect("map inputs come with shadow maps");
        let layout = &(self.pipelines.iter().map(|p| &p.shade.layout))
            .find(|l| l.bindings.contains_key(&(SHADOW_SET, 0)))
            .expect("a shading pipeline reads the shadow maps");
        maps.descriptor_set(res, layout, m)
    }

    /// Declare the frame's shadow maps: the views for the shaders, and one
    /// pass drawing every casting instance into each map's tile of the
    /// atlas (no view-frustum culling: casters out of view still shadow).
    fn declare_maps<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        maps: &ShadowMaps,
        scene: &Scene,
        options: &RenderOptions,
        inputs: &Inputs,
    ) -> MapInputs {
        let atlas = maps.atlas(scene, options.width, options.height);
        let data = ShadowMaps::declare_data(graph, ShadowMaps::data(scene, &atlas));
        let casting: Vec<bool> = self.slot_objects.iter().map(|&o| scene.objects[o].occludes()).collect();
        let casters = runs(&self.batches, &casting);
        let masked = casters.iter().any(|r| self.variant(&self.batches[r.batch]).alpha == AlphaClass::Mask);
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
        let inputs = inputs.clone();
        let image = graph.add_pass("shadow maps", |p| {
            let image = p.create_image("shadow atlas", ImageDesc::new(atlas.width, atlas.height, SHADOW_MAP_FORMAT));
            p.depth(image, Load::ClearDepth(1.0));
            inputs.declare(p, false, masked);
            p.raster(move |cmd, res| {
                self.bind_streams(cmd, res, &inputs.streams);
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
                    self.draw_runs(cmd, res, push, (&casters, Stage::Map), None);
                }
            });
            image
        });
        MapInputs { atlas: image, data }
    }
}

/// What the forward passes read, as the frame's graph holds it.
#[derive(Clone)]
struct Inputs {
    streams: Vec<BufferHandle>,
    blocks: Vec<BufferHandle>,
    lights: BufferHandle,
    material_blocks: Vec<BufferHandle>,
    textures: Vec<ImageHandle>,
}

impl Inputs {
    /// Declare the reads of a pass: always the vertex streams and instance
    /// blocks; the lights when it shades; the materials when it shades or
    /// tests alpha masks.
    fn declare(&self, p: &mut crate::graph::PassBuilder<'_, '_>, shades: bool, materials: bool) {
        for &s in &self.streams {
            p.read(s, Access::VertexRead);
        }
        for &b in &self.blocks {
            p.read(b, Access::UniformRead);
        }
        if shades {
            p.read(self.lights, Access::UniformRead);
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

/// What the forward passes produce.
pub struct ForwardImages {
    /// Depth of the pre-pass (DEPTH_FORMAT; DEPTH_STENCIL_FORMAT with
    /// shadow volumes).
    pub depth: ImageHandle,
    /// Linear radiance (HDR_FORMAT).
    pub radiance: ImageHandle,
    pub counts: DrawCounts,
    /// The deferred path's G-buffer.
    pub gbuffer: Option<GBuffer>,
}
