//! The solve (lecture sections 51.2 and 51.6): K steps of the Neumann
//! series L_k = L_e + ρ G A L_{k−1} in compute, RGB, with ρ = c/π per
//! element (c its diffuse reflectance) and G the hemicube's weights, rows
//! summing to π; the lecture writes it L_k = L_e + D (G/π) A L_{k−1} with
//! D = π ρ = diag(c): per step one dispatch averages the radiance over
//! each macroelement (x = A L, shaders/radiosity/average.glsl) and one
//! gathers each element's irradiance from G and steps it, recording the
//! step's residual max |L_k − L_{k−1}|. The gather reads G as `Kernel`
//! says: in row blocks (`blocks.rs`, shaders/radiosity/gather_blocks.comp)
//! where subgroups allow and the blocks' fill makes them pay, else in
//! packets of four entries (`packets.rs`, gather_packets.glsl) where m
//! allows, else the CSR
//! (shaders/radiosity/gather.glsl: with x in a uniform block where it
//! fits, `UNIFORM_X`, else in a storage buffer). Then the irradiance
//! G A L_K (without D), which the lightmap holds: into its texels and
//! dilated by a ring (shaders/radiosity/lightmap_texels.comp,
//! lightmap_dilate.comp). All steps are passes of one frame graph.
//!
//! Oracle: `iterate_on_cpu`, the same iteration in f64 (tests/radiosity.rs
//! compares them, on every kernel), `bake::lightmap` for the texels, and
//! two laws: with ρ = 0 the solution is L_e exactly, and the residual
//! falls geometrically.

use super::blocks::Blocks;
use super::elements::Elements;
use super::matrix::{Matrix, Row, Sparse};
use super::packets::{Packets, MAX_COLUMNS, PACKET_ROW};
use super::BakeError;
use crate::graph::{Access, Bound, BufferHandle, FrameGraph};
use crate::vk::bytes::{of_f32, of_u32, of_vec3s, vec3s, word};
use crate::vk::pipeline::Pipeline;
use crate::vk::reflect::shaders;
use crate::vk::{Buffer, Context, Image, ImageDesc};
use ash::vk;
use glam::DVec3;
use gpu_allocator::MemoryLocation;
use std::f64::consts::PI;
use std::sync::Arc;

/// The name of each step's passes, before the step's number.
const STEP: &str = "radiosity step ";

/// The most macroelements whose x the gather reads from a uniform block
/// (`UNIFORM_X` in shaders/radiosity/gather.glsl: 64 KiB of vec4), where
/// the device's uniform range allows it.
pub const UNIFORM_X: usize = 4096;

/// A by macroelement: per macroelement its (element, weight) pairs.
pub fn averaging_rows(elements: &Elements) -> Sparse {
    let mut rows: Vec<Row> = vec![Vec::new(); elements.macroelements];
    for (e, (m, w)) in elements.averaging().into_iter().enumerate() {
        rows[m].push((e as u32, w as f32));
    }
    Sparse::from_rows(&rows)
}

/// What the solve gives: per element L_K and G A L_K, and the residual of
/// each step.
#[derive(Debug, Clone)]
pub struct Solution {
    pub radiance: Vec<DVec3>,
    pub irradiance: Vec<DVec3>,
    pub residuals: Vec<f64>,
    /// The dilated lightmap's texels (RGBA, w y + x), when asked for.
    pub texels: Option<Vec<[f32; 4]>>,
    /// GPU milliseconds of the lightmap's passes.
    pub texture_ms: f64,
    /// GPU milliseconds of a step (A L and G x), the mean over the steps.
    pub step_ms: f64,
    /// The kernel the steps ran.
    pub kernel: Kernel,
}

/// Where the lightmap's texels are: its size and each texel's element.
#[derive(Clone, Copy)]
pub struct Texels<'a> {
    pub width: u32,
    pub height: u32,
    pub element: &'a [Option<u32>],
}

