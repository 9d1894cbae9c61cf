//! `strato score`: core's metrics of a closed loop run elsewhere (an FMU co-simulation, a flight
//! log), from its trace, so that no importer needs its own copy of them. The trace is a CSV read
//! by column name (docs/scenario.md, "Traces for `strato score`"; [`FORMAT`] is the help text):
//! `t`, the tracking error `e.x..e.psi` (or `e_x..e_psi`), the applied sat(u) `u.Fx..u.Mz` (or
//! `u_Fx..u_Mz`) and optionally `h`, the interval each sample was held; other columns are
//! ignored. One row per sample, then one final row with the u columns (and h) empty: the end
//! time and the final tracking error. So the CSV of `strato simulate --csv` scores as that run.
use strato_core::{Metrics, MetricsAccumulator, Vector6, AXES, INPUTS};

/// The trace format, as `strato score --help` prints it.
pub const FORMAT: &str = "\
The trace is a CSV with a header line; columns are found by name, others are ignored:
  t                 the sample time t_k [s]
  h                 optional: the interval sample k was held [s] (> 0)
  e.x ... e.psi     the tracking error e1 = x1 - x1_d at t_k [m, rad] (or e_x ... e_psi)
  u.Fx ... u.Mz     the applied input sat(u_k) [N, N m] (or u_Fx ... u_Mz)
One row per sample, in time order. The last row is the final row: the end time t_end and the
final error e1(t_end), with the u columns (and h) empty; nothing may follow it. The RMS errors
are taken over the second half of the trace (t >= t_0 + span / 2), as in a simulated run.
Without an h column the intervals are the steps between the times: when every t_k lies on the
grid t_0 + k h (h = t_1 - t_0, to h/1000), times are taken on that grid, so the CSV of
`strato simulate --csv` (rows every step, times rounded to the grid) scores bit for bit as
`strato simulate --json`. The CSVs of `strato paper` hold a row every --csv-interval: their
metrics are those of the samples in the file.
Example (the exchange form, as an FMU master writes it):
  t,h,e.x,e.y,e.z,e.phi,e.theta,e.psi,u.Fx,u.Fy,u.Fz,u.Mx,u.My,u.Mz
  0,0.01,-3,0,0,0,0,0,50000,-1200,-400,0,15,-80
  ...
  200,,1.2e-4,-9e-5,3e-5,1e-6,-2e-6,4e-6,,,,,,";

/// The header of the exchange form (`t,h,e.x..e.psi,u.Fx..u.Mz`).
pub fn header() -> String {
    let mut h = vec!["t".to_string(), "h".to_string()];
    h.extend(AXES.iter().map(|a| format!("e.{a}")));
    h.extend(INPUTS.iter().map(|i| format!("u.{i}")));
    h.join(",")
}

/// Where the columns a trace needs are.
struct Columns {
    t: usize,
    h: Option<usize>,
    e: [usize; 6],
    u: [usize; 6],
    count: usize,
}

impl Columns {
    fn find(header: &str) -> Result<Self, String> {
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let index = |forms: &[String]| names.iter().position(|n| forms.iter().any(|f| f == n));
        let need =
            |forms: [String; 2]| index(&forms).ok_or_else(|| format!("no column {} (or {})", forms[0], forms[1]));
        let t = index(&["t".into()]).ok_or("no column t")?;
        let mut e = [0; 6];
        let mut u = [0; 6];
        for i in 0..6 {
            e[i] = need([format!("e.{}", AXES[i]), format!("e_{}", AXES[i])])?;
            u[i] = need([format!("u.{}", INPUTS[i]), format!("u_{}", INPUTS[i])])?;
        }
        Ok(Self { t, h: index(&["h".into()]), e, u, count: names.len() })
    }
}

/// One parsed sample row.
struct Row {
    t: f64,
    h: Option<f64>,
    e: Vector6,
    u: Vector6,
}

