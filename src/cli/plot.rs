//! Charts for `sweep --out` and `simulate --out`, written as SVG and PNG with plotters: line
//! charts with one or more panels (small multiples: one panel per joint) and stacked bars.
//!
//! Text is rasterised with ab_glyph from the DejaVu Sans font compiled into the binary
//! (assets/fonts/), so the PNG files have labels on a machine without any font libraries.

use robot_energy::output::OutputSet;

use plotters::coord::Shift;
use plotters::coord::ranged1d::Ranged as _;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::CliError;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

fn register() -> Result<(), CliError> {
    static DONE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(CliError::Failed(
            "error: the shipped plot font cannot be read".into(),
        ))
    }
}

/// One curve: legend entry and points.
pub struct Curve {
    /// Legend entry (empty: none).
    pub name: String,
    /// `(x, y)` points; non-finite ones are skipped.
    pub points: Vec<(f64, f64)>,
    /// Draw markers at the points.
    pub markers: bool,
    /// Join the points with a line.
    pub line: bool,
    /// Draw the markers as rings, large enough to show a marker under them.
    pub ring: bool,
}

impl Curve {
    /// A line through `points`.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            name: name.into(),
            points,
            markers: false,
            line: true,
            ring: false,
        }
    }

    /// Markers at `points`, not joined.
    pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            name: name.into(),
            points,
            markers: true,
            line: false,
            ring: false,
        }
    }

    /// Rings around `points` (an optimum among swept points).
    pub fn rings(name: impl Into<String>, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            ring: true,
            ..Curve::markers(name, points)
        }
    }
}

/// One panel of a chart: a title, a y label and its curves (the x label is the chart's).
pub struct Panel {
    /// Panel title (a joint's name; empty for a single-panel chart).
    pub title: String,
    /// y axis label with unit.
    pub y_label: String,
    /// The curves; each gets its colour by position, the same in every panel.
    pub curves: Vec<Curve>,
    /// Draw a horizontal line at y = 0 (where the sign of the quantity matters).
    pub zero_line: bool,
}

const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
];

/// Which file a chart is drawn into: the bitmap rasteriser needs thick lines drawn segment by
/// segment (below).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Target {
    Svg,
    Png,
}

fn finite(points: &[(f64, f64)]) -> impl Iterator<Item = (f64, f64)> + '_ {
    points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
}

/// The padded range of the values `f` picks from every finite point.
fn range<'a>(
    points: impl Iterator<Item = &'a (f64, f64)>,
    f: impl Fn(&(f64, f64)) -> f64,
    include_zero: bool,
) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for p in points.filter(|p| p.0.is_finite() && p.1.is_finite()) {
        lo = lo.min(f(p));
        hi = hi.max(f(p));
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if include_zero {
        lo = lo.min(0.0);
        hi = hi.max(0.0);
    }
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let h = if hi == 0.0 { 1.0 } else { 0.1 * hi.abs() };
        return (lo - h, hi + h);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Tick labels for an axis over `lo..hi` with about `n` ticks: as many decimals as the tick
/// step needs (`1200`, `0.25`, `-1.5`), never `-0`.
pub fn tick_formatter(lo: f64, hi: f64, n: usize) -> impl Fn(&f64) -> String {
    let ticks = RangedCoordf64::from(lo..hi).key_points(n);
    let step = ticks
        .windows(2)
        .map(|w| w[1] - w[0])
        .find(|s| *s > 0.0)
        .unwrap_or(hi - lo);
    let decimals = if step > 0.0 && step.is_finite() {
        (-step.log10() - 1e-9).ceil().clamp(0.0, 9.0) as usize
    } else {
        0
    };
    // Big or tiny numbers in scientific notation, with as many digits as the step needs.
    let big = hi.abs().max(lo.abs());
    let sci = big >= 1e6 || (big > 0.0 && big < 1e-3);
    let sci_digits = if sci && step > 0.0 {
        ((big.log10().floor() - step.log10().floor()).max(0.0) as usize).min(9)
    } else {
        0
    };
    move |v: &f64| {
        // A tick at zero computed as a tiny residue.
        let v = if v.abs() < 1e-9 * step.abs() { 0.0 } else { *v };
        let s = if sci && v == 0.0 {
            "0".to_owned()
        } else if sci {
            format!("{v:.sci_digits$e}")
        } else {
            format!("{v:.decimals$}")
        };
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_owned()
        } else {
            s
        }
    }
}

