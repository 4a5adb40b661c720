//! Command pools and one-shot recording.

use super::{Context, Error};
use ash::vk;
use std::sync::Arc;

/// A command pool with one primary command buffer, reset before each use.
pub struct Commands {
    ctx: Arc<Context>,
    pool: vk::CommandPool,
    pub buffer: vk::CommandBuffer,
}

impl Commands {
    pub fn new(ctx: &Arc<Context>, name: &str) -> Result<Commands, Error> {
        let info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        let pool = unsafe { ctx.device.create_command_pool(&info, None) }.map_err(Error::vk("vkCreateCommandPool"))?;
        ctx.created(pool, name);
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        let buffer = match unsafe { ctx.device.allocate_command_buffers(&alloc) } {
            Ok(b) => b[0],
            Err(e) => {
                unsafe { ctx.device.destroy_command_pool(pool, None) };
                return Err(Error::vk("vkAllocateCommandBuffers")(e));
            }
        };
        ctx.created(buffer, name);
        Ok(Commands { ctx: ctx.clone(), pool, buffer })
    }

    pub fn begin(&self) -> Result<vk::CommandBuffer, Error> {
        unsafe {
            self.ctx
                .device
                .reset_command_pool(self.pool, vk::CommandPoolResetFlags::empty())
                .map_err(Error::vk("vkResetCommandPool"))?;
            let info = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            self.ctx.device.begin_command_buffer(self.buffer, &info).map_err(Error::vk("vkBeginCommandBuffer"))?;
        }
        Ok(self.buffer)
    }

    pub fn end(&self) -> Result<(), Error> {
        unsafe { self.ctx.device.end_command_buffer(self.buffer) }.map_err(Error::vk("vkEndCommandBuffer"))
    }

    /// End recording, submit, and wait for completion.
    pub fn submit_and_wait(&self) -> Result<(), Error> {
        self.end()?;
        let value = self.ctx.submit(&[self.buffer])?;
        self.ctx.wait(value)
    }
}

impl Drop for Commands {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_command_pool(self.pool, None) };
    }
}

/// Record `f` into a fresh command buffer, submit it and wait. Used for
/// uploads before a frame; the timeline semaphore orders it before every
/// later submission.
pub fn one_shot(ctx: &Arc<Context>, name: &str, f: impl FnOnce(vk::CommandBuffer)) -> Result<(), Error> {
    let commands = Commands::new(ctx, name)?;
    f(commands.begin()?);
    commands.submit_and_wait()
}

/// Record the copy of a whole colour image (in TRANSFER_SRC_OPTIMAL) into a
/// buffer, tightly packed, rows top to bottom.
pub fn copy_image_to_buffer(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    image: vk::Image,
    aspect: vk::ImageAspectFlags,
    extent: vk::Extent2D,
    buffer: vk::Buffer,
) {
    let region = vk::BufferImageCopy::default()
        .image_subresource(vk::ImageSubresourceLayers::default().aspect_mask(aspect).layer_count(1))
        .image_extent(vk::Extent3D { width: extent.width, height: extent.height, depth: 1 });
    unsafe { device.cmd_copy_image_to_buffer(cmd, image, vk::ImageLayout::TRANSFER_SRC_OPTIMAL, buffer, &[region]) };
}

/// A binary semaphore (swapchain acquire).
pub struct Semaphore {
    ctx: Arc<Context>,
    pub raw: vk::Semaphore,
}

impl Semaphore {
    pub fn new(ctx: &Arc<Context>, name: &str) -> Result<Semaphore, Error> {
        let raw = unsafe { ctx.device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
            .map_err(Error::vk("vkCreateSemaphore"))?;
        ctx.created(raw, name);
        Ok(Semaphore { ctx: ctx.clone(), raw })
    }
}

impl Drop for Semaphore {
    fn drop(&mut self) {
        unsafe { self.ctx.device.destroy_semaphore(self.raw, None) };
    }
}
