//! The "Tuned" section of `strato paper` (docs/scenario.md, "Tuning"; README, "The paper run"):
//! does the paper's ranking survive fair tuning? Both laws run the paper scenario as Table 2 does
//! (continuous, noiseless) with the gains `strato tune` found for each on that scenario with the
//! same seed and budget, objective the IAE of zeta_e. The gains are the shipped files
//! scenarios/tuned/bnftsmc.toml and bsmc.toml (made by scenarios/tuned/regenerate.sh; the tune
//! is not rerun here); the section prints Table 2's metrics with the paper's gains and the tuned
//! ones, the tuned gains, and whether BNFTSMC stays below BSMC on IAE zeta_e, as it comes out.
use super::table;
use crate::scenario_file;
use strato_core::schema::{self, Kind};
use strato_core::{ControllerConfig, Law, Metrics, Scenario};

/// The shipped gain files: (law, path in the repository, text).
const FILES: [(Law, &str, &str); 2] = [
    (Law::Bnftsmc, "scenarios/tuned/bnftsmc.toml", include_str!("../../../scenarios/tuned/bnftsmc.toml")),
    (Law::Bsmc, "scenarios/tuned/bsmc.toml", include_str!("../../../scenarios/tuned/bsmc.toml")),
];

/// One law's tuned gains.
#[derive(Debug, Clone, Copy)]
pub struct TunedGains {
    /// The law.
    pub law: Law,
    /// The file's controller (its law is `law`).
    pub controller: ControllerConfig,
    /// `--budget` and `--seed` of the tune, from the file's first comment.
    pub budget: Option<u64>,
    /// See `budget`.
    pub seed: Option<u64>,
}

/// The line of the file that names the tune (`# Tuned by \`strato tune ...\``, tune/output.rs).
const TUNED_BY: &str = "# Tuned by `strato tune paper.toml --law ";

/// The number after `--NAME ` in the file's tune line.
fn flag(text: &str, name: &str) -> Option<u64> {
    let first = text.lines().find(|l| l.starts_with(TUNED_BY))?;
    let rest = &first[first.find(&format!("--{name} "))? + name.len() + 3..];
    rest.split(|c: char| !c.is_ascii_digit()).next()?.parse().ok()
}

/// The shipped files, parsed and validated by the scenario reader; a file of the wrong law is
/// refused with its path.
pub fn shipped() -> Result<Vec<TunedGains>, String> {
    FILES
        .iter()
        .map(|&(law, path, text)| {
            let s = scenario_file::parse(text, path).map_err(|e| e.to_string())?;
            if s.controller.law != law {
                return Err(format!("{path}: law = \"{}\", expected \"{}\"", s.controller.law.name(), law.name()));
            }
            Ok(TunedGains { law, controller: s.controller, budget: flag(text, "budget"), seed: flag(text, "seed") })
        })
        .collect()
}

/// "8.7 / 0.03" for a position / attitude pair, one value when all channels agree, else six.
fn channels(v: &[f64]) -> String {
    let f = |x: &f64| format!("{x:.4e}");
    if v.iter().all(|x| *x == v[0]) {
        f(&v[0])
    } else if v.len() == 6 && v[..3].iter().all(|x| *x == v[0]) && v[3..].iter().all(|x| *x == v[3]) {
        format!("{} / {}", f(&v[0]), f(&v[3]))
    } else {
        v.iter().map(f).collect::<Vec<_>>().join(", ")
    }
}

/// Every real controller setting the tune changed: (key, the paper's, tuned).
fn changed(paper: &ControllerConfig, tuned: &ControllerConfig) -> Vec<(&'static str, String, String)> {
    schema::controller_parameters()
        .filter(|p| p.kind == Kind::Real)
        .filter_map(|p| {
            let a: Vec<f64> = (0..p.channels).map(|i| (p.get)(paper, i)).collect();
            let b: Vec<f64> = (0..p.channels).map(|i| (p.get)(tuned, i)).collect();
            (a.iter().zip(&b).any(|(x, y)| x.to_bits() != y.to_bits())).then(|| (p.key, channels(&a), channels(&b)))
        })
        .collect()
}

/// The runs of the section, each law's metrics or why core refused the run.
pub struct Runs<'a> {
    /// Table 2's runs (the paper's gains): (BSMC, BNFTSMC).
    pub paper: (&'a Metrics, &'a Metrics),
    /// The tuned runs: (BSMC, BNFTSMC).
    pub tuned: (&'a Result<Metrics, String>, &'a Result<Metrics, String>),
}