/// The earlier curve of the panel that `curves[k]` lies on (at least 90 % of its points
/// within 1 % of the y span of that curve's), which it would hide: it is then drawn dashed.
fn lies_on(curves: &[Curve], k: usize, y_span: f64) -> Option<usize> {
    let c = &curves[k];
    (0..k).find(|&i| {
        let o = &curves[i];
        let close = o
            .points
            .iter()
            .zip(&c.points)
            .filter(|(a, b)| a.0 == b.0 && (a.1 - b.1).abs() <= 0.01 * y_span)
            .count();
        o.line
            && o.points.len() == c.points.len()
            && !c.points.is_empty()
            && close * 10 >= 9 * c.points.len()
    })
}

/// Draws a polyline in data coordinates. The bitmap backend strokes a polyline wider than
/// one pixel as one polygon whose corner vertices are line intersections; where dense data
/// folds back within a pixel column those intersections lie far off the curve, and the
/// polygon draws spikes across the chart and its title (plotters issue #549). Separate
/// segments have no corners, so the PNG is drawn that way; SVG viewers stroke polylines
/// with a miter limit and get the whole line. A dashed line is drawn as on/off runs of
/// `dash` pixels measured along the curve.
fn polyline<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    points: &[(f64, f64)],
    style: ShapeStyle,
    dash: Option<usize>,
    target: Target,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    if points.len() < 2 {
        return Ok(());
    }
    if dash.is_none() && target == Target::Svg {
        chart
            .draw_series(std::iter::once(PathElement::new(points.to_vec(), style)))
            .map_err(|e| e.to_string())?;
        return Ok(());
    }
    // Split into the runs to draw: the whole line, or its dashes.
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    match dash {
        None => runs.push(points.to_vec()),
        Some(k) => {
            let on = 6.0 + 3.0 * k as f64;
            let mut run = vec![points[0]];
            let mut length = 0.0;
            let mut drawing = true;
            let mut last = chart.backend_coord(&points[0]);
            for &p in &points[1..] {
                let px = chart.backend_coord(&p);
                length += f64::from(px.0 - last.0).hypot(f64::from(px.1 - last.1));
                last = px;
                if drawing {
                    run.push(p);
                }
                if length >= on {
                    if drawing {
                        runs.push(std::mem::take(&mut run));
                    } else {
                        run = vec![p];
                    }
                    drawing = !drawing;
                    length = 0.0;
                }
            }
            if drawing && run.len() > 1 {
                runs.push(run);
            }
        }
    }
    let pieces: Vec<Vec<(f64, f64)>> = match target {
        Target::Svg => runs,
        Target::Png => {
            let mut v = Vec::new();
            for run in runs {
                let mut prev = run[0];
                let mut prev_px = chart.backend_coord(&prev);
                for &p in &run[1..] {
                    let px = chart.backend_coord(&p);
                    if px != prev_px {
                        v.push(vec![prev, p]);
                        prev = p;
                        prev_px = px;
                    }
                }
            }
            v
        }
    };
    chart
        .draw_series(pieces.into_iter().map(|s| PathElement::new(s, style)))
        .map_err(|e| e.to_string())?;
    Ok(())
}

