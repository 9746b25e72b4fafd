//! Files the program writes: the core's atomic writes ([`fullcircle_core::files`]) and PNG
//! images on top of them.

pub use fullcircle_core::files::*;
use std::io;
use std::path::Path;

/// Encodes `image` as PNG in memory and writes it atomically.
pub fn write_png(path: &Path, image: &image::RgbaImage) -> io::Result<()> {
    write_atomic(path, &encode_png(image)?)
}

/// An image as PNG bytes.
pub fn encode_png(image: &image::RgbaImage) -> io::Result<Vec<u8>> {
    let mut png = Vec::new();
    image
        .write_to(&mut io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(io::Error::other)?;
    Ok(png)
}
