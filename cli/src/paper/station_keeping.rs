//! `strato paper`'s "Station keeping" section and Fig. 20 (docs/scenario.md, "Reference: hold"):
//! the shipped scenarios/station_keeping.toml (hold a point at 20 km nose into a 10 m/s mean wind
//! with 1e-4 turbulence, SBAS GNSS and AHRS with their noise declared, 100 Hz) flown by both laws,
//! and the same file in a steady 5 m/s wind without turbulence or sensor noise (the goal of
//! station keeping: at most 0.5 m RMS). Reported: RMS |zeta_e| and |gamma_e| over the second half
//! and the peak |zeta_e| after the first 100 s; the figure shows the ground track around the point
//! and |zeta_e| against time.
use plotters::prelude::*;
use rayon::prelude::*;
use std::fmt::Write;
use std::path::Path;
use strato_core::{Law, Metrics, Scenario, Sensors, Simulation};

/// The shipped scenario, compiled in so `strato paper` runs from any directory.
const FILE: (&str, &str) = ("scenarios/station_keeping.toml", include_str!("../../../scenarios/station_keeping.toml"));
/// The figure file and its caption.
pub const FIGURE: (&str, &str) = (
    "fig20_station_keeping.svg",
    "Fig. 20: station keeping at 20 km into a 10 m/s wind with turbulence, SBAS/AHRS (scenarios/station_keeping.toml): \
     ground track around the point and |zeta_e| against time, both laws",
);
/// One trace point every this many samples (0.5 s at 100 Hz).
const EVERY: u64 = 50;
/// The peak is taken after the turn-in transient \[s\].
const SETTLED: f64 = 100.0;
const LAWS: [Law; 2] = [Law::Bnftsmc, Law::Bsmc];

/// One run: its metrics, its peak after [`SETTLED`] and its trace (t, north, east offsets, |zeta_e|).
struct Run {
    law: Law,
    steady: bool,
    metrics: Result<Metrics, String>,
    peak: f64,
    trace: Vec<[f64; 4]>,
}

/// The section's runs.
pub struct StationKeeping {
    runs: Vec<Run>,
    duration: f64,
}

/// The shipped file, parsed.
fn scenario() -> Result<Scenario, String> {
    crate::scenario_file::parse(FILE.1, FILE.0).map_err(|e| e.to_string())
}

/// The same mission in a steady 5 m/s wind of the same direction, without turbulence or noise.
fn steady(mut s: Scenario) -> Scenario {
    let speed = (s.wind.mean[0] * s.wind.mean[0] + s.wind.mean[1] * s.wind.mean[1]).sqrt();
    for i in 0..2 {
        s.wind.mean[i] *= 5.0 / speed;
    }
    s.wind.turbulence_probability = 0.0;
    s.wind.turbulence_sigma = 0.0;
    s.sensors = Sensors::default();
    s.controller.measurement_noise = [0.0; 6];
    s
}

fn fly(s: &Scenario, law: Law, steady: bool) -> Run {
    let mut s = *s;
    s.controller.law = law;
    let point = s.reference.point;
    let (mut peak, mut trace, mut k) = (0.0f64, Vec::new(), 0u64);
    let metrics = Simulation::new(&s).map_err(|e| e.to_string()).and_then(|mut sim| {
        sim.run(|x| {
            let e = x.e1.rows(0, 3).norm();
            if x.t >= SETTLED {
                peak = peak.max(e);
            }
            if k % EVERY == 0 {
                trace.push([x.t, x.x1[0] - point[0], x.x1[1] - point[1], e]);
            }
            k += 1;
        })
        .map_err(|e| e.to_string())
    });
    Run { law, steady, metrics, peak, trace }
}

