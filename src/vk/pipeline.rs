//! Pipelines from reflection: the descriptor-set layouts, push-constant
//! range and vertex input of a pipeline are derived from the `Reflection`
//! tables `build.rs` generated for its shaders, never typed by hand.
//! Also samplers; descriptor sets allocated against these layouts are
//! `descriptors.rs`.

use super::descriptors::DescriptorSet;
use super::reflect::{Binding, Shader, Stage};
use super::{Context, Error};
use ash::vk;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// One binding of a pipeline layout: the union over its shader stages.
#[derive(Debug, Clone, Copy)]
pub struct LayoutBinding {
    pub binding: Binding,
    pub stages: vk::ShaderStageFlags,
}

/// Merge the reflections of a pipeline's shaders. Two stages declaring the
/// same (set, binding) with different kinds or counts is an error.
pub fn merge_bindings(shaders: &[&Shader]) -> Result<BTreeMap<(u32, u32), LayoutBinding>, Error> {
    let mut merged: BTreeMap<(u32, u32), LayoutBinding> = BTreeMap::new();
    for s in shaders {
        for b in s.reflection.bindings {
            let stages = s.reflection.stage.flags();
            match merged.get_mut(&(b.set, b.binding)) {
                Some(m) if m.binding.kind != b.kind || m.binding.count != b.count => {
                    return Err(Error::Mismatch(format!(
                        "set {} binding {} is {:?}[{}] in one shader and {:?}[{}] in {}",
                        b.set, b.binding, m.binding.kind, m.binding.count, b.kind, b.count, s.name
                    )))
                }
                Some(m) => m.stages |= stages,
                None => {
                    merged.insert((b.set, b.binding), LayoutBinding { binding: *b, stages });
                }
            }
        }
    }
    Ok(merged)
}

/// A pipeline layout with its descriptor-set layouts, built from reflection.
pub struct PipelineLayout {
    ctx: Arc<Context>,
    /// Unique in the process (a handle value may be reused once destroyed):
    /// what a [`DescriptorArena`] keeps its sets by.
    pub(super) id: u64,
    pub raw: vk::PipelineLayout,
    pub set_layouts: Vec<vk::DescriptorSetLayout>,
    pub bindings: BTreeMap<(u32, u32), LayoutBinding>,
    pub push_stages: vk::ShaderStageFlags,
    pub push_size: u32,
    pub name: String,
}

impl PipelineLayout {
    pub fn new(ctx: &Arc<Context>, name: &str, shaders: &[&Shader]) -> Result<PipelineLayout, Error> {
        let bindings = merge_bindings(shaders)?;
        let set_count = bindings.keys().map(|(s, _)| s + 1).max().unwrap_or(0);
        static NEXT_ID: AtomicU64 = AtomicU64::new(0);
        let mut layout = PipelineLayout {
            ctx: ctx.clone(),
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            raw: vk::PipelineLayout::null(),
            set_layouts: Vec::new(),
            bindings,
            push_stages: vk::ShaderStageFlags::empty(),
            push_size: 0,
            name: name.into(),
        };
        for set in 0..set_count {
            let vk_bindings: Vec<_> = layout
                .bindings
                .values()
                .filter(|b| b.binding.set == set)
                .map(|b| {
                    vk::DescriptorSetLayoutBinding::default()
                        .binding(b.binding.binding)
                        .descriptor_type(b.binding.kind.vk())
                        .descriptor_count(b.binding.count)
                        .stage_flags(b.stages)
                })
                .collect();
            let info = vk::DescriptorSetLayoutCreateInfo::default().bindings(&vk_bindings);
            let raw = unsafe { ctx.device.create_descriptor_set_layout(&info, None) }
                .map_err(Error::vk("vkCreateDescriptorSetLayout"))?;
            ctx.created(raw, &format!("{name} set {set}"));
            layout.set_layouts.push(raw);
        }
        for s in shaders {
            if s.reflection.push_constant_size > 0 {
                layout.push_stages |= s.reflection.stage.flags();
                layout.push_size = layout.push_size.max(s.reflection.push_constant_size);
            }
        }
        let ranges = [vk::PushConstantRange::default().stage_flags(layout.push_stages).size(layout.push_size)];
        let info = vk::PipelineLayoutCreateInfo::default()
            .set_layouts(&layout.set_layouts)
            .push_constant_ranges(if layout.push_size > 0 { &ranges } else { &[] });
        layout.raw =
            unsafe { ctx.device.create_pipeline_layout(&info, None) }.map_err(Error::vk("vkCreatePipelineLayout"))?;
        ctx.created(layout.raw, name);
        Ok(layout)
    }