/// How a step's G x reads G: benches/solve.rs measures each against a
/// copy of the bytes it reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kernel {
    /// The CSR, an invocation a row (the gather before packets), x in a
    /// uniform block where it fits (`UNIFORM_X`).
    Csr,
    /// Packets (`packets.rs`), x in an RGBA32F image: with `subgroup` a
    /// subgroup of 8 lanes a row (where the device's subgroups are 8 lanes
    /// with arithmetic; else the solver takes an invocation a row). Past
    /// the u16 columns or the packet images the solve reads the CSR.
    Packets { subgroup: bool },
    /// Row blocks (`blocks.rs`): a subgroup of 8 lanes a block of 8 rows,
    /// x in an RGBA32F image. Where `Blocks::supported` says no the solver
    /// takes packets, and where blocks would hold too many empty slots
    /// (`blocks::MIN_FILL`) the solve reads packets, unless packets cannot
    /// run there (past their u16 columns).
    Blocks,
}

/// The kernel the bake uses (the fastest in benches/solve.rs).
pub const KERNEL: Kernel = Kernel::Blocks;

/// G repacked for a solver's steps (`Solver::repack`).
pub enum Repacked {
    Csr,
    Packets(Packets),
    Blocks(Blocks),
}

impl Repacked {
    /// Into `g`, where its later solves read it.
    pub fn store(self, g: &mut Matrix) {
        match self {
            Repacked::Csr => {}
            Repacked::Packets(p) => g.packets = Some(p),
            Repacked::Blocks(b) => g.blocks = Some(b),
        }
    }

    fn read(&self) -> Read<'_> {
        match self {
            Repacked::Csr => Read::Csr,
            Repacked::Packets(p) => Read::Packets(p),
            Repacked::Blocks(b) => Read::Blocks(b),
        }
    }
}

