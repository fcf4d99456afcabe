//! Configuration pictures (the paper's Figs. 5–6): every disk drawn to scale,
//! coloured by a per-disk value, with a title and a colour bar. The same
//! renderer makes the animation frames; binned pictures ([`crate::binned`]) get
//! the same frame around their raster.
//!
//! Disks are splatted with area-conserving antialiasing: each disk spreads
//! exactly its area π r² over the pixels it touches (weights falling off over one
//! pixel at its rim), so disks smaller than a pixel still show the true local
//! coverage — clusters read as bright, dense patches and voids as white.

use crate::boundary::Boundary;
use crate::colour::{Map, Scale};
use crate::plot::{init_fonts, FONT};
use granular::Wall;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// An RGB image.
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

/// The reduced density of hexagonal close packing, 2/√3: the most a local ρ* can
/// reach, the top of the density colour bar.
pub const CLOSE_PACKING: f64 = 1.154_700_538_379_251_5;

/// The colour bar: the value range, the label (one or two lines) and the ticks
/// with their text.
#[derive(Clone, Debug)]
pub struct Bar {
    pub scale: Scale,
    pub label: &'static [&'static str],
    pub ticks: Vec<(f64, String)>,
}

impl Bar {
    /// Local reduced density from 0 to hexagonal close packing.
    pub fn density() -> Bar {
        Bar::density_labelled(&["local ρ*", "within 4σ"])
    }

    /// The density bar under another label (binned pictures say their window).
    pub fn density_labelled(label: &'static [&'static str]) -> Bar {
        let mut ticks: Vec<(f64, String)> = [0.0, 0.25, 0.5, 0.75, 1.0]
            .iter()
            .map(|&v| (v, crate::plot::chart::tick(v)))
            .collect();
        ticks.push((CLOSE_PACKING, "2/√3".into()));
        Bar {
            scale: Scale {
                lo: 0.0,
                hi: CLOSE_PACKING,
                map: Map::Viridis,
            },
            label,
            ticks,
        }
    }

    /// Speed over the rms speed, from 0 to 2.5.
    pub fn speed() -> Bar {
        Bar::speed_labelled(&["|v| / v_rms"])
    }

    /// Peculiar speed |c| = |v − u(y)| (relative to the shear flow) over its rms.
    pub fn peculiar_speed() -> Bar {
        Bar::speed_labelled(&["|c| / c_rms", "c = v − u(y)"])
    }

    /// The speed bar under another label (binned pictures show mean speeds).
    pub fn speed_labelled(label: &'static [&'static str]) -> Bar {
        Bar {
            scale: Scale {
                lo: 0.0,
                hi: 2.5,
                map: Map::Viridis,
            },
            label,
            ticks: (0..=5)
                .map(|k| (0.5 * k as f64, crate::plot::chart::tick(0.5 * k as f64)))
                .collect(),
        }
    }
}

/// The fraction of disks whose |ω| the spin scale covers: the rest, the fastest
/// spinners, saturate instead of washing out everyone else's colours.
pub const SPIN_QUANTILE: f64 = 0.99;

impl Bar {
    /// Angular velocity on the diverging map, symmetric about 0: from −w to +w,
    /// w the 99th percentile of |ω| rounded up to two significant digits (1 when
    /// every disk is at rest).
    pub fn spin(spins: &[f64]) -> Bar {
        Bar::spin_scaled(
            nice_up(quantile_abs(spins, SPIN_QUANTILE)),
            &["ω", "ccw > 0"],
        )
    }

    /// The spin bar from −w to +w under `label`.
    pub fn spin_scaled(w: f64, label: &'static [&'static str]) -> Bar {
        Bar {
            scale: Scale {
                lo: -w,
                hi: w,
                map: Map::Diverging,
            },
            label,
            ticks: [-1.0, -0.5, 0.0, 0.5, 1.0]
                .iter()
                .map(|&f| (f * w, crate::plot::chart::tick(f * w)))
                .collect(),
        }
    }
}

