//! PNG pictures: line charts (stress–strain curves, crest displacement per level,
//! crack histories) and particle maps (damage fields).
//!
//! Drawn with `plotters` (bitmap backend): a maintained, pure-Rust plotting crate, so a
//! picture needs no Python or system libraries. Text uses the DejaVu Sans font shipped
//! in `assets/` (its licence beside it) through plotters' `ab_glyph` renderer, so the
//! pictures look the same on every machine, with or without system fonts.

use anyhow::{Context, anyhow};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::Once;

pub(crate) const FONT: &str = "sans-serif";
static FONT_BYTES: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse (the tests draw with it).
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES);
    });
}

/// One line of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
    /// Marks each point.
    pub markers: bool,
    /// Joins the points in order.
    pub line: bool,
}

/// The palette of the series, in order.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(90, 90, 90),
];

/// A chart's text.
#[derive(Debug, Clone, Copy)]
pub struct Labels<'a> {
    pub title: &'a str,
    pub x: &'a str,
    pub y: &'a str,
}

fn padded_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Draws into a hidden temporary PNG beside `path`, then renames it over `path`, so a
/// picture is never seen half-written (plotters picks the format from the extension,
/// hence the `.png` ending of the temporary name).
pub(crate) fn atomically(path: &Path, draw: impl FnOnce(&Path) -> anyhow::Result<()>) -> anyhow::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("picture.png");
    let tmp = path.with_file_name(format!(".{name}.{}.tmp.png", std::process::id()));
    let drawn = draw(&tmp);
    if drawn.is_err() {
        let _ = std::fs::remove_file(&tmp);
        return drawn;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("renaming {} to {}", tmp.display(), path.display()))
}

fn draw_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> anyhow::Error + '_ {
    move |e| anyhow!("drawing {}: {e}", path.display())
}

/// Writes a line chart of `series` to `path` (PNG, 900 × 600).
pub fn line_chart(path: &Path, labels: Labels, series: &[Series]) -> anyhow::Result<()> {
    atomically(path, |tmp| draw_line_chart(tmp, labels, series))
}

fn draw_line_chart(path: &Path, labels: Labels, series: &[Series]) -> anyhow::Result<()> {
    register_font();
    let err = draw_err(path);
    let (x0, x1) = padded_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let (y0, y1) = padded_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    {
        let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(labels.title, (FONT, 22))
            .margin(15)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(&err)?;
        chart
            .configure_mesh()
            .x_desc(labels.x)
            .y_desc(labels.y)
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(&err)?;
        for s in series {
            let color = s.color;
            let joined = if s.line { s.points.as_slice() } else { &[] };
            chart
                .draw_series(LineSeries::new(joined.iter().copied(), color.stroke_width(2)))
                .map_err(&err)?
                .label(s.label.clone())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
            if s.markers {
                chart.draw_series(s.points.iter().map(|&p| Circle::new(p, 4, color.filled()))).map_err(&err)?;
            }
        }
        if series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .label_font((FONT, 15))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(&err)?;
        }
        root.present().map_err(&err)?;
    }
    Ok(())
}

/// A particle map: a dot per particle at (x, y) in the colour of its class, the
/// geometry drawn to scale; `legend` names the classes.
pub struct ParticleMap<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    /// Index into `legend` per particle.
    pub class: &'a [usize],
    pub legend: &'a [(&'a str, RGBColor)],
    /// Particle spacing (sets the dot size).
    pub spacing: f64,
    /// The fissures' traces, drawn over the particles in [`LINE`] with the legend entry
    /// [`LINES_LABEL`]; none: `&[]`.
    pub lines: &'a [Vec<(f64, f64)>],
}

/// The legend entry of a particle map's lines.
pub const LINES_LABEL: &str = "fissure";

/// The colour of a particle map's lines.
pub const LINE: RGBColor = RGBColor(0, 0, 0);

/// Writes a particle map to `path` (PNG, about 900 pixels on its longer side).
pub fn particle_map(path: &Path, title: &str, map: &ParticleMap) -> anyhow::Result<()> {
    atomically(path, |tmp| draw_particle_map(tmp, title, map))
}

fn draw_particle_map(path: &Path, title: &str, map: &ParticleMap) -> anyhow::Result<()> {
    register_font();
    let err = draw_err(path);
    let (w, h, scale) = map_size(map.x, map.y, 820.0);
    let root = BitMapBackend::new(path, (w, h)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    draw_map_on(&root, title, map, scale, 20, true).map_err(&err)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// Pixel size of a map of the points (x, y) whose longer side is `plot_px`, and its
/// scale (pixels per m).
fn map_size(x: &[f64], y: &[f64], plot_px: f64) -> (u32, u32, f64) {
    let (x0, x1) = padded_range(x.iter().copied());
    let (y0, y1) = padded_range(y.iter().copied());
    let scale = plot_px / (x1 - x0).max(y1 - y0);
    let (w, h) = (((x1 - x0) * scale) as u32 + 110, ((y1 - y0) * scale) as u32 + 130);
    (w.max(420), h, scale)
}

type MapChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The axes of a map of the points (x, y) on `root`, to scale, captioned `title`.
fn map_chart<'a, DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x: &[f64],
    y: &[f64],
    title_size: u32,
) -> Result<MapChart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
    let (x0, x1) = padded_range(x.iter().copied());
    let (y0, y1) = padded_range(y.iter().copied());
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, title_size))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart.configure_mesh().disable_mesh().x_desc("x (m)").y_desc("y (m)").label_style((FONT, 13)).draw()?;
    Ok(chart)
}