const LABEL_FONT: u32 = 14;

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_label: &str,
    x_range: (f64, f64),
    legend: bool,
    target: Target,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    if panel.curves.is_empty() {
        // Nothing to draw: the title alone, in the middle of the panel.
        let (w, h) = area.dim_in_pixel();
        let style = TextStyle::from(("sans-serif", 16).into_font()).pos(
            plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Center,
            ),
        );
        area.draw(&Text::new(
            panel.title.clone(),
            (w as i32 / 2, h as i32 / 2),
            style,
        ))
        .map_err(|e| e.to_string())?;
        return Ok(());
    }
    let (x0, x1) = x_range;
    let (y0, y1) = range(
        panel.curves.iter().flat_map(|c| c.points.iter()),
        |p| p.1,
        panel.zero_line,
    );
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(72);
    if !panel.title.is_empty() {
        builder.caption(&panel.title, ("sans-serif", 16));
    }
    let mut chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    let (nx, ny) = (8, 6);
    let fx = tick_formatter(x0, x1, nx);
    let fy = tick_formatter(y0, y1, ny);
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(&panel.y_label)
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(235, 235, 235))
        .label_style(("sans-serif", LABEL_FONT))
        .draw()
        .map_err(|e| e.to_string())?;
    if panel.zero_line && y0 < 0.0 && y1 > 0.0 {
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![(x0, 0.0), (x1, 0.0)],
                BLACK.mix(0.5).stroke_width(1),
            )))
            .map_err(|e| e.to_string())?;
    }
    let mut named = false;
    for (k, c) in panel.curves.iter().enumerate() {
        let col = COLOURS[k % COLOURS.len()];
        let pts: Vec<(f64, f64)> = finite(&c.points).collect();
        let under = if c.line {
            lies_on(&panel.curves, k, y1 - y0)
        } else {
            None
        };
        let dash = under.map(|_| 1);
        if c.line {
            polyline(&mut chart, &pts, col.stroke_width(2), dash, target)?;
        }
        if c.markers {
            let style = if c.ring {
                col.stroke_width(3)
            } else {
                col.filled()
            };
            let r = if c.ring { 9 } else { 5 };
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, r, style)))
                .map_err(|e| e.to_string())?;
        }
        if legend && !c.name.is_empty() {
            named = true;
            let name = match under {
                Some(i) => format!("{} (dashed: on {})", c.name, panel.curves[i].name),
                None => c.name.clone(),
            };
            let (line, markers, ring) = (c.line, c.markers, c.ring);
            // An empty series carries the legend entry.
            let series = chart
                .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(|e| e.to_string())?;
            series.label(name);
            let stroke = move || PathElement::new(vec![(0, 0), (20, 0)], col.stroke_width(2));
            let dot = move || {
                if ring {
                    Circle::new((10, 0), 7, col.stroke_width(3))
                } else {
                    Circle::new((10, 0), 5, col.filled())
                }
            };
            match (line, markers) {
                (true, true) => {
                    series.legend(move |(x, y)| EmptyElement::at((x, y)) + stroke() + dot())
                }
                (true, false) => series.legend(move |(x, y)| EmptyElement::at((x, y)) + stroke()),
                _ => series.legend(move |(x, y)| EmptyElement::at((x, y)) + dot()),
            };
        }
    }
    if named {
        let corner = legend_corner(&chart, panel);
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", LABEL_FONT))
            .position(corner)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The corner of the plotting area where the legend covers the fewest points.
fn legend_corner<DB: DrawingBackend>(
    chart: &ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    panel: &Panel,
) -> SeriesLabelPosition {
    let named: Vec<&Curve> = panel.curves.iter().filter(|c| !c.name.is_empty()).collect();
    let chars = named.iter().map(|c| c.name.len() + 24).max().unwrap_or(0) as i32;
    let (w, h) = (30 + 8 * chars, 12 + 20 * named.len() as i32);
    let area = chart.plotting_area();
    let (x0, y0) = area.get_base_pixel();
    let (aw, ah) = area.dim_in_pixel();
    let (x1, y1) = (x0 + aw as i32, y0 + ah as i32);
    let corners = [
        (SeriesLabelPosition::UpperRight, (x1 - w, y0)),
        (SeriesLabelPosition::UpperLeft, (x0, y0)),
        (SeriesLabelPosition::LowerRight, (x1 - w, y1 - h)),
        (SeriesLabelPosition::LowerLeft, (x0, y1 - h)),
    ];
    let covered = |(bx, by): (i32, i32)| {
        panel
            .curves
            .iter()
            .flat_map(|c| finite(&c.points))
            .map(|p| chart.backend_coord(&p))
            .filter(|&(x, y)| x >= bx && x <= bx + w && y >= by && y <= by + h)
            .count()
    };
    corners
        .into_iter()
        .min_by_key(|(_, at)| covered(*at))
        .map_or(SeriesLabelPosition::UpperRight, |(p, _)| p)
}

/// Rows and columns for `n` panels.
fn grid(n: usize) -> (usize, usize) {
    match n {
        0 | 1 => (1, 1),
        2 => (2, 1),
        3 => (3, 1),
        4 => (2, 2),
        5 | 6 => (2, 3),
        7..=9 => (3, 3),
        _ => (n.div_ceil(4), 4),
    }
}

fn draw_panels<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    x_label: &str,
    panels: &[Panel],
    (rows, cols): (usize, usize),
    target: Target,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, ("sans-serif", 20))
        .map_err(|e| e.to_string())?;
    let x_range = range(
        panels
            .iter()
            .flat_map(|p| p.curves.iter().flat_map(|c| c.points.iter())),
        |p| p.0,
        false,
    );
    // Data on a time axis starts at its first sample: no padding before or after.
    let x_range = {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for p in panels
            .iter()
            .flat_map(|p| p.curves.iter().flat_map(|c| finite(&c.points)))
        {
            lo = lo.min(p.0);
            hi = hi.max(p.0);
        }
        if hi > lo && panels.iter().all(|p| p.curves.iter().all(|c| c.line)) {
            (lo, hi)
        } else {
            x_range
        }
    };
    // The same curves in every panel: one legend, in the first.
    for (k, (area, panel)) in body
        .split_evenly((rows, cols))
        .iter()
        .zip(panels)
        .enumerate()
    {
        let same_names = k > 0
            && panel
                .curves
                .iter()
                .map(|c| &c.name)
                .eq(panels[0].curves.iter().map(|c| &c.name));
        draw_panel(area, panel, x_label, x_range, !same_names, target)?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// Stages `DIR/stem.svg` and `DIR/stem.png`, drawn by the two closures (one per backend).
pub fn write_both(
    dir: &mut OutputSet,
    stem: &str,
    size: (u32, u32),
    draw_svg: impl Fn(DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), String>,
    draw_png: impl Fn(DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), String>,
) -> Result<(), CliError> {
    register()?;
    // Staged in the output set: renamed into place when the command commits it.
    dir.write_with(&format!("{stem}.svg"), |p| {
        draw_svg(SVGBackend::new(p, size).into_drawing_area())
    })
    .map_err(|e| super::output_error(dir.error_kind(), e))?;
    dir.write_with(&format!("{stem}.png"), |p| {
        draw_png(BitMapBackend::new(p, size).into_drawing_area())
    })
    .map_err(|e| super::output_error(dir.error_kind(), e))?;
    Ok(())
}

/// Writes `DIR/stem.svg` and `DIR/stem.png`: the panels in a grid under `title`, all on the
/// same x range.
pub fn panels(
    dir: &mut OutputSet,
    stem: &str,
    title: &str,
    x_label: &str,
    panels: &[Panel],
) -> Result<(), CliError> {
    let (rows, cols) = grid(panels.len());
    let (w, h) = match cols {
        1 => (
            900,
            if rows == 1 {
                540
            } else {
                60 + 330 * rows as u32
            },
        ),
        _ => (420 * cols as u32, 60 + 300 * rows as u32),
    };
    write_both(
        dir,
        stem,
        (w, h),
        |a| draw_panels(a, title, x_label, panels, (rows, cols), Target::Svg),
        |a| draw_panels(a, title, x_label, panels, (rows, cols), Target::Png),
    )
}

/// Writes `DIR/stem.svg` and `DIR/stem.png`: one panel.
pub fn chart(
    dir: &mut OutputSet,
    stem: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: Vec<Curve>,
) -> Result<(), CliError> {
    panels(
        dir,
        stem,
        title,
        x_label,
        &[Panel {
            title: String::new(),
            y_label: y_label.to_owned(),
            curves,
            zero_line: true,
        }],
    )
}

/// A stacked-bar chart: one bar per category, one segment per entry.
pub struct Bars {
    /// Category labels (`1.3 s`), left to right.
    pub categories: Vec<String>,
    /// Entries stacked in order: label and one value per category (positive values stack up
    /// from zero, negative ones down from zero). A category without data has `NaN`.
    pub stacked: Vec<(String, Vec<f64>)>,
    /// Drawn as its own bar beside each stack (not part of the sum), e.g. energy fed back.
    pub beside: Option<(String, Vec<f64>)>,
    /// A marker per category, e.g. the net sum the stack must reach.
    pub total: Option<(String, Vec<f64>)>,
    /// Categories to mark as not feasible (labelled so).
    pub note: Vec<bool>,
    /// Lines of explanation under the legend.
    pub notes: Vec<String>,
}

fn draw_bars<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    y_label: &str,
    bars: &Bars,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let body = root
        .titled(title, ("sans-serif", 20))
        .map_err(|e| e.to_string())?;
    let n = bars.categories.len();
    let mut lo: f64 = 0.0;
    let mut hi: f64 = 0.0;
    for c in 0..n {
        let (mut up, mut down) = (0.0, 0.0);
        for (_, v) in &bars.stacked {
            let x = v[c];
            if x.is_finite() {
                if x >= 0.0 {
                    up += x;
                } else {
                    down += x;
                }
            }
        }
        lo = lo.min(down);
        hi = hi.max(up);
        for (_, v) in bars.beside.iter().chain(&bars.total) {
            if v[c].is_finite() {
                lo = lo.min(v[c]);
                hi = hi.max(v[c]);
            }
        }
    }
    let pad = 0.06 * (hi - lo).max(1e-12);
    let (y0, y1) = (lo - pad, hi + pad);
    let (x0, x1) = (-0.6, n as f64 - 0.4);
    let legend_w = 270;
    let (plot_area, legend_area) = body.split_horizontally(body.dim_in_pixel().0 - legend_w);
    let mut chart = ChartBuilder::on(&plot_area)
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(72)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    let fy = tick_formatter(y0, y1, 8);
    let cats = bars.categories.clone();
    let note = bars.note.clone();
    let fx = move |x: &f64| {
        let k = x.round();
        if (x - k).abs() > 1e-6 || k < 0.0 || k as usize >= cats.len() {
            return String::new();
        }
        let k = k as usize;
        if note.get(k).copied().unwrap_or(false) {
            format!("{} (infeasible)", cats[k])
        } else {
            cats[k].clone()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_desc("duration")
        .y_desc(y_label)
        .x_labels(n.max(1) * 4 + 1)
        .y_labels(8)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .light_line_style(RGBColor(235, 235, 235))
        .label_style(("sans-serif", LABEL_FONT))
        .draw()
        .map_err(|e| e.to_string())?;
    let mut legend: Vec<(String, Key)> = Vec::new();
    let width = if bars.beside.is_some() { 0.32 } else { 0.6 };
    let offset = if bars.beside.is_some() { -0.18 } else { 0.0 };
    let zero: Vec<&str> = bars
        .stacked
        .iter()
        .filter(|(_, v)| v.iter().all(|x| !x.is_finite() || *x == 0.0))
        .map(|(l, _)| l.as_str())
        .collect();
    for (k, (label, values)) in bars.stacked.iter().enumerate() {
        let col = COLOURS[k % COLOURS.len()];
        if zero.contains(&label.as_str()) {
            continue;
        }
        let mut rects = Vec::new();
        for c in 0..n {
            let v = values[c];
            if !v.is_finite() || v == 0.0 {
                continue;
            }
            // Where this entry starts: the sum of the earlier entries of the same sign.
            let base: f64 = bars.stacked[..k]
                .iter()
                .map(|(_, w)| w[c])
                .filter(|w| w.is_finite() && (*w >= 0.0) == (v >= 0.0))
                .sum();
            let xc = c as f64 + offset;
            rects.push(Rectangle::new(
                [(xc - width / 2.0, base), (xc + width / 2.0, base + v)],
                col.filled(),
            ));
        }
        chart.draw_series(rects).map_err(|e| e.to_string())?;
        legend.push((label.clone(), Key::Box(col.filled())));
    }
    if let Some((label, values)) = &bars.beside {
        let col = RGBColor(90, 90, 90);
        let rects: Vec<_> = (0..n)
            .filter(|&c| values[c].is_finite())
            .map(|c| {
                let xc = c as f64 + 0.18;
                Rectangle::new(
                    [(xc - width / 2.0, 0.0), (xc + width / 2.0, values[c])],
                    col.mix(0.45).filled(),
                )
            })
            .collect();
        chart.draw_series(rects).map_err(|e| e.to_string())?;
        legend.push((label.clone(), Key::Box(col.mix(0.45).filled())));
    }
    if let Some((label, values)) = &bars.total {
        let pts: Vec<(f64, f64)> = (0..n)
            .filter(|&c| values[c].is_finite())
            .map(|c| (c as f64 + offset, values[c]))
            .collect();
        chart
            .draw_series(pts.iter().map(|&p| Cross::new(p, 7, BLACK.stroke_width(2))))
            .map_err(|e| e.to_string())?;
        legend.push((label.clone(), Key::Cross));
    }
    chart
        .draw_series(std::iter::once(PathElement::new(
            vec![(x0, 0.0), (x1, 0.0)],
            BLACK.stroke_width(1),
        )))
        .map_err(|e| e.to_string())?;
    // The legend right of the bars, so that it covers none of them; stacked entries listed
    // top-down as they are stacked bottom-up.
    let font = ("sans-serif", LABEL_FONT).into_font();
    let stacked = (bars.stacked.len() - zero.len()).min(legend.len());
    legend[..stacked].reverse();
    let mut y = 30;
    for (label, key) in &legend {
        match key {
            Key::Box(style) => legend_area
                .draw(&Rectangle::new([(10, y - 7), (28, y + 7)], *style))
                .map_err(|e| e.to_string())?,
            Key::Cross => legend_area
                .draw(&Cross::new((19, y), 6, BLACK.stroke_width(2)))
                .map_err(|e| e.to_string())?,
        }
        legend_area
            .draw(&Text::new(
                label.clone(),
                (36, y),
                TextStyle::from(font.clone()).pos(plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Left,
                    plotters::style::text_anchor::VPos::Center,
                )),
            ))
            .map_err(|e| e.to_string())?;
        y += 24;
    }
    let mut notes = bars.notes.clone();
    if !zero.is_empty() {
        notes.push("Zero at every duration:".into());
        notes.extend(zero.iter().map(|z| format!("  {z}")));
    }
    for line in &notes {
        y += 6;
        legend_area
            .draw(&Text::new(line.clone(), (10, y), font.clone()))
            .map_err(|e| e.to_string())?;
        y += 12;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// A legend key of the bar chart.
enum Key {
    Box(ShapeStyle),
    Cross,
}

/// Writes `DIR/stem.svg` and `DIR/stem.png`: stacked bars.
pub fn stacked_bars(
    dir: &mut OutputSet,
    stem: &str,
    title: &str,
    y_label: &str,
    bars: &Bars,
) -> Result<(), CliError> {
    let w = (500 + 110 * bars.categories.len() as u32).max(1000);
    write_both(
        dir,
        stem,
        (w, 560),
        |a| draw_bars(a, title, y_label, bars),
        |a| draw_bars(a, title, y_label, bars),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_the_decimals_their_step_needs() {
        let f = tick_formatter(0.0, 1300.0, 8);
        assert_eq!(f(&1200.0), "1200");
        assert_eq!(f(&-0.0), "0");
        assert_eq!(f(&0.0), "0");
        let f = tick_formatter(-2.6, 2.6, 8);
        assert_eq!(f(&-1.0), "-1");
        let f = tick_formatter(-0.26, 0.26, 6);
        assert_eq!(f(&-0.1), "-0.1");
        assert_eq!(f(&0.2), "0.2");
        assert_eq!(f(&0.0), "0.0");
        let f = tick_formatter(0.0, 0.0004, 6);
        assert_eq!(f(&0.0001), "1e-4");
        assert_eq!(f(&1e-20), "0");
    }

    /// Pixels of the first curve colour in the rows `rows` of a rendered chart.
    fn curve_pixels(buf: &[u8], width: usize, rows: std::ops::Range<usize>) -> usize {
        let c = COLOURS[0];
        rows.flat_map(|y| (0..width).map(move |x| 3 * (y * width + x)))
            .filter(|&i| buf[i] == c.0 && buf[i + 1] == c.1 && buf[i + 2] == c.2)
            .count()
    }

    #[test]
    fn dense_data_that_folds_back_stays_inside_the_axes() {
        register().unwrap();
        // Shaped like the bus power of `simulate kr5_arc --duration 1.5 --out` (trace.csv):
        // a rise, then a drop at the end of the acceleration that turns back up within one
        // pixel column; the values after the drop are the trace's.
        let dt = 0.000741106719367589;
        let mut points: Vec<(f64, f64)> = (0..506)
            .map(|k| (k as f64 * dt, 2920.0 * k as f64 * dt))
            .collect();
        let tail = [838.58, 40.80, 57.65, 81.16, 97.18, 107.75, 114.52];
        for (k, y) in tail.iter().enumerate() {
            points.push(((506 + k) as f64 * dt, *y));
        }
        for k in 513..2024 {
            let t = k as f64 * dt;
            points.push((t, 114.5 - 200.0 * (t - 0.38)));
        }
        let panel = Panel {
            title: String::new(),
            y_label: "y".into(),
            curves: vec![Curve::line("", points)],
            zero_line: false,
        };
        let (w, h) = (900usize, 540usize);
        let mut buf = vec![0u8; 3 * w * h];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
            draw_panels(
                root,
                "title",
                "x",
                std::slice::from_ref(&panel),
                (1, 1),
                Target::Png,
            )
            .unwrap();
        }
        assert!(curve_pixels(&buf, w, 300..400) > 0, "the curve is drawn");
        // The title band and the margins above the plotting area stay clear of the curve.
        assert_eq!(curve_pixels(&buf, w, 0..40), 0);
    }

    #[test]
    fn a_curve_on_an_earlier_one_is_found() {
        let a = Curve::line("a", vec![(0.0, 1.0), (1.0, 2.0)]);
        let b = Curve::line("b", vec![(0.0, 1.0), (1.0, 2.001)]);
        let c = Curve::line("c", vec![(0.0, 1.0), (1.0, 3.0)]);
        let v = vec![a, b, c];
        assert_eq!(lies_on(&v, 0, 2.0), None);
        assert_eq!(lies_on(&v, 1, 2.0), Some(0));
        assert_eq!(lies_on(&v, 2, 2.0), None);
    }
}
