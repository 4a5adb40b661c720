//! The swapchain: made for the context's window surface, FIFO by default
//! (mailbox or immediate on request, falling back to FIFO where the surface
//! lacks them), recreated by its owner on resize, out-of-date or suboptimal.
//! Images are UNORM (B8G8R8A8 or R8G8B8A8): the tonemap pass writes values
//! already sRGB-encoded, so an `_SRGB` format would encode twice.
//! One render-finished semaphore per image, so a semaphore is never reused
//! while the presentation engine may still wait on it. `vkDeviceWaitIdle`
//! does not cover presentation, so a replaced swapchain is kept (by the
//! viewer) until frames presented from its successor have completed,
//! before it and its semaphores are destroyed.

use super::{Context, Error};
use ash::vk;
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresentMode {
    Fifo,
    Mailbox,
    Immediate,
}

impl PresentMode {
    fn vk(self) -> vk::PresentModeKHR {
        match self {
            PresentMode::Fifo => vk::PresentModeKHR::FIFO,
            PresentMode::Mailbox => vk::PresentModeKHR::MAILBOX,
            PresentMode::Immediate => vk::PresentModeKHR::IMMEDIATE,
        }
    }
}

/// What acquiring an image gave.
pub enum Acquired {
    Image {
        index: u32,
        suboptimal: bool,
    },
    /// The swapchain no longer matches the surface: recreate it.
    OutOfDate,
}

pub struct Swapchain {
    ctx: Arc<Context>,
    pub raw: vk::SwapchainKHR,
    pub images: Vec<vk::Image>,
    pub views: Vec<vk::ImageView>,
    pub render_finished: Vec<vk::Semaphore>,
    pub format: vk::Format,
    pub extent: vk::Extent2D,
    pub present_mode: vk::PresentModeKHR,
}

impl Swapchain {
    /// The extent a swapchain for the surface must have: its current
    /// extent, or `fallback` (the window's size) where the surface leaves
    /// it to the swapchain; zero while minimised.
    fn extent_of(caps: &vk::SurfaceCapabilitiesKHR, fallback: vk::Extent2D) -> vk::Extent2D {
        if caps.current_extent.width != u32::MAX {
            caps.current_extent
        } else {
            vk::Extent2D {
                width: fallback.width.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: fallback.height.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        }
    }

    /// The surface's extent now (see `extent_of`).
    pub fn surface_extent(ctx: &Context, fallback: vk::Extent2D) -> Result<vk::Extent2D, Error> {
        let (loader, surface) =
            ctx.surface.as_ref().ok_or_else(|| Error::Mismatch("the context has no surface".into()))?;
        let caps = unsafe { loader.get_physical_device_surface_capabilities(ctx.physical, *surface) }
            .map_err(Error::vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))?;
        Ok(Self::extent_of(&caps, fallback))
    }

