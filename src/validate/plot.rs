//! Minimal line and scatter plots written as PNG (axes, ticks, labels, legend), for the
//! validation report. Text uses the public-domain 8x8 ASCII font of the `font8x8` crate.

use font8x8::UnicodeFonts;
use std::path::Path;

pub type Rgb = [u8; 3];

/// Distinct colours for up to eight series (Okabe-Ito), then they repeat.
pub const PALETTE: [Rgb; 8] = [
    [0, 114, 178],
    [213, 94, 0],
    [0, 158, 115],
    [204, 121, 167],
    [230, 159, 0],
    [86, 180, 233],
    [120, 120, 120],
    [240, 228, 66],
];

pub const BLACK: Rgb = [0, 0, 0];

enum Item {
    Line { pts: Vec<[f64; 2]>, color: Rgb, width: i64 },
    Dots { pts: Vec<[f64; 2]>, color: Rgb, size: i64 },
    Colored { pts: Vec<([f64; 2], Rgb)>, size: i64 },
}

/// A colour bar: its label, its range and the colour map.
pub type Colorbar = (String, f64, f64, fn(f32) -> Rgb);

pub struct Plot {
    pub width: i64,
    pub height: i64,
    pub x: [f64; 2],
    pub y: [f64; 2],
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    items: Vec<Item>,
    legend: Vec<(String, Rgb)>,
    /// Same scale on both axes (the plot height follows the width).
    pub equal_aspect: bool,
    pub colorbar: Option<Colorbar>,
}

const MARGIN_L: i64 = 70;
const MARGIN_R: i64 = 20;
const MARGIN_T: i64 = 30;
const MARGIN_B: i64 = 50;

fn text(img: &mut Image, s: &str, x: i64, y: i64, c: Rgb) {
    for (k, ch) in s.chars().enumerate() {
        if let Some(g) = font8x8::BASIC_FONTS.get(ch) {
            for (row, bits) in g.iter().enumerate() {
                for col in 0..8 {
                    if bits & (1 << col) != 0 {
                        img.put(x + 8 * k as i64 + col, y + row as i64, c);
                    }
                }
            }
        }
    }
}

fn text_width(s: &str) -> i64 {
    8 * s.chars().count() as i64
}

struct Image {
    w: i64,
    h: i64,
    px: Vec<u8>,
}

impl Image {
    fn put(&mut self, x: i64, y: i64, c: Rgb) {
        if x >= 0 && x < self.w && y >= 0 && y < self.h {
            let k = ((y * self.w + x) * 3) as usize;
            self.px[k..k + 3].copy_from_slice(&c);
        }
    }
    fn rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, c: Rgb) {
        for y in y0..y1 {
            for x in x0..x1 {
                self.put(x, y, c);
            }
        }
    }
    fn line(&mut self, a: [f64; 2], b: [f64; 2], c: Rgb, width: i64) {
        let n = ((b[0] - a[0]).abs().max((b[1] - a[1]).abs()).ceil() as i64).max(1);
        for i in 0..=n {
            let s = i as f64 / n as f64;
            let (x, y) = (a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]));
            let (x, y) = (x.round() as i64 - width / 2, y.round() as i64 - width / 2);
            self.rect(x, y, x + width, y + width, c);
        }
    }
}

/// A "nice" tick step for a range (1, 2 or 5 times a power of ten), about 6 ticks.
pub fn tick_step(lo: f64, hi: f64) -> f64 {
    let raw = (hi - lo).abs().max(1e-300) / 6.0;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.decimals$}")
}

impl Plot {
    pub fn new(title: &str, xlabel: &str, ylabel: &str, x: [f64; 2], y: [f64; 2]) -> Plot {
        Plot {
            width: 900,
            height: 420,
            x,
            y,
            title: title.into(),
            xlabel: xlabel.into(),
            ylabel: ylabel.into(),
            items: vec![],
            legend: vec![],
            equal_aspect: false,
            colorbar: None,
        }
    }