/// The metrics of a trace (see [`FORMAT`]); errors name the line.
pub fn score(text: &str, origin: &str) -> Result<Metrics, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let cols = match lines.next() {
        Some((_, h)) => Columns::find(h),
        None => Err("empty".into()),
    }
    .map_err(|e| format!("{origin}: line 1: {e}; the header names t, e.x..e.psi, u.Fx..u.Mz (e.g. {})", header()))?;
    let mut rows = Vec::new();
    let mut end: Option<(usize, f64, Vector6)> = None;
    for (n, line) in lines {
        let at = |what: String| format!("{origin}: line {}: {what}", n + 1);
        if let Some((m, _, _)) = end {
            return Err(at(format!("a row after the final row (line {})", m + 1)));
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != cols.count {
            return Err(at(format!("{} fields, expected {} (as in the header)", fields.len(), cols.count)));
        }
        let num = |i: usize| fields[i].parse::<f64>().map_err(|_| at(format!("`{}` is not a number", fields[i])));
        let vec = |idx: &[usize; 6]| -> Result<Vector6, String> {
            let mut v = Vector6::zeros();
            for (k, &i) in idx.iter().enumerate() {
                v[k] = num(i)?;
            }
            Ok(v)
        };
        let t = num(cols.t)?;
        if !t.is_finite() {
            return Err(at(format!("t = {t}: allowed a finite time")));
        }
        if let Some(prev) = rows.last().map(|r: &Row| r.t) {
            // t is finite here (checked above), so `<=` refuses exactly what is not increasing.
            if t <= prev {
                return Err(at(format!("t = {t} does not follow t = {prev}: times must increase")));
            }
        }
        if cols.u.iter().all(|&i| fields[i].is_empty()) {
            if rows.is_empty() {
                return Err(at("the final row comes after at least one sample".into()));
            }
            end = Some((n, t, vec(&cols.e)?));
            continue;
        }
        let h = match cols.h {
            Some(i) => {
                let h = num(i)?;
                if !(h > 0.0 && h.is_finite()) {
                    return Err(at(format!("h = {h}: allowed h > 0")));
                }
                Some(h)
            }
            None => None,
        };
        rows.push(Row { t, h, e: vec(&cols.e)?, u: vec(&cols.u)? });
    }
    let (_, t_end, e_final) =
        end.ok_or_else(|| format!("{origin}: no final row (t_end, the final error, the u columns empty)"))?;
    Ok(match cols.h {
        Some(_) => {
            let h0 = rows[0].h.expect("an h column");
            // The span as the run's duration: n h on a fixed step (a sum of n h drifts from it).
            let span = if rows.iter().all(|r| r.h == Some(h0)) {
                rows.len() as f64 * h0
            } else {
                rows.iter().map(|r| r.h.expect("an h column")).sum()
            };
            let mut acc = MetricsAccumulator::new(h0).with_rms_from(rows[0].t + 0.5 * span);
            for r in &rows {
                acc.record_over(r.t, r.h.expect("an h column"), &r.e, &r.u);
            }
            acc.finish(t_end, &e_final)
        }
        None => from_times(&rows, t_end, &e_final),
    })
}

