//! What the tracers meet on a scene's CSG solids and Bézier patches and,
//! when asked, its triangles, evaluated on the GPU for given rays
//! (`shaders/raytrace/meet_probe.comp`: trace_scene.glsl's `solids_meet`,
//! and `bvh_closest_hit` with `triangle_meeting`, over `TraceScene`'s
//! buffers), so that tests check the uploaded scene end to end
//! (tests/raytrace.rs: the teapot's patch hits against `raytrace::bezier`
//! in f64 and the reference's fine tessellation, the CSG hits against
//! `reference::csg`; tests/raytrace_levels.rs: instanced meshes' hits,
//! normals and materials through the two-level BVH against the object-space
//! meshes carried by each instance's transform in f64).

use super::trace_scene::TraceScene;
use crate::graph::{Access, BufferHandle, FrameGraph};
use crate::vk::bytes::{f32s, of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Error};
use ash::vk;
use glam::Vec3;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// What a ray met.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Met {
    pub t: f32,
    /// The unit shading normal, toward the ray's side.
    pub n: Vec3,
    /// The unit geometric normal, toward the ray's side.
    pub g: Vec3,
    /// From the solid's or the surface's outside.
    pub outside: bool,
    /// The material's index in `TraceScene`'s materials.
    pub material: u32,
}

/// Per ray (origin, direction) of `scene` (lit by `scene_lights`, the
/// light block the tracers bind), what `solids_meet` finds, and with
/// `triangles` the nearer of that and the BVH's triangles.
pub fn meet_on_gpu(
    ctx: &Arc<Context>,
    (scene, scene_lights): (&TraceScene, &[u8]),
    rays: &[(Vec3, Vec3)],
    triangles: bool,
) -> Result<Vec<Option<Met>>, Error> {
    let pipeline = Pipeline::compute(ctx, "meet probe", &shaders::RAYTRACE_MEET_PROBE_COMP)?;
    let input: Vec<f32> = rays.iter().flat_map(|(o, d)| [o.x, o.y, o.z, 0.0, d.x, d.y, d.z, 0.0]).collect();
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let lights = Buffer::with_data(ctx, "meet probe lights", vk::BufferUsageFlags::UNIFORM_BUFFER, scene_lights)?;
    let input = Buffer::with_data(ctx, "meet probe rays", storage, &of_f32(&input))?;
    let size = (48 * rays.len()).max(48) as u64;
    let mut out = Buffer::new(ctx, "meet probe results", size, storage, MemoryLocation::GpuToCpu)?;
    {
        let mut graph = FrameGraph::new();
        let uploaded = Some(Access::TransferDst);
        let lights_h = graph.import_buffer(&lights, uploaded, None);
        let set0: Vec<BufferHandle> = scene.set0().map(|b| graph.import_buffer(b, uploaded, None)).collect();
        let records = graph.import_buffer(&scene.triangles, uploaded, None);
        let materials = graph.import_buffer(&scene.materials, uploaded, None);
        let input_h = graph.import_buffer(&input, uploaded, None);
        let out_h = graph.import_buffer(&out, None, Some(Access::HostRead));
        let n = rays.len() as u32;
        let pass = set0.into_iter().fold(graph.compute_pass("meet probe", &pipeline).read(lights_h), |p, b| p.read(b));
        let constants = of_u32(&[n, u32::from(triangles)]);
        (pass.read(records).read(materials).read(input_h)).write(out_h).constants(&constants).dispatch([n, 1, 1]);
        graph.execute(ctx)?;
    }
    let r = f32s(&out.read()?);
    Ok((0..rays.len())
        .map(|i| {
            let (a, b, g) = (&r[12 * i..12 * i + 4], &r[12 * i + 4..12 * i + 8], &r[12 * i + 8..12 * i + 11]);
            (b[0] > 0.5).then(|| Met {
                t: a[0],
                n: Vec3::new(a[1], a[2], a[3]),
                g: Vec3::from_slice(g),
                outside: b[1] > 0.5,
                material: b[2].to_bits(),
            })
        })
        .collect())
}
