//! 8-bit RGB pixels encoded as PNG bytes: the plots' raster copies here, the frames and the
//! animation in `media` (which maps the error to its own).

/// `rgb` (row-major from the top, three bytes a pixel) as the bytes of a PNG file.
pub fn encode_rgb_png(
    rgb: &[u8],
    width: u32,
    height: u32,
    compression: png::Compression,
) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::with_capacity(rgb.len() / 3);
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(compression);
    let mut writer = encoder.write_header()?;
    writer.write_image_data(rgb)?;
    writer.finish()?;
    Ok(out)
}