/// Several particle maps side by side (`panels`: caption and map, on a grid of
/// `columns`), under one title; each map to the same scale. The legend is a strip above
/// the maps, where it covers no particle (one panel is drawn as large as
/// [`particle_map`] draws).
pub fn particle_maps(path: &Path, title: &str, panels: &[(String, ParticleMap)], columns: usize) -> anyhow::Result<()> {
    atomically(path, |tmp| {
        register_font();
        let err = draw_err(tmp);
        let Some((_, first)) = panels.first() else { return Err(anyhow!("no panels to draw")) };
        let (w, h, scale) = map_size(first.x, first.y, if panels.len() == 1 { 820.0 } else { 560.0 });
        let columns = columns.clamp(1, panels.len());
        let rows = panels.len().div_ceil(columns);
        let root = BitMapBackend::new(tmp, (w * columns as u32, h * rows as u32 + 70)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let body = root.titled(title, (FONT, 22)).map_err(&err)?;
        // One legend for all panels, in a strip above them, where it covers no particle:
        // as many rows of entries as the picture's width needs.
        let style = TextStyle::from((FONT, 15)).pos(Pos::new(HPos::Left, VPos::Center));
        let mut entries: Vec<(&str, Option<RGBColor>)> = first.legend.iter().map(|&(n, c)| (n, Some(c))).collect();
        if !first.lines.is_empty() {
            entries.push((LINES_LABEL, None));
        }
        let width = (w * columns as u32) as i32;
        let mut placed = Vec::with_capacity(entries.len());
        let (mut at, mut row) = (70, 0);
        for &(name, color) in &entries {
            let text = body.estimate_text_size(name, &style).map_err(&err)?.0 as i32;
            if at > 70 && at + 24 + text > width - 20 {
                (at, row) = (70, row + 1);
            }
            placed.push((name, color, at, 17 + 26 * row));
            at += 24 + text + 26;
        }
        let (strip, body) = body.split_vertically(34 + 26 * row as u32);
        for (name, color, x, y) in placed {
            match color {
                Some(c) => strip.draw(&Circle::new((x, y), 6, c.filled())).map_err(&err)?,
                None => {
                    strip.draw(&PathElement::new(vec![(x - 8, y), (x + 6, y)], LINE.stroke_width(2))).map_err(&err)?
                }
            }
            strip.draw(&Text::new(name.to_string(), (x + 12, y), style.clone())).map_err(&err)?;
        }
        for ((caption, map), area) in panels.iter().zip(body.split_evenly((rows, columns))) {
            draw_map_on(&area, caption, map, scale, 17, false).map_err(&err)?;
        }
        root.present().map_err(&err)?;
        Ok(())
    })
}

fn draw_map_on<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    map: &ParticleMap,
    scale: f64,
    title_size: u32,
    legend: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let radius = ((0.5 * map.spacing * scale).ceil() as i32).max(1);
    let mut chart = map_chart(root, title, map.x, map.y, title_size)?;
    for (k, &(name, color)) in map.legend.iter().enumerate() {
        let count = map.class.iter().filter(|&&c| c == k).count();
        let dots = (0..map.x.len())
            .filter(|&i| map.class[i] == k)
            .map(|i| Circle::new((map.x[i], map.y[i]), radius, color.filled()));
        chart
            .draw_series(dots)?
            .label(format!("{name} ({count})"))
            .legend(move |(x, y)| Circle::new((x + 8, y), 5, color.filled()));
    }
    if !map.lines.is_empty() {
        let lines = map.lines.iter().map(|l| PathElement::new(l.clone(), LINE.stroke_width(2)));
        chart
            .draw_series(lines)?
            .label(LINES_LABEL)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], LINE.stroke_width(2)));
    }
    if !legend {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .label_font((FONT, 14))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// A diverging colour for `v` on a scale symmetric about zero (`limit` > 0): blue for
/// negative (compression), white at zero, red for positive (tension).
pub fn diverging(v: f64, limit: f64) -> RGBColor {
    let t = (v / limit).clamp(-1.0, 1.0);
    let mix = |a: u8, b: u8, f: f64| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (end, f) = if t < 0.0 { ((33, 102, 172), -t) } else { ((178, 24, 43), t) };
    RGBColor(mix(247, end.0, f), mix(247, end.1, f), mix(247, end.2, f))
}

/// A particle map coloured by a value per particle on a diverging scale symmetric
/// about zero, with a colour bar (`unit`: the bar's label).
pub struct FieldMap<'a> {
    pub x: &'a [f64],
    pub y: &'a [f64],
    pub value: &'a [f64],
    pub spacing: f64,
    pub unit: &'a str,
}

