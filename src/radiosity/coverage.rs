//! Elements on the GPU (lecture section 51.3, GPU preprocessing steps 1–3
//! and 5): the bake triangles drawn into the lightmap domain, each as its
//! texel-aligned bounding box so that every texel it touches gets a
//! fragment however thin it is (the lecture draws the edges, then the
//! interiors, to the same end), each fragment the texel clipped against
//! its triangle by Sutherland–Hodgman (shaders/radiosity/coverage.*),
//! blended into the texel's covered part, covered world area and largest
//! piece; a second draw keeps the triangle of the largest piece
//! (best_triangle.frag); a texel covered at least `MIN_COVER` is an
//! element (element_flags.comp), numbered in texel order by a prefix sum of
//! the flags, whose last value is n (`prefix_sum.rs`); each records its
//! triangle, area and collocation point, the preimage of its largest
//! piece's centroid, and the texel table its element
//! (element_records.comp).
//!
//! The host then averages each element's reflectance and emission over its
//! piece, textures included (`elements::element`), as the CPU path does.
//!
//! Oracle: `elements::texel_elements`, the same in f64 on the CPU
//! (tests/radiosity.rs: the same texels, triangles, areas and points).

use super::atlas::Atlas;
use super::elements::{element, Elements, MIN_COVER};
use super::prefix_sum::PrefixSum;
use super::BakeError;
use crate::geom::polygon::{area, bounds, clip, texel};
use crate::graph::{Access, Bind, FrameGraph, Load};
use crate::scene::Scene;
use crate::vk::bytes::{of_f32, of_u32, word};
use crate::vk::pipeline::{Blend, GraphicsDesc, Pipeline, Sampler};
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, ImageDesc};
use ash::vk;
use glam::{DVec2, DVec3};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

const COVERAGE_FORMAT: vk::Format = vk::Format::R32G32B32A32_SFLOAT;
const BEST_FORMAT: vk::Format = vk::Format::R32_SFLOAT;
/// Triangle indices are exact as f32 below this (best_triangle.frag).
const MAX_TRIANGLES: usize = 1 << 24;
/// No triangle yet (Blend::Min keeps the lowest index).
const NO_TRIANGLE: f32 = 3.0e38;
/// Invocations a workgroup of the per-element kernels (gather.comp,
/// emission_average.comp): the smaller local size.
const PER_ELEMENT_GROUP: u32 = {
    let gather = shaders::RADIOSITY_GATHER_COMP.reflection.workgroup_size[0];
    let emission = shaders::RADIOSITY_EMISSION_AVERAGE_COMP.reflection.workgroup_size[0];
    if gather < emission {
        gather
    } else {
        emission
    }
};
/// The most elements: the per-element dispatches stay within the 65535
/// workgroups along x that every device takes.
pub const MAX_ELEMENTS: usize = 65535 * PER_ELEMENT_GROUP as usize;

