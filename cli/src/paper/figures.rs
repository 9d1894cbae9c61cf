//! The paper's figures 4-17 as SVG (docs/scenario.md, "Figures"): both laws together, the reference
//! dashed, the actuator limits dashed green. Data are the decimated samples of each run.
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use strato_core::{Sample, AXES, INPUTS};

/// Decimated samples of one run.
pub struct Trace {
    /// Law name shown in the legend.
    pub label: String,
    /// Line colour.
    pub color: RGBColor,
    /// Rows of `Sample::values()`.
    pub rows: Vec<[f64; 83]>,
}

/// Column index of a sample field by name.
pub fn col(name: &str) -> usize {
    Sample::COLUMNS.iter().position(|c| *c == name).unwrap_or_else(|| panic!("no column {name}"))
}

/// One figure: its file, its caption in the report, the title drawn in the image and what it plots.
struct Figure {
    file: &'static str,
    caption: &'static str,
    title: &'static str,
    draw: Draw,
}

/// What a figure plots.
#[derive(Clone, Copy)]
enum Draw {
    /// The trajectory in 3-D (x, altitude, y).
    Trajectory3d,
    /// The x-z and y-z projections.
    Projections,
    /// One panel per channel of a subsystem (`first` = 0 for position, 3 for attitude), in `units`.
    Panels { plot: Plot, first: usize, units: &'static str },
}

/// The quantity a panel of channel `n` plots.
#[derive(Clone, Copy)]
enum Plot {
    /// `{prefix}n` with its reference `{prefix}n_d` dashed ("" the pose, "d" its rate).
    Tracking(&'static str),
    /// The tracking error `e_n`.
    Error,
    /// The input `u_n` (n an input name) with its saturation limits.
    Input,
    /// The observer's rate error `esterr_dn`.
    ObserverError,
    /// The disturbance `D_n` with its estimate `Dhat_n` dashed.
    Disturbance,
}

const POSITION: usize = 0;
const ATTITUDE: usize = 3;

const fn panels(plot: Plot, first: usize, units: &'static str) -> Draw {
    Draw::Panels { plot, first, units }
}

/// Figures 4-17 in the order of the report.
#[rustfmt::skip] // one figure per line
const FIGURES: [Figure; 14] = [
    Figure { file: "fig04_trajectory_3d.svg", caption: "Fig. 4: trajectory tracking in 3-D", title: "Fig. 4: trajectory tracking in three-dimensional space", draw: Draw::Trajectory3d },
    Figure { file: "fig05_projections.svg", caption: "Fig. 5: x-z and y-z projections", title: "Fig. 5: projections on the x-z and y-z planes (altitude = -z)", draw: Draw::Projections },
    Figure { file: "fig06_position.svg", caption: "Fig. 6: position tracking", title: "Fig. 6: position tracking", draw: panels(Plot::Tracking(""), POSITION, "m") },
    Figure { file: "fig07_attitude.svg", caption: "Fig. 7: attitude tracking", title: "Fig. 7: attitude tracking", draw: panels(Plot::Tracking(""), ATTITUDE, "rad") },
    Figure { file: "fig08_position_error.svg", caption: "Fig. 8: position tracking errors", title: "Fig. 8: position tracking errors", draw: panels(Plot::Error, POSITION, "m") },
    Figure { file: "fig09_attitude_error.svg", caption: "Fig. 9: attitude tracking errors", title: "Fig. 9: attitude tracking errors", draw: panels(Plot::Error, ATTITUDE, "rad") },
    Figure { file: "fig10_linear_velocity.svg", caption: "Fig. 10: linear velocity tracking (x2 = earth-frame rates)", title: "Fig. 10: linear velocity tracking", draw: panels(Plot::Tracking("d"), POSITION, "m/s") },
    Figure { file: "fig11_angular_velocity.svg", caption: "Fig. 11: angular velocity tracking (Euler rates)", title: "Fig. 11: angular velocity tracking", draw: panels(Plot::Tracking("d"), ATTITUDE, "rad/s") },
    Figure { file: "fig12_forces.svg", caption: "Fig. 12: force inputs sat(u) with the saturation limits", title: "Fig. 12: force inputs", draw: panels(Plot::Input, POSITION, "N") },
    Figure { file: "fig13_torques.svg", caption: "Fig. 13: torque inputs sat(u) with the saturation limits", title: "Fig. 13: torque inputs", draw: panels(Plot::Input, ATTITUDE, "N m") },
    Figure { file: "fig14_observer_error_position.svg", caption: "Fig. 14: ESO errors, position subsystem", title: "Fig. 14: observation errors of the ESO, position subsystem", draw: panels(Plot::ObserverError, POSITION, "m/s") },
    Figure { file: "fig15_observer_error_attitude.svg", caption: "Fig. 15: ESO errors, attitude subsystem", title: "Fig. 15: observation errors of the ESO, attitude subsystem", draw: panels(Plot::ObserverError, ATTITUDE, "rad/s") },
    Figure { file: "fig16_disturbance_position.svg", caption: "Fig. 16: disturbance and its estimate, position subsystem", title: "Fig. 16: disturbance D and estimate D_hat, position subsystem", draw: panels(Plot::Disturbance, POSITION, "m/s^2") },
    Figure { file: "fig17_disturbance_attitude.svg", caption: "Fig. 17: disturbance and its estimate, attitude subsystem", title: "Fig. 17: disturbance D and estimate D_hat, attitude subsystem", draw: panels(Plot::Disturbance, ATTITUDE, "rad/s^2") },
];

struct Panel {
    ylabel: String,
    /// Column plotted for every trace.
    column: usize,
    /// Reference column drawn dashed from the first trace.
    reference: Option<usize>,
    /// A second per-trace column drawn dashed (an estimate next to the truth).
    estimate: Option<usize>,
    /// Horizontal limits.
    limits: Option<(f64, f64)>,
}

impl Plot {
    /// The panel of channel `i` (0..6) of u or the pose.
    fn panel(self, i: usize, units: &str, u_min: &[f64; 6], u_max: &[f64; 6]) -> Panel {
        let n = AXES[i];
        let (label, column) = match self {
            Plot::Tracking(prefix) => (n.to_string(), format!("{prefix}{n}")),
            Plot::Error => (format!("e_{n}"), format!("e_{n}")),
            Plot::Input => (INPUTS[i].to_string(), format!("u_{}", INPUTS[i])),
            Plot::ObserverError => (format!("x2 - x2_hat, d{n}"), format!("esterr_d{n}")),
            Plot::Disturbance => (format!("D_{n}"), format!("D_{n}")),
        };
        Panel {
            ylabel: format!("{label} [{units}]"),
            reference: matches!(self, Plot::Tracking(_)).then(|| col(&format!("{column}_d"))),
            column: col(&column),
            estimate: matches!(self, Plot::Disturbance).then(|| col(&format!("Dhat_{n}"))),
            limits: matches!(self, Plot::Input).then(|| (u_min[i], u_max[i])),
        }
    }
}

const REF: RGBColor = RGBColor(0, 0, 0);
const LIMIT: RGBColor = RGBColor(0, 150, 0);

type Res = Result<(), Box<dyn std::error::Error>>;
type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
type Chart2d<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-12 * hi.abs().max(1.0)).max(1e-15);
    (lo - pad, hi + pad)
}