    /// Record push constants; `data` must be exactly the reflected size.
    pub fn push(&self, cmd: vk::CommandBuffer, data: &[u8]) {
        assert_eq!(
            data.len() as u32,
            self.push_size,
            "push constants of {} must be {} bytes",
            self.name,
            self.push_size
        );
        unsafe { self.ctx.device.cmd_push_constants(cmd, self.raw, self.push_stages, 0, data) };
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        unsafe {
            self.ctx.device.destroy_pipeline_layout(self.raw, None);
            for &s in &self.set_layouts {
                self.ctx.device.destroy_descriptor_set_layout(s, None);
            }
        }
    }
}

struct ShaderModule<'a> {
    ctx: &'a Context,
    raw: vk::ShaderModule,
}

impl<'a> ShaderModule<'a> {
    /// From the shader's override (a hot reload) if it has one, else from
    /// the SPIR-V build.rs compiled.
    fn new(ctx: &'a Context, shader: &Shader) -> Result<Self, Error> {
        let words: Arc<[u32]> = match ctx.shader_overrides.get(shader) {
            Some(words) => words,
            None => ash::util::read_spv(&mut std::io::Cursor::new(shader.spirv))
                .map_err(|e| Error::Mismatch(format!("{}: bad SPIR-V: {e}", shader.name)))?
                .into(),
        };
        let info = vk::ShaderModuleCreateInfo::default().code(&words);
        let raw = unsafe { ctx.device.create_shader_module(&info, None) }.map_err(Error::vk("vkCreateShaderModule"))?;
        ctx.created(raw, shader.name);
        Ok(ShaderModule { ctx, raw })
    }
}

impl Drop for ShaderModule<'_> {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_shader_module(self.raw, None) };
    }
}

/// Depth testing of a graphics pipeline.
#[derive(Debug, Clone, Copy)]
pub struct DepthState {
    pub test: bool,
    pub write: bool,
    pub compare: vk::CompareOp,
}

impl DepthState {
    pub const NONE: DepthState = DepthState { test: false, write: false, compare: vk::CompareOp::ALWAYS };
}

/// How a pipeline's colour output meets what the attachment holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Blend {
    /// Replace it.
    Off,
    /// `src·α + dst·(1 − α)` (alpha likewise).
    Alpha,
    /// `src + dst` in colour, the alpha kept: accumulation, one light at a
    /// time.
    Add,
    /// `src + dst` in colour, `max(src, dst)` in alpha: a sum and a largest
    /// value per pixel (the bake's texel coverage).
    SumAndMax,
    /// `min(src, dst)` in every channel.
    Min,
}

/// Two-sided stencil state, the reference value 0, all bits compared and
/// written.
#[derive(Debug, Clone, Copy)]
pub struct StencilState {
    pub front: vk::StencilOpState,
    pub back: vk::StencilOpState,
}

impl StencilState {
    /// The same ops on both faces.
    pub fn both(compare: vk::CompareOp, pass: vk::StencilOp, depth_fail: vk::StencilOp) -> StencilState {
        let face = stencil_face(compare, pass, depth_fail);
        StencilState { front: face, back: face }
    }
}

/// One face's stencil ops: fail (of the stencil test) keeps; reference 0.
pub fn stencil_face(compare: vk::CompareOp, pass: vk::StencilOp, depth_fail: vk::StencilOp) -> vk::StencilOpState {
    vk::StencilOpState {
        fail_op: vk::StencilOp::KEEP,
        pass_op: pass,
        depth_fail_op: depth_fail,
        compare_op: compare,
        compare_mask: 0xff,
        write_mask: 0xff,
        reference: 0,
    }
}

