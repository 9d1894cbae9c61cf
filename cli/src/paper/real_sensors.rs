//! `strato paper`'s "With real sensors" section and Fig. 19 (docs/control.md, "Measurement
//! noise"): the paper scenario as deployed at 100 Hz (sampled, discrete observer, paper gains),
//! white noise of a GNSS class on position and of an AHRS on attitude. Each law runs with the
//! default bandwidth, with the sensor's noise declared (the observer's Kalman gains), and with the
//! noise declared and e1 formed from the observer's estimate (`error_source = "estimate"`).
//! Reported: RMS |zeta_e| and |gamma_e| over the second half, the mean of several noise seeds.
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use rayon::prelude::*;
use std::fmt::Write;
use std::path::Path;
use strato_core::{AttitudeSensor, ErrorSource, Law, Measurement, PositionSensor, Scenario, Sensors, Simulation};

/// Noise seeds per table entry.
const SEEDS: u64 = 4;
/// Noise seeds per figure point.
const FIGURE_SEEDS: u64 = 2;
/// Position noise std of the figure's points \[m\].
const FIGURE_STD: [f64; 8] = [0.01, 0.02, 0.05, 0.1, 0.2, 0.4, 1.0, 2.5];
/// The sample time of the section \[s\].
const DT: f64 = 0.01;

/// The figure file and its caption.
pub const FIGURE: (&str, &str) = (
    "fig19_noise.svg",
    "Fig. 19: RMS position error over the second half against position noise std (100 Hz, AHRS attitude), both laws, \
     default and declared-noise gains",
);

/// How the controller is set for the sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Gains {
    /// omega_o = 20 rad/s on every channel, nothing declared.
    Default,
    /// measurement_noise = the sensor's std.
    Declared,
    /// Declared, and e1 from the observer's estimate.
    DeclaredEstimate,
}

const GAINS: [Gains; 3] = [Gains::Default, Gains::Declared, Gains::DeclaredEstimate];
const LAWS: [Law; 2] = [Law::Bnftsmc, Law::Bsmc];
const SENSORS: [PositionSensor; 3] = [PositionSensor::Rtk, PositionSensor::Sbas, PositionSensor::Gps];

impl Gains {
    fn label(self) -> &'static str {
        match self {
            Gains::Default => "defaults (omega_o = 20)",
            Gains::Declared => "declared noise",
            Gains::DeclaredEstimate => "declared, e1 from x1_hat",
        }
    }
}

/// One run: a law, a position noise std, the gains and a seed.
#[derive(Debug, Clone, Copy)]
struct Case {
    law: Law,
    position_std: f64,
    gains: Gains,
    seed: u64,
}

impl Case {
    fn scenario(&self, base: &Scenario) -> Scenario {
        let mut sc = Scenario { dt: DT, measurement: Measurement::Sampled, ..*base };
        sc.controller.law = self.law;
        sc.sensors = Sensors {
            position_std: Some([self.position_std; 3]),
            attitude: Some(AttitudeSensor::Ahrs),
            ..Sensors::default()
        };
        sc.noise.seed = self.seed;
        if self.gains != Gains::Default {
            sc.controller.measurement_noise = sc.sensors.std();
        }
        if self.gains == Gains::DeclaredEstimate {
            sc.controller.error_source = ErrorSource::Estimate;
        }
        sc
    }
}

/// The mean RMS errors of the seeds of one entry, and how many runs diverged.
#[derive(Debug, Clone, Copy, Default)]
struct Entry {
    rms_pos: f64,
    rms_att: f64,
    diverged: u64,
    runs: u64,
}

impl Entry {
    fn text(&self) -> (String, String) {
        if self.diverged == self.runs {
            return ("lost (diverged)".into(), "-".into());
        }
        let lost =
            if self.diverged > 0 { format!(" ({} of {} diverged)", self.diverged, self.runs) } else { String::new() };
        (format!("{:.3e}{lost}", self.rms_pos), format!("{:.3e}", self.rms_att))
    }
}

/// The section's results.
pub struct Study {
    duration: f64,
    /// (law, sensor, gains) -> entry.
    table: Vec<(Law, PositionSensor, Gains, Entry)>,
    /// (law, gains, std) -> entry.
    curve: Vec<(Law, Gains, f64, Entry)>,
}

fn entry(runs: &[Option<(f64, f64)>]) -> Entry {
    let ok: Vec<(f64, f64)> = runs.iter().flatten().copied().collect();
    let n = ok.len().max(1) as f64;
    Entry {
        rms_pos: ok.iter().map(|r| r.0).sum::<f64>() / n,
        rms_att: ok.iter().map(|r| r.1).sum::<f64>() / n,
        diverged: (runs.len() - ok.len()) as u64,
        runs: runs.len() as u64,
    }
}

/// Runs every case through rayon; `base` gives the duration and the airship.
pub fn run(base: &Scenario) -> Study {
    let cases_of =
        |law, std, gains, seeds: u64| (1..=seeds).map(move |seed| Case { law, position_std: std, gains, seed });
    let mut keys = Vec::new();
    let mut cases = Vec::new();
    for law in LAWS {
        for sensor in SENSORS {
            for gains in GAINS {
                keys.push((law, sensor, gains));
                cases.extend(cases_of(law, sensor.std()[0], gains, SEEDS));
            }
        }
    }
    let mut curve_keys = Vec::new();
    let mut curve_cases = Vec::new();
    for law in LAWS {
        for gains in GAINS {
            for std in FIGURE_STD {
                curve_keys.push((law, gains, std));
                curve_cases.extend(cases_of(law, std, gains, FIGURE_SEEDS));
            }
        }
    }
    let all: Vec<Case> = cases.iter().chain(&curve_cases).copied().collect();
    let runs: Vec<Option<(f64, f64)>> = all
        .par_iter()
        .map(|c| Simulation::new(&c.scenario(base)).ok()?.run(|_| {}).ok().map(|m| (m.rms_pos, m.rms_att)))
        .collect();
    let (table_runs, curve_runs) = runs.split_at(cases.len());
    let table =
        keys.into_iter().zip(table_runs.chunks(SEEDS as usize)).map(|((l, s, g), r)| (l, s, g, entry(r))).collect();
    let curve = curve_keys
        .into_iter()
        .zip(curve_runs.chunks(FIGURE_SEEDS as usize))
        .map(|((l, g, s), r)| (l, g, s, entry(r)))
        .collect();
    Study { duration: base.duration, table, curve }
}