/// A white SVG canvas of `size` with `title` on top; the returned area is below the title.
fn canvas<'a>(path: &'a Path, size: (u32, u32), title: &str) -> Result<Area<'a>, Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    Ok(root.titled(title, ("sans-serif", 20))?)
}

/// The legend's sample of a line in `style`.
fn key<S: Into<ShapeStyle> + Copy + 'static>(style: S) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style)
}

/// A 2-D chart with its mesh and axis labels, lines only (no light grid).
fn chart_2d<'a, 'b>(
    area: &'a Area<'b>,
    x: (f64, f64),
    y: (f64, f64),
    x_desc: &str,
    y_desc: &str,
) -> Result<Chart2d<'a, 'b>, Box<dyn std::error::Error>> {
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(80)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)?;
    chart.configure_mesh().x_desc(x_desc).y_desc(y_desc).light_line_style(WHITE.mix(0.0)).draw()?;
    Ok(chart)
}

/// The first trace's reference, dashed black; `point` gives a row's (x, y).
fn draw_reference(chart: &mut Chart2d, traces: &[Trace], point: impl Fn(&[f64; 83]) -> (f64, f64) + Clone) -> Res {
    if let Some(t) = traces.first() {
        chart
            .draw_series(DashedLineSeries::new(t.rows.iter().map(point), 6, 4, REF.stroke_width(1)))?
            .label("reference")
            .legend(key(REF));
    }
    Ok(())
}

/// One trace, solid in its colour and labelled with its law; `point` gives a row's (x, y).
fn draw_trace(chart: &mut Chart2d, t: &Trace, point: impl Fn(&[f64; 83]) -> (f64, f64)) -> Res {
    chart
        .draw_series(LineSeries::new(t.rows.iter().map(point), t.color.stroke_width(1)))?
        .label(t.label.as_str())
        .legend(key(t.color));
    Ok(())
}