    pub fn line(&mut self, label: Option<&str>, pts: Vec<[f64; 2]>, color: Rgb, width: i64) {
        if let Some(l) = label {
            self.legend.push((l.into(), color));
        }
        self.items.push(Item::Line { pts, color, width });
    }

    pub fn dots(&mut self, label: Option<&str>, pts: Vec<[f64; 2]>, color: Rgb, size: i64) {
        if let Some(l) = label {
            self.legend.push((l.into(), color));
        }
        self.items.push(Item::Dots { pts, color, size });
    }

    pub fn colored_dots(&mut self, pts: Vec<([f64; 2], Rgb)>, size: i64) {
        self.items.push(Item::Colored { pts, size });
    }

    /// Render and write the PNG.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        let pw = self.width - MARGIN_L - MARGIN_R;
        let ph = if self.equal_aspect {
            ((pw as f64) * (self.y[1] - self.y[0]) / (self.x[1] - self.x[0])).round() as i64
        } else {
            self.height - MARGIN_T - MARGIN_B
        };
        let bar = if self.colorbar.is_some() { 40 } else { 0 };
        let h = ph + MARGIN_T + MARGIN_B + bar;
        let mut img = Image { w: self.width, h, px: vec![255; (self.width * h * 3) as usize] };
        let to_px = |p: [f64; 2]| {
            [
                MARGIN_L as f64 + (p[0] - self.x[0]) / (self.x[1] - self.x[0]) * pw as f64,
                (MARGIN_T + ph) as f64 - (p[1] - self.y[0]) / (self.y[1] - self.y[0]) * ph as f64,
            ]
        };
        let inside = |q: [f64; 2]| {
            q[0] >= MARGIN_L as f64 - 1.0
                && q[0] <= (MARGIN_L + pw) as f64 + 1.0
                && q[1] >= MARGIN_T as f64 - 1.0
                && q[1] <= (MARGIN_T + ph) as f64 + 1.0
        };
        // grid and ticks
        let grey = [225, 225, 225];
        let sx = tick_step(self.x[0], self.x[1]);
        let mut v = (self.x[0] / sx).ceil() * sx;
        while v <= self.x[1] + 1e-9 * sx {
            let q = to_px([v, self.y[0]]);
            img.rect(q[0] as i64, MARGIN_T, q[0] as i64 + 1, MARGIN_T + ph, grey);
            let l = tick_label(v, sx);
            text(&mut img, &l, q[0] as i64 - text_width(&l) / 2, MARGIN_T + ph + 6, BLACK);
            v += sx;
        }
        let sy = tick_step(self.y[0], self.y[1]);
        let mut v = (self.y[0] / sy).ceil() * sy;
        while v <= self.y[1] + 1e-9 * sy {
            let q = to_px([self.x[0], v]);
            img.rect(MARGIN_L, q[1] as i64, MARGIN_L + pw, q[1] as i64 + 1, grey);
            let l = tick_label(v, sy);
            text(&mut img, &l, MARGIN_L - 6 - text_width(&l), q[1] as i64 - 4, BLACK);
            v += sy;
        }
        // data
        for it in &self.items {
            match it {
                Item::Line { pts, color, width } => {
                    for w in pts.windows(2) {
                        let (a, b) = (to_px(w[0]), to_px(w[1]));
                        if inside(a) && inside(b) {
                            img.line(a, b, *color, *width);
                        }
                    }
                }
                Item::Dots { pts, color, size } => {
                    for p in pts {
                        let q = to_px(*p);
                        if inside(q) {
                            let (x, y) = (q[0] as i64 - size / 2, q[1] as i64 - size / 2);
                            img.rect(x, y, x + size, y + size, *color);
                        }
                    }
                }
                Item::Colored { pts, size } => {
                    for (p, c) in pts {
                        let q = to_px(*p);
                        if inside(q) {
                            let (x, y) = (q[0] as i64 - size / 2, q[1] as i64 - size / 2);
                            img.rect(x, y, x + size, y + size, *c);
                        }
                    }
                }
            }
        }
        // frame, labels, legend
        img.rect(MARGIN_L, MARGIN_T, MARGIN_L + pw, MARGIN_T + 1, BLACK);
        img.rect(MARGIN_L, MARGIN_T + ph, MARGIN_L + pw + 1, MARGIN_T + ph + 1, BLACK);
        img.rect(MARGIN_L, MARGIN_T, MARGIN_L + 1, MARGIN_T + ph, BLACK);
        img.rect(MARGIN_L + pw, MARGIN_T, MARGIN_L + pw + 1, MARGIN_T + ph, BLACK);
        text(&mut img, &self.title, MARGIN_L, 10, BLACK);
        text(&mut img, &self.xlabel, MARGIN_L + pw / 2 - text_width(&self.xlabel) / 2, MARGIN_T + ph + 24, BLACK);
        text(&mut img, &self.ylabel, 4, MARGIN_T - 14, BLACK);
        let mut ly = MARGIN_T + 8;
        for (label, c) in &self.legend {
            let lx = MARGIN_L + pw - 12 - text_width(label) - 24;
            img.rect(lx - 4, ly - 3, MARGIN_L + pw - 6, ly + 11, [255, 255, 255]);
            img.rect(lx, ly + 2, lx + 16, ly + 6, *c);
            text(&mut img, label, lx + 22, ly, BLACK);
            ly += 14;
        }
        if let Some((label, lo, hi, ramp)) = &self.colorbar {
            let y0 = MARGIN_T + ph + MARGIN_B;
            let (x0, x1) = (MARGIN_L, MARGIN_L + pw / 2);
            for x in x0..x1 {
                let c = ramp((x - x0) as f32 / (x1 - x0 - 1).max(1) as f32);
                img.rect(x, y0, x + 1, y0 + 12, c);
            }
            let (l0, l1) = (format!("{lo}"), format!("{hi}"));
            text(&mut img, &l0, x0, y0 + 16, BLACK);
            text(&mut img, &l1, x1 - text_width(&l1), y0 + 16, BLACK);
            text(&mut img, label, x1 + 16, y0 + 2, BLACK);
        }
        let file = std::fs::File::create(path)?;
        let mut enc = png::Encoder::new(std::io::BufWriter::new(file), self.width as u32, h as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut wr = enc.write_header().map_err(std::io::Error::other)?;
        wr.write_image_data(&img.px).map_err(std::io::Error::other)?;
        wr.finish().map_err(std::io::Error::other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round() {
        assert_eq!(tick_step(0.0, 1.0), 0.2);
        assert_eq!(tick_step(0.3, 1.1), 0.1);
        assert_eq!(tick_step(0.0, 60.0), 10.0);
        assert_eq!(tick_label(0.30000000004, 0.1), "0.3");
    }

    #[test]
    fn a_plot_writes_a_png_of_the_right_size() {
        // removed when dropped, also when an assertion below panics
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path();
        let mut p = Plot::new("t", "x (m)", "y (m)", [0.0, 1.0], [0.0, 0.5]);
        p.equal_aspect = true;
        p.line(Some("a"), vec![[0.0, 0.0], [1.0, 0.5]], PALETTE[0], 2);
        p.dots(Some("b"), vec![[0.5, 0.25]], PALETTE[1], 3);
        let f = dir.join("p.png");
        p.save(&f).unwrap();
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&f).unwrap()));
        let r = dec.read_info().unwrap();
        let info = r.info();
        assert_eq!(info.width, 900);
        assert_eq!(info.height as i64, (810.0f64 * 0.5).round() as i64 + MARGIN_T + MARGIN_B);
    }
}
