//! SVG plots with `plotters` (its SVG backend: text is left to the viewer, so no font library
//! is needed on the machine that draws).

use crate::figures::{limits, Figure, Kind};
use crate::metrics::{MetricSettings, Trajectory};
use crate::mission::RunReport;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Most points drawn per series: longer series are reduced to the min and max of each bucket,
/// so peaks survive.
pub const MAX_POINTS: usize = 4000;

/// An axis: range and scale.
#[derive(Clone, Copy, Debug)]
pub struct Axis {
    pub min: f64,
    pub max: f64,
    pub log: bool,
}

impl Axis {
    pub fn lin(min: f64, max: f64) -> Axis {
        let (min, max) = if max > min { (min, max) } else { (min - 0.5, min + 0.5) };
        Axis { min, max, log: false }
    }

    pub fn log(min: f64, max: f64) -> Axis {
        let min = min.max(1e-300);
        let max = if max > min { max } else { min * 10.0 };
        Axis { min, max, log: true }
    }

    /// A linear axis around the data with 5 % margins.
    pub fn lin_fit<'a>(data: impl IntoIterator<Item = &'a f64>) -> Axis {
        let (lo, hi) = data
            .into_iter()
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        if !lo.is_finite() {
            return Axis::lin(0.0, 1.0);
        }
        let pad = 0.05 * (hi - lo).max(1e-12 * hi.abs().max(1e-300));
        Axis::lin(lo - pad, hi + pad)
    }

    /// A log axis over the positive data, in whole decades.
    pub fn log_fit<'a>(data: impl IntoIterator<Item = &'a f64>, floor: f64) -> Axis {
        let (lo, hi) = data
            .into_iter()
            .filter(|x| x.is_finite() && **x > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        if !lo.is_finite() {
            return Axis::log(floor, floor * 10.0);
        }
        Axis::log(10f64.powf(lo.max(floor).log10().floor()), 10f64.powf(hi.log10().ceil()))
    }

    fn clamp(&self, v: f64) -> f64 {
        if self.log {
            v.clamp(self.min, self.max)
        } else {
            v
        }
    }
}

pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: RGBColor,
}

/// One chart: axes, series, reference lines and marked points.
pub struct Panel {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    /// Horizontal reference lines (value, label).
    pub hlines: Vec<(f64, String, RGBColor)>,
    /// Vertical reference lines.
    pub vlines: Vec<(f64, String, RGBColor)>,
    pub marks: Vec<(f64, f64, String, RGBColor)>,
}

impl Panel {
    pub fn new(title: &str, x_desc: &str, y_desc: &str, x: Axis, y: Axis) -> Panel {
        Panel {
            title: title.into(),
            x_desc: x_desc.into(),
            y_desc: y_desc.into(),
            x,
            y,
            series: vec![],
            hlines: vec![],
            vlines: vec![],
            marks: vec![],
        }
    }
}

pub const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];
pub const GREY: RGBColor = RGBColor(110, 110, 110);
pub const RED: RGBColor = RGBColor(200, 30, 30);

