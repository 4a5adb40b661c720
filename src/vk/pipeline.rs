//! Pipelines from reflection: the descriptor-set layouts, push-constant
//! range and vertex input of a pipeline are derived from the `Reflection`
//! tables `build.rs` generated for its shaders, never typed by hand.
//! Also descriptor sets (allocated and written against those layouts, with
//! a check that each write matches a reflected binding) and samplers.

use super::reflect::{Binding, DescriptorKind, Shader, Stage};
use super::{Context, Error};
use ash::vk;
use std::collections::{BTreeMap, HashMap};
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
    id: u64,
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
        let multisample =
            vk::PipelineMultisampleStateCreateInfo::default().rasterization_samples(vk::SampleCountFlags::TYPE_1);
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
        if shader.reflection.stage != Stage::Compute {
            return Err(Error::Mismatch(format!("{} is not a compute shader", shader.name)));
        }
        let layout = PipelineLayout::new(ctx, name, &[shader])?;
        let module = ShaderModule::new(ctx, shader)?;
        let stage = vk::PipelineShaderStageCreateInfo::default()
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

/// A descriptor set, with the reflected bindings its writes are checked
/// against. Made with [`DescriptorSet::new`] it owns a pool of its own (a
/// set written once, like a scene's lights); made by a [`DescriptorArena`]
/// it is valid until the arena is recycled (per-frame sets).
pub struct DescriptorSet {
    ctx: Arc<Context>,
    own_pool: Option<vk::DescriptorPool>,
    pub raw: vk::DescriptorSet,
    bindings: Vec<LayoutBinding>,
    name: String,
}

/// A resource to write into a descriptor binding.
pub enum Descriptor {
    Buffer(vk::Buffer),
    Image(vk::ImageView, vk::ImageLayout),
    Sampler(vk::Sampler),
}

fn set_layout(layout: &PipelineLayout, set: u32) -> Result<(vk::DescriptorSetLayout, Vec<LayoutBinding>), Error> {
    let bindings: Vec<LayoutBinding> = layout.bindings.values().filter(|b| b.binding.set == set).copied().collect();
    let raw = *layout
        .set_layouts
        .get(set as usize)
        .ok_or_else(|| Error::Mismatch(format!("{} has no descriptor set {set}", layout.name)))?;
    Ok((raw, bindings))
}

fn allocate_from(
    ctx: &Context,
    pool: vk::DescriptorPool,
    layout: vk::DescriptorSetLayout,
) -> Result<vk::DescriptorSet, vk::Result> {
    let layouts = [layout];
    let alloc = vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts);
    unsafe { ctx.device.allocate_descriptor_sets(&alloc) }.map(|s| s[0])
}

impl DescriptorSet {
    pub fn new(ctx: &Arc<Context>, name: &str, layout: &PipelineLayout, set: u32) -> Result<DescriptorSet, Error> {
        let (set_layout, bindings) = set_layout(layout, set)?;
        let sizes: Vec<_> = bindings
            .iter()
            .map(|b| vk::DescriptorPoolSize::default().ty(b.binding.kind.vk()).descriptor_count(b.binding.count))
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes);
        let pool =
            unsafe { ctx.device.create_descriptor_pool(&info, None) }.map_err(Error::vk("vkCreateDescriptorPool"))?;
        ctx.created(pool, name);
        let raw = match allocate_from(ctx, pool, set_layout) {
            Ok(s) => s,
            Err(e) => {
                unsafe { ctx.device.destroy_descriptor_pool(pool, None) };
                return Err(Error::vk("vkAllocateDescriptorSets")(e));
            }
        };
        ctx.created(raw, name);
        Ok(DescriptorSet { ctx: ctx.clone(), own_pool: Some(pool), raw, bindings, name: name.into() })
    }

    /// Write one binding, checking it against the reflection.
    pub fn write(&self, binding: u32, what: Descriptor) -> Result<(), Error> {
        let b = self
            .bindings
            .iter()
            .find(|b| b.binding.binding == binding)
            .ok_or_else(|| Error::Mismatch(format!("{}: the shaders declare no binding {binding}", self.name)))?;
        let kind = b.binding.kind;
        let ok = matches!(
            (&what, kind),
            (Descriptor::Buffer(_), DescriptorKind::UniformBuffer | DescriptorKind::StorageBuffer)
                | (Descriptor::Image(..), DescriptorKind::SampledImage | DescriptorKind::StorageImage)
                | (Descriptor::Sampler(_), DescriptorKind::Sampler)
        );
        if !ok {
            return Err(Error::Mismatch(format!(
                "{}: binding {binding} ({}) is a {kind:?}",
                self.name, b.binding.name
            )));
        }
        let buffers;
        let images;
        let mut write =
            vk::WriteDescriptorSet::default().dst_set(self.raw).dst_binding(binding).descriptor_type(kind.vk());
        match what {
            Descriptor::Buffer(buffer) => {
                buffers = [vk::DescriptorBufferInfo::default().buffer(buffer).range(vk::WHOLE_SIZE)];
                write = write.buffer_info(&buffers);
            }
            Descriptor::Image(view, layout) => {
                images = [vk::DescriptorImageInfo::default().image_view(view).image_layout(layout)];
                write = write.image_info(&images);
            }
            Descriptor::Sampler(sampler) => {
                images = [vk::DescriptorImageInfo::default().sampler(sampler)];
                write = write.image_info(&images);
            }
        }
        unsafe { self.ctx.device.update_descriptor_sets(&[write], &[]) };
        Ok(())
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        if let Some(pool) = self.own_pool {
            unsafe { self.ctx.device.destroy_descriptor_pool(pool, None) };
        }
    }
}

