//! L_e on the GPU (lecture section 51.6): the bake's triangles drawn into
//! the lightmap domain at `SCALE` times its resolution, each sample the
//! lights' unshadowed irradiance, then a compute dispatch giving each
//! element its emission plus c/π times the mean of its SCALE × SCALE
//! samples (a texel too thin for any sample takes its collocation point's
//! irradiance), c its own texture-averaged reflectance.
//! Shaders: shaders/radiosity/emission.*, common/emitted.glsl.
//!
//! Oracle: `bake::emission`, the same radiance at the collocation points
//! in f64 (tests/radiosity.rs: equal for emitters, within the variation of
//! the lights over a texel otherwise).

use super::atlas::Atlas;
use super::elements::Elements;
use super::BakeError;
use crate::graph::{Access, Bind, FrameGraph, Load};
use crate::scene::Scene;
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

/// L_e per element, from the GPU; the scene's lights count unless they
/// stand for its emitters.
pub fn emission_on_gpu(
    ctx: &Arc<Context>,
    scene: &Scene,
    atlas: &Atlas,
    elements: &Elements,
) -> Result<Vec<DVec3>, BakeError> {
    let light_count = if scene.lights_stand_for_emitters { 0 } else { scene.lights.len() as u32 };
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
    let records: Vec<f32> = (elements.elements.iter())
        .flat_map(|e| {
            let (p, n, c, l) = (e.point.as_vec3(), e.normal.as_vec3(), e.reflectance.as_vec3(), e.emission.as_vec3());
            [p.x, p.y, p.z, e.x as f32, n.x, n.y, n.z, e.y as f32, c.x, c.y, c.z, 0.0, l.x, l.y, l.z, 0.0]
        })
        .collect();
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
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
        let elements_h = graph.import_buffer(&element_buffer, uploaded, None);
        let out_h = graph.import_buffer(&out, None, Some(Access::HostRead));
        let size = [atlas.width, atlas.height, light_count, 0];
        let samples = graph.add_pass("radiosity: emission samples", |p| {
            let samples = p.create_image("emission samples", ImageDesc::new(w, h, SAMPLE_FORMAT));
            p.color(samples, Load::Clear([0.0; 4]));
            for &b in &vb {
                p.read(b, Access::VertexRead);
            }
            let (draw, vb) = (&draw, vb.clone());
            let bindings = p.bind(draw, &[Bind::read(lights_h)]);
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
        // Set 0: the lights; set 1: the samples, their sampler, the
        // elements and L_e.
        (graph.compute_pass("radiosity: emission per element", &average))
            .read(lights_h)
            .read(samples)
            .sampler(&sampler)
            .read(elements_h)
            .write(out_h)
            .constants(&of_u32(&[n as u32, SCALE, light_count, 0]))
            .dispatch([n as u32, 1, 1]);
        graph.execute(ctx)?;
    }
    Ok(vec3s(&out.read()?)[..n].to_vec())
}
