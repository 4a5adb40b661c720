//! A drawing as SVG: the viewBox is the frame in pixels, a white
//! background, one `<path>` per class of visible lines (silhouettes
//! thickest, then boundaries, then creases), solid and black, and with
//! `Hidden::Dashed` one per class of hidden lines under them, thin, grey
//! and dashed; a `<title>` with the scene's name. Written atomically.
//!
//! Oracle: tests/hidden_lines.rs renders the file with rsvg-convert and
//! finds dark pixels along the segments.

use super::{Class, Drawing, Error, Segment};
use crate::settings::Hidden;
use std::fmt::Write;
use std::path::Path;

/// Stroke width in pixels of a visible line of each class.
fn stroke_width(class: Class) -> f64 {
    match class {
        Class::Silhouette => 2.0,
        Class::Boundary => 1.5,
        Class::Crease => 1.0,
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// One path's `d`: a move and a line per segment.
fn path_data<'a>(segments: impl Iterator<Item = &'a Segment>) -> String {
    let mut d = String::new();
    for s in segments {
        let [a, b] = s.image;
        let _ = write!(d, "M{:.2} {:.2}L{:.2} {:.2}", a.x, a.y, b.x, b.y);
    }
    d
}

/// The SVG text of `drawing`.
pub fn to_svg(drawing: &Drawing, hidden: Hidden) -> String {
    let (w, h) = drawing.size();
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(out, r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#);
    let _ = writeln!(out, "<title>{} (hidden lines removed, umbra)</title>", escape(&drawing.title));
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let mut layers = Vec::new();
    if hidden == Hidden::Dashed {
        layers.extend(Class::ALL.map(|c| (c, false)));
    }
    layers.extend(Class::ALL.map(|c| (c, true)));
    for (class, visible) in layers {
        let d = path_data(drawing.segments.iter().filter(|s| s.class == class && s.visible() == visible));
        if d.is_empty() {
            continue;
        }
        let (name, style) = if visible {
            (class.name().to_string(), format!(r#"stroke="black" stroke-width="{}""#, stroke_width(class)))
        } else {
            (
                format!("hidden-{}", class.name()),
                r##"stroke="#909090" stroke-width="0.75" stroke-dasharray="4 3""##.into(),
            )
        };
        let _ = writeln!(out, r#"<path class="{name}" fill="none" stroke-linecap="round" {style} d="{d}"/>"#);
    }
    out.push_str("</svg>\n");
    out
}

pub fn write(drawing: &Drawing, hidden: Hidden, path: &Path) -> Result<(), Error> {
    let text = to_svg(drawing, hidden);
    Ok(crate::files::write_atomically(path, |tmp| std::fs::write(tmp, text).map_err(|e| e.to_string()))?)
}