/// The elements of `atlas`, found on the GPU; their macroelements not yet
/// numbered.
pub fn elements_on_gpu(ctx: &Arc<Context>, scene: &Scene, atlas: &Atlas) -> Result<Elements, BakeError> {
    let (w, h) = (atlas.width, atlas.height);
    let texels = w * h;
    if atlas.triangles.is_empty() || texels == 0 {
        return Ok(Elements { elements: Vec::new(), texel_element: vec![None; texels as usize], macroelements: 0 });
    }
    let refuse = |message: String| Err(BakeError::Scene { scene: scene.name.clone(), message });
    if atlas.triangles.len() >= MAX_TRIANGLES {
        let count = atlas.triangles.len();
        return refuse(format!("{count} triangles to bake, {MAX_TRIANGLES} or more: simplify it"));
    }
    for format in [COVERAGE_FORMAT, BEST_FORMAT] {
        let features = unsafe { ctx.instance.get_physical_device_format_properties(ctx.physical, format) };
        if !features.optimal_tiling_features.contains(vk::FormatFeatureFlags::COLOR_ATTACHMENT_BLEND) {
            return refuse(format!("this device cannot blend into {format:?}, which the bake's texel coverage needs"));
        }
    }
    // Per vertex of each triangle's box (6 a triangle): the corner, the
    // triangle counter-clockwise as whole texels and fractions, the world
    // area per texel², the triangle. Per triangle for the records: the
    // same vertices and the world corners in the same order.
    let mut streams: [Vec<f32>; 5] = Default::default();
    let mut indices: Vec<u32> = Vec::new();
    let mut records: Vec<f32> = Vec::with_capacity(24 * atlas.triangles.len());
    for (i, t) in atlas.triangles.iter().enumerate() {
        let order = t.ccw_order();
        let tri = t.lightmap_ccw();
        let split = tri.map(|p| {
            let whole = p.floor();
            [whole.x as f32, whole.y as f32, (p.x - whole.x) as f32, (p.y - whole.y) as f32]
        });
        records.extend(split.concat());
        for k in order {
            records.extend(t.world[k].as_vec3().extend(0.0).to_array());
        }
        let lightmap_area = area(&tri);
        let (lo, hi) = bounds(&tri);
        let (lo, hi) = (lo.floor().max(DVec2::ZERO), hi.ceil().min(DVec2::new(w as f64, h as f64)));
        if lightmap_area <= 0.0 || hi.x <= lo.x || hi.y <= lo.y {
            continue;
        }
        let scale = (t.area() / lightmap_area) as f32;
        for corner in [(lo.x, lo.y), (hi.x, lo.y), (hi.x, hi.y), (lo.x, lo.y), (hi.x, hi.y), (lo.x, hi.y)] {
            streams[0].extend([corner.0 as f32, corner.1 as f32]);
            for k in 0..3 {
                streams[1 + k].extend(split[k]);
            }
            streams[4].push(scale);
            indices.push(i as u32);
        }
    }
    let vertex_count = indices.len() as u32;
    let vertex = vk::BufferUsageFlags::VERTEX_BUFFER;
    let names = ["box corners", "triangles' a", "triangles' b", "triangles' c", "world scales"];
    let mut vertex_buffers = (streams.iter().zip(names))
        .map(|(s, name)| Buffer::with_data(ctx, &format!("coverage {name}"), vertex, &of_f32(s)))
        .collect::<Result<Vec<_>, _>>()?;
    vertex_buffers.push(Buffer::with_data(ctx, "coverage triangle indices", vertex, &of_u32(&indices))?);
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let triangle_table = Buffer::with_data(ctx, "coverage triangles", storage, &of_f32(&records))?;

    let desc = |fragment, format: &'static [vk::Format], blend| GraphicsDesc {
        blend,
        ..GraphicsDesc::fullscreen(&shaders::RADIOSITY_COVERAGE_VERT, fragment, format)
    };
    let coverage_draw = Pipeline::graphics(
        ctx,
        "texel coverage",
        &desc(&shaders::RADIOSITY_COVERAGE_FRAG, &[COVERAGE_FORMAT], Blend::SumAndMax),
    )?;
    let best_draw = Pipeline::graphics(
        ctx,
        "texel triangles",
        &desc(&shaders::RADIOSITY_BEST_TRIANGLE_FRAG, &[BEST_FORMAT], Blend::Min),
    )?;
    let flags = Pipeline::compute(ctx, "element flags", &shaders::RADIOSITY_ELEMENT_FLAGS_COMP)?;
    let record = Pipeline::compute(ctx, "element records", &shaders::RADIOSITY_ELEMENT_RECORDS_COMP)?;
    let sampler = Sampler::nearest(ctx, "coverage sampler")?;
    let prefix = PrefixSum::new(ctx, "element flags", texels)?;
    let host = |name: &str, bytes: u64| {
        let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
        Buffer::new(ctx, name, bytes.max(16), usage, MemoryLocation::GpuToCpu)
    };
    // At most one element per texel, and at most MAX_ELEMENTS.
    let room = (texels as usize).min(MAX_ELEMENTS);
    let mut out_records = host("element records", 32 * room as u64)?;
    let mut out_table = host("texel elements", 4 * texels as u64)?;
    let mut out_count = host("element count", 4)?;
    {
        let mut graph = FrameGraph::new();
        let uploaded = Some(Access::TransferDst);
        let vb: Vec<_> = vertex_buffers.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let triangles = graph.import_buffer(&triangle_table, uploaded, None);
        let levels = prefix.import(&mut graph);
        let records_h = graph.import_buffer(&out_records, None, Some(Access::HostRead));
        let table_h = graph.import_buffer(&out_table, None, Some(Access::HostRead));
        let count_h = graph.import_buffer(&out_count, None, Some(Access::HostRead));
        let size = [w, h, 0, 0];
        let draw = move |cmd: vk::CommandBuffer, res: &crate::graph::Resources, pipeline: &Pipeline, vb: &[_]| {
            let raw: Vec<vk::Buffer> = vb.iter().map(|&b| res.buffer(b)).collect();
            pipeline.layout.push(cmd, &of_u32(&size));
            unsafe {
                res.device().cmd_bind_vertex_buffers(cmd, 0, &raw, &[0; 6]);
                res.device().cmd_draw(cmd, vertex_count, 1, 0, 0);
            }
        };
        let coverage = graph.add_pass("elements: texel coverage", |p| {
            let coverage = p.create_image("texel coverage", ImageDesc::new(w, h, COVERAGE_FORMAT));
            p.color(coverage, Load::Clear([0.0; 4]));
            for &b in &vb {
                p.read(b, Access::VertexRead);
            }
            let (pipeline, vb) = (&coverage_draw, vb.clone());
            p.raster(move |cmd, res| {
                pipeline.bind(cmd);
                draw(cmd, res, pipeline, &vb);
            });
            coverage
        });
        let sampler = &sampler;
        let best = graph.add_pass("elements: texel triangles", |p| {
            let best = p.create_image("texel triangles", ImageDesc::new(w, h, BEST_FORMAT));
            p.color(best, Load::Clear([NO_TRIANGLE; 4]));
            for &b in &vb {
                p.read(b, Access::VertexRead);
            }
            let (pipeline, vb) = (&best_draw, vb.clone());
            let bindings = p.bind(pipeline, &[Bind::read(coverage), Bind::sampler(sampler.raw)]);
            p.raster(move |cmd, res| {
                bindings.bind(cmd, res);
                draw(cmd, res, pipeline, &vb);
            });
            best
        });
        let flags_h = levels[0];
        (graph.compute_pass("elements: used texels", &flags))
            .read(coverage)
            .read(best)
            .sampler(sampler)
            .write(flags_h)
            .constants(&of_u32(&[w, texels, (MIN_COVER as f32).to_bits(), 0]))
            .dispatch([texels, 1, 1]);
        prefix.declare(&mut graph, &levels);
        (graph.compute_pass("elements: records", &record))
            .read(coverage)
            .read(best)
            .sampler(sampler)
            .read(flags_h)
            .read(triangles)
            .write(records_h)
            .write(table_h)
            .write(count_h)
            .constants(&of_u32(&[w, texels, room as u32, 0]))
            .dispatch([texels, 1, 1]);
        graph.execute(ctx)?;
    }
    let n = word(&out_count.read()?, 0) as usize;
    if n > MAX_ELEMENTS {
        return Err(BakeError::Scene {
            scene: scene.name.clone(),
            message: format!("{n} elements, more than {MAX_ELEMENTS}: bake with a larger --texel"),
        });
    }
    let bytes = out_records.read()?;
    let table = out_table.read()?;
    let elements = (0..n)
        .map(|e| {
            let f = |c: usize| f32::from_bits(word(&bytes, 8 * e + c)) as f64;
            let (x, y, triangle) = (word(&bytes, 8 * e + 4), word(&bytes, 8 * e + 5), word(&bytes, 8 * e + 6) as usize);
            let piece = clip(&texel(x as f64, y as f64), &atlas.triangles[triangle].lightmap_ccw());
            element(scene, atlas, (x, y), triangle, (DVec3::new(f(0), f(1), f(2)), f(3)), &piece)
        })
        .collect();
    let texel_element = (0..texels as usize).map(|k| Some(word(&table, k)).filter(|&e| e != u32::MAX)).collect();
    Ok(Elements { elements, texel_element, macroelements: 0 })
}
