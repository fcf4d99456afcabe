//! Binned configuration pictures: what drawing disks smaller than a pixel one by
//! one converges to, in memory per pixel instead of per disk, from one pass over
//! the engine's state.
//!
//! The pass deposits each disk's area (and, to colour by speed or spin, its area
//! times that value) into the four pixels nearest its centre, with cloud-in-cell
//! weights: the area is conserved, and a disk crossing a pixel edge changes the
//! picture smoothly. Each pixel then averages over a window of radius 4σ about it
//! (at least the pixel itself; pixels at the rim weighted by how much of them the
//! circle covers): the window's covered fraction φ gives the local reduced
//! density ρ* = 4φ/π (N σ²/A for disks of one size: the disk-by-disk density
//! colouring's quantity, over the same radius), and the area-weighted mean of the
//! values there the speed or spin colour. A pixel is the colour bar's colour
//! blended over white by φ, as a disk-by-disk picture composites subpixel disks by
//! their coverage: clusters read as bright, dense patches, voids as white.
//!
//! Edges as the boundary shows them: periodic axes wrap, walls bound (a window
//! counts only its pixels inside the box, as the local density counts the part of
//! its circle inside), and across a sliding Lees-Edwards edge the images are
//! shifted by the offset.

use crate::analysis::LOCAL_ALPHA;
use crate::boundary::Boundary;
use crate::picture::{self, nice_up, Bar, Image, SPIN_QUANTILE};
use crate::scene_file::Colour;
use granular::{DiskState, Simulation};

/// The disks a binned picture is drawn from, visited once each: the engine's
/// state in place, or disks given.
pub trait Disks {
    /// Calls `f` once per disk.
    fn visit(&self, f: impl FnMut(DiskState));
}

impl Disks for Simulation {
    fn visit(&self, f: impl FnMut(DiskState)) {
        self.for_each_disk(f)
    }
}

impl Disks for [DiskState] {
    fn visit(&self, mut f: impl FnMut(DiskState)) {
        for d in self {
            f(*d)
        }
    }
}

/// Per-pixel sums of one pass over the disks.
pub struct Bins {
    w: usize,
    h: usize,
    /// Pixels per unit length along x and y.
    scale: [f64; 2],
    periodic: [bool; 2],
    /// The Lees-Edwards offset in pixels.
    shift: f64,
    /// Disk area per pixel, in square pixels.
    area: Vec<f32>,
    /// Disk area times value per pixel, when there are values.
    value: Option<Vec<f32>>,
    disks: usize,
    diameters: f64,
    squares: f64,
}

/// The averages over every pixel's window.
pub struct Field {
    pub w: usize,
    pub h: usize,
    /// The covered area fraction φ.
    pub cover: Vec<f32>,
    /// The area-weighted mean value (0 where nothing is covered), when there are
    /// values.
    pub mean: Option<Vec<f32>>,
    /// Whether the window is the pixel alone (4σ is at most half a pixel).
    pub per_pixel: bool,
}

/// (i, t) with x = i + t, 0 ≤ t < 1 (floor by truncation: the baseline x86-64
/// target has no floor instruction, and this runs twice per disk).
fn split(x: f64) -> (i64, f64) {
    let mut i = x as i64;
    if i as f64 > x {
        i -= 1;
    }
    (i, x - i as f64)
}

impl Bins {
    /// Empty sums for a `w` × `h` raster of the boundary's box; `values` keeps the
    /// area-weighted sums of a per-disk value too.
    pub fn new(w: usize, h: usize, boundary: &Boundary, values: bool) -> Bins {
        let [lx, ly] = boundary.box_size;
        let scale = [w as f64 / lx, h as f64 / ly];
        Bins {
            w,
            h,
            scale,
            periodic: [boundary.periodic(0), boundary.periodic(1)],
            shift: {
                // Taken into [−w/2, w/2], a whole number of widths being no shift:
                // a column then wraps at most once.
                let s = boundary.shear_offset * scale[0];
                s - w as f64 * (s / w as f64).round()
            },
            area: vec![0.0; w * h],
            value: values.then(|| vec![0.0; w * h]),
            disks: 0,
            diameters: 0.0,
            squares: 0.0,
        }
    }

    /// The raster row of row `i` (counted down from the top, past the edges
    /// too), and the shift along x that crossing a sliding edge brings: a point
    /// past the top edge at x is the point as far past the bottom edge at
    /// x − offset (the image one box up sits the offset further along x), and a
    /// point past the bottom edge the one past the top at x + offset.
    fn row(&self, i: i64) -> (usize, f64) {
        let h = self.h as i64;
        if (0..h).contains(&i) {
            (i as usize, 0.0)
        } else if !self.periodic[1] {
            (i.clamp(0, h - 1) as usize, 0.0)
        } else if i < 0 {
            ((i + h) as usize, -self.shift)
        } else {
            ((i - h) as usize, self.shift)
        }
    }

