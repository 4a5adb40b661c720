//! The viewer's pictures made on the CPU: the software path's frame
//! (`--path software`, the lecture's pipeline in `software/`) shown in
//! place of the GPU's, and the hidden-line drawing (Appel's quantitative
//! invisibility, `software::hidden_lines`) drawn over whichever picture
//! is shown (key H: off, visible lines, visible and hidden dashed).
//!
//! Each frame slot has a host-visible buffer for the software path's
//! pixels and one for the overlay's vertices, written after the viewer
//! waited for the slot's last submission and replaced only when they are
//! too small (a resize). The software path renders at whatever rate the
//! CPU reaches; the drawing is made again only when the camera, the frame
//! size, the clip planes or the pose change. An animated scene's software
//! frame and drawing are made from the posed scene (its objects moved to
//! the pose), the software path's scene made again each frame.
//!
//! Oracle: tests/view.rs (the script switches to the software path, cycles
//! its visibility algorithms and the overlay, with zero validation
//! messages); the pictures themselves are tested in tests/software.rs and
//! tests/hidden_lines.rs.

use crate::graph::{FrameGraph, ImageHandle};
use crate::render::cpu_image;
use crate::render::line_overlay::{self, LineOverlay, LineStyle};
use crate::scene::{Camera, Scene};
use crate::settings::{FramePlan, RenderOptions, Visibility};
use crate::software::hidden_lines::{self, Drawing};
use crate::software::{Software, SoftwareFrame};
use crate::vk::memory::Buffer;
use crate::vk::Context;
use ash::vk;
use gpu_allocator::MemoryLocation;
use std::sync::Arc;

/// What the overlay draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Overlay {
    #[default]
    Off,
    Visible,
    /// The visible lines, and the hidden ones dashed.
    WithHidden,
}

impl Overlay {
    pub fn next(self) -> Overlay {
        match self {
            Overlay::Off => Overlay::Visible,
            Overlay::Visible => Overlay::WithHidden,
            Overlay::WithHidden => Overlay::Off,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Overlay::Off => "off",
            Overlay::Visible => "visible lines",
            Overlay::WithHidden => "visible and hidden lines",
        }
    }
}

/// The overlay's line width in pixels, and its styles.
const LINE_WIDTH: f32 = 1.5;
const VISIBLE: LineStyle = LineStyle { color: [0.05, 0.05, 0.05, 0.9], dash: 0.0 };
const HIDDEN: LineStyle = LineStyle { color: [0.35, 0.35, 0.35, 0.8], dash: 8.0 };

#[derive(Default)]
struct SlotBuffers {
    pixels: Option<Buffer>,
    vertices: Option<Buffer>,
    /// The overlay's runs of vertices written for this slot's frame, each in its style.
    runs: Vec<(std::ops::Range<u32>, LineStyle)>,
}

/// Objects moved by an animation: (object, world transform).
pub type Pose = [(usize, glam::Mat4)];

/// What a drawing shows: the view, the frame, the clip planes and the pose.
#[derive(PartialEq)]
struct MadeFor {
    camera: Camera,
    extent: (u32, u32),
    clip_planes: Vec<glam::Vec4>,
    pose: Option<Vec<(usize, glam::Mat4)>>,
}

/// The drawing for one view: what it was made for, and its quads' vertices
/// (the visible lines' first, then the hidden ones').
struct Lines {
    made_for: MadeFor,
    vertices: Vec<[f32; 3]>,
    visible: u32,
}

pub struct CpuFrames {
    ctx: Arc<Context>,
    slots: Vec<SlotBuffers>,
    overlay: LineOverlay,
    pub mode: Overlay,
    /// The software path's scene, made for the plan drawn (None: rebuild).
    software: Option<Software>,
    lines: Option<Lines>,
}

/// A host-visible buffer of at least `size` bytes in `slot`, kept while it is big enough.
fn sized<'b>(
    ctx: &Arc<Context>,
    slot: &'b mut Option<Buffer>,
    name: &str,
    size: u64,
    usage: vk::BufferUsageFlags,
) -> Result<&'b mut Buffer, crate::vk::Error> {
    if slot.as_ref().is_none_or(|b| b.size < size) {
        *slot = Some(Buffer::new(ctx, name, size.max(4), usage, MemoryLocation::CpuToGpu)?);
    }
    Ok(slot.as_mut().expect("made above"))
}

impl CpuFrames {
    pub fn new(ctx: &Arc<Context>, slots: usize) -> Result<CpuFrames, crate::render::Error> {
        Ok(CpuFrames {
            ctx: ctx.clone(),
            slots: (0..slots).map(|_| SlotBuffers::default()).collect(),
            overlay: LineOverlay::new(ctx)?,
            mode: Overlay::Off,
            software: None,
            lines: None,
        })
    }

    /// A new plan (or scene pose) was switched to: the software path's scene is made again.
    pub fn invalidate(&mut self) {
        self.software = None;
    }