/// What a solve's steps read.
#[derive(Clone, Copy)]
enum Read<'g> {
    Csr,
    Packets(&'g Packets),
    Blocks(&'g Blocks),
}

pub struct Solver {
    kernel: Kernel,
    average: Pipeline,
    /// x = A L into an image, for packets and blocks.
    average_image: Option<Pipeline>,
    gather: Pipeline,
    /// The gather with x in a uniform block (`UNIFORM_X`).
    gather_uniform: Pipeline,
    /// The gather on packets (`Kernel::Packets`, and `Blocks` where blocks
    /// would not pay), a subgroup a row where `subgroup_packets`.
    gather_packets: Option<Pipeline>,
    subgroup_packets: bool,
    /// The gather on blocks, for `Kernel::Blocks`.
    gather_blocks: Option<Pipeline>,
    texels: Pipeline,
    dilate: Pipeline,
}

impl Solver {
    pub fn new(ctx: &Arc<Context>) -> Result<Solver, BakeError> {
        Self::with_kernel(ctx, KERNEL)
    }

    pub fn with_kernel(ctx: &Arc<Context>, kernel: Kernel) -> Result<Solver, BakeError> {
        let kernel = match kernel {
            Kernel::Blocks if !Blocks::supported(ctx) => Kernel::Packets { subgroup: true },
            k => k,
        };
        let kernel = match kernel {
            Kernel::Packets { subgroup: true } if !eight_lane_subgroups(ctx) => Kernel::Packets { subgroup: false },
            k => k,
        };
        let subgroup_packets = matches!(kernel, Kernel::Blocks | Kernel::Packets { subgroup: true });
        let compute = |name: &str, shader| Pipeline::compute(ctx, name, shader);
        let (average_image, gather_packets) = match (kernel, subgroup_packets) {
            (Kernel::Csr, _) => (None, None),
            (_, subgroup) => (
                Some(compute("radiosity: A L into an image", &shaders::RADIOSITY_AVERAGE_IMAGE_COMP)?),
                Some(match subgroup {
                    true => Pipeline::compute_full_subgroups(
                        ctx,
                        "radiosity: G x on packets, 8 lanes a row",
                        &shaders::RADIOSITY_GATHER_PACKETS_SUBGROUP_COMP,
                    )?,
                    false => compute("radiosity: G x on packets", &shaders::RADIOSITY_GATHER_PACKETS_COMP)?,
                }),
            ),
        };
        let gather_blocks = match kernel {
            Kernel::Blocks => Some(Pipeline::compute_full_subgroups(
                ctx,
                "radiosity: G x on blocks",
                &shaders::RADIOSITY_GATHER_BLOCKS_COMP,
            )?),
            _ => None,
        };
        Ok(Solver {
            kernel,
            average: compute("radiosity: A L", &shaders::RADIOSITY_AVERAGE_COMP)?,
            average_image,
            gather: compute("radiosity: G x", &shaders::RADIOSITY_GATHER_COMP)?,
            gather_uniform: compute("radiosity: G x, x uniform", &shaders::RADIOSITY_GATHER_UNIFORM_COMP)?,
            gather_packets,
            subgroup_packets,
            gather_blocks,
            texels: compute("lightmap texels", &shaders::RADIOSITY_LIGHTMAP_TEXELS_COMP)?,
            dilate: compute("lightmap dilation", &shaders::RADIOSITY_LIGHTMAP_DILATE_COMP)?,
        })
    }

    /// The kernel this solver runs where G suits it: the one asked for, or
    /// the one the device can run in its place (`Kernel`'s fallbacks).
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// `g` (of `m` macroelements) repacked for this solver's steps: row
    /// blocks where their step beats the packets' (`Blocks::new`) or
    /// packets cannot run, else packets where m and the images allow,
    /// else nothing (the CSR).
    pub fn repack(&self, ctx: &Arc<Context>, g: &Matrix, m: usize) -> Result<Repacked, BakeError> {
        let packets_run = m <= MAX_COLUMNS && Packets::fit(ctx, g);
        let packets = || -> Result<Repacked, BakeError> {
            match packets_run {
                true => Ok(Repacked::Packets(Packets::new(ctx, g)?)),
                false => Ok(Repacked::Csr),
            }
        };
        match self.kernel {
            Kernel::Csr => Ok(Repacked::Csr),
            Kernel::Packets { .. } => packets(),
            // Where packets cannot run, blocks beat the CSR at any fill.
            Kernel::Blocks if !packets_run => Ok(Repacked::Blocks(Blocks::in_pages_of(ctx, g, u64::MAX)?)),
            Kernel::Blocks => match Blocks::new(ctx, g)? {
                Some(blocks) => Ok(Repacked::Blocks(blocks)),
                None => packets(),
            },
        }
    }

    /// K = `iterations` steps from L_0 = L_e (`emitted`), with the elements'
    /// reflectance `c`, G on the GPU and A; with `texels`, the irradiance
    /// into them too, dilated (lecture section 51.6, t_3).
    pub fn solve(
        &self,
        ctx: &Arc<Context>,
        (g, a): (&Matrix, &Sparse),
        (emitted, reflectance): (&[DVec3], &[DVec3]),
        iterations: usize,
        texels: Option<Texels>,
    ) -> Result<Solution, BakeError> {
        let (n, m) = (g.rows(), a.rows());
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        // Empty buffers still bind (a zero-size buffer does not exist).
        let data = |name: &str, bytes: Vec<u8>| {
            let bytes = if bytes.is_empty() { vec![0; 16] } else { bytes };
            Buffer::with_data(ctx, name, storage | vk::BufferUsageFlags::TRANSFER_SRC, &bytes)
        };
        let host = |name: &str, size: usize| {
            let usage = storage | vk::BufferUsageFlags::TRANSFER_DST;
            Buffer::new(ctx, name, size.max(16) as u64, usage, MemoryLocation::GpuToCpu)
        };
        let inputs = [
            data("A starts", of_u32(&a.start))?,
            data("A elements", of_u32(&a.column))?,
            data("A weights", of_f32(&a.value))?,
            data("emitted radiance", of_vec3s(emitted))?,
            data("reflectance", of_vec3s(reflectance))?,
        ];
        // The steps' vectors stay on the device; L_K is copied out.
        let device = |name: &str, size: usize| {
            let usage = storage | vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST;
            Buffer::new(ctx, name, size.max(16) as u64, usage, MemoryLocation::GpuOnly)
        };
        let radiance = [device("radiance 0", 16 * n)?, device("radiance 1", 16 * n)?];
        // G as the steps read it: what `g` holds for this kernel, else
        // built for this solve.
        let built;
        let read = match (self.kernel, &g.blocks, &g.packets) {
            (Kernel::Csr, _, _) => Read::Csr,
            (Kernel::Blocks, Some(blocks), _) => Read::Blocks(blocks),
            (_, _, Some(packets)) if m <= MAX_COLUMNS => Read::Packets(packets),
            _ => {
                built = self.repack(ctx, g, m)?;
                built.read()
            }
        };
        let kernel = match read {
            Read::Csr => Kernel::Csr,
            Read::Packets(_) => Kernel::Packets { subgroup: self.subgroup_packets },
            Read::Blocks(_) => Kernel::Blocks,
        };
        let x_image = kernel != Kernel::Csr;
        // x as a uniform block where it fits: its declared size bound.
        let x_in_uniforms = !x_image && x_fits_uniforms(ctx, m);
        let macro_radiance = if x_in_uniforms {
            let usage = storage | vk::BufferUsageFlags::UNIFORM_BUFFER;
            Buffer::new(ctx, "macroelement radiance", 16 * UNIFORM_X as u64, usage, MemoryLocation::GpuOnly)?
        } else {
            device("macroelement radiance", 16 * m)?
        };
        let x_texels =
            ImageDesc::new(PACKET_ROW, (m as u32).div_ceil(PACKET_ROW).max(1), vk::Format::R32G32B32A32_SFLOAT);
        let macro_image = match x_image {
            true => Some(Image::new(ctx, "macroelement radiance", &x_texels, vk::ImageUsageFlags::STORAGE)?),
            false => None,
        };
        let gather = match (read, &self.gather_packets, &self.gather_blocks) {
            (Read::Blocks(_), _, Some(p)) | (Read::Packets(_), Some(p), _) => p,
            _ if x_in_uniforms => &self.gather_uniform,
            _ => &self.gather,
        };
        let mut final_radiance = host("radiance L_K", 16 * n)?;
        let mut irradiance = host("irradiance", 16 * n)?;
        let mut residuals = host("residuals", 4 * iterations.max(1))?;
        let table = texels.map(|t| -> Vec<u32> { t.element.iter().map(|e| e.unwrap_or(u32::MAX)).collect() });
        let count = table.as_ref().map_or(0, Vec::len);
        let lightmap = match &table {
            Some(table) => Some([
                data("texel elements", of_u32(table))?,
                Buffer::new(ctx, "lightmap texels", 16 * count as u64, storage, MemoryLocation::GpuOnly)?,
                host("lightmap", 16 * count)?,
            ]),
            None => None,
        };
        let (texture_ms, step_ms);
        {
            let mut graph = FrameGraph::new();
            let uploaded = Some(Access::TransferDst);
            let ins: Vec<BufferHandle> = inputs.iter().map(|b| graph.import_buffer(b, uploaded, None)).collect();
            let written = Some(g.written_by);
            let g_start = graph.import_buffer(&g.start, written, None);
            let pages: Vec<PageHandles> = match read {
                Read::Blocks(blocks) => (blocks.pages.iter())
                    .map(|p| PageHandles {
                        rows: p.rows.clone(),
                        base: 0,
                        inputs: [
                            graph.import_buffer(&p.first, Some(Access::TransferDst), None).into(),
                            graph.import_image(&p.weights, Some(blocks.written_by()), None).into(),
                            graph.import_image(&p.columns, Some(blocks.written_by()), None).into(),
                        ],
                    })
                    .collect(),
                Read::Packets(packets) => (packets.pages.iter())
                    .map(|p| PageHandles {
                        rows: p.rows.clone(),
                        base: p.base,
                        inputs: [
                            g_start.into(),
                            graph.import_image(&p.values, Some(packets.written_by()), None).into(),
                            graph.import_image(&p.columns, Some(packets.written_by()), None).into(),
                        ],
                    })
                    .collect(),
                Read::Csr => (g.pages.iter())
                    .map(|p| PageHandles {
                        rows: p.rows.clone(),
                        base: p.base,
                        inputs: [
                            g_start.into(),
                            graph.import_buffer(&p.column, written, None).into(),
                            graph.import_buffer(&p.value, written, None).into(),
                        ],
                    })
                    .collect(),
            };
            let l = [graph.import_buffer(&radiance[0], None, None), graph.import_buffer(&radiance[1], None, None)];
            let l_k = graph.import_buffer(&final_radiance, None, Some(Access::HostRead));
            let x: Bound = match &macro_image {
                Some(image) => graph.import_image(image, None, None).into(),
                None => graph.import_buffer(&macro_radiance, None, None).into(),
            };
            let e = graph.import_buffer(&irradiance, None, Some(Access::HostRead));
            let r = graph.import_buffer(&residuals, None, Some(Access::HostRead));
            graph.fill_buffer("radiosity: clear residuals", r, 0);
            let bytes = (16 * n as u64).max(16);
            graph.copy_buffer("radiosity: L_0 = L_e", ins[3], l[0], bytes);
            for k in 0..=iterations {
                let (current, next) = (l[k % 2], l[(k + 1) % 2]);
                let last = k == iterations;
                let (average, name, out) = if last {
                    ("radiosity: A L_K".into(), "radiosity: irradiance G A L_K".into(), e)
                } else {
                    (format!("{STEP}{k}: A L"), format!("{STEP}{k}: G x"), next)
                };
                self.declare_average(&mut graph, &average, (&ins[0..3], current, x), m);
                let step = [k as u32, u32::from(last), 0, 0];
                let vectors = Vectors { x, emitted: ins[3], reflectance: ins[4], old: current, new: out, residuals: r };
                declare_gather(&mut graph, (gather, kernel), &name, &pages, vectors, step);
            }
            graph.copy_buffer("radiosity: L_K to the host", l[iterations % 2], l_k, bytes);
            if let (Some(t), Some([table, undilated, dilated])) = (texels, &lightmap) {
                let table = graph.import_buffer(table, uploaded, None);
                let undilated = graph.import_buffer(undilated, None, None);
                let dilated = graph.import_buffer(dilated, None, Some(Access::HostRead));
                (graph.compute_pass("lightmap: texels", &self.texels))
                    .read(table)
                    .read(e)
                    .write(undilated)
                    .constants(&of_u32(&[count as u32, 0, 0, 0]))
                    .dispatch([count as u32, 1, 1]);
                (graph.compute_pass("lightmap: dilation", &self.dilate))
                    .read(undilated)
                    .write(dilated)
                    .constants(&of_u32(&[t.width, t.height, 0, 0]))
                    .dispatch([count as u32, 1, 1]);
            }
            let timings = graph.execute(ctx)?;
            let ms = |prefix: &str| -> f64 {
                timings.passes.iter().filter(|p| p.name.starts_with(prefix)).map(|p| p.gpu_ms).sum()
            };
            texture_ms = ms("lightmap");
            step_ms = ms(STEP) / iterations.max(1) as f64;
        }
        let texels = match lightmap {
            Some([_, _, mut dilated]) => {
                let bytes = dilated.read()?;
                Some((0..count).map(|k| std::array::from_fn(|c| f32::from_bits(word(&bytes, 4 * k + c)))).collect())
            }
            None => None,
        };
        let final_radiance = vec3s(&final_radiance.read()?)[..n].to_vec();
        let bits = residuals.read()?;
        let residuals = (0..iterations).map(|k| f32::from_bits(word(&bits, k)) as f64).collect();
        let irradiance = vec3s(&irradiance.read()?)[..n].to_vec();
        Ok(Solution { radiance: final_radiance, irradiance, residuals, texels, texture_ms, step_ms, kernel })
    }

    fn declare_average<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        name: &str,
        (a, l, x): (&[BufferHandle], BufferHandle, Bound),
        m: usize,
    ) {
        let average = self.average_image.as_ref().filter(|_| matches!(x, Bound::Image(_)));
        (graph.compute_pass(name, average.unwrap_or(&self.average)))
            .read(a[0])
            .read(a[1])
            .read(a[2])
            .read(l)
            .write(x)
            .constants(&of_u32(&[m as u32, 0, 0, 0]))
            .dispatch([m as u32, 1, 1]);
    }
}

