//! The `kind = "table"` reference of a scenario file (docs/scenario.md, "Reference: table"): the
//! CSV beside the scenario is read here (t and x1_d = x, y, z, phi, theta, psi per row; an
//! optional header naming those columns; `#` comments), its rows are checked by core, its
//! headings unwrapped, and each channel is fitted with the cubic smoothing spline of the `csaps`
//! crate (de Boor's, as MATLAB's csaps: it minimises p sum (y_i - f(t_i))^2 + (1 - p) int f''^2
//! dt with natural end conditions; p = `smoothing`, 1 = the interpolating spline). Core
//! evaluates the resulting pp form; the coefficients are leaked so that the `Copy` scenario can
//! refer to them for the rest of the process (one table per scenario file read).
use std::path::Path;
use strato_core::reference::table::{TableReference, TableRow};
use strato_core::reference::ReferenceKind;
use strato_core::{Scenario, AXES};

/// The header a table may start with.
pub const COLUMNS: [&str; 7] = ["t", "x", "y", "z", "phi", "theta", "psi"];

/// The rows of a CSV table and the line each came from; the error names the file, the line
/// and what is wrong.
pub fn parse_csv(text: &str, origin: &str) -> Result<(Vec<TableRow>, Vec<usize>), String> {
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if rows.is_empty() && lines.is_empty() && fields.iter().any(|f| f.parse::<f64>().is_err()) {
            if fields != COLUMNS {
                return Err(format!(
                    "{origin}: line {}: a header must be `{}` (found `{line}`)",
                    n + 1,
                    COLUMNS.join(",")
                ));
            }
            lines.push(0);
            continue;
        }
        if fields.len() != 7 {
            return Err(format!(
                "{origin}: line {}: {} values, expected 7 ({})",
                n + 1,
                fields.len(),
                COLUMNS.join(", ")
            ));
        }
        let mut row = [0.0; 7];
        for (c, f) in fields.iter().enumerate() {
            row[c] =
                f.parse().map_err(|_| format!("{origin}: line {}: {} = `{f}` is not a number", n + 1, COLUMNS[c]))?;
        }
        rows.push(row);
        lines.push(n + 1);
    }
    if lines.first() == Some(&0) {
        lines.remove(0);
    }
    Ok((rows, lines))
}

/// Checks the rows (core's rule: at least 4, finite, t strictly increasing), unwraps psi and
/// fits the smoothing spline with parameter `smoothing`.
pub fn fit(rows: &[TableRow], lines: &[usize], smoothing: f64, origin: &str) -> Result<TableReference, String> {
    TableReference::check_rows(rows).map_err(|e| match e.index {
        Some(i) => format!(
            "{origin}: line {}: invalid {} = {}: allowed {}",
            lines.get(i).copied().unwrap_or(i + 1),
            e.field,
            e.value,
            e.allowed
        ),
        None => format!("{origin}: {} rows: allowed {}", e.value, e.allowed),
    })?;
    let mut rows = rows.to_vec();
    TableReference::unwrap_heading(&mut rows);
    let t: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let pieces = t.len() - 1;
    let mut coefficients = vec![[[0.0; 4]; 6]; pieces];
    for ch in 0..6 {
        let y: Vec<f64> = rows.iter().map(|r| r[ch + 1]).collect();
        let spline = csaps::CubicSmoothingSpline::new(&t, &y)
            .with_smooth(smoothing)
            .make()
            .map_err(|e| format!("{origin}: the spline of column {}: {e}", AXES[ch]))?;
        let pp = spline.spline().ok_or_else(|| format!("{origin}: no spline for column {}", AXES[ch]))?;
        let c = pp.coeffs();
        for (i, piece) in coefficients.iter_mut().enumerate() {
            for m in 0..4 {
                piece[ch][m] = c[[0, m * pieces + i]];
            }
        }
    }
    let breaks: &'static [f64] = Box::leak(t.into_boxed_slice());
    let coefficients: &'static [[[f64; 4]; 6]] = Box::leak(coefficients.into_boxed_slice());
    TableReference::new(breaks, coefficients).map_err(|e| format!("{origin}: {e}"))
}

