//! The ray tracer's dielectric surface (`shaders/raytrace/dielectric.glsl`,
//! lecture section 47's exact Fresnel and section 57's refracted ray)
//! evaluated on the GPU for given incidences (`fresnel_probe.comp`), so
//! that tests check the shader's own Fresnel reflectance and refraction
//! (tests/raytrace.rs: against the transmittance of the amplitude
//! coefficients in f64, R + T = 1; total internal reflection past the
//! critical angle; Snell's law).

use crate::graph::{Access, FrameGraph};
use crate::vk::bytes::{f32s, of_f32, of_u32};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Error};
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// What the shader gives for one incidence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Split {
    /// The reflected ray's weight F.
    pub reflected: f32,
    /// The refracted ray's weight (0 under total internal reflection).
    pub transmitted: f32,
    pub refracts: bool,
    /// The refracted direction's sine from the normal (sin θ₂).
    pub sine: f32,
}

/// Per case (index from, index into, incidence angle in radians), the
/// shader's split.
pub fn dielectric_on_gpu(ctx: &Arc<Context>, cases: &[(f32, f32, f32)]) -> Result<Vec<Split>, Error> {
    let pipeline = Pipeline::compute(ctx, "fresnel probe", &shaders::RAYTRACE_FRESNEL_PROBE_COMP)?;
    let input: Vec<f32> = cases.iter().flat_map(|&(a, b, t)| [a, b, t, 0.0]).collect();
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let input = Buffer::with_data(ctx, "fresnel probe cases", storage, &of_f32(&input))?;
    let size = (16 * cases.len()).max(16) as u64;
    let mut out = Buffer::new(ctx, "fresnel probe results", size, storage, MemoryLocation::GpuToCpu)?;
    {
        let mut graph = FrameGraph::new();
        let input_h = graph.import_buffer(&input, Some(Access::TransferDst), None);
        let out_h = graph.import_buffer(&out, None, Some(Access::HostRead));
        let n = cases.len() as u32;
        (graph.compute_pass("fresnel probe", &pipeline))
            .read(input_h)
            .write(out_h)
            .constants(&of_u32(&[n]))
            .dispatch([n, 1, 1]);
        graph.execute(ctx)?;
    }
    let r = f32s(&out.read()?);
    Ok((0..cases.len())
        .map(|i| Split {
            reflected: r[4 * i],
            transmitted: r[4 * i + 1],
            refracts: r[4 * i + 2] > 0.5,
            sine: r[4 * i + 3],
        })
        .collect())
}