/// The passes of one G x: a pass per page of G (of its blocks, for
/// `Kernel::Blocks`), its rows' invocations, each writing its row of the
/// new radiance.
fn declare_gather<'a>(
    graph: &mut FrameGraph<'a>,
    (gather, kernel): (&'a Pipeline, Kernel),
    name: &str,
    pages: &[PageHandles],
    v: Vectors,
    step: [u32; 4],
) {
    for (k, page) in pages.iter().enumerate() {
        let name = if pages.len() == 1 { name.to_string() } else { format!("{name}, page {k}") };
        let rows = page.rows.len() as u32;
        let push = [page.rows.start as u32, rows, page.base, 0, step[0], step[1], step[2], step[3]];
        let pass = (graph.compute_pass(&name, gather))
            .read(page.inputs[0])
            .read(page.inputs[1])
            .read(page.inputs[2])
            .read(v.x)
            .read(v.emitted)
            .read(v.reflectance)
            .read(v.old)
            .write(v.new)
            .read_write(v.residuals)
            .constants(&of_u32(&push));
        match kernel {
            // 8 blocks of 8 rows a workgroup (gather_blocks.comp).
            Kernel::Blocks => pass.dispatch_groups([rows.div_ceil(super::blocks::WORKGROUP), 1, 1]),
            // 8 rows a workgroup (gather_packets.glsl's SUBGROUP_ROW).
            Kernel::Packets { subgroup: true } => pass.dispatch_groups([rows.div_ceil(8), 1, 1]),
            _ => pass.dispatch([rows, 1, 1]),
        }
    }
}

