//! "As deployed" in `strato paper`: both laws as a digital controller runs them (`sampled`
//! measurement: y held over each sample) with the paper's ESO and the discrete observer of
//! docs/control.md, from 5 Hz to 5 kHz. The table at 1 kHz, 100 Hz and 10 Hz, the figure of the
//! final position error and the velocity-estimate error against the sample rate, and the
//! statement of what they show, worded from the numbers of the run (nothing here is hard-coded
//! about the outcome). A run that core refuses (divergence) is reported as such, never as NaN.
use super::runs::{law_color, Finished, RunResult};
use crate::simulate::omega_text;
use plotters::prelude::*;
use std::path::Path;
use strato_core::{Law, ObserverKind, Scenario};

/// Sample rates of the sweep \[Hz\] (the figure).
pub const RATES_HZ: [f64; 10] = [5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0];
/// Rates of the table \[Hz\].
pub const TABLE_RATES_HZ: [f64; 3] = [1000.0, 100.0, 10.0];
/// Rate whose runs are also written as CSV \[Hz\] (what a flight computer runs).
pub const CSV_RATE_HZ: f64 = 100.0;
/// The figure's file and caption.
pub const FIGURE: (&str, &str) = (
    "fig18_sample_rate.svg",
    "Fig. 18 (as deployed): final position error and velocity-estimate error against the sample rate",
);

/// A number read off a finished run.
type Quantity = fn(&Finished) -> f64;

/// Every sampled run of `strato paper`.
pub struct Sweep {
    duration: f64,
    plant_step: f64,
    eso_bandwidth: f64,
    omega_o: [f64; 6],
    observers: Vec<ObserverKind>,
    runs: Vec<RunResult>,
}

const LAWS: [Law; 2] = [Law::Bnftsmc, Law::Bsmc];

fn observer_label(o: ObserverKind) -> &'static str {
    match o {
        ObserverKind::Discrete => "discrete",
        ObserverKind::Eso => "paper ESO",
    }
}

fn rate_label(rate: f64) -> String {
    if rate >= 1000.0 {
        format!("{} kHz", rate / 1000.0)
    } else {
        format!("{rate} Hz")
    }
}