/// The q-quantile of |x| (the smallest value at least a fraction q of them do
/// not exceed); 0 for none.
fn quantile_abs(x: &[f64], q: f64) -> f64 {
    let mut a: Vec<f64> = x
        .iter()
        .map(|v| v.abs())
        .filter(|v| v.is_finite())
        .collect();
    if a.is_empty() {
        return 0.0;
    }
    a.sort_by(f64::total_cmp);
    let k = ((q * a.len() as f64).ceil() as usize).clamp(1, a.len()) - 1;
    a[k]
}

/// x > 0 rounded up to two significant digits; 1 for x = 0 (or not finite).
pub fn nice_up(x: f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return 1.0;
    }
    let e = x.log10().floor() as i32 - 1;
    // Below 10, divide by an exact power of ten, so that short decimals print
    // short (0.42, not 0.42000000000000004).
    if e < 0 {
        let p = 10f64.powi(-e);
        (x * p - 1e-9).ceil() / p
    } else {
        let p = 10f64.powi(e);
        (x / p - 1e-9).ceil() * p
    }
}

/// What to draw.
pub struct Scene<'a> {
    pub positions: &'a [[f64; 2]],
    pub diameters: &'a [f64],
    pub box_size: [f64; 2],
    /// One value per disk, mapped through the bar's scale.
    pub values: &'a [f64],
    pub bar: &'a Bar,
    pub title: &'a str,
    /// Which edges are periodic, sliding or walls.
    pub boundary: &'a Boundary,
}

/// Wall colours: thermal walls red, moving walls blue, hard walls dark grey.
fn wall_colour(w: Wall) -> [u8; 3] {
    if w.is_thermal() {
        [214, 39, 40]
    } else if w.amplitude().is_some() {
        [31, 119, 180]
    } else {
        [70, 70, 70]
    }
}

/// The configuration's raster for a picture `pixels` wide: as tall as the box's
/// aspect makes it, and at least 16 pixels (validation keeps the framed picture
/// within [`MAX_SIDE`]: see [`framed_height`]).
pub fn raster_size(pixels: u32, box_size: [f64; 2]) -> (usize, usize) {
    let w = pixels as usize;
    let h = ((pixels as f64 * box_size[1] / box_size[0]).round() as usize).max(16);
    (w, h)
}

/// The most pixels a picture or animation frame has along a side: GIF's limit
/// (its sizes are 16-bit), kept for the PNG pictures too.
pub const MAX_SIDE: usize = 65_535;

/// The frame's room about a `w`-wide raster: the font size, the header above
/// (the title and a two-line colour-bar label), the margin and the colour bar's
/// width.
fn layout(w: usize) -> (f64, usize, usize, usize) {
    let font = (w as f64 / 40.0).clamp(12.0, 30.0);
    let header = (2.7 * font).round() as usize;
    let margin = (0.8 * font).round() as usize;
    let bar_w = (4.5 * font).round() as usize;
    (font, header, margin, bar_w)
}

/// The framed picture's width and height about a `w` × `h` raster.
pub fn framed_size(w: usize, h: usize) -> (usize, usize) {
    let (_, header, margin, bar_w) = layout(w);
    (margin + w + margin + bar_w + margin, header + h + margin)
}

/// The framed picture's height for a picture `pixels` wide of the box, computed
/// in floating point so that any box gives a number (to compare with
/// [`MAX_SIDE`] before anything is sized by it).
pub fn framed_height(pixels: u32, box_size: [f64; 2]) -> f64 {
    let (_, header, margin, _) = layout(pixels as usize);
    let h = (pixels as f64 * box_size[1] / box_size[0])
        .round()
        .max(16.0);
    (header + margin) as f64 + h
}

