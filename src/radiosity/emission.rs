//! L_e on the GPU (lecture section 51.6): the bake's triangles drawn into
//! the lightmap domain at `SCALE` times its resolution, each sample the
//! lights' irradiance, then a compute dispatch giving each element its
//! emission plus c/π times the mean of its SCALE × SCALE samples (a texel
//! too thin for any sample takes its collocation point's irradiance), c
//! its own texture-averaged reflectance.
//!
//! The lecture's L_0 ignores occlusion: a point light lights a floor
//! through the teapot standing on it. Shadowed (`BakeOptions::shadowed`,
//! the default), each sample and each collocation point counts a light
//! only where a shadow ray reaches it, through a BVH of the occluders
//! built on the CPU (`raytrace::bvh`) and traversed by
//! shaders/raytrace/bvh.glsl: the ray starts `shadow_offset` along the
//! surface's normal (a ten-thousandth of the scene's diagonal), so that it
//! does not meet its own triangle, and ends at the light (a directional
//! light: never). The occluders are the bake's triangles of the objects
//! that cast shadows (`Object::occludes`: not the blended ones), from both
//! sides, less the alpha-masked ones, whose cut-outs the traversal cannot
//! read (no texture arrays on lavapipe): those cast no shadow in the bake.
//! Lights with `casts_shadows = false` stay unshadowed. The unshadowed
//! form is kept for comparison (`umbra bake --unshadowed`). Emissive
//! surfaces light the scene through the form factors, as before.
//! Shaders: shaders/radiosity/emission.*, common/emitted.glsl.
//!
//! Oracle: `bake::emission`, the same radiance at the collocation points
//! in f64, shadowed through `reference::shadow` (tests/radiosity.rs:
//! equal for emitters, within the variation of the lights over a texel
//! otherwise, shadowed and not).

