//! A [`Figure`] drawn as SVG text or PNG bytes, with plotters; files
//! written atomically.

use super::{Figure, Panel, SeriesKind};
use crate::error::{Error, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// A plot file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlotFormat {
    /// Scalable vector graphics (text).
    Svg,
    /// Portable network graphics (a bitmap).
    Png,
}

impl PlotFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            PlotFormat::Svg => "svg",
            PlotFormat::Png => "png",
        }
    }
}

/// Line colours, in order (the first for the design or the left wheel).
const COLOURS: [RGBColor; 12] = [
    RGBColor(0, 0, 0),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(174, 199, 232),
];
/// Limits and marks.
const LIMIT: RGBColor = RGBColor(160, 0, 0);

/// The font plotters draws with: DejaVu Sans, built into the binary.
const FONT: &str = "sans-serif";

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is a valid TrueType file shipped by the `dejavu` crate.
        let _ = plotters::style::register_font(
            FONT,
            plotters::style::FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// The figure's size in pixels: 600 × 400 per panel, a panel of
/// categories wider (12 px each, up to 2 400).
pub fn size(f: &Figure) -> (u32, u32) {
    let columns = f.columns.max(1);
    let rows = f.panels.len().div_ceil(columns).max(1);
    let widest = f
        .panels
        .iter()
        .filter_map(|p| p.categories.as_ref())
        .map(|c| (160 + 12 * c.len() as u32).clamp(600, 2400))
        .max()
        .unwrap_or(600);
    (widest * columns as u32, 60 + 400 * rows as u32)
}

fn plot_error<E: std::fmt::Debug>(f: &Figure) -> impl Fn(E) -> Error + '_ {
    move |e| Error::Simulation(format!("drawing plot `{}`: {e:?}", f.name))
}

