//! RAII buffers and images over gpu-allocator, each with a debug name;
//! staging uploads and host readback.
//!
//! An [`Image`] or [`Buffer`] either owns its allocation or is bound into a
//! [`Memory`] block that the frame graph shares between transients whose
//! lifetimes do not overlap (aliasing).

use super::commands::one_shot;
use super::{Context, Error};
use ash::vk;
use gpu_allocator::vulkan::{Allocation, AllocationCreateDesc, AllocationScheme};
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// A block of device memory that resources are bound into.
pub struct Memory {
    ctx: Arc<Context>,
    allocation: Option<Allocation>,
}

impl Memory {
    pub fn new(
        ctx: &Arc<Context>,
        name: &str,
        requirements: vk::MemoryRequirements,
        location: MemoryLocation,
        linear: bool,
    ) -> Result<Memory, Error> {
        let allocation = ctx.allocator().allocate(&AllocationCreateDesc {
            name,
            requirements,
            location,
            linear,
            allocation_scheme: AllocationScheme::GpuAllocatorManaged,
        })?;
        ctx.allocated();
        Ok(Memory { ctx: ctx.clone(), allocation: Some(allocation) })
    }

    fn allocation(&self) -> &Allocation {
        self.allocation.as_ref().expect("allocation present until drop")
    }

    /// The `VkDeviceMemory` and offset a resource binds to.
    pub fn binding(&self) -> (vk::DeviceMemory, u64) {
        let a = self.allocation();
        // SAFETY: the memory outlives every resource bound to it: the frame
        // graph drops its resources before its memory blocks.
        (unsafe { a.memory() }, a.offset())
    }
}

impl Drop for Memory {
    fn drop(&mut self) {
        if let Some(a) = self.allocation.take() {
            let _ = self.ctx.allocator().free(a);
        }
    }
}

pub struct Buffer {
    ctx: Arc<Context>,
    pub raw: vk::Buffer,
    pub size: u64,
    pub name: String,
    memory: Option<Memory>,
}

impl Buffer {
    /// A buffer with its own memory.
    pub fn new(
        ctx: &Arc<Context>,
        name: &str,
        size: u64,
        usage: vk::BufferUsageFlags,
        location: MemoryLocation,
    ) -> Result<Buffer, Error> {
        let mut buffer = Self::unbound(ctx, name, size, usage)?;
        let memory = Memory::new(ctx, name, buffer.requirements(), location, true)?;
        buffer.bind(&memory)?;
        buffer.memory = Some(memory);
        Ok(buffer)
    }

    /// A buffer without memory; bind it with [`Buffer::bind`].
    pub fn unbound(ctx: &Arc<Context>, name: &str, size: u64, usage: vk::BufferUsageFlags) -> Result<Buffer, Error> {
        let raw = unsafe { ctx.device.create_buffer(&buffer_info(size, usage), None) }
            .map_err(Error::vk("vkCreateBuffer"))?;
        ctx.created(raw, name);
        Ok(Buffer { ctx: ctx.clone(), raw, size, name: name.to_string(), memory: None })
    }

    pub fn requirements(&self) -> vk::MemoryRequirements {
        unsafe { self.ctx.device.get_buffer_memory_requirements(self.raw) }
    }

    /// What [`Buffer::unbound`] with these arguments would require, without
    /// creating it (`vkGetDeviceBufferMemoryRequirements`, Vulkan 1.3).
    pub fn requirements_of(ctx: &Context, size: u64, usage: vk::BufferUsageFlags) -> vk::MemoryRequirements {
        let info = buffer_info(size, usage);
        let query = vk::DeviceBufferMemoryRequirements::default().create_info(&info);
        let mut out = vk::MemoryRequirements2::default();
        unsafe { ctx.device.get_device_buffer_memory_requirements(&query, &mut out) };
        out.memory_requirements
    }

    pub fn bind(&self, memory: &Memory) -> Result<(), Error> {
        let (mem, offset) = memory.binding();
        unsafe { self.ctx.device.bind_buffer_memory(self.raw, mem, offset) }.map_err(Error::vk("vkBindBufferMemory"))
    }

    /// A host-visible transfer source holding `data`, for uploading `name`.
    pub fn staging(ctx: &Arc<Context>, name: &str, data: &[u8]) -> Result<Buffer, Error> {
        let mut staging = Buffer::new(
            ctx,
            &format!("{name} (staging)"),
            data.len() as u64,
            vk::BufferUsageFlags::TRANSFER_SRC,
            MemoryLocation::CpuToGpu,
        )?;
        staging.write(data)?;
        Ok(staging)
    }