/// The disks drawn into a `w` × `h` RGB raster: coverage and colour accumulated
/// per pixel, then composited on white.
pub fn rasterise(s: &Scene, w: usize, h: usize) -> Vec<u8> {
    let mut cover = vec![0f32; w * h];
    let mut colour = vec![[0f32; 3]; w * h];
    let sx = w as f64 / s.box_size[0];
    let sy = h as f64 / s.box_size[1];
    let mut touched: Vec<(usize, f32)> = Vec::with_capacity(64);
    for (i, p) in s.positions.iter().enumerate() {
        let r = 0.5 * s.diameters[i] * sx;
        let c = s.bar.scale.colour(s.values[i]).map(|v| v as f32);
        // Pixel coordinates with y up, as in the paper's pictures.
        let cx = p[0] * sx;
        let cy = h as f64 - p[1] * sy;
        // Periodic images: the copies a disk near a periodic edge shows on the far
        // side (none across a wall); across a sliding edge the copy is shifted
        // along x by the Lees-Edwards offset.
        let reach = r + 1.0;
        let periodic = [s.boundary.periodic(0), s.boundary.periodic(1)];
        let shift = s.boundary.shear_offset * sx;
        let mut ys: Vec<(f64, f64)> = vec![(cy, cx)];
        if periodic[1] {
            // Pixel y grows downwards: the copy one box up is drawn h pixels higher.
            if cy < reach {
                ys.push((cy + h as f64, cx - shift));
            } else if cy > h as f64 - reach {
                ys.push((cy - h as f64, cx + shift));
            }
        }
        touched.clear();
        let mut total = 0f64;
        for &(y, x) in &ys {
            let x = if periodic[0] {
                x.rem_euclid(w as f64)
            } else {
                x
            };
            let mut xs: Vec<f64> = vec![x];
            if periodic[0] {
                if x < reach {
                    xs.push(x + w as f64);
                } else if x > w as f64 - reach {
                    xs.push(x - w as f64);
                }
            }
            for &x in &xs {
                let (x0, x1) = ((x - reach).floor() as i64, (x + reach).ceil() as i64);
                let (y0, y1) = ((y - reach).floor() as i64, (y + reach).ceil() as i64);
                for py in y0.max(0)..y1.min(h as i64) {
                    for px in x0.max(0)..x1.min(w as i64) {
                        let dx = px as f64 + 0.5 - x;
                        let dy = py as f64 + 0.5 - y;
                        let wgt = (r + 0.5 - (dx * dx + dy * dy).sqrt()).clamp(0.0, 1.0);
                        if wgt > 0.0 {
                            touched.push((py as usize * w + px as usize, wgt as f32));
                            total += wgt;
                        }
                    }
                }
            }
        }
        if total <= 0.0 {
            continue;
        }
        // The disk's images together carry its area once.
        let norm = (std::f64::consts::PI * r * r / total) as f32;
        for &(k, wgt) in &touched {
            let a = wgt * norm;
            cover[k] += a;
            for ch in 0..3 {
                colour[k][ch] += a * c[ch];
            }
        }
    }
    let mut rgb = vec![255u8; w * h * 3];
    for k in 0..w * h {
        let a = cover[k].min(1.0);
        if a > 0.0 {
            for ch in 0..3 {
                let c = colour[k][ch] / cover[k];
                rgb[3 * k + ch] = (255.0 * (1.0 - a) + c * a).round().clamp(0.0, 255.0) as u8;
            }
        }
    }
    rgb
}

fn blit(dst: &mut [u8], dst_w: usize, x0: usize, y0: usize, src: &[u8], w: usize, h: usize) {
    for y in 0..h {
        let d = 3 * ((y0 + y) * dst_w + x0);
        dst[d..d + 3 * w].copy_from_slice(&src[3 * y * w..3 * (y + 1) * w]);
    }
}

/// Draws the configuration `pixels` wide, with a title above and a colour bar
/// to the right.
pub fn render(s: &Scene, pixels: u32) -> Result<Image, String> {
    let (w, h) = raster_size(pixels, s.box_size);
    let disks = rasterise(s, w, h);
    frame(&disks, w, h, s.bar, s.title, s.boundary)
}