fn sensor_label(s: PositionSensor) -> String {
    let name = match s {
        PositionSensor::Rtk => "RTK",
        PositionSensor::Sbas => "SBAS",
        PositionSensor::Gps => "GPS",
    };
    format!("{name} ({} m)", s.std()[0])
}

impl Study {
    /// The number of runs the section took.
    pub fn runs(&self) -> u64 {
        self.table.iter().map(|e| e.3.runs).chain(self.curve.iter().map(|e| e.3.runs)).sum()
    }

    fn get(&self, law: Law, sensor: PositionSensor, gains: Gains) -> Entry {
        self.table.iter().find(|e| (e.0, e.1, e.2) == (law, sensor, gains)).map(|e| e.3).unwrap_or_default()
    }

    /// The printed table and the sentences under it.
    pub fn table(&self) -> String {
        let mut out = format!(
            "With real sensors: the paper scenario sampled at 100 Hz (discrete observer, paper gains), {} s, white noise of a \
             GNSS class on position and an AHRS on attitude (0.0035, 0.0035, 0.017 rad); RMS over t >= {} s, mean of {SEEDS} \
             noise seeds\n",
            self.duration,
            self.duration / 2.0
        );
        let _ = writeln!(
            out,
            "{:<16} {:<8} {:<26} {:>24} {:>18}",
            "position sensor", "law", "gains", "RMS |zeta_e| [m]", "RMS |gamma_e| [rad]"
        );
        for sensor in SENSORS {
            for law in LAWS {
                for gains in GAINS {
                    let (p, a) = self.get(law, sensor, gains).text();
                    let _ = writeln!(
                        out,
                        "{:<16} {:<8} {:<26} {p:>24} {a:>18}",
                        sensor_label(sensor),
                        law.name().to_uppercase(),
                        gains.label()
                    );
                }
            }
        }
        out.push_str(
            "gains: defaults = omega_o 20 rad/s on every channel; declared noise = controller.measurement_noise set to the \
             sensor's std (steady-state Kalman gains, disturbance_rate at its default); e1 from x1_hat = also \
             controller.error_source = \"estimate\".\n",
        );
        for law in LAWS {
            let line: Vec<String> = SENSORS
                .iter()
                .map(|&s| {
                    let (d, k) = (self.get(law, s, Gains::Default), self.get(law, s, Gains::Declared));
                    let e = self.get(law, s, Gains::DeclaredEstimate);
                    format!(
                        "{}: {} with the defaults, {} declared, {} with e1 from x1_hat",
                        sensor_label(s),
                        short(&d),
                        short(&k),
                        short(&e)
                    )
                })
                .collect();
            let _ = writeln!(out, "- {} RMS |zeta_e|: {}.", law.name().to_uppercase(), line.join("; "));
        }
        out
    }

    /// Fig. 19.
    pub fn figure(&self, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (1000, 620)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!(
                "Fig. 19: with real sensors (100 Hz, AHRS attitude, {} s): RMS |zeta_e| over the second half",
                self.duration
            ),
            ("sans-serif", 20),
        )?;
        let values: Vec<f64> = self.curve.iter().map(|c| c.3.rms_pos).filter(|v| v.is_finite() && *v > 0.0).collect();
        let lo = values.iter().cloned().fold(f64::INFINITY, f64::min) / 2.0;
        let hi = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max) * 3.0;
        let (x0, x1) = (FIGURE_STD[0] * 0.8, FIGURE_STD[FIGURE_STD.len() - 1] * 1.25);
        let mut chart = ChartBuilder::on(&root)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d((x0..x1).log_scale(), (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("position noise std per axis [m]")
            .y_desc("RMS |zeta_e| [m]")
            .x_label_formatter(&|x| format!("{x}"))
            .y_label_formatter(&|y| format!("{y:.0e}"))
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for law in LAWS {
            let color = super::runs::law_color(law);
            for gains in GAINS {
                let pts: Vec<(f64, f64)> = self
                    .curve
                    .iter()
                    .filter(|c| c.0 == law && c.1 == gains && c.3.diverged < c.3.runs)
                    .map(|c| (c.2, c.3.rms_pos))
                    .collect();
                let style = color.stroke_width(2);
                let label = format!("{} {}", law.name().to_uppercase(), gains.label());
                // One dash pattern per gains, in the plot and its legend entry.
                let (dash, gap) = match gains {
                    Gains::Default => (8, 5),
                    Gains::Declared => (1000, 0),
                    Gains::DeclaredEstimate => (2, 4),
                };
                chart.draw_series(DashedLineSeries::new(pts.clone(), dash, gap, style))?.label(label).legend(
                    move |(x, y)| {
                        DashedPathElement::new(vec![(x, y), (x + 24, y)], dash.min(24), gap, color.stroke_width(2))
                    },
                );
                chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperLeft)
            .draw()?;
        root.present()?;
        Ok(())
    }
}

fn short(e: &Entry) -> String {
    if e.diverged == e.runs {
        "lost".into()
    } else {
        format!("{:.2e} m", e.rms_pos)
    }
}