/// Fixed-function state of a graphics pipeline for dynamic rendering.
#[derive(Debug, Clone)]
pub struct GraphicsDesc<'a> {
    pub vertex: &'a Shader,
    pub fragment: Option<&'a Shader>,
    pub color_formats: &'a [vk::Format],
    pub depth_format: Option<vk::Format>,
    pub depth: DepthState,
    pub cull: vk::CullModeFlags,
    pub blend: Blend,
    /// None: the stencil test is off. A depth format with a stencil aspect
    /// is also the pipeline's stencil attachment format.
    pub stencil: Option<StencilState>,
    /// Depth bias (constant factor, slope factor), for shadow maps.
    pub depth_bias: Option<(f32, f32)>,
    /// Rasterisation samples: the attachments' sample count.
    pub samples: u32,
}

impl<'a> GraphicsDesc<'a> {
    /// A fullscreen pass's: no depth, no culling, no blending (one triangle
    /// from `vertex`, or any geometry drawn flat, as the bake's lightmap-
    /// domain passes do).
    pub fn fullscreen(vertex: &'a Shader, fragment: &'a Shader, color_formats: &'a [vk::Format]) -> Self {
        GraphicsDesc {
            vertex,
            fragment: Some(fragment),
            color_formats,
            depth_format: None,
            depth: DepthState::NONE,
            cull: vk::CullModeFlags::NONE,
            blend: Blend::Off,
            stencil: None,
            depth_bias: None,
            samples: 1,
        }
    }
}

pub struct Pipeline {
    ctx: Arc<Context>,
    pub raw: vk::Pipeline,
    pub layout: PipelineLayout,
    pub bind_point: vk::PipelineBindPoint,
    /// A compute shader's workgroup size, from its reflection (1, 1, 1
    /// for graphics).
    workgroup: [u32; 3],
}

