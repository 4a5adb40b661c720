//! Output files written atomically: each beside its destination under a
//! temporary name, then renamed into place, so a failure never leaves a
//! half-written file (frames, AOVs, lightmaps, DOT graphs). Oracle:
//! tests/cli.rs (an unwritable path leaves no file behind).

use std::path::{Path, PathBuf};

/// A file that could not be written: its path and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot write {path}: {message}")]
pub struct FileError {
    pub path: String,
    pub message: String,
}

fn temporary(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".{name}.partial"))
}

/// Write a file through `write_to` (given a temporary path beside `path`)
/// and rename it into place; on any failure the temporary file is removed,
/// so `path` is either complete or untouched.
pub fn write_atomically(path: &Path, write_to: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), FileError> {
    let tmp = temporary(path);
    let result = write_to(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string()));
    result.map_err(|message| {
        let _ = std::fs::remove_file(&tmp);
        FileError { path: path.display().to_string(), message }
    })
}

/// Write `w × h` RGBA f32 pixels, `pixel(x, y)` (row 0 at the top), as an
/// EXR, atomically.
pub fn write_rgba_exr(
    path: &Path,
    (w, h): (u32, u32),
    pixel: impl Fn(usize, usize) -> [f32; 4] + Sync,
) -> Result<(), FileError> {
    write_atomically(path, |tmp| {
        exr::prelude::write_rgba_file(tmp, w as usize, h as usize, |x, y| {
            let [r, g, b, a] = pixel(x, y);
            (r, g, b, a)
        })
        .map_err(|e| e.to_string())
    })
}
