//! A reference from a table (docs/scenario.md, "Reference: table"): rows (t, x, y, z, phi,
//! theta, psi) read from a CSV file by the CLI, smoothed there by a cubic smoothing spline, and
//! evaluated here in pp form: on [b_i, b_{i+1}] each of the six channels is
//! x(t) = c0 (t - b_i)^3 + c1 (t - b_i)^2 + c2 (t - b_i) + c3, with the analytic derivatives
//! 3 c0 d^2 + 2 c1 d + c2 and 6 c0 d + 2 c1. Outside [b_0, b_n] the reference holds the end
//! value at rest (a scenario is refused unless its table covers [0, duration]).
//!
//! The rows a table may have ([`TableReference::check_rows`]): at least [`MIN_TABLE_ROWS`], every
//! value finite, t strictly increasing. The coefficients are borrowed for the whole program
//! (`&'static`): a scenario is `Copy`, so it can only refer to data that outlives it; the CLI
//! loads each table once.
use super::{Reference, ReferencePoint};
use crate::error::ConfigError;
use crate::{Vector6, AXES};

/// One row of a table: t \[s\] then x1_d = (x, y, z \[m\], phi, theta, psi \[rad\]).
pub type TableRow = [f64; 7];

/// The fewest rows of a table: a cubic on each interval is fixed by the data only with at least
/// four points (fewer leave the spline to its end conditions).
pub const MIN_TABLE_ROWS: usize = 4;

/// A piecewise-cubic reference over `breaks` (b_0 < ... < b_n) with one set of coefficients
/// (highest power first) per interval and channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableReference {
    breaks: &'static [f64],
    coefficients: &'static [[[f64; 4]; 6]],
}

impl TableReference {
    /// A table reference; refused unless there is one coefficient set per interval, the breaks
    /// strictly increase and everything is finite.
    pub fn new(breaks: &'static [f64], coefficients: &'static [[[f64; 4]; 6]]) -> Result<Self, ConfigError> {
        if breaks.len() < 2 || coefficients.len() + 1 != breaks.len() {
            return Err(ConfigError::new(
                "table",
                breaks.len() as f64,
                "one set of cubic coefficients per interval between breaks",
            ));
        }
        for (i, w) in breaks.windows(2).enumerate() {
            if !(w[1] > w[0] && w[0].is_finite() && w[1].is_finite()) {
                return Err(ConfigError::at("t", i + 1, w[1], "strictly increasing and finite breaks [s]"));
            }
        }
        if coefficients.iter().flatten().flatten().any(|c| !c.is_finite()) {
            return Err(ConfigError::new("table", f64::NAN, "finite spline coefficients"));
        }
        Ok(Self { breaks, coefficients })
    }

    /// Checks rows before fitting: at least [`MIN_TABLE_ROWS`], every value finite, t strictly
    /// increasing. The error names the column (`t`, `x` .. `psi`), the row (1-based in the
    /// message: the first data row is 1) and the value.
    pub fn check_rows(rows: &[TableRow]) -> Result<(), ConfigError> {
        if rows.len() < MIN_TABLE_ROWS {
            return Err(ConfigError::new("table", rows.len() as f64, "at least 4 rows (t and x1_d)"));
        }
        for (i, row) in rows.iter().enumerate() {
            if let Some(c) = row.iter().position(|v| !v.is_finite()) {
                let name = if c == 0 { "t" } else { AXES[c - 1] };
                return Err(ConfigError::at(name, i, row[c], "a finite number"));
            }
            if i > 0 && !(row[0] > rows[i - 1][0]) {
                return Err(ConfigError::at(
                    "t",
                    i,
                    row[0],
                    "strictly increasing t [s] (each row later than the one before)",
                ));
            }
        }
        Ok(())
    }

    /// Makes the psi column continuous: adds the multiple of 2 pi that puts each row's heading
    /// within pi of the previous row's (a table may wrap its headings to [-pi, pi)).
    pub fn unwrap_heading(rows: &mut [TableRow]) {
        for i in 1..rows.len() {
            let prev = rows[i - 1][6];
            rows[i][6] = prev + crate::wrap_angle(rows[i][6] - prev);
        }
    }