    /// The software path's frame of `scene` (moved to `pose`, when it is
    /// animated) seen by `camera`, as `plan` asks.
    pub fn software_frame(
        &mut self,
        (scene, pose): (&Scene, Option<&Pose>),
        plan: &FramePlan,
        camera: &Camera,
        options: &RenderOptions,
        visibility: Visibility,
    ) -> SoftwareFrame {
        if let Some(pose) = pose {
            self.software = Some(Software::new(&posed(scene, pose), &plan.technique));
        }
        let software = self.software.get_or_insert_with(|| Software::new(scene, &plan.technique));
        software.render_from(camera, options, visibility)
    }

    /// Write `frame`'s pixels into `slot`'s buffer (after the slot's last
    /// submission completed).
    pub fn write_software(&mut self, slot: usize, frame: &SoftwareFrame) -> Result<(), crate::vk::Error> {
        let usage = vk::BufferUsageFlags::TRANSFER_SRC;
        let name = format!("software frame {slot}");
        let pixels = sized(&self.ctx, &mut self.slots[slot].pixels, &name, frame.ldr.len() as u64, usage)?;
        pixels.write(&frame.ldr)
    }

    /// The display image filled from `slot`'s software frame.
    pub fn declare_software<'a>(&'a self, graph: &mut FrameGraph<'a>, slot: usize, extent: (u32, u32)) -> ImageHandle {
        let pixels = self.slots[slot].pixels.as_ref().expect("written before it is declared");
        cpu_image::declare_upload(graph, pixels, extent)
    }

    /// Write the overlay's vertices for `scene` seen by `camera` into
    /// `slot`'s buffer, when it is on (the drawing made again only for a
    /// new view); a drawing that cannot be made is printed and the overlay
    /// turned off.
    pub fn write_overlay(
        &mut self,
        slot: usize,
        (scene, pose): (&Scene, Option<&Pose>),
        (plan, camera): (&FramePlan, &Camera),
        extent: (u32, u32),
    ) -> Result<(), crate::vk::Error> {
        self.slots[slot].runs.clear();
        if self.mode == Overlay::Off {
            return Ok(());
        }
        let made_for = MadeFor {
            camera: *camera,
            extent,
            clip_planes: plan.technique.clip_planes.clone(),
            pose: pose.map(<[_]>::to_vec),
        };
        if self.lines.as_ref().is_none_or(|l| l.made_for != made_for) {
            let mut seen = pose.map_or_else(|| scene.clone(), |pose| posed(scene, pose));
            seen.camera = *camera;
            let options = hidden_lines::Options { clip_planes: made_for.clip_planes.clone(), ..Default::default() };
            match hidden_lines::draw(&seen, extent, &options) {
                Ok(drawing) => self.lines = Some(lines_of(&drawing, made_for, extent)),
                Err(e) => {
                    println!("hidden lines: {e}; the overlay is off");
                    self.mode = Overlay::Off;
                    return Ok(());
                }
            }
        }
        let lines = self.lines.as_ref().expect("made above");
        let count = match self.mode {
            Overlay::WithHidden => lines.vertices.len() as u32,
            _ => lines.visible,
        };
        if count == 0 {
            return Ok(());
        }
        let bytes: Vec<u8> = lines.vertices[..count as usize].iter().flatten().flat_map(|f| f.to_le_bytes()).collect();
        let name = format!("line overlay vertices {slot}");
        let usage = vk::BufferUsageFlags::VERTEX_BUFFER;
        let buffers = &mut self.slots[slot];
        sized(&self.ctx, &mut buffers.vertices, &name, bytes.len() as u64, usage)?.write(&bytes)?;
        // The hidden lines first, so the visible ones are drawn over them.
        if count > lines.visible {
            buffers.runs.push((lines.visible..count, HIDDEN));
        }
        buffers.runs.push((0..lines.visible, VISIBLE));
        Ok(())
    }

    /// The overlay written into `slot`, drawn over `display`.
    pub fn declare_overlay<'a>(&'a self, graph: &mut FrameGraph<'a>, slot: usize, display: ImageHandle) {
        let buffers = &self.slots[slot];
        if let (Some(vertices), false) = (&buffers.vertices, buffers.runs.is_empty()) {
            self.overlay.declare(graph, display, vertices, buffers.runs.clone());
        }
    }
}

/// `scene` with its objects moved to `pose` (object, world transform).
fn posed(scene: &Scene, pose: &Pose) -> Scene {
    let mut out = scene.clone();
    for &(object, transform) in pose {
        out.objects[object].transform = transform;
    }
    out
}

fn lines_of(drawing: &Drawing, made_for: MadeFor, extent: (u32, u32)) -> Lines {
    let ends = |visible: bool| -> Vec<[f32; 4]> {
        (drawing.segments.iter().filter(|s| s.visible() == visible))
            .map(|s| [s.image[0].x, s.image[0].y, s.image[1].x, s.image[1].y].map(|c| c as f32))
            .collect()
    };
    let mut vertices = line_overlay::quads(&ends(true), extent, LINE_WIDTH);
    let visible = vertices.len() as u32;
    vertices.extend(line_overlay::quads(&ends(false), extent, LINE_WIDTH));
    Lines { made_for, vertices, visible }
}