impl Pipeline {
    /// A graphics pipeline. Vertex input: one stream per reflected vertex
    /// input, binding number = location, tightly packed. Viewport and
    /// scissor are dynamic; front faces are counter-clockwise.
    pub fn graphics(ctx: &Arc<Context>, name: &str, desc: &GraphicsDesc) -> Result<Pipeline, Error> {
        if desc.vertex.reflection.stage != Stage::Vertex {
            return Err(Error::Mismatch(format!("{} is not a vertex shader", desc.vertex.name)));
        }
        let mut shaders = vec![desc.vertex];
        shaders.extend(desc.fragment);
        let layout = PipelineLayout::new(ctx, name, &shaders)?;
        let modules: Vec<ShaderModule> = shaders.iter().map(|s| ShaderModule::new(ctx, s)).collect::<Result<_, _>>()?;
        let stages: Vec<_> = shaders
            .iter()
            .zip(&modules)
            .map(|(s, m)| {
                vk::PipelineShaderStageCreateInfo::default()
                    .stage(s.reflection.stage.flags())
                    .module(m.raw)
                    .name(c"main")
            })
            .collect();
        let inputs = desc.vertex.reflection.vertex_inputs;
        let vb: Vec<_> = inputs
            .iter()
            .map(|i| {
                vk::VertexInputBindingDescription::default()
                    .binding(i.location)
                    .stride(i.format.size())
                    .input_rate(vk::VertexInputRate::VERTEX)
            })
            .collect();
        let va: Vec<_> = inputs
            .iter()
            .map(|i| {
                vk::VertexInputAttributeDescription::default()
                    .location(i.location)
                    .binding(i.location)
                    .format(i.format.vk())
            })
            .collect();
        let vertex_input = vk::PipelineVertexInputStateCreateInfo::default()
            .vertex_binding_descriptions(&vb)
            .vertex_attribute_descriptions(&va);
        let assembly =
            vk::PipelineInputAssemblyStateCreateInfo::default().topology(vk::PrimitiveTopology::TRIANGLE_LIST);
        let viewport = vk::PipelineViewportStateCreateInfo::default().viewport_count(1).scissor_count(1);
        let raster = vk::PipelineRasterizationStateCreateInfo::default()
            .polygon_mode(vk::PolygonMode::FILL)
            .cull_mode(desc.cull)
            .front_face(vk::FrontFace::COUNTER_CLOCKWISE)
            .line_width(1.0);
        let raster = match desc.depth_bias {
            Some((constant, slope)) => {
                raster.depth_bias_enable(true).depth_bias_constant_factor(constant).depth_bias_slope_factor(slope)
            }
            None => raster,
        };
        let multisample = vk::PipelineMultisampleStateCreateInfo::default()
            .rasterization_samples(vk::SampleCountFlags::from_raw(desc.samples));
        let mut depth = vk::PipelineDepthStencilStateCreateInfo::default()
            .depth_test_enable(desc.depth.test)
            .depth_write_enable(desc.depth.write)
            .depth_compare_op(desc.depth.compare);
        if let Some(st) = desc.stencil {
            depth = depth.stencil_test_enable(true).front(st.front).back(st.back);
        }
        // Accumulation adds colour and keeps the alpha already there; MIN
        // and MAX ignore the factors.
        let one = (vk::BlendFactor::ONE, vk::BlendFactor::ONE);
        let (add, max, min) = (vk::BlendOp::ADD, vk::BlendOp::MAX, vk::BlendOp::MIN);
        let (((src, dst), color_op), ((src_alpha, dst_alpha), alpha_op)) = match desc.blend {
            Blend::Off | Blend::Alpha => {
                let over = (vk::BlendFactor::SRC_ALPHA, vk::BlendFactor::ONE_MINUS_SRC_ALPHA);
                ((over, add), (over, add))
            }
            Blend::Add => ((one, add), ((vk::BlendFactor::ZERO, vk::BlendFactor::ONE), add)),
            Blend::SumAndMax => ((one, add), (one, max)),
            Blend::Min => ((one, min), (one, min)),
        };
        let attachments: Vec<_> = desc
            .color_formats
            .iter()
            .map(|_| {
                vk::PipelineColorBlendAttachmentState::default()
                    .color_write_mask(vk::ColorComponentFlags::RGBA)
                    .blend_enable(desc.blend != Blend::Off)
                    .src_color_blend_factor(src)
                    .dst_color_blend_factor(dst)
                    .color_blend_op(color_op)
                    .src_alpha_blend_factor(src_alpha)
                    .dst_alpha_blend_factor(dst_alpha)
                    .alpha_blend_op(alpha_op)
            })
            .collect();
        let blend = vk::PipelineColorBlendStateCreateInfo::default().attachments(&attachments);
        let dynamic_states = [vk::DynamicState::VIEWPORT, vk::DynamicState::SCISSOR];
        let dynamic = vk::PipelineDynamicStateCreateInfo::default().dynamic_states(&dynamic_states);
        let depth_format = desc.depth_format.unwrap_or(vk::Format::UNDEFINED);
        let has_stencil = super::memory::aspect_of(depth_format).contains(vk::ImageAspectFlags::STENCIL);
        let mut rendering = vk::PipelineRenderingCreateInfo::default()
            .color_attachment_formats(desc.color_formats)
            .depth_attachment_format(depth_format)
            .stencil_attachment_format(if has_stencil { depth_format } else { vk::Format::UNDEFINED });
        let info = vk::GraphicsPipelineCreateInfo::default()
            .stages(&stages)
            .vertex_input_state(&vertex_input)
            .input_assembly_state(&assembly)
            .viewport_state(&viewport)
            .rasterization_state(&raster)
            .multisample_state(&multisample)
            .depth_stencil_state(&depth)
            .color_blend_state(&blend)
            .dynamic_state(&dynamic)
            .layout(layout.raw)
            .push_next(&mut rendering);
        let raw = unsafe { ctx.device.create_graphics_pipelines(ctx.pipeline_cache(), &[info], None) }
            .map_err(|(_, e)| Error::vk("vkCreateGraphicsPipelines")(e))?[0];
        ctx.created(raw, name);
        Ok(Pipeline { ctx: ctx.clone(), raw, layout, bind_point: vk::PipelineBindPoint::GRAPHICS, workgroup: [1; 3] })
    }

    /// A compute pipeline.
    pub fn compute(ctx: &Arc<Context>, name: &str, shader: &Shader) -> Result<Pipeline, Error> {
        Self::compute_with(ctx, name, shader, vk::PipelineShaderStageCreateFlags::empty())
    }

