//! One frame of the viewer on the GPU (`mod.rs` is the window and its
//! events): the frame slots, each with its command pool, timestamps and
//! acquire semaphore; the swapchain recreated when stale or suboptimal;
//! a frame recorded into its slot once the slot's previous frame is done,
//! submitted on the timeline and presented; screenshots read back.
//!
//! Oracle: `tests/view.rs` (Xvfb, validation on, every setting cycled,
//! resizes; zero messages and a clean exit).

use super::{App, Error, ACQUIRE_WAIT_STAGE, FRAMES_IN_FLIGHT};
use crate::graph::{FrameGraph, Recording, TransientCache};
use crate::render::{self, output, present, Readbacks, Renderer};
use crate::vk::commands::{Commands, Semaphore};
use crate::vk::swapchain::{Acquired, Swapchain};
use crate::vk::timestamps::Timestamps;
use crate::vk::{Context, ImageDesc};
use ash::vk;
use std::sync::Arc;

pub(super) struct Slot {
    pub(super) commands: Commands,
    pub(super) timestamps: Option<Timestamps>,
    pub(super) acquire: Semaphore,
    /// Timeline value of this slot's last submission.
    pub(super) submitted: u64,
    /// The last frame recorded in this slot, and its recording.
    pub(super) recorded: u64,
    pub(super) recording: Option<Recording>,
}

/// Everything on the GPU; fields drop in order, the context last.
pub(super) struct Gpu {
    pub(super) slots: Vec<Slot>,
    /// Replaced swapchains with the frame they were replaced at: destroyed
    /// once frames presented from their successor have completed, as the
    /// presentation engine may still wait on their semaphores.
    pub(super) retired: Vec<(u64, Swapchain)>,
    pub(super) swapchain: Option<Swapchain>,
    /// The software path's frames and the hidden-line overlay (`cpu_frames.rs`).
    pub(super) cpu: super::cpu_frames::CpuFrames,
    pub(super) renderer: Renderer,
    pub(super) cache: TransientCache,
    pub(super) ctx: Arc<Context>,
}

impl Drop for Gpu {
    fn drop(&mut self) {
        // Frames in flight still use the slots' pools and semaphores.
        let _ = self.ctx.wait_idle();
    }
}