    /// The first break \[s\].
    pub fn start(&self) -> f64 {
        self.breaks[0]
    }
    /// The last break \[s\].
    pub fn end(&self) -> f64 {
        self.breaks[self.breaks.len() - 1]
    }
    /// The breaks.
    pub fn breaks(&self) -> &'static [f64] {
        self.breaks
    }
    /// The coefficients, one set per interval.
    pub fn coefficients(&self) -> &'static [[[f64; 4]; 6]] {
        self.coefficients
    }

    fn eval(&self, i: usize, d: f64) -> ReferencePoint {
        let mut p = ReferencePoint::default();
        for (ch, [c0, c1, c2, c3]) in self.coefficients[i].iter().enumerate() {
            p.pos[ch] = ((c0 * d + c1) * d + c2) * d + c3;
            p.vel[ch] = (3.0 * c0 * d + 2.0 * c1) * d + c2;
            p.acc[ch] = 6.0 * c0 * d + 2.0 * c1;
        }
        p
    }
}

impl Reference for TableReference {
    fn at(&self, t: f64) -> ReferencePoint {
        let last = self.coefficients.len() - 1;
        if !(t >= self.start()) || t > self.end() {
            // At rest at the nearer end (NaN t: the start).
            let (i, d) = if t > self.end() { (last, self.end() - self.breaks[last]) } else { (0, 0.0) };
            return ReferencePoint { pos: self.eval(i, d).pos, vel: Vector6::zeros(), acc: Vector6::zeros() };
        }
        // The interval [b_i, b_{i+1}] holding t (the last one includes its end).
        let i = (self.breaks.partition_point(|b| *b <= t).max(1) - 1).min(last);
        self.eval(i, t - self.breaks[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    static BREAKS: [f64; 3] = [0.0, 1.0, 3.0];
    // x = t^3 on [0, 1], then 1 + 3 d + 3 d^2 + d^3 = (1 + d)^3 on [1, 3]; psi = 0.5 t.
    static COEFFS: [[[f64; 4]; 6]; 2] = [
        [[1.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4], [0.0, 0.0, 0.5, 0.0]],
        [[1.0, 3.0, 3.0, 1.0], [0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4], [0.0, 0.0, 0.5, 0.5]],
    ];

    #[test]
    fn evaluates_the_pp_form_and_its_derivatives() {
        // x = t^3 exactly: x' = 3 t^2 and x'' = 6 t on both intervals and at the shared break.
        let r = TableReference::new(&BREAKS, &COEFFS).unwrap();
        for t in [0.0, 0.5, 1.0, 2.0, 3.0] {
            let p = r.at(t);
            assert!((p.pos[0] - t * t * t).abs() < 1e-12, "t = {t}");
            assert!((p.vel[0] - 3.0 * t * t).abs() < 1e-12 && (p.acc[0] - 6.0 * t).abs() < 1e-12);
            assert!((p.pos[5] - 0.5 * t).abs() < 1e-15 && p.vel[5] == 0.5);
        }
        // Beyond the ends: the end value at rest.
        let after = r.at(10.0);
        assert!((after.pos[0] - 27.0).abs() < 1e-12 && after.vel == Vector6::zeros());
        assert_eq!(r.at(-1.0).pos[0], 0.0);
        assert_eq!(r.at(f64::NAN).pos[0], 0.0);
    }

    #[test]
    fn rows_are_checked_with_row_and_column() {
        let good: [TableRow; 4] = [[0.0; 7], [1.0; 7], [2.0; 7], [3.0; 7]];
        TableReference::check_rows(&good).unwrap();
        assert_eq!(TableReference::check_rows(&good[..3]).unwrap_err().value, 3.0);
        let mut bad = good;
        bad[2][0] = 1.0;
        let e = TableReference::check_rows(&bad).unwrap_err();
        assert_eq!((e.field, e.index, e.value), ("t", Some(2), 1.0));
        let mut bad = good;
        bad[3][4] = f64::INFINITY;
        let e = TableReference::check_rows(&bad).unwrap_err();
        assert_eq!((e.field, e.index), ("phi", Some(3)));
        assert!(TableReference::new(&BREAKS, &COEFFS[..1]).is_err());
    }

    #[test]
    fn headings_are_unwrapped() {
        // A heading crossing +-pi must not turn the long way round.
        let mut rows: [TableRow; 3] = [[0.0; 7], [1.0; 7], [2.0; 7]];
        rows[0][6] = 3.0;
        rows[1][6] = -3.1;
        rows[2][6] = -2.9;
        TableReference::unwrap_heading(&mut rows);
        let two_pi = 2.0 * core::f64::consts::PI;
        assert!((rows[1][6] - (-3.1 + two_pi)).abs() < 1e-12 && (rows[2][6] - (-2.9 + two_pi)).abs() < 1e-12);
    }
}
