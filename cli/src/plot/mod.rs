//! Figures. Plotters draws axes, ticks, legends and log scales into our own RGB
//! buffer (its bitmap backend, without the `image` crate), with DejaVu Sans
//! rasterised by ab_glyph from the embedded `dejavu` crate, and `png` encodes the
//! buffer: pure Rust, nothing needed from the system at build or run time, and
//! far less code than a hand-written axis/legend/text renderer.

pub mod chart;
pub mod figures;
pub mod profiles;

use std::path::Path;
use std::sync::Once;

/// The font family name figures ask plotters for.
pub const FONT: &str = "sans-serif";

/// Registers the embedded font with plotters (once per process).
pub fn init_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // DejaVu Sans is a valid TrueType font: registration cannot fail.
        let _ = plotters::style::register_font(
            FONT,
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font(
            FONT,
            plotters::style::FontStyle::Bold,
            dejavu::sans::bold(),
        );
    });
}

/// Images of more pixels than this (a square box's picture from 1893 pixels wide)
/// are PNG-compressed fast instead of best: best costs about 1 µs a pixel (a
/// minute for a picture 8192 pixels wide), fast 50 times less, for files 20–30 %
/// larger.
pub const BEST_PNG_PIXELS: u64 = 1 << 22;

/// Writes an RGB buffer as an 8-bit RGB PNG (complete or not at all).
pub fn save_png(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), String> {
    let name = path.display().to_string();
    // Encoded in memory, then written atomically.
    let mut bytes = Vec::new();
    let mut enc = png::Encoder::new(&mut bytes, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(if width as u64 * height as u64 > BEST_PNG_PIXELS {
        png::Compression::Fast
    } else {
        png::Compression::Best
    });
    let mut w = enc.write_header().map_err(|e| format!("{name}: {e}"))?;
    w.write_image_data(rgb)
        .map_err(|e| format!("{name}: {e}"))?;
    w.finish().map_err(|e| format!("{name}: {e}"))?;
    crate::output::atomic::write(path, &bytes)
}