fn ratio(x: f64) -> String {
    if x >= 1000.0 {
        format!("{x:.1e}")
    } else if x >= 10.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

impl Sweep {
    /// The sampled runs of `strato paper` over `base`.
    pub fn new(base: &Scenario, runs: Vec<RunResult>) -> Self {
        let mut observers: Vec<ObserverKind> = Vec::new();
        for r in &runs {
            if !observers.contains(&r.job.observer) {
                observers.push(r.job.observer);
            }
        }
        Self {
            duration: base.duration,
            plant_step: base.plant_step(),
            eso_bandwidth: base.controller.h * base.controller.l,
            omega_o: base.controller.omega_o,
            observers,
            runs,
        }
    }

    fn get(&self, law: Law, observer: ObserverKind, rate: f64) -> Option<&RunResult> {
        self.runs
            .iter()
            .find(|r| r.job.law == law && r.job.observer == observer && (1.0 / r.job.dt - rate).abs() < 1e-6 * rate)
    }

    fn finished(&self, law: Law, observer: ObserverKind, rate: f64) -> Option<&Finished> {
        self.get(law, observer, rate).and_then(|r| r.outcome.as_ref().ok())
    }

    /// The "As deployed" table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "As deployed: sampled measurement (a digital controller, y held over each sample), {} s; \
             the paper's ESO (h l = {} rad/s) and the discrete observer (omega_o = {})\n",
            self.duration,
            self.eso_bandwidth,
            omega_text(&self.omega_o)
        );
        let heads = [
            ("final |zeta_e|", "[m]"),
            ("IAE zeta_e", "[m s]"),
            ("IAE gamma_e", "[rad s]"),
            ("ITAE zeta_e", "[m s^2]"),
            ("ITAE gamma_e", "[rad s^2]"),
            ("ISE u_v", "[N^2 s]"),
            ("ISE u_w", "[N^2 m^2 s]"),
            ("vel. est. err", "[m/s]"),
        ];
        s += &format!("{:<9}{:<11}{:>8}", "law", "observer", "rate");
        for (h, _) in heads {
            s += &format!("{h:>15}");
        }
        s += &format!("\n{:<9}{:<11}{:>8}", "", "", "");
        for (_, u) in heads {
            s += &format!("{u:>15}");
        }
        s.push('\n');
        for law in LAWS {
            for &o in &self.observers {
                for rate in TABLE_RATES_HZ {
                    let Some(r) = self.get(law, o, rate) else { continue };
                    s += &format!("{:<9}{:<11}{:>8}", law.name().to_uppercase(), observer_label(o), rate_label(rate));
                    match &r.outcome {
                        Ok(f) => {
                            let m = &f.metrics;
                            for v in [
                                m.final_position_error(),
                                m.iae_pos,
                                m.iae_att,
                                m.itae_pos,
                                m.itae_att,
                                m.ise_force,
                                m.ise_torque,
                                f.velocity_error,
                            ] {
                                s += &format!("{:>15.4e}", v);
                            }
                        }
                        Err(e) => s += &format!("  {}", crate::simulate::refusal(e.t, &e.error)),
                    }
                    s.push('\n');
                }
            }
        }
        s += &format!(
            "vel. est. err: root mean square, over the samples with t >= {} s (the second half), of |x2 - x2_hat|\n\
             over the three position channels (x2: the earth-frame velocity; x2_hat: the estimate the law used).\n\
             At every rate the plant advances in RK4 substeps of at most {} s.\n",
            self.duration / 2.0,
            self.plant_step
        );
        s
    }

    fn describe(&self, law: Law, o: ObserverKind, rate: f64, what: fn(&Finished) -> f64, unit: &str) -> String {
        match self.get(law, o, rate).map(|r| &r.outcome) {
            Some(Ok(f)) => format!("{} {unit} at {}", sci(what(f)), rate_label(rate)),
            Some(Err(e)) => format!("a divergence at {} (refused at t = {:.1} s)", rate_label(rate), e.t),
            None => format!("no run at {}", rate_label(rate)),
        }
    }

    /// The slowest rate from which every faster rate of the sweep finished below `limit` \[m\].
    fn below_from(&self, law: Law, o: ObserverKind, limit: f64) -> Option<f64> {
        let mut from = None;
        for &rate in RATES_HZ.iter().rev() {
            match self.finished(law, o, rate) {
                Some(f) if f.metrics.final_position_error() < limit => from = Some(rate),
                _ => break,
            }
        }
        from
    }

    fn below_text(&self, law: Law, o: ObserverKind, limit: f64, limit_text: &str) -> String {
        let top = rate_label(RATES_HZ[RATES_HZ.len() - 1]);
        match self.below_from(law, o, limit) {
            Some(r) if r == RATES_HZ[0] => format!("below {limit_text} at every rate from {} to {top}", rate_label(r)),
            Some(r) => format!("below {limit_text} from {} to {top}", rate_label(r)),
            None => format!("not below {limit_text} even at {top}"),
        }
    }

    /// What the figure shows, in words, with the numbers of this run: one paragraph per line.
    pub fn statement(&self) -> Vec<String> {
        let mut out = vec!["What Fig. 18 shows (the numbers of this run):".to_string()];
        let fin = |f: &Finished| f.metrics.final_position_error();
        let vel = |f: &Finished| f.velocity_error;
        let shown = [5000.0, 1000.0, 100.0, 10.0, 5.0];
        for law in LAWS {
            for &o in &self.observers {
                let list: Vec<String> = shown.iter().map(|&r| self.describe(law, o, r, fin, "m")).collect();
                out.push(format!(
                    "- {} with the {}: final |zeta_e| {}; {} and {}.",
                    law.name().to_uppercase(),
                    observer_words(o),
                    list.join(", "),
                    self.below_text(law, o, 1e-3, "1 mm"),
                    self.below_text(law, o, 1.0, "1 m"),
                ));
            }
        }
        if self.observers.contains(&ObserverKind::Eso) && self.observers.contains(&ObserverKind::Discrete) {
            for rate in [1000.0, 100.0] {
                let pairs: Vec<String> = LAWS
                    .iter()
                    .filter_map(|&law| {
                        let e = self.finished(law, ObserverKind::Eso, rate)?;
                        let d = self.finished(law, ObserverKind::Discrete, rate)?;
                        Some(format!(
                            "{} {} m/s with the paper's ESO against {} m/s with the discrete observer \
                             (its final |zeta_e| is {} times the discrete observer's)",
                            law.name().to_uppercase(),
                            sci(vel(e)),
                            sci(vel(d)),
                            ratio(fin(e) / fin(d))
                        ))
                    })
                    .collect();
                if !pairs.is_empty() {
                    out.push(format!("- At {} the velocity-estimate error is {}.", rate_label(rate), pairs.join("; ")));
                }
            }
        }
        for &o in &self.observers {
            let warned: Vec<&RunResult> =
                RATES_HZ.iter().filter_map(|&r| self.get(LAWS[0], o, r)).filter(|r| r.advice.is_some()).collect();
            let rates: Vec<String> = warned.iter().map(|r| rate_label(1.0 / r.job.dt)).collect();
            out.push(match warned.first().and_then(|r| r.advice) {
                None => format!("- Core's sampling advice (the warning of `strato simulate`) stays silent for the {} at every rate.", observer_words(o)),
                Some(a) => format!(
                    "- Core's sampling advice (the warning of `strato simulate`) fires for the {} at {} of the {} rates ({}): it is meant for sample times <= {} s.",
                    observer_words(o),
                    rates.len(),
                    RATES_HZ.len(),
                    rates.join(", "),
                    a.max_sample_time
                ),
            });
        }
        let refused: Vec<String> = self
            .runs
            .iter()
            .filter_map(|r| {
                let e = r.outcome.as_ref().err()?;
                Some(format!(
                    "{} with the {} at {} ({})",
                    r.job.law.name().to_uppercase(),
                    observer_words(r.job.observer),
                    rate_label(1.0 / r.job.dt),
                    crate::simulate::refusal(e.t, &e.error)
                ))
            })
            .collect();
        out.push(if refused.is_empty() {
            "- No run diverged.".to_string()
        } else {
            format!(
                "- Refused by the divergence guard (marked x in the figure, not plotted as a value): {}.",
                refused.join("; ")
            )
        });
        out
    }

    /// Fig. 18: two log-log panels against the sample rate, the legend beside them.
    pub fn figure(&self, path: &Path) -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (1000, 900)).into_drawing_area();
        root.fill(&WHITE)?;
        let root = root.titled(
            &format!("Fig. 18: as deployed (sampled, {} s): the paper's ESO and the discrete observer", self.duration),
            ("sans-serif", 20),
        )?;
        let (charts, legend) = root.split_horizontally(790);
        let panels = charts.split_evenly((2, 1));
        let series: Vec<(Law, ObserverKind)> =
            LAWS.iter().flat_map(|&l| self.observers.iter().map(move |&o| (l, o))).collect();
        let any_refused = self.runs.iter().any(|r| r.outcome.is_err());
        let quantities: [(&str, Quantity); 2] = [
            ("final |zeta_e| [m]", |f| f.metrics.final_position_error()),
            ("velocity-estimate error, RMS over the second half [m/s]", |f| f.velocity_error),
        ];
        let (x0, x1) = (RATES_HZ[0] * 0.8, RATES_HZ[RATES_HZ.len() - 1] * 1.25);
        for (area, (ylabel, value)) in panels.iter().zip(quantities) {
            let values: Vec<f64> = self
                .runs
                .iter()
                .filter_map(|r| r.outcome.as_ref().ok().map(value))
                .filter(|v| v.is_finite() && *v > 0.0)
                .collect();
            let lo = values.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let (lo, hi) = if lo.is_finite() { (lo / 3.0, hi * 30.0) } else { (1e-6, 1.0) };
            // Refused runs are drawn as crosses on a row above every value.
            let refused_y = hi / 3.0;
            let mut chart = ChartBuilder::on(area)
                .margin(10)
                .x_label_area_size(40)
                .y_label_area_size(80)
                .build_cartesian_2d((x0..x1).log_scale(), (lo..hi).log_scale())?;
            chart
                .configure_mesh()
                .x_desc("sample rate [Hz]")
                .y_desc(ylabel)
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{y:.0e}"))
                .light_line_style(WHITE.mix(0.0))
                .draw()?;
            for (i, &(law, o)) in series.iter().enumerate() {
                let color = law_color(law);
                let pts: Vec<(f64, Option<f64>)> = RATES_HZ
                    .iter()
                    .map(|&rate| (rate, self.finished(law, o, rate).map(value).filter(|v| v.is_finite() && *v > 0.0)))
                    .collect();
                // One line per stretch of consecutive finished rates.
                for stretch in pts.split(|(_, v)| v.is_none()) {
                    let seg: Vec<(f64, f64)> = stretch.iter().filter_map(|&(r, v)| Some((r, v?))).collect();
                    let style = color.stroke_width(2);
                    if o == ObserverKind::Eso {
                        chart.draw_series(DashedLineSeries::new(seg.clone(), 8, 5, style))?;
                        chart.draw_series(seg.iter().map(|&p| TriangleMarker::new(p, 5, color.filled())))?;
                    } else {
                        chart.draw_series(LineSeries::new(seg.clone(), style))?;
                        chart.draw_series(seg.iter().map(|&p| Circle::new(p, 4, color.filled())))?;
                    }
                }
                // Refused runs: a cross per series, spread a little so coincident ones stay visible.
                let spread = 1.0 + 0.08 * (i as f64 - (series.len() as f64 - 1.0) / 2.0);
                for &rate in &RATES_HZ {
                    if let Some(Err(_)) = self.get(law, o, rate).map(|r| &r.outcome) {
                        chart.draw_series(std::iter::once(Cross::new(
                            (rate * spread, refused_y),
                            6,
                            color.stroke_width(2),
                        )))?;
                    }
                }
            }
            for &rate in &RATES_HZ {
                if self.runs.iter().any(|r| (1.0 / r.job.dt - rate).abs() < 1e-6 * rate && r.outcome.is_err()) {
                    chart.draw_series(std::iter::once(Text::new(
                        "diverged",
                        (rate * 1.25, refused_y * 1.3),
                        ("sans-serif", 13),
                    )))?;
                }
            }
        }
        // The legend, by hand: line style and marker tell the observer, colour the law.
        let mut y = 80;
        for &(law, o) in &series {
            let color = law_color(law);
            let style = color.stroke_width(2);
            if o == ObserverKind::Eso {
                for x in [10, 24] {
                    legend.draw(&PathElement::new(vec![(x, y), (x + 9, y)], style))?;
                }
                legend.draw(&TriangleMarker::new((22, y), 5, color.filled()))?;
            } else {
                legend.draw(&PathElement::new(vec![(10, y), (34, y)], style))?;
                legend.draw(&Circle::new((22, y), 4, color.filled()))?;
            }
            legend.draw(&Text::new(law.name().to_uppercase(), (42, y - 14), ("sans-serif", 14)))?;
            legend.draw(&Text::new(observer_words(o), (42, y + 2), ("sans-serif", 14)))?;
            y += 46;
        }
        if any_refused {
            legend.draw(&Cross::new((22, y), 6, BLACK.stroke_width(2)))?;
            legend.draw(&Text::new("diverged:", (42, y - 14), ("sans-serif", 14)))?;
            legend.draw(&Text::new("run refused", (42, y + 2), ("sans-serif", 14)))?;
        }
        root.present()?;
        Ok(())
    }
}

fn observer_words(o: ObserverKind) -> &'static str {
    match o {
        ObserverKind::Eso => "paper's ESO",
        ObserverKind::Discrete => "discrete observer",
    }
}