fn panels_figure(path: &Path, title: &str, traces: &[Trace], panels: &[Panel]) -> Res {
    let root = canvas(path, (900, 260 * panels.len() as u32 + 40), title)?;
    let areas = root.split_evenly((panels.len(), 1));
    let t_end = traces.iter().flat_map(|t| t.rows.last().map(|r| r[0])).fold(1e-9, f64::max);
    for (area, p) in areas.iter().zip(panels) {
        let mut cols: Vec<usize> = vec![p.column];
        cols.extend(p.reference);
        cols.extend(p.estimate);
        let mut ys: Vec<f64> =
            traces.iter().flat_map(|t| t.rows.iter().flat_map(|r| cols.iter().map(move |&c| r[c]))).collect();
        if let Some((lo, hi)) = p.limits {
            ys.push(lo * 1.05);
            ys.push(hi * 1.05);
        }
        let mut chart = chart_2d(area, (0.0, t_end), range(ys.into_iter()), "t [s]", p.ylabel.as_str())?;
        if let Some(rc) = p.reference {
            draw_reference(&mut chart, traces, |r| (r[0], r[rc]))?;
        }
        for t in traces {
            draw_trace(&mut chart, t, |r| (r[0], r[p.column]))?;
            if let Some(ec) = p.estimate {
                let light = t.color.mix(0.6);
                chart
                    .draw_series(DashedLineSeries::new(
                        t.rows.iter().map(|r| (r[0], r[ec])),
                        5,
                        3,
                        light.stroke_width(1),
                    ))?
                    .label(format!("{} estimate", t.label))
                    .legend(key(light));
            }
        }
        if let Some((lo, hi)) = p.limits {
            for v in [lo, hi] {
                chart.draw_series(DashedLineSeries::new(vec![(0.0, v), (t_end, v)], 8, 5, LIMIT.stroke_width(1)))?;
            }
            chart
                .draw_series(std::iter::once(PathElement::new(vec![(0.0, hi), (0.0, hi)], LIMIT)))?
                .label("saturation limit")
                .legend(key(LIMIT));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    root.present()?;
    Ok(())
}

fn projection(path: &Path, title: &str, traces: &[Trace]) -> Res {
    let root = canvas(path, (1000, 460), title)?;
    let halves = root.split_evenly((1, 2));
    for (area, (xc, name)) in halves.iter().zip([(col("x"), "x [m]"), (col("y"), "y [m]")]) {
        let zc = col("z");
        let xd = if xc == col("x") { col("x_d") } else { col("y_d") };
        let all = || traces.iter().flat_map(|t| t.rows.iter());
        let x = range(all().flat_map(|r| [r[xc], r[xd]]));
        let h = range(all().flat_map(|r| [-r[zc], -r[col("z_d")]]));
        let mut chart = chart_2d(area, x, h, name, "altitude [m]")?;
        draw_reference(&mut chart, traces, |r| (r[xd], -r[col("z_d")]))?;
        for t in traces {
            draw_trace(&mut chart, t, |r| (r[xc], -r[zc]))?;
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    }
    root.present()?;
    Ok(())
}

fn trajectory_3d(path: &Path, title: &str, traces: &[Trace]) -> Res {
    let root = canvas(path, (900, 700), title)?;
    let all = || traces.iter().flat_map(|t| t.rows.iter());
    let (x0, x1) = range(all().flat_map(|r| [r[col("x")], r[col("x_d")]]));
    let (y0, y1) = range(all().flat_map(|r| [r[col("y")], r[col("y_d")]]));
    let (h0, h1) = range(all().flat_map(|r| [-r[col("z")], -r[col("z_d")]]));
    let mut chart = ChartBuilder::on(&root).margin(20).build_cartesian_3d(x0..x1, h0..h1, y0..y1)?;
    chart.with_projection(|mut p| {
        p.pitch = 0.45;
        p.yaw = 0.6;
        p.scale = 0.85;
        p.into_matrix()
    });
    chart.configure_axes().draw()?;
    if let Some(t) = traces.first() {
        chart
            .draw_series(LineSeries::new(
                t.rows.iter().map(|r| (r[col("x_d")], -r[col("z_d")], r[col("y_d")])),
                REF.stroke_width(1),
            ))?
            .label("reference (x, altitude, y)")
            .legend(key(REF));
    }
    for t in traces {
        let color = t.color;
        chart
            .draw_series(LineSeries::new(
                t.rows.iter().map(|r| (r[col("x")], -r[col("z")], r[col("y")])),
                color.stroke_width(2),
            ))?
            .label(t.label.as_str())
            .legend(key(color));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    root.present()?;
    Ok(())
}

/// Writes figures 4-17 into `dir` and returns (file name, caption) for the report.
pub fn write_all(
    dir: &Path,
    traces: &[Trace],
    u_max: &[f64; 6],
    u_min: &[f64; 6],
) -> Result<Vec<(String, String)>, Box<dyn std::error::Error>> {
    for f in &FIGURES {
        let path = dir.join(f.file);
        match f.draw {
            Draw::Trajectory3d => trajectory_3d(&path, f.title, traces)?,
            Draw::Projections => projection(&path, f.title, traces)?,
            Draw::Panels { plot, first, units } => {
                let panels: Vec<Panel> = (first..first + 3).map(|i| plot.panel(i, units, u_min, u_max)).collect();
                panels_figure(&path, f.title, traces, &panels)?
            }
        }
    }
    Ok(FIGURES.iter().map(|f| (f.file.to_string(), f.caption.to_string())).collect())
}
