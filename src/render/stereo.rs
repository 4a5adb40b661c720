//! Stereo output (lecture section 9): a frame rendered from each camera of
//! the scene's stereo pair (`scene/stereo.rs`), then the two written side
//! by side or as a red-cyan anaglyph (red from the left view, green and
//! blue from the right; the display values, as anaglyph glasses filter
//! them). Oracle: tests/stereo.rs (the CPU reference's two views, composed
//! the same way, as a golden image).

use super::{Error, Frame, RenderOptions, Renderer};
use crate::scene::stereo::{Stereo, StereoOutput};

/// Two images of `width` pixels a row (four channels a pixel) made one;
/// side by side doubles the width.
pub fn compose<T: Copy>(left: &[T], right: &[T], width: u32, output: StereoOutput) -> Vec<T> {
    match output {
        StereoOutput::SideBySide => {
            let row = 4 * width as usize;
            left.chunks(row).zip(right.chunks(row)).flat_map(|(l, r)| l.iter().chain(r).copied()).collect()
        }
        StereoOutput::Anaglyph => {
            left.chunks(4).zip(right.chunks(4)).flat_map(|(l, r)| [l[0], r[1], r[2], l[3]]).collect()
        }
    }
}

/// The composed frame's width.
pub fn composed_width(width: u32, output: StereoOutput) -> u32 {
    match output {
        StereoOutput::SideBySide => 2 * width,
        StereoOutput::Anaglyph => width,
    }
}

/// Render both views of `stereo` and compose them; the timings are the
/// two frames' passes, named for their eye. The scene's camera is left as
/// it was. (The plan refuses a stereo pair with the gamut's desaturation,
/// which takes one factor for a whole picture.)
pub fn render(renderer: &mut Renderer, options: &RenderOptions, stereo: &Stereo) -> Result<Frame, Error> {
    let centre = renderer.scene.camera;
    let mut frames = Vec::new();
    for eye in stereo.rig.cameras(&centre) {
        renderer.scene.camera = eye;
        let frame = renderer.render(options);
        renderer.scene.camera = centre;
        frames.push(frame?);
    }
    let [left, right]: [Frame; 2] = frames.try_into().expect("two views");
    let mut timings = left.timings.clone();
    timings.passes = (left.timings.passes.iter().map(|p| ("left", p)))
        .chain(right.timings.passes.iter().map(|p| ("right", p)))
        .map(|(eye, p)| crate::graph::PassTiming { name: format!("{eye}: {}", p.name), ..p.clone() })
        .collect();
    let hdr = match (&left.hdr, &right.hdr) {
        (Some(l), Some(r)) => Some(compose(l, r, options.width, stereo.output)),
        _ => None,
    };
    Ok(Frame {
        width: composed_width(options.width, stereo.output),
        height: options.height,
        ldr: compose(&left.ldr, &right.ldr, options.width, stereo.output),
        hdr,
        timings,
        counts: left.counts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn side_by_side_puts_rows_together_and_anaglyph_mixes_channels() {
        // Two 2x1 images.
        let left = [1u8, 2, 3, 4, 5, 6, 7, 8];
        let right = [11u8, 12, 13, 14, 15, 16, 17, 18];
        assert_eq!(
            compose(&left, &right, 2, StereoOutput::SideBySide),
            [1, 2, 3, 4, 5, 6, 7, 8, 11, 12, 13, 14, 15, 16, 17, 18]
        );
        assert_eq!(compose(&left, &right, 2, StereoOutput::Anaglyph), [1, 12, 13, 4, 5, 16, 17, 8]);
    }
}
