//! Writing frames: `.png` (display sRGB) or `.exr` (linear radiance, no
//! tonemap). Each file is written beside its destination under a temporary
//! name and renamed into place, so a failure never leaves a half-written
//! output.

use super::{Error, Frame};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OutputKind {
    Png,
    Exr,
}

impl OutputKind {
    pub fn of(path: &Path) -> Result<OutputKind, Error> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("png") => Ok(OutputKind::Png),
            Some("exr") => Ok(OutputKind::Exr),
            _ => Err(Error::Output {
                path: path.display().to_string(),
                message: "unknown output format: use a .png (display sRGB) or .exr (linear HDR) file name".into(),
            }),
        }
    }
}

fn temporary(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

fn fail(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Output { path: path.display().to_string(), message: e.to_string() }
}

/// Write `frame` to `path` in the format its extension names.
pub fn write(frame: &Frame, path: &Path) -> Result<(), Error> {
    let kind = OutputKind::of(path)?;
    let tmp = temporary(path);
    let result = match kind {
        OutputKind::Png => image::save_buffer_with_format(
            &tmp,
            &frame.ldr,
            frame.width,
            frame.height,
            image::ExtendedColorType::Rgba8,
            image::ImageFormat::Png,
        )
        .map_err(|e| fail(path, e)),
        OutputKind::Exr => {
            let hdr =
                frame.hdr.as_ref().ok_or_else(|| fail(path, "the frame was rendered without its HDR radiance"))?;
            let w = frame.width as usize;
            exr::prelude::write_rgb_file(&tmp, w, frame.height as usize, |x, y| {
                let i = 4 * (y * w + x);
                (hdr[i], hdr[i + 1], hdr[i + 2])
            })
            .map_err(|e| fail(path, e))
        }
    };
    match result {
        Ok(()) => std::fs::rename(&tmp, path).map_err(|e| fail(path, e)),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}