/// The metrics of samples whose intervals are the steps between their times (no h column).
fn from_times(rows: &[Row], t_end: f64, e_final: &Vector6) -> Metrics {
    let times: Vec<f64> = rows.iter().map(|r| r.t).chain([t_end]).collect();
    let h = times[1] - times[0];
    // A fixed grid is summed as a fixed-step run accumulates its time (t_{k+1} = t_k + h), so
    // that times printed rounded to the grid give the run's own sums.
    let mut grid = Vec::with_capacity(times.len());
    let mut t = times[0];
    for &tk in &times {
        if (tk - t).abs() > h * 1e-3 {
            grid.clear();
            break;
        }
        grid.push(t);
        t += h;
    }
    let fixed = grid.len() == times.len();
    // RMS errors over the second half, as core's simulation takes them (t >= duration / 2).
    let span = if fixed { rows.len() as f64 * h } else { t_end - times[0] };
    let mut acc = MetricsAccumulator::new(h).with_rms_from(times[0] + 0.5 * span);
    if fixed {
        for (r, &t) in rows.iter().zip(&grid) {
            acc.record_over(t, h, &r.e, &r.u);
        }
        acc.finish(grid[rows.len()], e_final)
    } else {
        for (k, r) in rows.iter().enumerate() {
            acc.record_over(r.t, times[k + 1] - r.t, &r.e, &r.u);
        }
        acc.finish(t_end, e_final)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::{Scenario, Simulation};

    #[test]
    fn a_trace_of_the_native_run_scores_as_the_native_run() {
        // The same samples in, core's metrics out: bit for bit what the simulation reports.
        let s =
            Scenario { duration: 5.0, dt: 0.01, measurement: strato_core::Measurement::Sampled, ..Scenario::default() };
        let mut sim = Simulation::new(&s).unwrap();
        let mut text = header() + "\n";
        let want = sim
            .run(|x| {
                let v: Vec<String> = x.e1.iter().chain(x.u.iter()).map(|v| format!("{v}")).collect();
                text += &format!("{},{},{}\n", x.t, s.dt, v.join(","));
            })
            .unwrap();
        let e = sim.tracking_error();
        let v: Vec<String> = e.iter().map(|v| format!("{v}")).collect();
        text += &format!("{},,{},,,,,,\n", sim.time(), v.join(","));
        assert_eq!(score(&text, "trace").unwrap(), want);
        assert!(score("t,h\n", "trace").unwrap_err().contains("line 1: no column e.x (or e_x)"));
        let cut: String = text.lines().take(3).map(|l| format!("{l}\n")).collect();
        assert!(score(&cut, "trace").unwrap_err().contains("no final row"));
        let after = format!("{text}{}", text.lines().nth(1).unwrap());
        assert!(score(&after, "trace").unwrap_err().contains("a row after the final row"));
        let gap: String = text.lines().enumerate().filter(|(i, _)| *i != 2).map(|(_, l)| format!("{l}\n")).collect();
        assert_ne!(score(&gap, "trace").unwrap().iae_pos, want.iae_pos, "with h given, a dropped sample is missing");
    }

    #[test]
    fn the_csv_of_simulate_scores_as_simulate() {
        // The CSV sink's own output (times rounded to the grid, a final row): both measurement
        // modes give back the run's metrics bit for bit.
        for measurement in [strato_core::Measurement::Continuous, strato_core::Measurement::Sampled] {
            let s = Scenario { duration: 3.0, measurement, ..Scenario::default() };
            let dir = std::env::temp_dir().join(format!("strato-score-test-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join(format!("{}.csv", measurement.name()));
            let mut sink = crate::simulate::csv::CsvSink::create(&path, 1, s.dt).unwrap();
            let mut sim = Simulation::new(&s).unwrap();
            let want = sim.run(|x| sink.push(x).unwrap()).unwrap();
            sink.finish(&sim).unwrap();
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(text.lines().any(|l| l.starts_with("0.999,")), "times print on the grid");
            assert_eq!(score(&text, "csv").unwrap(), want, "{}", measurement.name());
            // Every other row: a trace of half the samples on a grid of 2 dt, scored as such.
            let half: String = text
                .lines()
                .enumerate()
                .filter(|(i, _)| *i == 0 || *i % 2 == 1 || *i == text.lines().count() - 1)
                .map(|(_, l)| format!("{l}\n"))
                .collect();
            let m = score(&half, "csv").unwrap();
            assert_eq!(m.final_error, want.final_error);
            assert!((m.iae_pos - want.iae_pos).abs() < 1e-2 * want.iae_pos, "{} vs {}", m.iae_pos, want.iae_pos);
            std::fs::remove_dir_all(&dir).ok();
        }
    }

    #[test]
    fn uneven_times_are_intervals() {
        // Without h, times off a fixed grid give each sample the step to the next time.
        let text = "t,e_x,e_y,e_z,e_phi,e_theta,e_psi,u_Fx,u_Fy,u_Fz,u_Mx,u_My,u_Mz\n\
                    0,1,0,0,0,0,0,1,0,0,0,0,0\n\
                    0.5,2,0,0,0,0,0,1,0,0,0,0,0\n\
                    2,0.5,0,0,0,0,0,,,,,,\n";
        let m = score(text, "csv").unwrap();
        assert_eq!(m.iae_pos, 0.5 * 1.0 + 1.5 * 2.0);
        assert_eq!(m.final_error[0], 0.5);
        assert!(score(&text.replace("\n0.5,", "\n0,"), "csv").unwrap_err().contains("times must increase"));
    }
}