    /// A compute pipeline whose workgroups come in full subgroups
    /// (`REQUIRE_FULL_SUBGROUPS`, without varying sizes: its workgroup's
    /// width a multiple of the device's subgroup size), for shaders that
    /// take a subgroup's lanes as the rows of a block or the lanes of a
    /// row.
    pub fn compute_full_subgroups(ctx: &Arc<Context>, name: &str, shader: &Shader) -> Result<Pipeline, Error> {
        Self::compute_with(ctx, name, shader, vk::PipelineShaderStageCreateFlags::REQUIRE_FULL_SUBGROUPS)
    }

    fn compute_with(
        ctx: &Arc<Context>,
        name: &str,
        shader: &Shader,
        flags: vk::PipelineShaderStageCreateFlags,
    ) -> Result<Pipeline, Error> {
        if shader.reflection.stage != Stage::Compute {
            return Err(Error::Mismatch(format!("{} is not a compute shader", shader.name)));
        }
        let layout = PipelineLayout::new(ctx, name, &[shader])?;
        let module = ShaderModule::new(ctx, shader)?;
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .flags(flags)
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(module.raw)
            .name(c"main");
        let info = vk::ComputePipelineCreateInfo::default().stage(stage).layout(layout.raw);
        let raw = unsafe { ctx.device.create_compute_pipelines(ctx.pipeline_cache(), &[info], None) }
            .map_err(|(_, e)| Error::vk("vkCreateComputePipelines")(e))?[0];
        ctx.created(raw, name);
        let workgroup = shader.reflection.workgroup_size.map(|n| n.max(1));
        Ok(Pipeline { ctx: ctx.clone(), raw, layout, bind_point: vk::PipelineBindPoint::COMPUTE, workgroup })
    }

    /// The reflected workgroup size (local size) of a compute shader.
    pub fn workgroup_size(&self) -> [u32; 3] {
        self.workgroup
    }

    /// The workgroups that cover `invocations` invocations of a compute
    /// shader, per axis.
    pub fn groups(&self, invocations: [u32; 3]) -> [u32; 3] {
        std::array::from_fn(|k| invocations[k].div_ceil(self.workgroup[k]))
    }

    pub fn bind(&self, cmd: vk::CommandBuffer) {
        unsafe { self.ctx.device.cmd_bind_pipeline(cmd, self.bind_point, self.raw) };
    }

    pub fn bind_set(&self, cmd: vk::CommandBuffer, set: u32, descriptors: &DescriptorSet) {
        unsafe {
            self.ctx.device.cmd_bind_descriptor_sets(
                cmd,
                self.bind_point,
                self.layout.raw,
                set,
                &[descriptors.raw],
                &[],
            )
        };
    }
}

impl Drop for Pipeline {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_pipeline(self.raw, None) };
    }
}

pub struct Sampler {
    ctx: Arc<Context>,
    pub raw: vk::Sampler,
}

impl Sampler {
    /// A sampler as `info` describes it.
    pub fn new(ctx: &Arc<Context>, name: &str, info: &vk::SamplerCreateInfo) -> Result<Sampler, Error> {
        let raw = unsafe { ctx.device.create_sampler(info, None) }.map_err(Error::vk("vkCreateSampler"))?;
        ctx.created(raw, name);
        Ok(Sampler { ctx: ctx.clone(), raw })
    }

    /// Nearest-neighbour, clamp to edge.
    pub fn nearest(ctx: &Arc<Context>, name: &str) -> Result<Sampler, Error> {
        Sampler::new(ctx, name, &Sampler::nearest_info())
    }

    /// What [`Sampler::nearest`] makes, to build on.
    pub fn nearest_info() -> vk::SamplerCreateInfo<'static> {
        vk::SamplerCreateInfo::default()
            .mag_filter(vk::Filter::NEAREST)
            .min_filter(vk::Filter::NEAREST)
            .address_mode_u(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_v(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .address_mode_w(vk::SamplerAddressMode::CLAMP_TO_EDGE)
            .max_lod(0.0)
    }
}

impl Drop for Sampler {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_sampler(self.raw, None) };
    }
}
