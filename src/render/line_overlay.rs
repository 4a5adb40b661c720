//! Line drawings over the display image: the viewer's overlay of the
//! hidden-line drawing (`software::hidden_lines`, lecture section 38) on
//! the GPU's picture. Each segment is drawn as a quad of the line's width
//! in pixels (lavapipe has no wide lines), its corners expanded on the CPU
//! and carried with the distance along the segment for the dashes of
//! hidden lines. Shaders: `shaders/overlay/lines.*`. Oracle:
//! `tests/view.rs` (the overlay on and off with zero validation messages)
//! and the test below (the quads' corners).

use crate::graph::{Access, FrameGraph, ImageHandle, Load};
use crate::render::{Error, LDR_FORMAT};
use crate::vk::bytes::of_f32;
use crate::vk::memory::Buffer;
use crate::vk::pipeline::{Blend, GraphicsDesc, Pipeline};
use crate::vk::reflect::shaders;
use crate::vk::Context;
use std::ops::Range;
use std::sync::Arc;

/// How a run of segments is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineStyle {
    /// Straight (not premultiplied) RGBA, blended over the image.
    pub color: [f32; 4],
    /// Dash period in pixels; 0 draws solid lines.
    pub dash: f32,
}

/// Corners of one segment's quad: (along, across) in half-widths.
const CORNERS: [(f32, f32); 6] = [(0.0, -1.0), (1.0, -1.0), (1.0, 1.0), (0.0, -1.0), (1.0, 1.0), (0.0, 1.0)];

/// The vertices of `segments` ([x0, y0, x1, y1] in pixels of a frame of
/// `extent`, y down) drawn `width` pixels wide: six a segment, each its
/// normalized device position and its distance along the segment. The
/// quad extends half a width past both ends, so polylines join.
pub fn quads(segments: &[[f32; 4]], extent: (u32, u32), width: f32) -> Vec<[f32; 3]> {
    let size = glam::Vec2::new(extent.0 as f32, extent.1 as f32);
    let half = 0.5 * width;
    let mut out = Vec::with_capacity(6 * segments.len());
    for s in segments {
        let (a, b) = (glam::Vec2::new(s[0], s[1]), glam::Vec2::new(s[2], s[3]));
        let length = (b - a).length();
        let t = if length > 0.0 { (b - a) / length } else { glam::Vec2::X };
        let n = t.perp();
        for (end, side) in CORNERS {
            let p = a.lerp(b, end) + t * (2.0 * end - 1.0) * half + n * side * half;
            let ndc = p / size * 2.0 - 1.0;
            out.push([ndc.x, ndc.y, end * length]);
        }
    }
    out
}

pub struct LineOverlay {
    pipeline: Pipeline,
}

impl LineOverlay {
    pub fn new(ctx: &Arc<Context>) -> Result<LineOverlay, Error> {
        let desc = GraphicsDesc {
            blend: Blend::Alpha,
            ..GraphicsDesc::fullscreen(&shaders::OVERLAY_LINES_VERT, &shaders::OVERLAY_LINES_FRAG, &[LDR_FORMAT])
        };
        Ok(LineOverlay { pipeline: Pipeline::graphics(ctx, "line overlay", &desc)? })
    }

    /// Declare the drawing of `vertices` (from `quads`, written by the
    /// host) over `display`: each range of vertices in its style.
    pub fn declare<'a>(
        &'a self,
        graph: &mut FrameGraph<'a>,
        display: ImageHandle,
        vertices: &'a Buffer,
        runs: Vec<(Range<u32>, LineStyle)>,
    ) {
        let stream = graph.import_buffer(vertices, Some(Access::HostWrite), None);
        graph.add_pass("line overlay", |p| {
            p.read(stream, Access::VertexRead);
            p.color(display, Load::Keep);
            p.raster(move |cmd, res| {
                self.pipeline.bind(cmd);
                unsafe { res.device().cmd_bind_vertex_buffers(cmd, 0, &[res.buffer(stream)], &[0]) };
                for (range, style) in runs {
                    let mut push = of_f32(&style.color);
                    push.extend(of_f32(&[style.dash, 0.0, 0.0, 0.0]));
                    self.pipeline.layout.push(cmd, &push);
                    unsafe { res.device().cmd_draw(cmd, range.len() as u32, 1, range.start, 0) };
                }
            });
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A horizontal segment across a 10×10 frame, 2 pixels wide: its quad
    /// runs from a pixel before to a pixel after it, a pixel to each side.
    #[test]
    fn a_segments_quad_is_its_width_wide_and_reaches_past_its_ends() {
        let v = quads(&[[2.0, 5.0, 8.0, 5.0]], (10, 10), 2.0);
        assert_eq!(v.len(), 6);
        let pixel = |c: [f32; 3]| ((c[0] + 1.0) * 5.0, (c[1] + 1.0) * 5.0, c[2]);
        let corners: Vec<_> = v.iter().map(|c| pixel(*c)).collect();
        let close =
            |a: (f32, f32, f32), b: (f32, f32, f32)| (a.0 - b.0).abs() + (a.1 - b.1).abs() + (a.2 - b.2).abs() < 1e-5;
        assert!(close(corners[0], (1.0, 4.0, 0.0)), "{:?}", corners[0]);
        assert!(close(corners[2], (9.0, 6.0, 6.0)), "{:?}", corners[2]);
        assert!(close(corners[5], (1.0, 6.0, 0.0)), "{:?}", corners[5]);
    }
}