impl App {
    /// Render and present one frame; returns false when nothing was drawn.
    pub(super) fn draw(&mut self) -> Result<bool, Error> {
        self.switch_plan()?;
        self.hot_reload()?;
        let running = self.running.as_mut().expect("drawing after start");
        let gpu = &mut running.gpu;
        let size = running.window.inner_size();
        let fallback = vk::Extent2D { width: size.width, height: size.height };
        let extent = Swapchain::surface_extent(&gpu.ctx, fallback)?;
        if extent.width == 0 || extent.height == 0 {
            self.report.skipped_minimised += 1;
            return Ok(false);
        }
        let stale = gpu.swapchain.as_ref().is_none_or(|s| s.extent != extent);
        if self.recreate || stale {
            let old = gpu.swapchain.take();
            let Some(new) = Swapchain::new(&gpu.ctx, fallback, self.options.present_mode, old.as_ref())? else {
                gpu.swapchain = old;
                self.report.skipped_minimised += 1;
                return Ok(false);
            };
            gpu.swapchain = Some(new);
            gpu.retired.extend(old.map(|o| (self.frame, o)));
            self.recreate = false;
            self.changed_at = self.frame;
            self.report.swapchain_recreations += 1;
        }
        let frame = self.frame;
        let slot_index = (frame % FRAMES_IN_FLIGHT as u64) as usize;
        gpu.retired.retain(|(at, _)| frame < at + FRAMES_IN_FLIGHT as u64 + 1);
        let swapchain = gpu.swapchain.as_ref().expect("made above");
        let extent = swapchain.extent;

        let slot = &mut gpu.slots[slot_index];
        gpu.ctx.wait(slot.submitted)?;
        if let Some(done) = slot.recording.take() {
            // Each slot's first frames after a change fill the cache anew
            // (and settle its descriptor pools).
            let steady = slot.recorded > self.changed_at + 2 * FRAMES_IN_FLIGHT as u64;
            let t = done.timings(slot.timestamps.as_ref().expect("made when recording"))?;
            self.stats.add_timings(t, steady);
        }
        let index = match swapchain.acquire(slot.acquire.raw)? {
            Acquired::Image { index, suboptimal } => {
                self.recreate |= suboptimal;
                index
            }
            Acquired::OutOfDate => {
                self.recreate = true;
                return Ok(false);
            }
        };

        // The frame before the last is done, and this one will be
        // submitted: its copy of the instance blocks may be written and
        // drawn from (`playback.rs`).
        let pose = gpu.renderer.scene.animation.clone().map(|a| a.pose(self.playback.at(a.duration())));
        if let Some(pose) = &pose {
            gpu.renderer.set_object_transforms(pose)?;
        }
        let mut options = self.plan.frame;
        options.width = extent.width;
        options.height = extent.height;
        options.read_hdr = self.screenshot;
        gpu.renderer.scene.camera = self.controls.camera;
        if self.screenshot {
            self.changed_at = self.frame;
        }
        let camera = self.controls.camera;
        let pose = pose.as_deref();
        let software = match self.plan.software {
            Some(visibility) => {
                let frame =
                    gpu.cpu.software_frame((&gpu.renderer.scene, pose), &self.plan, &camera, &options, visibility);
                gpu.cpu.write_software(slot_index, &frame)?;
                Some(frame)
            }
            None => None,
        };
        let size = (extent.width, extent.height);
        gpu.cpu.write_overlay(slot_index, (&gpu.renderer.scene, pose), (&self.plan, &camera), size)?;
        let shots = match self.screenshot && software.is_none() {
            true => Some(gpu.renderer.readbacks(&options)?),
            false => None,
        };

        let mut graph = FrameGraph::new();
        let images = match (&software, &self.plan.stereo) {
            (Some(_), _) => None,
            (None, Some(stereo)) => Some(gpu.renderer.declare_anaglyph(&mut graph, &options, stereo)),
            (None, None) => Some(gpu.renderer.declare_frame(&mut graph, &options)),
        };
        let display = match &images {
            Some(images) => images.display,
            None => gpu.cpu.declare_software(&mut graph, slot_index, size),
        };
        gpu.cpu.declare_overlay(&mut graph, slot_index, display);
        let target = graph.import_swapchain_image(
            &format!("swapchain image {index}"),
            ImageDesc::new(extent.width, extent.height, swapchain.format),
            swapchain.images[index as usize],
            swapchain.views[index as usize],
            ACQUIRE_WAIT_STAGE,
        );
        present::declare(&mut graph, display, target);
        if let (Some((ldr, hdr)), Some(images)) = (&shots, &images) {
            render::declare_readbacks(&mut graph, images, &Readbacks { ldr, hdr: hdr.as_ref() });
        }
        let cmd = slot.commands.begin()?;
        let recording = graph.record(&gpu.ctx, &gpu.cache, cmd, &mut slot.timestamps)?;
        slot.commands.end()?;
        slot.submitted = gpu.ctx.submit_with(
            &[cmd],
            &[(slot.acquire.raw, ACQUIRE_WAIT_STAGE)],
            &[swapchain.render_finished[index as usize]],
        )?;
        slot.recording = Some(recording);
        slot.recorded = self.frame;
        self.recreate |= swapchain.present(index)?;

        let shot = |path: &std::path::Path| println!("screenshot: wrote {}", path.display());
        let path = |ext: &str| std::path::PathBuf::from(format!("umbra-view-{:05}.{ext}", self.frame));
        if let (Some((mut ldr, mut hdr)), Some(images)) = (shots, &images) {
            gpu.ctx.wait(slot.submitted)?;
            let frame = render::read_frame(&options, &mut ldr, hdr.as_mut(), Default::default(), images.counts)?;
            for ext in ["png", "exr"] {
                output::write(&frame, &path(ext))?;
                shot(&path(ext));
            }
        }
        if let (Some(frame), true) = (&software, self.screenshot) {
            for ext in ["png", "exr"] {
                output::write_pixels(size, &frame.ldr, Some(&frame.hdr()), &path(ext))?;
                shot(&path(ext));
            }
        }
        self.screenshot = false;
        Ok(true)
    }
}