    /// A device-local buffer filled from `data` through a staging buffer;
    /// one zero word when `data` is empty (a buffer must hold something).
    pub fn with_data(
        ctx: &Arc<Context>,
        name: &str,
        usage: vk::BufferUsageFlags,
        data: &[u8],
    ) -> Result<Buffer, Error> {
        let data = if data.is_empty() { &[0u8; 4][..] } else { data };
        let buffer = Buffer::new(
            ctx,
            name,
            data.len() as u64,
            usage | vk::BufferUsageFlags::TRANSFER_DST,
            MemoryLocation::GpuOnly,
        )?;
        let staging = Buffer::staging(ctx, name, data)?;
        one_shot(ctx, &format!("upload {name}"), |cmd| unsafe {
            let region = [vk::BufferCopy::default().size(data.len() as u64)];
            ctx.device.cmd_copy_buffer(cmd, staging.raw, buffer.raw, &region);
        })?;
        Ok(buffer)
    }

    fn mapped(&mut self) -> Result<&mut [u8], Error> {
        let name = self.name.clone();
        self.memory
            .as_mut()
            .and_then(|m| m.allocation.as_mut())
            .and_then(|a| a.mapped_slice_mut())
            .ok_or_else(|| Error::Mismatch(format!("buffer {name} is not host-visible")))
    }

    /// Copy bytes into a host-visible buffer.
    pub fn write(&mut self, data: &[u8]) -> Result<(), Error> {
        let size = self.size as usize;
        let dst = self.mapped()?;
        if data.len() > size {
            return Err(Error::Mismatch(format!("{} bytes do not fit a {size}-byte buffer", data.len())));
        }
        dst[..data.len()].copy_from_slice(data);
        Ok(())
    }

    /// Read a host-visible buffer. The GPU writes must have been made
    /// available to the host (the frame graph's `HostRead` final access)
    /// and their submission waited for.
    pub fn read(&mut self) -> Result<Vec<u8>, Error> {
        let size = self.size as usize;
        Ok(self.mapped()?[..size].to_vec())
    }
}

fn buffer_info(size: u64, usage: vk::BufferUsageFlags) -> vk::BufferCreateInfo<'static> {
    vk::BufferCreateInfo::default().size(size.max(4)).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE)
}

impl Drop for Buffer {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_buffer(self.raw, None) };
    }
}

/// What an image is; its usage flags come from how it is used.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct ImageDesc {
    pub width: u32,
    pub height: u32,
    pub format: vk::Format,
    /// Mip levels (1 for render targets).
    pub mip_levels: u32,
    /// A cube map: six layers (+x, −x, +y, −y, +z, −z), viewed as a cube.
    pub cube: bool,
    /// Samples per pixel (1, or a multisampled attachment's count).
    pub samples: u32,
}

impl ImageDesc {
    pub fn new(width: u32, height: u32, format: vk::Format) -> Self {
        ImageDesc { width, height, format, mip_levels: 1, cube: false, samples: 1 }
    }

    /// A cube map of `side`-texel square faces.
    pub fn cube(side: u32, format: vk::Format) -> Self {
        ImageDesc { cube: true, ..ImageDesc::new(side, side, format) }
    }

    /// Array layers: 6 for a cube, else 1.
    pub fn layers(&self) -> u32 {
        if self.cube {
            6
        } else {
            1
        }
    }

    /// Every mip level and layer of the image's `aspect`.
    pub fn full_range(&self) -> vk::ImageSubresourceRange {
        subresource_range(self.aspect()).level_count(self.mip_levels).layer_count(self.layers())
    }

    /// The full chain of mip levels down to 1×1.
    pub fn with_full_mips(self) -> Self {
        let mip_levels = 32 - self.width.max(self.height).max(1).leading_zeros();
        ImageDesc { mip_levels, ..self }
    }

    /// A multisampled attachment of `samples` samples a pixel.
    pub fn with_samples(self, samples: u32) -> Self {
        ImageDesc { samples, ..self }
    }

    pub fn extent(&self) -> vk::Extent2D {
        vk::Extent2D { width: self.width, height: self.height }
    }

    pub fn aspect(&self) -> vk::ImageAspectFlags {
        aspect_of(self.format)
    }
}

pub fn aspect_of(format: vk::Format) -> vk::ImageAspectFlags {
    match format {
        vk::Format::D16_UNORM | vk::Format::D32_SFLOAT | vk::Format::X8_D24_UNORM_PACK32 => vk::ImageAspectFlags::DEPTH,
        vk::Format::D24_UNORM_S8_UINT | vk::Format::D32_SFLOAT_S8_UINT | vk::Format::D16_UNORM_S8_UINT => {
            vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL
        }
        vk::Format::S8_UINT => vk::ImageAspectFlags::STENCIL,
        _ => vk::ImageAspectFlags::COLOR,
    }
}

pub struct Image {
    ctx: Arc<Context>,
    pub raw: vk::Image,
    /// Null when the usage allows no view (a transfer-only image).
    pub view: vk::ImageView,
    /// The view shaders sample: `view`, except for a sampled depth-stencil
    /// image, whose sampled view may hold only one aspect (its depth).
    pub sampled_view: vk::ImageView,
    pub desc: ImageDesc,
    pub usage: vk::ImageUsageFlags,
    pub name: String,
    memory: Option<Memory>,
}