/// Reads the table of a `kind = "table"` scenario, its file relative to `dir` (the scenario
/// file's folder), and sets it on the scenario; other kinds are left as they are.
pub fn load(s: &mut Scenario, dir: &Path) -> Result<(), String> {
    if s.reference.kind != ReferenceKind::Table {
        return Ok(());
    }
    let path = dir.join(s.reference.file.as_str());
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{origin} (reference.file): {e}"))?;
    let (rows, lines) = parse_csv(&text, &origin)?;
    s.reference.table = Some(fit(&rows, &lines, s.reference.smoothing, &origin)?);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::reference::Reference;

    fn rows_of(f: impl Fn(f64) -> [f64; 6], ts: &[f64]) -> Vec<TableRow> {
        ts.iter()
            .map(|&t| {
                let x = f(t);
                [t, x[0], x[1], x[2], x[3], x[4], x[5]]
            })
            .collect()
    }

    #[test]
    fn a_straight_line_is_reproduced_with_its_derivatives() {
        // A line has zero second derivative: the natural spline through it is the line itself,
        // so x1_d_dot is the slope and x1_d_ddot zero, between rows and at them.
        let ts: Vec<f64> = (0..11).map(|i| i as f64 * 10.0).collect();
        let rows = rows_of(|t| [2.0 * t + 1.0, -t, -20_000.0 - 0.5 * t, 0.0, 0.0, 0.01 * t], &ts);
        let lines: Vec<usize> = (1..=rows.len()).collect();
        let r = fit(&rows, &lines, 1.0, "line.csv").unwrap();
        for t in [0.0, 5.0, 50.0, 99.0, 100.0] {
            let p = r.at(t);
            assert!((p.pos[0] - (2.0 * t + 1.0)).abs() < 1e-9 && (p.vel[0] - 2.0).abs() < 1e-9, "t = {t}");
            assert!(p.acc.abs().max() < 1e-9 && (p.vel[5] - 0.01).abs() < 1e-12);
        }
    }

    #[test]
    fn the_interpolating_spline_passes_every_row_and_is_c2() {
        // p = 1 interpolates; a cubic spline has continuous position, velocity and acceleration
        // at its breaks (checked just before and after each).
        let ts: Vec<f64> = (0..21).map(|i| i as f64 * 5.0).collect();
        let rows = rows_of(|t| [500.0 * (0.01 * t).sin(), 500.0 * (0.01 * t).cos(), -t, 0.0, 0.0, -0.01 * t], &ts);
        let lines: Vec<usize> = (1..=rows.len()).collect();
        let r = fit(&rows, &lines, 1.0, "helix.csv").unwrap();
        for row in &rows {
            assert!((r.at(row[0]).pos[0] - row[1]).abs() < 1e-9);
        }
        let eps = 1e-7;
        for &b in &ts[1..ts.len() - 1] {
            let (a, c) = (r.at(b - eps), r.at(b + eps));
            assert!((a.vel - c.vel).abs().max() < 1e-6 && (a.acc - c.acc).abs().max() < 1e-6, "t = {b}");
        }
        // Inside the table the derivative is the helix's (5 m/s cos 0.01 t) to the spline's accuracy.
        let v = r.at(50.0).vel[0];
        println!("x_dot at 50 s: {v} (helix: {})", 5.0 * 0.5f64.cos());
        assert!((v - 5.0 * 0.5f64.cos()).abs() < 1e-3);
    }

    #[test]
    fn bad_tables_are_refused_with_the_line() {
        let text =
            "# a test table\nt,x,y,z,phi,theta,psi\n0,0,0,0,0,0,0\n1,0,0,0,0,0,0\n1,0,0,0,0,0,0\n3,0,0,0,0,0,0\n";
        let (rows, lines) = parse_csv(text, "f.csv").unwrap();
        assert_eq!(lines, vec![3, 4, 5, 6]);
        let e = fit(&rows, &lines, 1.0, "f.csv").unwrap_err();
        assert!(e.contains("f.csv: line 5: invalid t = 1: allowed strictly increasing"), "{e}");
        let e = fit(&rows[..3], &lines[..3], 1.0, "f.csv").unwrap_err();
        assert!(e.contains("3 rows: allowed at least 4"), "{e}");
        let e = parse_csv("0,0,0\n", "f.csv").unwrap_err();
        assert!(e.contains("line 1: 3 values, expected 7"), "{e}");
        let e = parse_csv("0,0,0,0,0,0,0\n1,0,0,nan?,0,0,0\n", "f.csv").unwrap_err();
        assert!(e.contains("line 2: z = `nan?` is not a number"), "{e}");
        let e = parse_csv("time,x,y,z,phi,theta,psi\n", "f.csv").unwrap_err();
        assert!(e.contains("a header must be"), "{e}");
        let (rows, lines) =
            parse_csv("0,0,0,0,0,0,0\n1,0,0,inf,0,0,0\n2,0,0,0,0,0,0\n3,0,0,0,0,0,0\n", "f.csv").unwrap();
        let e = fit(&rows, &lines, 1.0, "f.csv").unwrap_err();
        assert!(e.contains("line 2: invalid z = inf: allowed a finite number"), "{e}");
    }
}