    /// The raster column of column `i`, at most a width past either edge.
    fn column(&self, i: i64) -> usize {
        let w = self.w as i64;
        if !self.periodic[0] {
            i.clamp(0, w - 1) as usize
        } else if i < 0 {
            (i + w) as usize
        } else if i >= w {
            (i - w) as usize
        } else {
            i as usize
        }
    }

    /// Deposits one disk: its area, and its area times `value`.
    pub fn add(&mut self, p: [f64; 2], diameter: f64, value: f64) {
        self.disks += 1;
        self.diameters += diameter;
        self.squares += value * value;
        let r = 0.5 * diameter * self.scale[0];
        let a = std::f64::consts::PI * r * r;
        // Pixel-centre coordinates, rows counted down from the top as in the raster.
        let u = p[0] * self.scale[0] - 0.5;
        let q = self.h as f64 - p[1] * self.scale[1] - 0.5;
        let (q0, tq) = split(q);
        for (i, wy) in [(q0, 1.0 - tq), (q0 + 1, tq)] {
            let (row, du) = self.row(i);
            let (c0, tx) = split(u + du);
            for (j, wx) in [(c0, 1.0 - tx), (c0 + 1, tx)] {
                let k = row * self.w + self.column(j);
                let wgt = a * wy * wx;
                self.area[k] += wgt as f32;
                if let Some(v) = self.value.as_mut() {
                    v[k] += (wgt * value) as f32;
                }
            }
        }
    }

    /// The disks' mean diameter.
    pub fn mean_diameter(&self) -> f64 {
        self.diameters / self.disks.max(1) as f64
    }

    /// The root mean square of the values deposited.
    pub fn rms(&self) -> f64 {
        (self.squares / self.disks.max(1) as f64).sqrt()
    }

    /// The window about a pixel, `radius` pixels wide: each pixel weighted by how
    /// much of it the circle covers, clamp(radius + ½ − distance, 0, 1), the rim
    /// the disks are drawn with (a sharp edge would alias against a lattice, and
    /// against the crystals in clusters), and narrower than the raster so that it
    /// never wraps onto itself.
    fn window(&self, radius: f64) -> Vec<WindowRow> {
        let reach = radius.max(0.0) + 0.5;
        let rows = ((reach.ceil() as i64) - 1).min((self.h as i64 - 1) / 2);
        let widest = (self.w as i64 - 1) / 2;
        (-rows..=rows)
            .map(|dy| {
                let weight = |dx: i64| (reach - ((dx * dx + dy * dy) as f64).sqrt()).min(1.0);
                let half = (0..=widest)
                    .take_while(|&dx| weight(dx) > 0.0)
                    .last()
                    .unwrap_or(0);
                let inner = (0..=half).take_while(|&dx| weight(dx) >= 1.0).last();
                // A long run of full weights is summed by prefix sums.
                let run = match inner {
                    Some(i) if 2 * i + 1 > LONG_RUN => i,
                    _ => -1,
                };
                WindowRow {
                    dy,
                    run,
                    terms: (-half..=half)
                        .filter(|dx| dx.abs() > run)
                        .map(|dx| (dx, weight(dx) as f32))
                        .collect(),
                }
            })
            .collect()
    }