/// Reduces a series to at most [`MAX_POINTS`] (min and max of each bucket, in order).
pub fn decimate(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(y.len());
    if n <= MAX_POINTS {
        return (0..n).map(|k| (t[k], y[k])).collect();
    }
    let bucket = n.div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for start in (0..n).step_by(bucket) {
        let end = (start + bucket).min(n);
        let (mut lo, mut hi) = (start, start);
        for k in start..end {
            if y[k] < y[lo] {
                lo = k;
            }
            if y[k] > y[hi] {
                hi = k;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push((t[a], y[a]));
        if b != a {
            out.push((t[b], y[b]));
        }
    }
    out
}

/// An axis label: 4 significant digits, no trailing zeros; powers of ten as `1e-5`.
pub fn tick(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if (1e-3..1e5).contains(&a) {
        return crate::format::num(v);
    }
    let s = format!("{v:.3e}");
    match s.split_once('e') {
        Some((m, e)) => {
            let m = if m.contains('.') { m.trim_end_matches('0').trim_end_matches('.') } else { m };
            format!("{m}e{e}")
        }
        None => s,
    }
}

fn fill<'a, DB: DrawingBackend + 'a, X, Y>(
    mut chart: ChartContext<'a, DB, Cartesian2d<X, Y>>,
    p: &Panel,
) -> Result<(), String>
where
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("plot {}: {e:?}", p.title);
    chart
        .configure_mesh()
        .x_desc(p.x_desc.as_str())
        .y_desc(p.y_desc.as_str())
        .x_label_formatter(&|v| tick(*v))
        .y_label_formatter(&|v| tick(*v))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    let mut legend = false;
    for s in &p.series {
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| (p.x.clamp(x), p.y.clamp(y)))
            .collect();
        let c = s.color;
        let a = chart.draw_series(LineSeries::new(pts, c.stroke_width(1))).map_err(e)?;
        if !s.label.is_empty() {
            a.label(s.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
            legend = true;
        }
    }
    for (v, label, c) in &p.hlines {
        let c = *c;
        let a = chart
            .draw_series(LineSeries::new(vec![(p.x.min, p.y.clamp(*v)), (p.x.max, p.y.clamp(*v))], c.stroke_width(1)))
            .map_err(e)?;
        if !label.is_empty() {
            a.label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(1)));
            legend = true;
        }
    }
    for (v, label, c) in &p.vlines {
        let c = *c;
        let a = chart
            .draw_series(LineSeries::new(vec![(p.x.clamp(*v), p.y.min), (p.x.clamp(*v), p.y.max)], c.stroke_width(1)))
            .map_err(e)?;
        if !label.is_empty() {
            a.label(label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x + 9, y - 6), (x + 9, y + 6)], c.stroke_width(1)));
            legend = true;
        }
    }
    for (x, y, label, c) in &p.marks {
        let c = *c;
        let a = chart.draw_series(std::iter::once(Circle::new((*x, *y), 4, c.filled()))).map_err(e)?;
        if !label.is_empty() {
            a.label(label.as_str()).legend(move |(x, y)| Circle::new((x + 9, y), 4, c.filled()));
            legend = true;
        }
    }
    if legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(GREY)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

/// Draws one panel into an area.
pub fn draw_panel<'a, DB: DrawingBackend + 'a>(area: &DrawingArea<DB, Shift>, p: &Panel) -> Result<(), String> {
    let mut b = ChartBuilder::on(area);
    b.caption(p.title.as_str(), ("sans-serif", 16)).margin(8).x_label_area_size(36).y_label_area_size(64);
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| format!("plot {}: {e:?}", p.title);
    let (x, y) = (p.x, p.y);
    match (x.log, y.log) {
        (false, false) => fill(b.build_cartesian_2d(x.min..x.max, y.min..y.max).map_err(e)?, p),
        (false, true) => fill(b.build_cartesian_2d(x.min..x.max, (y.min..y.max).log_scale()).map_err(e)?, p),
        (true, false) => fill(b.build_cartesian_2d((x.min..x.max).log_scale(), y.min..y.max).map_err(e)?, p),
        (true, true) => {
            fill(b.build_cartesian_2d((x.min..x.max).log_scale(), (y.min..y.max).log_scale()).map_err(e)?, p)
        }
    }
}

/// Writes panels stacked in `rows` × `cols` into one SVG file.
pub fn svg(path: &Path, size: (u32, u32), rows: usize, cols: usize, panels: &[Panel]) -> Result<PathBuf, String> {
    {
        let root = SVGBackend::new(path, size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| format!("{}: {e:?}", path.display()))?;
        let areas = root.split_evenly((rows, cols));
        for (a, p) in areas.iter().zip(panels) {
            draw_panel(a, p)?;
        }
        root.present().map_err(|e| format!("cannot write {}: {e:?}", path.display()))?;
    }
    Ok(path.to_path_buf())
}