impl StationKeeping {
    /// Flies both laws on the shipped file and on its steady variant.
    pub fn run() -> Result<Self, String> {
        let s = scenario()?;
        let cases: Vec<(Law, bool)> = [false, true].iter().flat_map(|&st| LAWS.map(|l| (l, st))).collect();
        let runs = cases.par_iter().map(|&(law, st)| fly(&if st { steady(s) } else { s }, law, st)).collect();
        Ok(Self { runs, duration: s.duration })
    }

    /// The number of runs.
    pub fn runs(&self) -> u64 {
        self.runs.len() as u64
    }

    /// The printed section.
    pub fn table(&self) -> String {
        let mut out = format!(
            "Station keeping ({}, {} s, 100 Hz): hold a point at 20 km nose into the wind; RMS over the second half,\n\
             peak |zeta_e| after {SETTLED} s\n",
            FILE.0, self.duration
        );
        let _ = writeln!(
            out,
            "  {:<8} {:<44} {:>12} {:>13} {:>12}",
            "law", "wind and sensors", "RMS |zeta_e|", "RMS |gamma_e|", "peak"
        );
        for r in &self.runs {
            let setting = if r.steady {
                "steady 5 m/s, no turbulence, no noise"
            } else {
                "10 m/s, turbulence 1e-4, SBAS/AHRS declared"
            };
            let cells = match &r.metrics {
                Ok(m) => format!("{:>10.3e} m {:>9.3e} rad {:>10.3e} m", m.rms_pos, m.rms_att, r.peak),
                Err(e) => format!("failed: {e}"),
            };
            let _ = writeln!(out, "  {:<8} {:<44} {cells}", r.law.name().to_uppercase(), setting);
        }
        out
    }

    /// Fig. 20: the ground track (east, north offsets from the point) and |zeta_e| against time
    /// of the shipped scenario's runs.
    pub fn figure(&self, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (1100, 520)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(
            "Fig. 20: station keeping at 20 km, 10 m/s wind, turbulence 1e-4, SBAS/AHRS (100 Hz)",
            ("sans-serif", 20),
        )?;
        let (left, right) = root.split_horizontally(480);
        let flown: Vec<&Run> = self.runs.iter().filter(|r| !r.steady).collect();
        let reach = flown
            .iter()
            .flat_map(|r| r.trace.iter().filter(|p| p[0] >= SETTLED).map(|p| p[1].abs().max(p[2].abs())))
            .fold(0.5f64, f64::max)
            * 1.1;
        let mut track = ChartBuilder::on(&left)
            .margin(15)
            .caption("ground track after 100 s (offset from the point)", ("sans-serif", 16))
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(-reach..reach, -reach..reach)?;
        track.configure_mesh().x_desc("east [m]").y_desc("north [m]").light_line_style(WHITE.mix(0.0)).draw()?;
        for r in &flown {
            let color = super::runs::law_color(r.law);
            let pts = r.trace.iter().filter(|p| p[0] >= SETTLED).map(|p| (p[2], p[1]));
            track.draw_series(LineSeries::new(pts, color.stroke_width(1)))?;
        }
        track.draw_series(std::iter::once(Cross::new((0.0, 0.0), 6, BLACK.stroke_width(2))))?;
        let top = flown.iter().flat_map(|r| r.trace.iter().map(|p| p[3])).fold(0.0f64, f64::max).max(1e-3) * 1.1;
        let mut err = ChartBuilder::on(&right)
            .margin(15)
            .caption("|zeta_e| against time", ("sans-serif", 16))
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..self.duration, 0.0..top)?;
        err.configure_mesh().x_desc("t [s]").y_desc("|zeta_e| [m]").light_line_style(WHITE.mix(0.0)).draw()?;
        for r in &flown {
            let color = super::runs::law_color(r.law);
            err.draw_series(LineSeries::new(r.trace.iter().map(|p| (p[0], p[3])), color.stroke_width(2)))?
                .label(r.law.name().to_uppercase())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], color.stroke_width(2)));
        }
        err.configure_series_labels().background_style(WHITE.mix(0.9)).border_style(BLACK).draw()?;
        root.present()?;
        Ok(())
    }
}
