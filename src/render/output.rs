//! Writing frames: `.png` (display sRGB) or `.exr` (linear radiance, no
//! tonemap). Each file is written beside its destination under a temporary
//! name and renamed into place, so a failure never leaves a half-written
//! output.

use super::{Error, Frame};
use crate::files::{write_atomically, write_rgba_exr, FileError};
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

fn fail(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::Output { path: path.display().to_string(), message: e.to_string() }
}

impl From<FileError> for Error {
    fn from(e: FileError) -> Error {
        Error::Output { path: e.path, message: e.message }
    }
}

/// Write `frame` to `path` in the format its extension names.
pub fn write(frame: &Frame, path: &Path) -> Result<(), Error> {
    write_pixels((frame.width, frame.height), &frame.ldr, frame.hdr.as_deref(), path)
}

/// Write a `width` × `height` image to `path` in the format its extension
/// names: `ldr` display RGBA8, `hdr` linear RGBA32F (the GPU path's
/// readbacks, or the software path's images).
pub fn write_pixels((width, height): (u32, u32), ldr: &[u8], hdr: Option<&[f32]>, path: &Path) -> Result<(), Error> {
    let kind = OutputKind::of(path)?;
    if kind == OutputKind::Exr && hdr.is_none() {
        return Err(fail(path, "the frame was rendered without its HDR radiance"));
    }
    Ok(write_atomically(path, |tmp| match kind {
        OutputKind::Png => image::save_buffer_with_format(
            tmp,
            ldr,
            width,
            height,
            image::ExtendedColorType::Rgba8,
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string()),
        OutputKind::Exr => {
            let hdr = hdr.expect("checked above");
            let w = width as usize;
            exr::prelude::write_rgb_file(tmp, w, height as usize, |x, y| {
                let i = 4 * (y * w + x);
                (hdr[i], hdr[i + 1], hdr[i + 2])
            })
            .map_err(|e| e.to_string())
        }
    })?)
}

/// Where AOV `aov` of an image written to `out` goes: `OUT_STEM.NAME.exr`
/// beside it.
pub fn aov_path(out: &Path, aov: super::aov::Aov) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    out.with_file_name(format!("{stem}.{}.exr", aov.name()))
}

/// Write an AOV as an RGBA f32 EXR.
pub fn write_aov(image: &super::aov::AovImage, path: &Path) -> Result<(), Error> {
    let w = image.width as usize;
    Ok(write_rgba_exr(path, (image.width, image.height), |x, y| {
        let i = 4 * (y * w + x);
        [image.rgba[i], image.rgba[i + 1], image.rgba[i + 2], image.rgba[i + 3]]
    })?)
}
