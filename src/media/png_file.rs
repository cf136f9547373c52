//! Reading and writing 8-bit RGB PNG files (frames, the animation's sources, tests).

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use super::RenderError;
use crate::output::encode_rgb_png;

/// Reads an 8-bit RGB PNG file: `(width, height, pixels)`, pixels row-major from the top.
pub fn read_png(path: &Path) -> Result<(u32, u32, Vec<u8>), RenderError> {
    let fail = |message: String| RenderError::Read {
        path: path.to_path_buf(),
        message,
    };
    let file = File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut reader = png::Decoder::new(BufReader::new(file))
        .read_info()
        .map_err(|e| fail(e.to_string()))?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| fail("image too large".into()))?;
    let mut buf = vec![0; size];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| fail(e.to_string()))?;
    if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
        return Err(fail(format!(
            "not 8-bit RGB ({:?}, {:?})",
            info.color_type, info.bit_depth
        )));
    }
    buf.truncate(info.buffer_size());
    Ok((info.width, info.height, buf))
}

/// Encodes 8-bit RGB pixels as PNG bytes.
pub fn encode_png(
    rgb: &[u8],
    width: u32,
    height: u32,
    compression: png::Compression,
) -> Result<Vec<u8>, RenderError> {
    encode_rgb_png(rgb, width, height, compression).map_err(|e| RenderError::Encode(e.to_string()))
}

/// Writes bytes to a file.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), RenderError> {
    std::fs::write(path, bytes).map_err(|source| RenderError::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes 8-bit RGB pixels as a PNG file.
pub fn write_png(
    path: &Path,
    rgb: &[u8],
    width: u32,
    height: u32,
    compression: png::Compression,
) -> Result<(), RenderError> {
    write_file(path, &encode_png(rgb, width, height, compression)?)
}