use super::atlas::Atlas;
use super::elements::Elements;
use super::BakeError;
use crate::graph::{Access, Bind, FrameGraph, Load};
use crate::raytrace::bvh::Bvh;
use crate::scene::{AlphaMode, Scene};
use crate::vk::bytes::{of_f32, of_u32, vec3s};
use crate::vk::pipeline::{GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use glam::DVec3;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// Samples per texel side (the lecture's s = 4).
pub const SCALE: u32 = 4;
const SAMPLE_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;

/// A shadow ray's start along the normal, as a fraction of the diagonal of
/// the scene's bounds.
const OFFSET: f64 = 1e-4;

/// How far along its surface's normal a shadow ray starts in `scene`.
pub fn shadow_offset(scene: &Scene) -> f64 {
    crate::scene::framing::scene_bounds(scene).map_or(0.0, |b| {
        let (lo, hi) = (b.aabb.lo.as_dvec3(), b.aabb.hi.as_dvec3());
        OFFSET * lo.distance(hi)
    })
}

/// Whether object `o`'s triangles block the bake's shadow rays.
pub fn occludes(o: &crate::scene::Object) -> bool {
    o.occludes() && !matches!(o.material.alpha_mode, AlphaMode::Mask { .. })
}

/// The bits of the lights whose shadows count (none unshadowed), and the
/// ray offset's bits: the shaders' `shadow` push constants.
fn shadow_constants(scene: &Scene, shadowed: bool) -> [u32; 4] {
    let mask = (scene.lights.iter().enumerate())
        .filter(|(_, l)| shadowed && l.casts_shadows)
        .fold(0u64, |m, (i, _)| m | 1u64 << i);
    [mask as u32, (mask >> 32) as u32, (shadow_offset(scene) as f32).to_bits(), 0]
}

/// L_e per element, from the GPU; the scene's lights count unless they
/// stand for its emitters, `shadowed` by the occluders or not.
pub fn emission_on_gpu(
    ctx: &Arc<Context>,
    scene: &Scene,
    atlas: &Atlas,
    elements: &Elements,
    shadowed: bool,
) -> Result<Vec<DVec3>, BakeError> {
    let light_count = if scene.lights_stand_for_emitters { 0 } else { scene.lights.len() as u32 };
    let shadow = shadow_constants(scene, shadowed);
    let occluders: Vec<[glam::Vec3; 3]> = (atlas.triangles.iter())
        .filter(|t| shadowed && occludes(&scene.objects[t.object]))
        .map(|t| t.world.map(|p| p.as_vec3()))
        .collect();
    let bvh = Bvh::build(&occluders);
    // No depth, culling or blending: GraphicsDesc::fullscreen's state.
    let (vertex, fragment) = (&shaders::RADIOSITY_EMISSION_VERT, &shaders::RADIOSITY_EMISSION_FRAG);
    let draw =
        Pipeline::graphics(ctx, "radiosity emission", &GraphicsDesc::fullscreen(vertex, fragment, &[SAMPLE_FORMAT]))?;
    let average = Pipeline::compute(ctx, "radiosity emission average", &shaders::RADIOSITY_EMISSION_AVERAGE_COMP)?;
    // Per triangle vertex: position, lightmap position, normal.
    let mut streams: [Vec<f32>; 3] = Default::default();
    for t in &atlas.triangles {
        for k in 0..3 {
            streams[0].extend(t.world[k].as_vec3().to_array());
            streams[1].extend(t.lightmap[k].as_vec2().to_array());
            streams[2].extend(t.normal.as_vec3().to_array());
        }
    }
    let vertex = vk::BufferUsageFlags::VERTEX_BUFFER;
    let names = ["positions", "lightmap positions", "normals"];
    let buffers = (streams.iter().zip(names))
        .map(|(s, n)| Buffer::with_data(ctx, &format!("emission {n}"), vertex, &of_f32(s)))
        .collect::<Result<Vec<_>, _>>()?;
    let uniform = vk::BufferUsageFlags::UNIFORM_BUFFER;
    let block = crate::scene::light_block::lights_block(scene);
    let lights = Buffer::with_data(ctx, "emission lights", uniform, &block)?;
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let bvh_buffers = (bvh.gpu_buffers().iter())
        .map(|(name, bytes)| Buffer::with_data(ctx, &format!("emission {name}"), storage, bytes))
        .collect::<Result<Vec<_>, _>>()?;
    let records: Vec<f32> = (elements.elements.iter())
        .flat_map(|e| {
            let (p, n, c, l) = (e.point.as_vec3(), e.normal.as_vec3(), e.reflectance.as_vec3(), e.emission.as_vec3());
            [p.x, p.y, p.z, e.x as f32, n.x, n.y, n.z, e.y as f32, c.x, c.y, c.z, 0.0, l.x, l.y, l.z, 0.0]
        })
        .collect();
    let element_buffer = Buffer::with_data(ctx, "emission elements", storage, &of_f32(&records))?;
    let n = elements.elements.len();
    let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
    let mut out = Buffer::new(ctx, "emitted radiance", (16 * n).max(16) as u64, usage, MemoryLocation::GpuToCpu)?;
    let sampler = Sampler::nearest(ctx, "emission samples")?;
    let (w, h) = (atlas.width * SCALE, atlas.height * SCALE);
    let vertex_count = 3 * atlas.triangles.len() as u32;
    {
        let mut graph = FrameGraph::new();
        let uploaded = Some(Access::TransferDst);
        let vb: Vec<_> = buffers.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let lights_h = graph.import_buffer(&lights, uploaded, None);
        let bvh_h: Vec<_> = bvh_buffers.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let elements_h = graph.import_buffer(&element_buffer, uploaded, None);
        let out_h = graph.import_buffer(&out, None, Some(Access::HostRead));
        let size = [atlas.width, atlas.height, light_count, 0, shadow[0], shadow[1], shadow[2], shadow[3]];
        let samples = graph.add_pass("radiosity: emission samples", |p| {
            let samples = p.create_image("emission samples", ImageDesc::new(w, h, SAMPLE_FORMAT));
            p.color(samples, Load::Clear([0.0; 4]));
            for &b in &vb {
                p.read(b, Access::VertexRead);
            }
            let (draw, vb) = (&draw, vb.clone());
            let reads: Vec<Bind> = [lights_h].iter().chain(&bvh_h).map(|&h| Bind::read(h)).collect();
            let bindings = p.bind(draw, &reads);
            p.raster(move |cmd, res| {
                bindings.bind(cmd, res);
                let raw: Vec<vk::Buffer> = vb.iter().map(|&b| res.buffer(b)).collect();
                draw.layout.push(cmd, &of_u32(&size));
                unsafe {
                    res.device().cmd_bind_vertex_buffers(cmd, 0, &raw, &[0; 3]);
                    res.device().cmd_draw(cmd, vertex_count, 1, 0, 0);
                }
            });
            samples
        });
        // Set 0: the lights and the BVH; set 1: the samples, their
        // sampler, the elements and L_e.
        let average_pass = graph.compute_pass("radiosity: emission per element", &average).read(lights_h);
        (bvh_h.iter().fold(average_pass, |p, &h| p.read(h)))
            .read(samples)
            .sampler(&sampler)
            .read(elements_h)
            .write(out_h)
            .constants(&of_u32(&[n as u32, SCALE, light_count, 0, shadow[0], shadow[1], shadow[2], shadow[3]]))
            .dispatch([n as u32, 1, 1]);
        graph.execute(ctx)?;
    }
    Ok(vec3s(&out.read()?)[..n].to_vec())
}