/// The section's text.
pub fn section(base: &Scenario, gains: &[TunedGains], runs: &Runs) -> String {
    let how = |g: &TunedGains| match (g.budget, g.seed) {
        (Some(b), Some(s)) => format!("budget {b} evaluations, seed {s}"),
        _ => "budget and seed not stated in the file".to_string(),
    };
    let hows: Vec<String> = gains.iter().map(how).collect();
    let same = if hows.windows(2).all(|w| w[0] == w[1]) {
        format!("the same tune for both ({})", hows[0])
    } else {
        format!(
            "NOT the same tune: {}",
            gains.iter().zip(&hows).map(|(g, h)| format!("{} {h}", g.law.name())).collect::<Vec<_>>().join(", ")
        )
    };
    let mut s = format!(
        "Tuned: both laws with the gains `strato tune` found on the paper scenario (noiseless, continuous, objective \
         IAE of zeta_e; {same}; scenarios/tuned/, made by scenarios/tuned/regenerate.sh), run as Table 2, {} s, dt = {} ms\n",
        base.duration,
        base.dt * 1e3
    );
    let cell = |r: &Result<Metrics, String>, f: &dyn Fn(&Metrics) -> String| r.as_ref().map_or("refused".into(), f);
    let (pb, pn) = (Ok(*runs.paper.0), Ok(*runs.paper.1));
    let cols: [&Result<Metrics, String>; 4] = [&pb, &pn, runs.tuned.0, runs.tuned.1];
    s += &format!("{:<28}{:>14}{:>14}{:>14}{:>14}\n", "metric", "BSMC", "BNFTSMC", "tuned BSMC", "tuned BNFTSMC");
    for (i, (name, _, _)) in table::PAPER_TABLE2.iter().enumerate() {
        s += &format!("{name:<28}");
        for c in cols {
            s += &format!("{:>14}", cell(c, &|m| format!("{:.4e}", table::table2(m)[i])));
        }
        s.push('\n');
    }
    let extra: Vec<Vec<(String, String, String)>> = [(cols[0], cols[1]), (cols[2], cols[3])]
        .iter()
        .map(|(b, n)| match (b, n) {
            (Ok(b), Ok(n)) => table::extra_rows(b, n),
            _ => Vec::new(),
        })
        .collect();
    for (k, (name, a, b)) in extra[0].iter().enumerate() {
        let (c, d) = extra[1].get(k).map_or(("refused".into(), "refused".into()), |r| (r.1.clone(), r.2.clone()));
        s += &format!("{name:<28}{a:>14}{b:>14}{c:>14}{d:>14}\n");
    }
    s += "tuned gains (the paper's -> tuned; position / attitude where the two groups differ):\n";
    for g in gains {
        let paper = ControllerConfig { law: g.law, ..base.controller };
        for (key, a, b) in changed(&paper, &g.controller) {
            s += &format!("  {:<9}{key:<18}{a:>26} -> {b}\n", g.law.name().to_uppercase());
        }
    }
    s += &match (runs.tuned.1, runs.tuned.0) {
        (Ok(n), Ok(b)) => {
            let holds = n.iae_pos < b.iae_pos;
            format!(
                "- The paper's ranking (BNFTSMC below BSMC on IAE zeta_e) {} after tuning: BNFTSMC {:.4e} m s, BSMC {:.4e} m s \
                 (with the paper's gains BNFTSMC {:.4e}, BSMC {:.4e}).\n",
                if holds { "holds" } else { "does not hold" },
                n.iae_pos,
                b.iae_pos,
                runs.paper.1.iae_pos,
                runs.paper.0.iae_pos
            )
        }
        (n, b) => format!(
            "- The ranking cannot be read: a tuned run was refused (BNFTSMC: {}; BSMC: {}).\n",
            n.as_ref().err().map_or("ran", |e| e.as_str()),
            b.as_ref().err().map_or("ran", |e| e.as_str())
        ),
    };
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped files parse, hold their law, and say how they were made (budget and seed),
    /// the same for both: the section's claim of "the same budget" reads them.
    #[test]
    fn the_shipped_files_are_tunes_of_their_law_with_one_budget_and_seed() {
        let g = shipped().unwrap();
        assert_eq!(g.iter().map(|g| g.law).collect::<Vec<_>>(), [Law::Bnftsmc, Law::Bsmc]);
        assert!(g[0].budget.is_some() && g[0].seed.is_some(), "{g:?}");
        assert_eq!((g[0].budget, g[0].seed), (g[1].budget, g[1].seed));
        for (law, path, text) in FILES {
            assert!(text.starts_with(&format!("# {path}: made by scenarios/tuned/regenerate.sh")), "{path}");
            assert!(text.contains(&format!("{TUNED_BY}{} --budget ", law.name())), "{path}");
            let s = scenario_file::parse(text, path).unwrap();
            assert_eq!(s.measurement, strato_core::Measurement::Continuous, "{path}: the paper's analysis");
        }
    }

    /// The ranking line says what the IAE values say, and no ranking when a tuned run was
    /// refused: the section must not claim a result it did not measure.
    #[test]
    fn the_ranking_line_follows_the_iae_values() {
        let base = Scenario { duration: 1.0, ..Scenario::default() };
        let m = strato_core::Simulation::new(&base).unwrap().run(|_| {}).unwrap();
        let with = |iae: f64| Metrics { iae_pos: iae, ..m };
        let gains = shipped().unwrap();
        let line = |n: &Result<Metrics, String>, b: &Result<Metrics, String>| {
            let t = section(&base, &gains, &Runs { paper: (&m, &m), tuned: (b, n) });
            t.lines().last().unwrap().to_string()
        };
        assert!(line(&Ok(with(1.0)), &Ok(with(2.0))).contains(") holds after tuning"));
        assert!(line(&Ok(with(2.0)), &Ok(with(1.0))).contains("does not hold after tuning"));
        assert!(line(&Ok(with(1.0)), &Ok(with(1.0))).contains("does not hold"), "a tie is not below");
        assert!(line(&Err("diverged".into()), &Ok(with(1.0))).contains("cannot be read"));
    }

    #[test]
    fn flags_and_channel_groups_read_as_written() {
        let line = "# Tuned by `strato tune paper.toml --law bsmc --budget 240 --seed 1` (IPOP-CMA-ES)";
        assert_eq!((flag(line, "budget"), flag(line, "seed"), flag(line, "jobs")), (Some(240), Some(1), None));
        assert_eq!(channels(&[2.0; 6]), "2.0000e0");
        assert_eq!(channels(&[1.0, 1.0, 1.0, 3.0, 3.0, 3.0]), "1.0000e0 / 3.0000e0");
        assert_eq!(channels(&[1.0, 2.0]), "1.0000e0, 2.0000e0");
    }
}