    /// Every pixel's window averages, the window of `radius` pixels; the values
    /// are divided by `unit`.
    pub fn smooth(&self, radius: f64, unit: f64) -> Field {
        let (w, h) = (self.w, self.h);
        let rows = self.window(radius);
        let runs = rows.iter().any(|r| r.run >= 0);
        let mut cover = vec![0f32; w * h];
        let mut mean = self.value.as_ref().map(|_| vec![0f32; w * h]);
        // A source row three times over (x from −w to 2w: its periodic copies, or
        // zeros beyond walls), so that every pixel's window is a contiguous slice;
        // `inside` marks the pixels in the box, to weigh the windows at walls.
        let extend = |row: &[f32], ext: &mut [f32]| {
            ext[w..2 * w].copy_from_slice(row);
            if self.periodic[0] {
                ext[..w].copy_from_slice(row);
                ext[2 * w..].copy_from_slice(row);
            }
        };
        let (mut ea, mut ev) = (vec![0f32; 3 * w], vec![0f32; 3 * w]);
        let mut inside = vec![0f32; 3 * w];
        extend(&vec![1.0; w], &mut inside);
        let (mut pa, mut pv, mut pi) = (
            vec![0f64; 3 * w + 1],
            vec![0f64; 3 * w + 1],
            vec![0f64; 3 * w + 1],
        );
        if runs {
            prefix(&inside, &mut pi);
        }
        let (mut sa, mut sv, mut sw) = (vec![0f64; w], vec![0f64; w], vec![0f64; w]);
        for y in 0..h {
            sa.fill(0.0);
            sv.fill(0.0);
            sw.fill(0.0);
            for wr in &rows {
                let i = y as i64 + wr.dy;
                if !self.periodic[1] && !(0..h as i64).contains(&i) {
                    continue;
                }
                let (row, du) = self.row(i);
                // The shift as whole pixels, taken into [−w/2, w/2): every window
                // then lies within the extended row.
                let half = (w / 2) as i64;
                let shift = (du.round() as i64 + half).rem_euclid(w as i64) - half;
                let base = w as i64 + shift;
                extend(&self.area[row * w..(row + 1) * w], &mut ea);
                if let Some(v) = &self.value {
                    extend(&v[row * w..(row + 1) * w], &mut ev);
                }
                for &(dx, weight) in &wr.terms {
                    let o = (base + dx) as usize;
                    add(&mut sa, &ea[o..o + w], weight);
                    add(&mut sw, &inside[o..o + w], weight);
                    if self.value.is_some() {
                        add(&mut sv, &ev[o..o + w], weight);
                    }
                }
                if wr.run >= 0 {
                    let (lo, hi) = ((base - wr.run) as usize, (base + wr.run + 1) as usize);
                    prefix(&ea, &mut pa);
                    span(&mut sa, &pa, lo, hi);
                    span(&mut sw, &pi, lo, hi);
                    if self.value.is_some() {
                        prefix(&ev, &mut pv);
                        span(&mut sv, &pv, lo, hi);
                    }
                }
            }
            for x in 0..w {
                let k = y * w + x;
                cover[k] = (sa[x] / sw[x]) as f32;
                if let Some(m) = mean.as_mut() {
                    m[k] = if sa[x] > 0.0 {
                        (sv[x] / sa[x] / unit) as f32
                    } else {
                        0.0
                    };
                }
            }
        }
        let pixels: usize = rows
            .iter()
            .map(|r| (2 * r.run + 1).max(0) as usize + r.terms.len())
            .sum();
        Field {
            w,
            h,
            cover,
            mean,
            per_pixel: pixels == 1,
        }
    }
}

/// Runs of full weight longer than this are summed by prefix sums, shorter ones
/// pixel by pixel (the windows `auto` bins with are at most 9 pixels across).
const LONG_RUN: i64 = 9;

/// One row of a pixel's window: a run of full-weight pixels from −run to +run
/// (none when run < 0), and the other pixels with their weights.
struct WindowRow {
    dy: i64,
    run: i64,
    terms: Vec<(i64, f32)>,
}

/// acc[x] += weight × row[x]: one term of the windows of a whole output row.
fn add(acc: &mut [f64], row: &[f32], weight: f32) {
    for (a, &r) in acc.iter_mut().zip(row) {
        *a += (weight * r) as f64;
    }
}

/// acc[x] += the sum of row[lo + x .. hi + x], from the row's prefix sums.
fn span(acc: &mut [f64], p: &[f64], lo: usize, hi: usize) {
    for (x, a) in acc.iter_mut().enumerate() {
        *a += p[hi + x] - p[lo + x];
    }
}

/// Prefix sums: p[j] is the sum of row[..j].
fn prefix(row: &[f32], p: &mut [f64]) {
    p[0] = 0.0;
    for (j, &a) in row.iter().enumerate() {
        p[j + 1] = p[j] + a as f64;
    }
}

impl Field {
    /// The RGB raster: each pixel the colour of its local density (or mean
    /// value) on `bar`, blended over white by its covered fraction.
    pub fn raster(&self, bar: &Bar) -> Vec<u8> {
        // The bar's colours at 4096 steps, looked up instead of interpolated per
        // pixel: half a step is 1/8190 of the range, under a tenth of an 8-bit
        // level of the maps.
        const STEPS: usize = 4096;
        let s = bar.scale;
        let lut: Vec<[f32; 3]> = (0..STEPS)
            .map(|k| {
                let v = s.lo + (s.hi - s.lo) * k as f64 / (STEPS - 1) as f64;
                s.colour(v).map(|c| c as f32)
            })
            .collect();
        let step = (STEPS - 1) as f64 / (s.hi - s.lo);
        let mut rgb = vec![255u8; self.w * self.h * 3];
        for (k, &phi) in self.cover.iter().enumerate() {
            let a = phi.min(1.0);
            if a <= 0.0 {
                continue;
            }
            let v = match &self.mean {
                Some(m) => m[k] as f64,
                None => density(phi),
            };
            // The saturating conversion clamps to the bar's ends.
            let c = lut[(((v - s.lo) * step + 0.5) as usize).min(STEPS - 1)];
            for ch in 0..3 {
                // In [0, 255.5): + ½ and truncation round to the nearest level.
                rgb[3 * k + ch] = (255.0 * (1.0 - a) + c[ch] * a + 0.5) as u8;
            }
        }
        rgb
    }