impl Image {
    /// A 2D image with its own device-local memory.
    pub fn new(ctx: &Arc<Context>, name: &str, desc: &ImageDesc, usage: vk::ImageUsageFlags) -> Result<Image, Error> {
        let mut image = Self::unbound(ctx, name, desc, usage)?;
        let memory = Memory::new(ctx, name, image.requirements(), MemoryLocation::GpuOnly, false)?;
        image.bind(&memory)?;
        image.memory = Some(memory);
        Ok(image)
    }

    /// An image without memory or view; [`Image::bind`] gives it both.
    pub fn unbound(
        ctx: &Arc<Context>,
        name: &str,
        desc: &ImageDesc,
        usage: vk::ImageUsageFlags,
    ) -> Result<Image, Error> {
        let raw =
            unsafe { ctx.device.create_image(&image_info(desc, usage), None) }.map_err(Error::vk("vkCreateImage"))?;
        ctx.created(raw, name);
        Ok(Image {
            ctx: ctx.clone(),
            raw,
            view: vk::ImageView::null(),
            sampled_view: vk::ImageView::null(),
            desc: desc.clone(),
            usage,
            name: name.into(),
            memory: None,
        })
    }

    pub fn requirements(&self) -> vk::MemoryRequirements {
        unsafe { self.ctx.device.get_image_memory_requirements(self.raw) }
    }

    /// What [`Image::unbound`] with these arguments would require, without
    /// creating it (`vkGetDeviceImageMemoryRequirements`, Vulkan 1.3).
    pub fn requirements_of(ctx: &Context, desc: &ImageDesc, usage: vk::ImageUsageFlags) -> vk::MemoryRequirements {
        let info = image_info(desc, usage);
        let query = vk::DeviceImageMemoryRequirements::default().create_info(&info);
        let mut out = vk::MemoryRequirements2::default();
        unsafe { ctx.device.get_device_image_memory_requirements(&query, &mut out) };
        out.memory_requirements
    }

    /// Bind to memory and create the image's view (when its usage allows one).
    pub fn bind(&mut self, memory: &Memory) -> Result<(), Error> {
        let (mem, offset) = memory.binding();
        unsafe { self.ctx.device.bind_image_memory(self.raw, mem, offset) }.map_err(Error::vk("vkBindImageMemory"))?;
        let viewable = vk::ImageUsageFlags::SAMPLED
            | vk::ImageUsageFlags::STORAGE
            | vk::ImageUsageFlags::COLOR_ATTACHMENT
            | vk::ImageUsageFlags::DEPTH_STENCIL_ATTACHMENT
            | vk::ImageUsageFlags::INPUT_ATTACHMENT;
        if !self.usage.intersects(viewable) {
            return Ok(());
        }
        let view = |aspect: vk::ImageAspectFlags, name: String| -> Result<vk::ImageView, Error> {
            let info = vk::ImageViewCreateInfo::default()
                .image(self.raw)
                .view_type(if self.desc.cube { vk::ImageViewType::CUBE } else { vk::ImageViewType::TYPE_2D })
                .format(self.desc.format)
                .subresource_range(self.desc.full_range().aspect_mask(aspect));
            let v =
                unsafe { self.ctx.device.create_image_view(&info, None) }.map_err(Error::vk("vkCreateImageView"))?;
            self.ctx.created(v, &name);
            Ok(v)
        };
        self.view = view(self.desc.aspect(), format!("{} view", self.name))?;
        let depth_stencil = vk::ImageAspectFlags::DEPTH | vk::ImageAspectFlags::STENCIL;
        self.sampled_view = if self.desc.aspect() == depth_stencil && self.usage.contains(vk::ImageUsageFlags::SAMPLED)
        {
            view(vk::ImageAspectFlags::DEPTH, format!("{} depth view", self.name))?
        } else {
            self.view
        };
        Ok(())
    }
}

fn image_info(desc: &ImageDesc, usage: vk::ImageUsageFlags) -> vk::ImageCreateInfo<'static> {
    vk::ImageCreateInfo::default()
        .image_type(vk::ImageType::TYPE_2D)
        .format(desc.format)
        .extent(vk::Extent3D { width: desc.width, height: desc.height, depth: 1 })
        .mip_levels(desc.mip_levels)
        .array_layers(desc.layers())
        .flags(if desc.cube { vk::ImageCreateFlags::CUBE_COMPATIBLE } else { vk::ImageCreateFlags::empty() })
        .samples(vk::SampleCountFlags::from_raw(desc.samples))
        .tiling(vk::ImageTiling::OPTIMAL)
        .usage(usage)
        .sharing_mode(vk::SharingMode::EXCLUSIVE)
        .initial_layout(vk::ImageLayout::UNDEFINED)
}

pub fn subresource_range(aspect: vk::ImageAspectFlags) -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default().aspect_mask(aspect).level_count(1).layer_count(1)
}

impl Drop for Image {
    fn drop(&mut self) {
        unsafe {
            if self.sampled_view != self.view {
                self.ctx.device.destroy_image_view(self.sampled_view, None);
            }
            if self.view != vk::ImageView::null() {
                self.ctx.device.destroy_image_view(self.view, None);
            }
            self.ctx.device.destroy_image(self.raw, None);
        }
    }
}