/// The x and y ranges that hold every point, limit and mark, padded by 5 %.
fn ranges(p: &Panel) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = (f64::INFINITY, f64::NEG_INFINITY);
    let take = |v: &mut (f64, f64), a: f64| {
        if a.is_finite() {
            v.0 = v.0.min(a);
            v.1 = v.1.max(a);
        }
    };
    for s in &p.series {
        for &(a, b) in &s.points {
            take(&mut x, a);
            take(&mut y, b);
        }
        if matches!(s.kind, SeriesKind::Bars { .. }) {
            take(&mut y, 0.0);
        }
    }
    for l in &p.levels {
        take(&mut y, l.y);
    }
    for m in &p.marks {
        take(&mut x, m.1);
    }
    if let Some(c) = &p.categories {
        take(&mut x, -0.5);
        take(&mut x, c.len() as f64 - 0.5);
    }
    let pad = |(lo, hi): (f64, f64), by: f64| {
        if !lo.is_finite() {
            return 0.0..1.0;
        }
        let d = if hi > lo {
            (hi - lo) * by
        } else {
            lo.abs().max(1.0) * 0.05
        };
        (lo - d)..(hi + d)
    };
    let categorical = p.categories.is_some();
    (pad(x, if categorical { 0.0 } else { 0.02 }), pad(y, 0.05))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    f: &Figure,
) -> Result<()> {
    let err = plot_error(f);
    let (xr, yr) = ranges(p);
    let (x0, x1) = (xr.start, xr.end);
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 18))
        .margin(12)
        .x_label_area_size(if p.categories.is_some() { 70 } else { 40 })
        .y_label_area_size(60)
        .build_cartesian_2d(xr, yr)
        .map_err(&err)?;
    let categories = p.categories.clone();
    let label_x = move |x: &f64| match &categories {
        Some(c) => {
            let k = x.round();
            if (x - k).abs() < 1e-6 && k >= 0.0 && (k as usize) < c.len() {
                c[k as usize].clone()
            } else {
                String::new()
            }
        }
        None => format!("{x}"),
    };
    let n_labels = p.categories.as_ref().map_or(10, |c| c.len().clamp(1, 13));
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .x_labels(n_labels)
        .x_label_formatter(&label_x)
        .label_style((FONT, 13))
        .axis_desc_style((FONT, 14))
        .draw()
        .map_err(&err)?;
    for (i, s) in p.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let legend = move |(x, y): (i32, i32)| {
            PathElement::new(vec![(x, y), (x + 18, y)], colour.stroke_width(3))
        };
        match s.kind {
            SeriesKind::Line => chart
                .draw_series(LineSeries::new(
                    s.points.iter().copied(),
                    colour.stroke_width(2),
                ))
                .map_err(&err)?
                .label(&s.label)
                .legend(legend),
            SeriesKind::Points => chart
                .draw_series(
                    s.points
                        .iter()
                        .map(|&(x, y)| Circle::new((x, y), 3, colour.filled())),
                )
                .map_err(&err)?
                .label(&s.label)
                .legend(move |(x, y)| Circle::new((x + 9, y), 3, colour.filled())),
            SeriesKind::Bars { width, offset } => chart
                .draw_series(s.points.iter().map(|&(x, y)| {
                    let c = x + offset;
                    Rectangle::new(
                        [(c - width / 2.0, 0.0), (c + width / 2.0, y)],
                        colour.filled(),
                    )
                }))
                .map_err(&err)?
                .label(&s.label)
                .legend(legend),
        };
    }
    let (y0, y1) = (chart.y_range().start, chart.y_range().end);
    for l in &p.levels {
        chart
            .draw_series(LineSeries::new(
                [(x0, l.y), (x1, l.y)],
                LIMIT.stroke_width(1),
            ))
            .map_err(&err)?;
        // The label just above its line.
        chart
            .draw_series(std::iter::once(Text::new(
                l.label.clone(),
                (x0 + 0.01 * (x1 - x0), l.y + 0.045 * (y1 - y0)),
                (FONT, 12).into_font().color(&LIMIT),
            )))
            .map_err(&err)?;
    }
    for (label, x) in &p.marks {
        chart
            .draw_series(LineSeries::new([(*x, y0), (*x, y1)], LIMIT.stroke_width(1)))
            .map_err(&err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                label.clone(),
                (*x, y1),
                (FONT, 12).into_font().color(&LIMIT),
            )))
            .map_err(&err)?;
    }
    if p.series.len() > 1 {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 12))
            .draw()
            .map_err(&err)?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, f: &Figure) -> Result<()> {
    let err = plot_error(f);
    root.fill(&WHITE).map_err(&err)?;
    let root = root.titled(&f.title, (FONT, 22)).map_err(&err)?;
    let columns = f.columns.max(1);
    let rows = f.panels.len().div_ceil(columns).max(1);
    for (area, p) in root.split_evenly((rows, columns)).iter().zip(&f.panels) {
        draw_panel(area, p, f)?;
    }
    root.present().map_err(&err)?;
    Ok(())
}

/// The figure as SVG text.
pub fn svg(f: &Figure) -> Result<String> {
    register_font();
    let mut out = String::new();
    draw(
        SVGBackend::with_string(&mut out, size(f)).into_drawing_area(),
        f,
    )?;
    Ok(out)
}

/// The figure as PNG bytes.
pub fn png(f: &Figure) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    register_font();
    let (w, h) = size(f);
    let mut rgb = vec![0u8; w as usize * h as usize * 3];
    draw(
        BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area(),
        f,
    )?;
    let mut out = Vec::new();
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| Error::Simulation(format!("encoding plot `{}` as PNG: {e}", f.name)))?;
    Ok(out)
}

/// Writes every figure into `dir` in each of `formats`, atomically. Returns the files.
pub fn write(figures: &[Figure], dir: &Path, formats: &[PlotFormat]) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut out = Vec::new();
    for f in figures {
        for &format in formats {
            let path = dir.join(format!("{}.{}", f.name, format.extension()));
            let bytes = match format {
                PlotFormat::Svg => svg(f)?.into_bytes(),
                PlotFormat::Png => png(f)?,
            };
            crate::files::write_atomically(&path, &bytes)?;
            out.push(path);
        }
    }
    Ok(out)
}