/// Whether the device's compute subgroups are 8 lanes with arithmetic (a
/// row's lanes in gather_packets.glsl's SUBGROUP_ROW: lavapipe's are).
fn eight_lane_subgroups(ctx: &Context) -> bool {
    let mut subgroups = vk::PhysicalDeviceSubgroupProperties::default();
    let mut properties = vk::PhysicalDeviceProperties2::default().push_next(&mut subgroups);
    unsafe { ctx.instance.get_physical_device_properties2(ctx.physical, &mut properties) };
    subgroups.subgroup_size == 8
        && subgroups.supported_stages.contains(vk::ShaderStageFlags::COMPUTE)
        && subgroups.supported_operations.contains(vk::SubgroupFeatureFlags::ARITHMETIC)
}

/// Whether x fits the gather's uniform block on this device.
fn x_fits_uniforms(ctx: &Context, m: usize) -> bool {
    m <= UNIFORM_X && 16 * UNIFORM_X <= ctx.info.max_uniform_buffer_range as usize
}

/// A page of G in a frame graph.
#[derive(Clone)]
struct PageHandles {
    rows: std::ops::Range<usize>,
    base: u32,
    /// The gather's first three bindings: G's row starts, columns and
    /// values (CSR); its row starts, weights and columns (packets); the
    /// blocks' first chunks, weights and columns.
    inputs: [Bound; 3],
}

/// The vectors of one step: x = A L, L_e, c, L_{k−1}, L_k (or the
/// irradiance) and the residuals.
#[derive(Clone, Copy)]
struct Vectors {
    x: Bound,
    emitted: BufferHandle,
    reflectance: BufferHandle,
    old: BufferHandle,
    new: BufferHandle,
    residuals: BufferHandle,
}

/// The same iteration in f64 on the CPU: L_K and G A L_K.
pub fn iterate_on_cpu(
    (g, a): (&Sparse, &Sparse),
    emitted: &[DVec3],
    reflectance: &[DVec3],
    iterations: usize,
) -> (Vec<DVec3>, Vec<DVec3>) {
    let gather = |l: &[DVec3]| -> Vec<DVec3> {
        let x: Vec<DVec3> = (0..a.rows()).map(|j| a.row(j).map(|(e, w)| l[e] * w).sum()).collect();
        (0..g.rows()).map(|i| g.row(i).map(|(j, v)| x[j] * v).sum()).collect()
    };
    let mut l = emitted.to_vec();
    for _ in 0..iterations {
        let y = gather(&l);
        l = (0..l.len()).map(|i| emitted[i] + reflectance[i] / PI * y[i]).collect();
    }
    let e = gather(&l);
    (l, e)
}