/// The plots of a run (ICD/issue list): ‖ω‖ with both thresholds; APE, RPE, determination and
/// rate errors with their requirements and goals (from the figures' table); magnetorquer
/// dipoles; wheel momentum and torque; the mode timeline.
pub fn mission_plots(dir: &Path, r: &RunReport) -> Result<Vec<PathBuf>, String> {
    let tr = &r.trajectory;
    let (Some(f), Some(s)) = (&r.figures, &r.settings) else { return Ok(vec![]) };
    if tr.is_empty() {
        return Ok(vec![]);
    }
    let t = &tr.t_s;
    let tx = Axis::lin(t[0], *t.last().expect("non-empty"));
    // the figures' times count from the run's start; the axis is the simulation time
    let at = |x: f64| f.start_time_s + x;
    let mut marks = Vec::new();
    if let Some(td) = f.detumble_time_s.map(at) {
        marks.push((td, format!("detumbled, t = {td:.0} s"), COLORS[2]));
    }
    if let Some(th) = f.handover_time_s.map(at) {
        marks.push((th, format!("handover, t = {th:.0} s"), COLORS[4]));
    }
    let window: Vec<(f64, String, RGBColor)> =
        f.window_start_s.map(at).map(|w| (w, format!("evaluation from {w:.0} s"), GREY)).into_iter().collect();
    let mut plots = vec![
        svg(&dir.join("omega_norm.svg"), (1000, 560), 1, 1, &[omega_panel(tr, s, tx, &marks)])?,
        svg(&dir.join("pointing_errors.svg"), (1200, 800), 2, 2, &pointing_panels(tr, s, tx, &window))?,
        svg(&dir.join("magnetorquers.svg"), (1000, 500), 1, 1, &[magnetorquer_panel(tr, s, tx)])?,
        svg(&dir.join("wheel.svg"), (1000, 700), 2, 1, &wheel_panels(tr, s, tx))?,
        svg(&dir.join("mode.svg"), (1000, 300), 1, 1, &[mode_panel(tr, tx, marks)])?,
    ];
    if tr.tracker_status.len() == tr.len() {
        plots.push(svg(&dir.join("star_tracker.svg"), (1000, 360), 1, 1, &[tracker_panel(tr, tx)])?);
    }
    Ok(plots)
}

/// ‖ω‖ with both thresholds, log scale.
fn omega_panel(tr: &Trajectory, s: &MetricSettings, tx: Axis, marks: &[(f64, String, RGBColor)]) -> Panel {
    let t = &tr.t_s;
    let mut p =
        Panel::new("true body rate ‖ω‖", "t [s]", "‖ω‖ [rad/s]", tx, Axis::log_fit(tr.omega_norm_rad_s.iter(), 1e-7));
    p.series.push(Series { label: "‖ω‖".into(), points: decimate(t, &tr.omega_norm_rad_s), color: COLORS[0] });
    p.hlines.push((s.detumble_rate_rad_s, format!("detumbling threshold {} rad/s", s.detumble_rate_rad_s), RED));
    p.hlines.push((s.handover_rate_rad_s, format!("handover threshold {} rad/s", s.handover_rate_rad_s), COLORS[1]));
    p.vlines = marks.to_vec();
    p
}

/// The pointing and estimation errors, one panel per pooled figure, with its requirement and
/// goal from the figures' table.
fn pointing_panels(tr: &Trajectory, s: &MetricSettings, tx: Axis, window: &[(f64, String, RGBColor)]) -> Vec<Panel> {
    let t = &tr.t_s;
    let rpe: Vec<f64> = tr.omega_norm_rad_s.iter().map(|w| w.to_degrees()).collect();
    let limit = |kind: Kind, f: Figure| limits(kind).iter().find(|l| l.figure == f).map(|l| l.limit(s));
    Figure::POOLED
        .iter()
        .map(|&fig| {
            let (title, y_desc, y, floor): (&str, &str, &[f64], f64) = match fig {
                Figure::Ape => ("APE: true attitude vs target", "[deg]", &tr.ape_deg, 1e-6),
                Figure::Rpe => ("RPE: true ‖ω‖", "[deg/s]", &rpe, 1e-7),
                Figure::AdError => ("attitude determination error", "[deg]", &tr.ad_error_deg, 1e-7),
                _ => ("rate estimation error", "[rad/s]", &tr.rate_error_rad_s, 1e-9),
            };
            let goal = limit(Kind::Goal, fig).expect("every pooled figure has a goal");
            let mut p = Panel::new(title, "t [s]", y_desc, tx, Axis::log_fit(y.iter().chain([goal].iter()), floor));
            p.series.push(Series { label: String::new(), points: decimate(t, y), color: COLORS[0] });
            if let Some(r) = limit(Kind::Requirement, fig) {
                p.hlines.push((r, format!("requirement {r}"), RED));
            }
            p.hlines.push((goal, format!("goal {goal}"), COLORS[2]));
            p.vlines = window.to_vec();
            p
        })
        .collect()
}

/// The applied magnetorquer dipoles and their limit.
fn magnetorquer_panel(tr: &Trajectory, s: &MetricSettings, tx: Axis) -> Panel {
    let t = &tr.t_s;
    let m = &tr.m_applied_am2;
    let mut p = Panel::new(
        "magnetorquer dipoles (applied)",
        "t [s]",
        "m [A m²]",
        tx,
        Axis::lin(-1.1 * s.mtq_max_am2, 1.1 * s.mtq_max_am2),
    );
    for (i, axis) in ["x", "y", "z"].iter().enumerate() {
        p.series.push(Series { label: format!("m_{axis}"), points: decimate(t, &m[i]), color: COLORS[i] });
    }
    p.hlines.push((s.mtq_max_am2, format!("±{} A m²", s.mtq_max_am2), RED));
    p.hlines.push((-s.mtq_max_am2, String::new(), RED));
    p
}

