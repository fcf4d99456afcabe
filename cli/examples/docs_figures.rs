//! Copies a main-job run's figures into docs/, as the README shows them.
//!
//! ```text
//! cargo run --release                                   # writes out/paper/
//! cargo run --release -p granular-cli --example docs_figures [-- FROM [TO]]
//! ```
//! (defaults: FROM = out/paper, TO = docs). The figures are copied as they are;
//! the configuration pictures at 1, 2 and 4 million collisions are halved (2 × 2
//! pixel means) and reduced to the animation's 256 colours (128 viridis steps,
//! 96 viridis-over-white blends, 32 greys), which keeps each near 0.3 MB instead
//! of 2.5 MB. Deterministic: the same run gives the same bytes.

use granular_cli::animation::{indexed, lookup, palette};
use std::path::Path;

const FIGURES: [&str; 8] = [
    "fig1_collision_number.png",
    "fig3_neighbourhood_homogeneous.png",
    "fig4_neighbourhood_cooling.png",
    "fig7_anti_percolation.png",
    "fig8_anti_percolation_log.png",
    "fig10_collision_rate.png",
    "energy_haff.png",
    "clusters.png",
];

const PICTURES: [&str; 3] = [
    "config_ncol0001000000.png",
    "config_ncol0002000000.png",
    "config_ncol0004000000.png",
];

/// An 8-bit RGB PNG: width, height, pixels.
fn read_rgb(path: &Path) -> Result<(u32, u32, Vec<u8>), String> {
    let name = path.display();
    let file = std::fs::File::open(path).map_err(|e| format!("{name}: {e}"))?;
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .map_err(|e| format!("{name}: {e}"))?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .map_err(|e| format!("{name}: {e}"))?;
    if info.color_type != png::ColorType::Rgb || info.bit_depth != png::BitDepth::Eight {
        return Err(format!("{name}: not an 8-bit RGB PNG"));
    }
    buf.truncate(info.buffer_size());
    Ok((info.width, info.height, buf))
}

/// Half the size: each output pixel the mean of a 2 × 2 block (an odd last row or
/// column is dropped).
fn halve(w: u32, h: u32, rgb: &[u8]) -> (u32, u32, Vec<u8>) {
    let (w2, h2) = (w / 2, h / 2);
    let mut out = Vec::with_capacity((w2 * h2 * 3) as usize);
    for y in 0..h2 as usize {
        for x in 0..w2 as usize {
            for c in 0..3 {
                let at = |dx: usize, dy: usize| {
                    rgb[3 * ((2 * y + dy) * w as usize + 2 * x + dx) + c] as u32
                };
                let sum = at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1);
                out.push(((sum + 2) / 4) as u8);
            }
        }
    }
    (w2, h2, out)
}

fn write_indexed(path: &Path, w: u32, h: u32, rgb: &[u8]) -> Result<(), String> {
    let p = palette();
    let indices = indexed(&lookup(&p), rgb);
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Indexed);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_palette(p.concat());
        enc.set_compression(png::Compression::Best);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer
            .write_image_data(&indices)
            .map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
    }
    granular_cli::output::atomic::write(path, &bytes)
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let from = Path::new(args.first().map_or("out/paper", |s| s.as_str()));
    let to = Path::new(args.get(1).map_or("docs", |s| s.as_str()));
    for name in FIGURES {
        let bytes = std::fs::read(from.join(name))
            .map_err(|e| format!("{}: {e}", from.join(name).display()))?;
        granular_cli::output::atomic::write(&to.join(name), &bytes)?;
        println!("{name}: copied");
    }
    for name in PICTURES {
        let (w, h, rgb) = read_rgb(&from.join(name))?;
        let (w2, h2, half) = halve(w, h, &rgb);
        write_indexed(&to.join(name), w2, h2, &half)?;
        println!("{name}: {w}x{h} -> {w2}x{h2}, 256 colours");
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