    /// A swapchain for the surface's extent at this moment (`fallback` is
    /// the window's size, for surfaces that leave it to the swapchain),
    /// replacing `old` if given; `None` while the surface has zero size.
    pub fn new(
        ctx: &Arc<Context>,
        fallback: vk::Extent2D,
        mode: PresentMode,
        old: Option<&Swapchain>,
    ) -> Result<Option<Swapchain>, Error> {
        let (loader, surface) =
            ctx.surface.as_ref().ok_or_else(|| Error::Mismatch("the context has no surface".into()))?;
        let swapchain_fn = ctx.swapchain_fn.as_ref().expect("a context with a surface has the swapchain extension");
        let caps = unsafe { loader.get_physical_device_surface_capabilities(ctx.physical, *surface) }
            .map_err(Error::vk("vkGetPhysicalDeviceSurfaceCapabilitiesKHR"))?;
        // The extent from the same query the swapchain is made against, so a
        // resize in between cannot make them disagree.
        let extent = Self::extent_of(&caps, fallback);
        if extent.width == 0 || extent.height == 0 {
            return Ok(None);
        }
        let formats = unsafe { loader.get_physical_device_surface_formats(ctx.physical, *surface) }
            .map_err(Error::vk("vkGetPhysicalDeviceSurfaceFormatsKHR"))?;
        let format = [vk::Format::B8G8R8A8_UNORM, vk::Format::R8G8B8A8_UNORM]
            .into_iter()
            .find_map(|f| formats.iter().find(|s| s.format == f && s.color_space == vk::ColorSpaceKHR::SRGB_NONLINEAR))
            .copied()
            .ok_or_else(|| {
                Error::Unsupported("the surface offers no B8G8R8A8_UNORM or R8G8B8A8_UNORM format".into())
            })?;
        let modes = unsafe { loader.get_physical_device_surface_present_modes(ctx.physical, *surface) }
            .map_err(Error::vk("vkGetPhysicalDeviceSurfacePresentModesKHR"))?;
        let present_mode = if modes.contains(&mode.vk()) { mode.vk() } else { vk::PresentModeKHR::FIFO };
        let mut count = caps.min_image_count + 1;
        if caps.max_image_count > 0 {
            count = count.min(caps.max_image_count);
        }
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(*surface)
            .min_image_count(count)
            .image_format(format.format)
            .image_color_space(format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::COLOR_ATTACHMENT)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(vk::CompositeAlphaFlagsKHR::OPAQUE)
            .present_mode(present_mode)
            .clipped(true)
            .old_swapchain(old.map_or(vk::SwapchainKHR::null(), |o| o.raw));
        let raw = unsafe { swapchain_fn.create_swapchain(&info, None) }.map_err(Error::vk("vkCreateSwapchainKHR"))?;
        ctx.created(raw, "swapchain");
        let mut swapchain = Swapchain {
            ctx: ctx.clone(),
            raw,
            images: Vec::new(),
            views: Vec::new(),
            render_finished: Vec::new(),
            format: format.format,
            extent,
            present_mode,
        };
        swapchain.images =
            unsafe { swapchain_fn.get_swapchain_images(raw) }.map_err(Error::vk("vkGetSwapchainImagesKHR"))?;
        for (i, &image) in swapchain.images.clone().iter().enumerate() {
            ctx.name(image, &format!("swapchain image {i}"));
            let view_info = vk::ImageViewCreateInfo::default()
                .image(image)
                .view_type(vk::ImageViewType::TYPE_2D)
                .format(format.format)
                .subresource_range(super::memory::subresource_range(vk::ImageAspectFlags::COLOR));
            let view =
                unsafe { ctx.device.create_image_view(&view_info, None) }.map_err(Error::vk("vkCreateImageView"))?;
            ctx.created(view, &format!("swapchain view {i}"));
            swapchain.views.push(view);
            let sem = unsafe { ctx.device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
                .map_err(Error::vk("vkCreateSemaphore"))?;
            ctx.created(sem, &format!("render finished {i}"));
            swapchain.render_finished.push(sem);
        }
        Ok(Some(swapchain))
    }

    pub fn acquire(&self, signal: vk::Semaphore) -> Result<Acquired, Error> {
        let f = self.ctx.swapchain_fn.as_ref().expect("swapchain extension");
        match unsafe { f.acquire_next_image(self.raw, u64::MAX, signal, vk::Fence::null()) } {
            Ok((index, suboptimal)) => Ok(Acquired::Image { index, suboptimal }),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(Acquired::OutOfDate),
            Err(e) => Err(Error::vk("vkAcquireNextImageKHR")(e)),
        }
    }

    /// Present image `index` after its render-finished semaphore. Returns
    /// whether the swapchain should be recreated (suboptimal or out of date).
    pub fn present(&self, index: u32) -> Result<bool, Error> {
        let f = self.ctx.swapchain_fn.as_ref().expect("swapchain extension");
        let waits = [self.render_finished[index as usize]];
        let swapchains = [self.raw];
        let indices = [index];
        let info =
            vk::PresentInfoKHR::default().wait_semaphores(&waits).swapchains(&swapchains).image_indices(&indices);
        let queue = self.ctx.queue();
        match unsafe { f.queue_present(*queue, &info) } {
            Ok(suboptimal) => Ok(suboptimal),
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => Ok(true),
            Err(e) => Err(Error::vk("vkQueuePresentKHR")(e)),
        }
    }
}

impl Drop for Swapchain {
    fn drop(&mut self) {
        unsafe {
            // Submissions that used the images and semaphores must be done.
            let _ = self.ctx.device.device_wait_idle();
            for &v in &self.views {
                self.ctx.device.destroy_image_view(v, None);
            }
            for &s in &self.render_finished {
                self.ctx.device.destroy_semaphore(s, None);
            }
            if let Some(f) = &self.ctx.swapchain_fn {
                f.destroy_swapchain(self.raw, None);
            }
        }
    }
}