/// Descriptor sets for one frame at a time. The frame that holds the arena
/// is handed sets; once the GPU has finished with that frame,
/// [`DescriptorArena::recycle`] makes them available again, so a frame
/// that asks for the same sets as the one before (same pipeline layouts,
/// same set numbers, in the same order) is handed the very same sets and
/// allocates nothing: it only rewrites them. A frame that leaves some sets
/// unused resets the pools instead (sets of a layout since destroyed go
/// with them) and the next frame allocates from the same pools again.
/// Grows by whole pools; pools are destroyed only with the arena.
pub struct DescriptorArena {
    ctx: Arc<Context>,
    pools: Vec<vk::DescriptorPool>,
    /// The sets allocated since the last reset, by (layout id, set
    /// number), in the order they were first handed out, with their names.
    sets: HashMap<(u64, u32), Vec<(vk::DescriptorSet, String)>>,
    /// Per key: how many of its sets the current frame has been handed.
    handed: HashMap<(u64, u32), usize>,
}

/// Sets and descriptors of each kind per pool.
const ARENA_POOL_SETS: u32 = 64;

impl DescriptorArena {
    pub fn new(ctx: &Arc<Context>) -> DescriptorArena {
        DescriptorArena { ctx: ctx.clone(), pools: Vec::new(), sets: HashMap::new(), handed: HashMap::new() }
    }

    fn grow(&mut self) -> Result<vk::DescriptorPool, Error> {
        let kinds = [
            DescriptorKind::UniformBuffer,
            DescriptorKind::StorageBuffer,
            DescriptorKind::SampledImage,
            DescriptorKind::StorageImage,
            DescriptorKind::Sampler,
        ];
        let sizes: Vec<_> = kinds
            .iter()
            .map(|k| vk::DescriptorPoolSize::default().ty(k.vk()).descriptor_count(4 * ARENA_POOL_SETS))
            .collect();
        let info = vk::DescriptorPoolCreateInfo::default().max_sets(ARENA_POOL_SETS).pool_sizes(&sizes);
        let pool = unsafe { self.ctx.device.create_descriptor_pool(&info, None) }
            .map_err(Error::vk("vkCreateDescriptorPool"))?;
        self.ctx.created(pool, "frame descriptor arena");
        self.pools.push(pool);
        Ok(pool)
    }

    /// A fresh set from the pools (trying each, then a new one).
    fn allocate_new(&mut self, layout: vk::DescriptorSetLayout) -> Result<vk::DescriptorSet, Error> {
        for &pool in &self.pools {
            match allocate_from(&self.ctx, pool, layout) {
                Ok(s) => return Ok(s),
                Err(vk::Result::ERROR_OUT_OF_POOL_MEMORY | vk::Result::ERROR_FRAGMENTED_POOL) => {}
                Err(e) => return Err(Error::vk("vkAllocateDescriptorSets")(e)),
            }
        }
        let pool = self.grow()?;
        allocate_from(&self.ctx, pool, layout).map_err(Error::vk("vkAllocateDescriptorSets"))
    }

    /// A set of `layout`'s set number `set`, valid until the arena is
    /// recycled: a set an earlier frame was handed at this point, or a new
    /// one.
    pub fn allocate(&mut self, name: &str, layout: &PipelineLayout, set: u32) -> Result<DescriptorSet, Error> {
        let (set_layout, bindings) = set_layout(layout, set)?;
        let key = (layout.id, set);
        let n = *self.handed.get(&key).unwrap_or(&0);
        let kept = self.sets.get(&key).map_or(0, Vec::len);
        let raw = if n < kept {
            let (raw, kept_name) = &mut self.sets.get_mut(&key).expect("counted above")[n];
            if kept_name != name {
                self.ctx.name(*raw, name);
                *kept_name = name.into();
            }
            *raw
        } else {
            let raw = self.allocate_new(set_layout)?;
            self.ctx.created(raw, name);
            self.sets.entry(key).or_default().push((raw, name.into()));
            raw
        };
        self.handed.insert(key, n + 1);
        Ok(DescriptorSet { ctx: self.ctx.clone(), own_pool: None, raw, bindings, name: name.into() })
    }

    /// Make the sets available to the next frame. The GPU must have
    /// finished with every command buffer that used them.
    pub fn recycle(&mut self) -> Result<(), Error> {
        let all_used = self.sets.iter().all(|(key, sets)| self.handed.get(key) == Some(&sets.len()));
        if !all_used {
            for &p in &self.pools {
                unsafe { self.ctx.device.reset_descriptor_pool(p, vk::DescriptorPoolResetFlags::empty()) }
                    .map_err(Error::vk("vkResetDescriptorPool"))?;
            }
            self.sets.clear();
        }
        self.handed.clear();
        Ok(())
    }
}

impl Drop for DescriptorArena {
    fn drop(&mut self) {
        for &p in &self.pools {
            unsafe { self.ctx.device.destroy_descriptor_pool(p, None) };
        }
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
