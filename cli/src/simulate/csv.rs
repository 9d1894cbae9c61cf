//! Streaming CSV of the samples of one run: every signal of `Sample::COLUMNS`, one row every
//! `every` steps, written as it runs (constant memory), then one final row: the state where the
//! run ended (docs/scenario.md, "CSV traces"), so that `strato score` can read the file.
use std::io::{BufWriter, Write};
use strato_core::{Kinematics, Reference, Sample, Simulation};

/// A CSV sink.
pub struct CsvSink {
    out: BufWriter<std::fs::File>,
    every: u64,
    k: u64,
    line: String,
    time_decimals: usize,
}

/// Decimals that print every time of a grid of step `dt` as its grid value: those of dt's
/// shortest decimal form (0.001 s: 3), so that t = 99.90000000011295 (sums of 0.001) prints
/// as 99.9. At most 17 (a dt such as 1/3 s keeps round-trip precision).
pub fn time_decimals(dt: f64) -> usize {
    let text = format!("{dt}");
    text.split_once('.').map_or(0, |(_, frac)| frac.len()).min(17)
}

/// `t` with `decimals` decimals, trailing zeros dropped (`99.9`, `100`).
pub fn format_time(t: f64, decimals: usize) -> String {
    let text = format!("{t:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

impl CsvSink {
    /// Creates the file and writes the header; `dt` is the run's step (it sets how times print).
    pub fn create(path: &std::path::Path, every: u64, dt: f64) -> std::io::Result<Self> {
        let mut out = BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
        writeln!(out, "{}", Sample::COLUMNS.join(","))?;
        Ok(Self { out, every: every.max(1), k: 0, line: String::with_capacity(2048), time_decimals: time_decimals(dt) })
    }

    fn write_line<'a>(&mut self, t: f64, values: impl Iterator<Item = Option<&'a f64>>) -> std::io::Result<()> {
        use std::fmt::Write as _;
        self.line.clear();
        self.line.push_str(&format_time(t, self.time_decimals));
        for v in values {
            self.line.push(',');
            if let Some(v) = v {
                let _ = write!(self.line, "{v}");
            }
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())
    }

    /// Writes the sample if it falls on the row interval.
    pub fn push(&mut self, s: &Sample) -> std::io::Result<()> {
        let due = self.k % self.every == 0;
        self.k += 1;
        if !due {
            return Ok(());
        }
        let values = s.values();
        self.write_line(s.t, values[1..].iter().map(Some))
    }

    /// Writes the final row (the state after the last step: t, x1, nu, x2, the reference and
    /// e1; the columns of the controller and the disturbance empty, there is no sample there)
    /// and flushes the file.
    pub fn finish(mut self, sim: &Simulation) -> std::io::Result<()> {
        let t = sim.time();
        let state = sim.plant_state();
        let x2 = Kinematics::of_x1(&state.x1).ok().map(|k| k.r(&state.nu));
        let reference = sim.controller().reference().at(t);
        let e = sim.tracking_error();
        let groups =
            [Some(&state.x1), Some(&state.nu), x2.as_ref(), Some(&reference.pos), Some(&reference.vel), Some(&e)];
        let known = groups.into_iter().flat_map(|g| (0..6).map(move |i| g.map(|v| &v[i])));
        let empty = std::iter::repeat_n(None, Sample::COLUMNS.len() - 1 - 36);
        self.write_line(t, known.chain(empty))?;
        self.out.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_print_on_their_grid() {
        assert_eq!(time_decimals(0.001), 3);
        assert_eq!(time_decimals(0.0002), 4);
        assert_eq!(time_decimals(1.0), 0);
        let t = (0..99_900).fold(0.0f64, |t, _| t + 0.001);
        assert_ne!(t, 99.9, "the sum drifts off the grid, which is why times are rounded");
        assert_eq!(format_time(t, 3), "99.9");
        assert_eq!(format_time(200.0, 3), "200");
        assert_eq!(format_time(0.0, 3), "0");
        assert_eq!(format_time(0.01, 2), "0.01");
    }
}
