//! Reading an equirectangular environment from a Radiance `.hdr` or an
//! OpenEXR `.exr` file (told apart by their first bytes, not the name),
//! every refusal an `EnvironmentError` naming the file: missing, empty,
//! neither format, truncated or corrupt, dimensions past the limits (read
//! from the header before anything is decoded or allocated), zero size, a
//! NaN, infinite or negative texel (the first one's position). Oracle:
//! tests/environments.rs over the files of tests/corpus/environments/.

use super::EquirectImage;
use image::ImageDecoder;
use std::io::Cursor;
use std::path::Path;

/// The longest side an environment image may have.
pub const MAX_SIDE: u32 = 16384;
/// The most texels an environment image may have (16384 × 8192, 1.5 GiB
/// as f32 RGB).
pub const MAX_TEXELS: u64 = 16384 * 8192;

#[derive(Debug, thiserror::Error)]
pub enum EnvironmentError {
    #[error("{path}: cannot read the environment image: {message}")]
    Read { path: String, message: String },
    #[error("{path}: the file is empty: give an equirectangular Radiance .hdr or OpenEXR .exr image")]
    Empty { path: String },
    #[error("{path}: neither a Radiance HDR (it starts with `#?`) nor an OpenEXR image: give a .hdr or .exr file")]
    NotHdr { path: String },
    #[error("{path}: cannot decode the {format} image (truncated or corrupt?): {message}")]
    Decode { path: String, format: &'static str, message: String },
    #[error(
        "{path}: the header says {width}x{height} texels, past the limit of {MAX_SIDE} a side and {MAX_TEXELS} texels: \
         give a smaller image"
    )]
    TooLarge { path: String, width: u64, height: u64 },
    #[error("{path}: the image is {width}x{height}: an environment needs at least one texel")]
    ZeroSize { path: String, width: u32, height: u32 },
    #[error(
        "{path}: texel ({x}, {y}) (column, row from the top) is {value:?}: environment radiance must be finite \
         and non-negative"
    )]
    BadTexel { path: String, x: u32, y: u32, value: [f32; 3] },
    #[error("environment `{spec}`: {message}")]
    Spec { spec: String, message: String },
}

const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

impl EquirectImage {
    /// Read and check an equirectangular HDR image (rows top to bottom).
    pub fn load(path: &Path) -> Result<EquirectImage, EnvironmentError> {
        let name = path.display().to_string();
        let bytes =
            std::fs::read(path).map_err(|e| EnvironmentError::Read { path: name.clone(), message: e.to_string() })?;
        EquirectImage::decode(&name, &bytes)
    }

    /// `load` from the file's bytes; `name` names it in errors.
    pub fn decode(name: &str, bytes: &[u8]) -> Result<EquirectImage, EnvironmentError> {
        let path = || name.to_string();
        let decode_error = |format| {
            move |e: &dyn std::fmt::Display| EnvironmentError::Decode { path: path(), format, message: e.to_string() }
        };
        let (width, height, rgb) = if bytes.is_empty() {
            return Err(EnvironmentError::Empty { path: path() });
        } else if bytes.starts_with(b"#?") {
            let error = decode_error("Radiance HDR");
            let decoder = image::codecs::hdr::HdrDecoder::new(Cursor::new(bytes)).map_err(|e| error(&e))?;
            let (w, h) = decoder.dimensions();
            check_size(name, w as u64, h as u64)?;
            let image = image::DynamicImage::from_decoder(decoder).map_err(|e| error(&e))?;
            (w, h, image.into_rgb32f().into_raw())
        } else if bytes.starts_with(&EXR_MAGIC) {
            let error = decode_error("OpenEXR");
            // The headers alone first, every layer's size checked before
            // the pixels (or the offset tables) are read.
            let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(|e| error(&e))?;
            for header in &meta.headers {
                let (data, display) = (header.layer_size, header.shared_attributes.display_window.size);
                check_size(name, data.width() as u64, data.height() as u64)?;
                check_size(name, display.width() as u64, display.height() as u64)?;
            }
            let decoder =
                image::codecs::openexr::OpenExrDecoder::with_alpha_preference(Cursor::new(bytes), Some(false))
                    .map_err(|e| error(&e))?;
            let (w, h) = decoder.dimensions();
            check_size(name, w as u64, h as u64)?;
            let image = image::DynamicImage::from_decoder(decoder).map_err(|e| error(&e))?;
            (w, h, image.into_rgb32f().into_raw())
        } else {
            return Err(EnvironmentError::NotHdr { path: path() });
        };
        let texels: Vec<[f32; 3]> = rgb.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        if let Some(i) = texels.iter().position(|t| t.iter().any(|x| !x.is_finite() || *x < 0.0)) {
            let (x, y) = (i as u32 % width, i as u32 / width);
            return Err(EnvironmentError::BadTexel { path: path(), x, y, value: texels[i] });
        }
        Ok(EquirectImage { name: name.into(), width, height, texels })
    }
}

/// Refuse a size past the limits, or with no texels.
fn check_size(name: &str, width: u64, height: u64) -> Result<(), EnvironmentError> {
    if width > MAX_SIDE as u64 || height > MAX_SIDE as u64 || width * height > MAX_TEXELS {
        return Err(EnvironmentError::TooLarge { path: name.into(), width, height });
    }
    if width == 0 || height == 0 {
        return Err(EnvironmentError::ZeroSize { path: name.into(), width: width as u32, height: height as u32 });
    }
    Ok(())
}
