//! Single frames as PNG files (`--frames DIR` output).

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use crate::error::RenderError;

/// The file name of frame `index` in a frames folder: `frame_00000.png`, `frame_00001.png`, ...
pub fn frame_file_name(index: u64) -> String {
    format!("frame_{index:05}.png")
}

/// Writes `rgba` (`width * height * 4` bytes, sRGB, rows top to bottom) as an 8-bit RGBA PNG
/// with fast compression. The file appears only complete: it is written under a temporary
/// name in the same folder and renamed (removed on error).
pub fn write_png(
    path: impl AsRef<Path>,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), RenderError> {
    let path = path.as_ref();
    let expected = width as usize * height as usize * 4;
    if rgba.len() != expected || width == 0 || height == 0 {
        return Err(RenderError::InvalidInput {
            what: "rgba image",
            detail: format!(
                "{} bytes for {width}x{height} RGBA; expected {expected}",
                rgba.len()
            ),
        });
    }
    let png_err = |e: png::EncodingError| match e {
        png::EncodingError::IoError(source) => RenderError::Io {
            path: PathBuf::from(path),
            source,
        },
        other => RenderError::Png {
            path: PathBuf::from(path),
            detail: other.to_string(),
        },
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let io_err = |source| RenderError::Io {
        path: PathBuf::from(path),
        source,
    };
    let result = (|| -> Result<(), RenderError> {
        // A new file (O_EXCL): a link planted at the temporary name is refused, not followed.
        let file = File::options()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(io_err)?;
        let mut buffered = BufWriter::new(file);
        let mut encoder = png::Encoder::new(&mut buffered, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut writer = encoder.write_header().map_err(png_err)?;
        writer.write_image_data(rgba).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
        // The buffer's last bytes flushed with their error seen (a full disk), not dropped.
        buffered.into_inner().map_err(|e| io_err(e.into_error()))?;
        std::fs::rename(&tmp, path).map_err(io_err)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