/// The wheel's momentum and applied torque.
fn wheel_panels(tr: &Trajectory, s: &MetricSettings, tx: Axis) -> [Panel; 2] {
    let t = &tr.t_s;
    let mut ph = Panel::new("wheel momentum h_rw", "t [s]", "h [N m s]", tx, Axis::lin_fit(tr.h_rw_nms.iter()));
    ph.series.push(Series { label: String::new(), points: decimate(t, &tr.h_rw_nms), color: COLORS[0] });
    if tr.h_rw_nms.iter().any(|h| h.abs() > 0.5 * s.rw_h_limit_nms) {
        ph.hlines.push((s.rw_h_limit_nms, format!("limit {} N m s", s.rw_h_limit_nms), RED));
    }
    let tq_mnm: Vec<f64> = tr.rw_torque_applied_nm.iter().map(|x| 1e3 * x).collect();
    let mut pt = Panel::new("wheel torque (applied)", "t [s]", "τ [mN m]", tx, Axis::lin_fit(tq_mnm.iter()));
    pt.series.push(Series { label: String::new(), points: decimate(t, &tq_mnm), color: COLORS[1] });
    [ph, pt]
}

/// An integer timeline as steps: the points where it changes (and both ends).
fn steps(t: &[f64], v: &[i32]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for (k, (&tk, &x)) in t.iter().zip(v).enumerate() {
        let changed = k > 0 && x != v[k - 1];
        if changed {
            out.push((tk, v[k - 1] as f64));
        }
        if k == 0 || k + 1 == v.len() || changed {
            out.push((tk, x as f64));
        }
    }
    out
}

/// The GNC's mode timeline, as steps.
fn mode_panel(tr: &Trajectory, tx: Axis, marks: Vec<(f64, String, RGBColor)>) -> Panel {
    let mut p = Panel::new("GNC mode (1 DETUMBLE, 2 POINTING)", "t [s]", "mode", tx, Axis::lin(0.5, 2.5));
    p.series.push(Series { label: String::new(), points: steps(&tr.t_s, &tr.mode), color: COLORS[4] });
    p.vlines = marks;
    p
}

/// The star tracker's status timeline (issue 17), as steps.
fn tracker_panel(tr: &Trajectory, tx: Axis) -> Panel {
    let title = "star tracker st_status (0 tracking, 1 Sun, 2 Earth, 3 Moon, 4 rate, 5 acquiring, 6 < 2 stars)";
    let mut p = Panel::new(title, "t [s]", "st_status", tx, Axis::lin(-0.5, 6.5));
    p.series.push(Series { label: String::new(), points: steps(&tr.t_s, &tr.tracker_status), color: COLORS[1] });
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks() {
        assert_eq!(tick(9.999999999999999e-5), "1e-4");
        assert_eq!(tick(2000.0), "2000");
        assert_eq!(tick(0.05), "0.05");
        assert_eq!(tick(2.5e-7), "2.5e-7");
    }

    #[test]
    fn decimation_keeps_extremes() {
        let n = 100_000;
        let t: Vec<f64> = (0..n).map(|k| k as f64).collect();
        let mut y: Vec<f64> = (0..n).map(|k| (k as f64 * 1e-3).sin()).collect();
        y[54_321] = 10.0;
        let d = decimate(&t, &y);
        assert!(d.len() <= MAX_POINTS + 2);
        assert!(d.iter().any(|p| p.1 == 10.0));
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn draws_an_svg_without_fonts() {
        let dir = tempfile::tempdir().unwrap();
        let mut p = Panel::new("test ‖ω‖", "t [s]", "y", Axis::lin(0.0, 10.0), Axis::log(1e-3, 1.0));
        p.series.push(Series { label: "a".into(), points: vec![(0.0, 1.0), (10.0, 0.0)], color: COLORS[0] });
        p.hlines.push((0.05, "threshold".into(), RED));
        p.marks.push((5.0, 0.1, "mark".into(), RED));
        let f = svg(&dir.path().join("t.svg"), (400, 300), 1, 1, &[p]).unwrap();
        let s = std::fs::read_to_string(f).unwrap();
        assert!(
            s.starts_with("<svg") && s.contains("threshold") && s.contains("<polyline"),
            "{}",
            &s[..200.min(s.len())]
        );
    }
}
