//! A drawing rasterised to PNG with the lecture's Bresenham lines
//! (section 11, `geom::bresenham`): white, the visible lines black, and
//! with `Hidden::Dashed` the hidden ones grey, drawn first, four pixels
//! on and three off. A segment is first cut to the frame (Liang–Barsky,
//! section 18: Bresenham walks every pixel of a line, and
//! a line that leaves the frame far behind a near-plane vertex could be
//! very long). Pixel (i, j) covers [i, i + 1) × [j, j + 1) of the
//! drawing's coordinates.
//!
//! Oracle: tests/hidden_lines.rs (the PNG's dark pixels along the visible
//! segments, as in the SVG's rendering).

use super::{Drawing, Error, Segment};
use crate::geom::bresenham::{line, Last};
use crate::geom::line_clip::{liang_barsky, Rect};
use crate::settings::Hidden;
use glam::{DVec2, IVec2};
use std::path::Path;

/// The part of `a`–`b` inside [0, w] × [0, h], if any: Liang–Barsky
/// (section 18, `geom::line_clip`).
fn clip_to_frame([a, b]: [DVec2; 2], (w, h): (u32, u32)) -> Option<[DVec2; 2]> {
    let frame = Rect { min: DVec2::ZERO, max: DVec2::new(w as f64, h as f64) };
    liang_barsky(a, b, &frame).map(|(a, b)| [a, b])
}

/// RGBA8 pixels of `drawing`, row 0 at the top.
pub fn rasterise(drawing: &Drawing, hidden: Hidden) -> Vec<u8> {
    let (w, h) = drawing.size();
    let mut rgba = vec![255u8; 4 * w as usize * h as usize];
    let mut draw = |s: &Segment, grey: u8, dashed: bool| {
        let Some([a, b]) = clip_to_frame(s.image, (w, h)) else { return };
        let pixel = |p: DVec2| p.floor().as_ivec2().clamp(IVec2::ZERO, IVec2::new(w as i32 - 1, h as i32 - 1));
        let mut k = 0;
        line(pixel(a), pixel(b), Last::Drawn, |p| {
            if !dashed || k % 7 < 4 {
                let i = 4 * (p.y as usize * w as usize + p.x as usize);
                rgba[i..i + 3].fill(grey);
            }
            k += 1;
        });
    };
    if hidden == Hidden::Dashed {
        drawing.segments.iter().filter(|s| !s.visible()).for_each(|s| draw(s, 144, true));
    }
    drawing.visible().for_each(|s| draw(s, 0, false));
    rgba
}

pub fn write(drawing: &Drawing, hidden: Hidden, path: &Path) -> Result<(), Error> {
    let (w, h) = drawing.size();
    let rgba = rasterise(drawing, hidden);
    Ok(crate::files::write_atomically(path, |tmp| {
        image::save_buffer_with_format(tmp, &rgba, w, h, image::ExtendedColorType::Rgba8, image::ImageFormat::Png)
            .map_err(|e| e.to_string())
    })?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_are_cut_to_the_frame() {
        let s = |a: (f64, f64), b: (f64, f64)| [DVec2::new(a.0, a.1), DVec2::new(b.0, b.1)];
        assert_eq!(clip_to_frame(s((-10.0, 5.0), (30.0, 5.0)), (20, 10)), Some(s((0.0, 5.0), (20.0, 5.0))));
        assert_eq!(clip_to_frame(s((-10.0, -5.0), (-1.0, 50.0)), (20, 10)), None);
        assert_eq!(clip_to_frame(s((2.0, 3.0), (4.0, 5.0)), (20, 10)), Some(s((2.0, 3.0), (4.0, 5.0))));
        let [a, b] = clip_to_frame(s((-1e9, -1e9), (1e9, 1e9)), (20, 10)).unwrap();
        assert!((a - DVec2::ZERO).length() < 1e-6 && (b - DVec2::new(10.0, 10.0)).length() < 1e-6);
    }
}