/// The picture around a configuration's `w` × `h` RGB raster: the title above,
/// bars along the walled edges and the colour bar to the right.
pub fn frame(
    raster: &[u8],
    w: usize,
    h: usize,
    bar: &Bar,
    title: &str,
    boundary: &Boundary,
) -> Result<Image, String> {
    init_fonts();
    let (font, header, margin, _) = layout(w);
    let (width, height) = framed_size(w, h);
    let mut rgb = vec![255u8; width * height * 3];
    blit(&mut rgb, width, margin, header, raster, w, h);
    // Walls: bars in the margin along the walled edges.
    let thick = (margin / 2).max(2);
    let mut fill = |x0: usize, y0: usize, x1: usize, y1: usize, c: [u8; 3]| {
        for y in y0..y1 {
            for x in x0..x1 {
                let k = 3 * (y * width + x);
                rgb[k..k + 3].copy_from_slice(&c);
            }
        }
    };
    if let Some(p) = boundary.walls.x {
        fill(
            margin - thick - 1,
            header,
            margin - 1,
            header + h,
            wall_colour(p.lower),
        );
        fill(
            margin + w + 1,
            header,
            margin + w + 1 + thick,
            header + h,
            wall_colour(p.upper),
        );
    }
    if let Some(p) = boundary.walls.y {
        fill(
            margin,
            header + h + 1,
            margin + w,
            header + h + 1 + thick,
            wall_colour(p.lower),
        );
        fill(
            margin,
            header - thick - 1,
            margin + w,
            header - 1,
            wall_colour(p.upper),
        );
    }
    // Colour bar: a vertical gradient beside the picture.
    let bar_x = margin + w + margin;
    let bar_wide = (font * 1.1).round() as usize;
    let (bar_top, bar_h) = (header, h);
    let scale = bar.scale;
    for y in 0..bar_h {
        let v = scale.hi - (scale.hi - scale.lo) * y as f64 / (bar_h - 1).max(1) as f64;
        let c = scale.colour(v);
        for x in 0..bar_wide {
            let k = 3 * ((bar_top + y) * width + bar_x + x);
            rgb[k..k + 3].copy_from_slice(&c);
        }
    }
    {
        let err = |e: DrawingAreaErrorKind<_>| format!("drawing a picture: {e:?}");
        let root =
            BitMapBackend::with_buffer(&mut rgb, (width as u32, height as u32)).into_drawing_area();
        let text = |size: f64| (FONT, size).into_font().color(&BLACK);
        root.draw(&Text::new(
            title.to_string(),
            (margin as i32, (header / 2) as i32),
            text(font).pos(Pos::new(HPos::Left, VPos::Center)),
        ))
        .map_err(err)?;
        root.draw(&Rectangle::new(
            [
                (margin as i32 - 1, header as i32 - 1),
                ((margin + w) as i32, (header + h) as i32),
            ],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
        root.draw(&Rectangle::new(
            [
                (bar_x as i32 - 1, bar_top as i32 - 1),
                ((bar_x + bar_wide) as i32, (bar_top + bar_h) as i32),
            ],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
        let small = 0.8 * font;
        for (v, label) in &bar.ticks {
            let f = (v - scale.lo) / (scale.hi - scale.lo);
            let y = bar_top as f64 + bar_h as f64 * (1.0 - f);
            let yi = y.round() as i32;
            root.draw(&PathElement::new(
                vec![
                    ((bar_x + bar_wide) as i32, yi),
                    ((bar_x + bar_wide) as i32 + 4, yi),
                ],
                BLACK.stroke_width(1),
            ))
            .map_err(err)?;
            root.draw(&Text::new(
                label.clone(),
                ((bar_x + bar_wide) as i32 + 6 + (0.25 * font) as i32, yi),
                text(small).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
        }
        // The label above the bar, its last line just above the bar's top.
        let lines = bar.label.len();
        for (k, line) in bar.label.iter().enumerate() {
            let from_bottom = (lines - 1 - k) as f64;
            let y = header as f64 - 0.6 * font - from_bottom * 1.1 * small;
            root.draw(&Text::new(
                line.to_string(),
                ((bar_x + bar_wide / 2) as i32, y.round() as i32),
                text(small).pos(Pos::new(HPos::Center, VPos::Bottom)),
            ))
            .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(Image {
        width: width as u32,
        height: height as u32,
        rgb,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The density bar reaches close packing, so a close-packed core (ρ* ≈ 1.15)
    /// and ρ* = 1 get different colours; the label is spelled out.
    #[test]
    fn the_density_bar_reaches_close_packing() {
        let bar = Bar::density();
        assert!(bar.scale.hi >= 2.0 / 3f64.sqrt() - 1e-12);
        assert!(bar.scale.hi < 1.16);
        assert_ne!(bar.scale.colour(1.0), bar.scale.colour(CLOSE_PACKING));
        assert_eq!(bar.label, ["local ρ*", "within 4σ"]);
        let top = bar.ticks.last().unwrap();
        assert_eq!((top.0, top.1.as_str()), (CLOSE_PACKING, "2/√3"));
        assert_eq!(bar.scale.map, Map::Viridis);
        // The drawn bar's top row has the colour of close packing.
        let img = render(
            &Scene {
                positions: &[[0.5, 0.5]],
                diameters: &[0.1],
                box_size: [1.0, 1.0],
                values: &[1.0],
                bar: &bar,
                title: "t",
                boundary: &Boundary {
                    box_size: [1.0, 1.0],
                    walls: granular::Walls::default(),
                    shear_rate: 0.0,
                    shear_offset: 0.0,
                },
            },
            200,
        )
        .unwrap();
        let font = (200.0f64 / 40.0).clamp(12.0, 30.0);
        let (header, margin) = ((2.7 * font).round() as usize, (0.8 * font).round() as usize);
        let x = margin + 200 + margin + 2;
        let k = 3 * (header * img.width as usize + x);
        assert_eq!(img.rgb[k..k + 3], bar.scale.colour(CLOSE_PACKING));
    }

    /// The spin bar is symmetric about 0 at a rounded 99th percentile of |ω|: one
    /// disk spinning a hundred times faster than the rest saturates instead of
    /// setting the scale, zero is the map's grey, and the sense of rotation picks
    /// the hue.
    #[test]
    fn the_spin_bar_is_symmetric_at_a_robust_maximum() {
        let mut w: Vec<f64> = (0..200).map(|k| (k as f64 - 99.5) / 99.5 * 0.42).collect();
        w.push(50.0);
        let bar = Bar::spin(&w);
        assert_eq!(bar.scale.map, Map::Diverging);
        assert_eq!(bar.scale.lo, -bar.scale.hi);
        assert_eq!(bar.scale.hi, 0.42);
        assert_eq!(bar.label, ["ω", "ccw > 0"]);
        let ticks: Vec<&str> = bar.ticks.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(ticks, ["-0.42", "-0.21", "0", "0.21", "0.42"]);
        assert_eq!(bar.scale.colour(0.0), crate::colour::diverging(0.5));
        assert_eq!(bar.scale.colour(50.0), bar.scale.colour(0.42));
        let (neg, pos) = (bar.scale.colour(-0.3), bar.scale.colour(0.3));
        assert!(neg[2] > neg[0] && pos[0] > pos[2], "{neg:?} {pos:?}");
        // At rest: a unit scale, not a division by zero.
        assert_eq!(Bar::spin(&[0.0; 4]).scale.hi, 1.0);
        assert_eq!(nice_up(0.4123), 0.42);
        assert_eq!(nice_up(387.2), 390.0);
        assert_eq!(nice_up(0.0123), 0.013);
        assert_eq!(nice_up(12.0), 12.0);
    }
}