    /// The q-quantile of |mean value| over the covered pixels (0 for none).
    fn quantile_abs(&self, q: f64) -> f64 {
        let Some(m) = &self.mean else { return 0.0 };
        let mut a: Vec<f32> = m
            .iter()
            .zip(&self.cover)
            .filter(|(_, &c)| c > 0.0)
            .map(|(v, _)| v.abs())
            .collect();
        if a.is_empty() {
            return 0.0;
        }
        let k = ((q * a.len() as f64).ceil() as usize).clamp(1, a.len()) - 1;
        *a.select_nth_unstable_by(k, f32::total_cmp).1 as f64
    }
}

/// The reduced density ρ* = 4φ/π of disks of one size covering a fraction φ.
pub fn density(phi: f32) -> f64 {
    4.0 * phi as f64 / std::f64::consts::PI
}

/// The value a disk contributes under `colour` (none for the density): its speed
/// relative to the imposed flow, or its angular velocity.
fn value(d: &DiskState, boundary: &Boundary, colour: Colour) -> f64 {
    match colour {
        Colour::Density => 0.0,
        Colour::Speed => {
            let c = [d.velocity[0] - boundary.flow(d.position[1]), d.velocity[1]];
            (c[0] * c[0] + c[1] * c[1]).sqrt()
        }
        Colour::Spin => d.spin,
    }
}

/// The binned raster `w` × `h` of `disks`, and its colour bar: the density's from
/// 0 to close packing; the mean speed over the rms speed of all disks on the speed
/// bar; the mean angular velocity on a bar symmetric about 0 up to the 99th
/// percentile of its |value| over the covered pixels.
pub fn raster(
    disks: &(impl Disks + ?Sized),
    boundary: &Boundary,
    colour: Colour,
    w: usize,
    h: usize,
) -> (Vec<u8>, Bar) {
    let mut bins = Bins::new(w, h, boundary, colour != Colour::Density);
    disks.visit(|d| bins.add(d.position, d.diameter, value(&d, boundary, colour)));
    let radius = LOCAL_ALPHA * bins.mean_diameter() * bins.scale[0];
    let unit = match colour {
        Colour::Speed if bins.rms() > 0.0 => bins.rms(),
        _ => 1.0,
    };
    let field = bins.smooth(radius, unit);
    drop(bins);
    let bar = match (colour, field.per_pixel) {
        (Colour::Density, false) => Bar::density_labelled(&["local ρ*", "within 4σ"]),
        (Colour::Density, true) => Bar::density_labelled(&["local ρ*", "per pixel"]),
        (Colour::Speed, _) if boundary.shear_rate != 0.0 => {
            Bar::speed_labelled(&["⟨|c|⟩ / c_rms", "c = v − u(y)"])
        }
        (Colour::Speed, false) => Bar::speed_labelled(&["⟨|v|⟩ / v_rms", "within 4σ"]),
        (Colour::Speed, true) => Bar::speed_labelled(&["⟨|v|⟩ / v_rms", "per pixel"]),
        (Colour::Spin, per_pixel) => Bar::spin_scaled(
            nice_up(field.quantile_abs(SPIN_QUANTILE)),
            if per_pixel {
                &["⟨ω⟩ per pixel", "ccw > 0"]
            } else {
                &["⟨ω⟩ within 4σ", "ccw > 0"]
            },
        ),
    };
    (field.raster(&bar), bar)
}

/// Draws `disks` binned into a picture `pixels` wide, with the title, walls and
/// colour bar of the disk-by-disk pictures.
pub fn render(
    disks: &(impl Disks + ?Sized),
    boundary: &Boundary,
    colour: Colour,
    title: &str,
    pixels: u32,
) -> Result<Image, String> {
    let (w, h) = picture::raster_size(pixels, boundary.box_size);
    let (rgb, bar) = raster(disks, boundary, colour, w, h);
    picture::frame(&rgb, w, h, &bar, title, boundary)
}