/// Writes a field map to `path` (PNG): the particles coloured by value, a colour bar
/// on the right from −limit to +limit, where limit is the largest |value|.
pub fn field_map(path: &Path, title: &str, map: &FieldMap) -> anyhow::Result<()> {
    atomically(path, |tmp| {
        register_font();
        let err = draw_err(tmp);
        let (w, h, scale) = map_size(map.x, map.y, 760.0);
        let limit = map.value.iter().fold(0.0f64, |m, v| if v.is_finite() { m.max(v.abs()) } else { m });
        let limit = if limit > 0.0 { limit } else { 1.0 };
        let root = BitMapBackend::new(tmp, (w + 130, h)).into_drawing_area();
        root.fill(&WHITE).map_err(&err)?;
        let (plot, bar) = root.split_horizontally(w);
        let radius = ((0.5 * map.spacing * scale).ceil() as i32).max(1);
        let mut chart = map_chart(&plot, title, map.x, map.y, 18).map_err(&err)?;
        let dots = (0..map.x.len())
            .filter(|&i| map.value[i].is_finite())
            .map(|i| Circle::new((map.x[i], map.y[i]), radius, diverging(map.value[i], limit).filled()));
        chart.draw_series(dots).map_err(&err)?;
        let mut bar_chart = ChartBuilder::on(&bar)
            .margin_top(50)
            .margin_bottom(60)
            .margin_right(10)
            .y_label_area_size(80)
            .caption(map.unit, (FONT, 14))
            .build_cartesian_2d(0.0..1.0, -limit..limit)
            .map_err(&err)?;
        bar_chart
            .configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_label_formatter(&|v| format!("{v:.3}"))
            .label_style((FONT, 13))
            .draw()
            .map_err(&err)?;
        let n = 100;
        let cells = (0..n).map(|k| {
            let (a, b) = (-limit + 2.0 * limit * k as f64 / n as f64, -limit + 2.0 * limit * (k + 1) as f64 / n as f64);
            Rectangle::new([(0.0, a), (1.0, b)], diverging(0.5 * (a + b), limit).filled())
        });
        bar_chart.draw_series(cells).map_err(&err)?;
        root.present().map_err(&err)?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// PNG files start with this signature.
    const PNG: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

    #[test]
    fn line_chart_writes_a_png() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("curve.png");
        let points: Vec<(f64, f64)> = (0..50).map(|k| (k as f64 * 1e-4, (k as f64).sin() * 1e6)).collect();
        let s = Series { label: "σ".into(), points, color: PALETTE[0], markers: true, line: true };
        line_chart(&path, Labels { title: "t", x: "strain", y: "stress (Pa)" }, &[s]).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes[..8], PNG);
        // Nothing else is left in the folder (the temporary file was renamed).
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn the_diverging_scale_is_white_at_zero_and_saturates_at_the_limit() {
        assert_eq!(diverging(0.0, 2.0), RGBColor(247, 247, 247));
        assert_eq!(diverging(-2.0, 2.0), RGBColor(33, 102, 172));
        assert_eq!(diverging(5.0, 2.0), RGBColor(178, 24, 43));
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("stress.png");
        let (x, y): (Vec<f64>, Vec<f64>) = (0..100).map(|k| ((k % 10) as f64, (k / 10) as f64)).unzip();
        let value: Vec<f64> = x.iter().map(|x| x - 4.5).collect();
        let map = FieldMap { x: &x, y: &y, value: &value, spacing: 1.0, unit: "σ1 (MPa)" };
        field_map(&path, "field", &map).unwrap();
        assert_eq!(std::fs::read(&path).unwrap()[..8], PNG);
    }

    #[test]
    fn particle_map_writes_a_png_with_the_body_to_scale() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("damage.png");
        let (mut x, mut y, mut class) = (vec![], vec![], vec![]);
        for i in 0..20 {
            for j in 0..40 {
                x.push(i as f64 * 0.0025);
                y.push(j as f64 * 0.0025);
                class.push(usize::from(i == j / 2));
            }
        }
        let legend = [("intact", RGBColor(200, 200, 200)), ("shear", RGBColor(214, 39, 40))];
        let lines = [vec![(0.0, 0.0), (0.04, 0.09)]];
        let map = ParticleMap { x: &x, y: &y, class: &class, legend: &legend, spacing: 0.0025, lines: &lines };
        particle_map(&path, "damage", &map).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes[..8], PNG);
    }
}
