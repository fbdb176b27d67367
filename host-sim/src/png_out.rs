//! PNG output of every pixel format: rgb888 as RGB, rgb565 widened to 8 bits per channel by
//! bit replication (`r8 = r5 << 3 | r5 >> 2`, `g8 = g6 << 2 | g6 >> 4`), gray8 as gray.

use crate::scene::PixelFormat;
use std::io::{BufWriter, Write};
use std::path::Path;

/// 8-bit RGB of display codes in `format`'s own units.
pub fn widen(format: PixelFormat, c: [u8; 3]) -> [u8; 3] {
    match format {
        PixelFormat::Rgb565 => [
            c[0] << 3 | c[0] >> 2,
            c[1] << 2 | c[1] >> 4,
            c[2] << 3 | c[2] >> 2,
        ],
        PixelFormat::Rgb888 => c,
        PixelFormat::Gray8 => [c[0]; 3],
    }
}

/// Encodes an image of display codes as PNG bytes.
pub fn encode(width: u32, height: u32, format: PixelFormat, codes: &[[u8; 3]]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, width, height);
        let data: Vec<u8> = if format == PixelFormat::Gray8 {
            enc.set_color(png::ColorType::Grayscale);
            codes.iter().map(|c| c[0]).collect()
        } else {
            enc.set_color(png::ColorType::Rgb);
            codes.iter().flat_map(|&c| widen(format, c)).collect()
        };
        enc.set_depth(png::BitDepth::Eight);
        // Writing to a Vec cannot fail.
        let mut w = enc.write_header().expect("PNG header to memory");
        w.write_image_data(&data).expect("PNG data to memory");
    }
    out
}

/// Writes an RGB8 image (already 8-bit) as PNG.
pub fn encode_rgb8(width: u32, height: u32, rgb: &[[u8; 3]]) -> Vec<u8> {
    encode(width, height, PixelFormat::Rgb888, rgb)
}

/// Writes PNG bytes to `path` (the whole file or nothing: written to a sibling temporary
/// file first, then renamed).
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension("png.partial");
    {
        let mut f = BufWriter::new(std::fs::File::create(&tmp)?);
        f.write_all(bytes)?;
        f.flush()?;
    }
    std::fs::rename(&tmp, path)
}
