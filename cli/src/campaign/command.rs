//! `strato campaign`: its flags, the one mode they select and the dispatch to it. The modes are
//! the native run (the default) and the pieces an external runner (python/strato_campaign.py on
//! Dask) calls: `--print-example`, `--plan`, `--rows-only`, `--todo`, `--report-only`. A flag set
//! selects one mode, in that order of precedence (the flags users' scripts pass today keep their
//! meaning); every refusal and failure goes through [`Failure`] and exits with the CLI's one
//! mapping (crate::exit).
use super::report::{self, Throughput};
use super::{run, CampaignConfig};
use crate::args::{parse_omega_o, ObserverArg};
use crate::exit::{emit, failed, refused, Failure};
use crate::fmi::cosim::FmuPair;
use std::path::PathBuf;

/// `strato campaign` arguments.
#[allow(rustdoc::broken_intra_doc_links)] // clap's help text writes units as `[s]`
#[derive(clap::Args)]
pub struct CampaignArgs {
    /// Campaign file (TOML; see `strato campaign --print-example`).
    config: Option<PathBuf>,
    /// Number of cases (overrides the file).
    #[arg(long)]
    runs: Option<u64>,
    /// Campaign seed (overrides the file).
    #[arg(long)]
    seed: Option<u64>,
    /// Output folder (cases.csv, summary.txt, report.html).
    #[arg(long, default_value = "out/campaign")]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Observer of every sampled case (overrides the file's; the cases draw the same values).
    #[arg(long, value_enum)]
    observer: Option<ObserverArg>,
    /// Discrete-observer bandwidth of every case [rad/s]: one number or six comma-separated.
    #[arg(long, value_name = "W", value_parser = parse_omega_o, allow_negative_numbers = true)]
    omega_o: Option<[f64; 6]>,
    /// Print an example campaign file.
    #[arg(long)]
    print_example: bool,
    /// Print the drawn cases as JSON lines (for external runners) and exit.
    #[arg(long)]
    plan: bool,
    /// Only these cases (with --rows-only): indices and half-open ranges, e.g. `0..8,10,12..16`.
    #[arg(long, value_name = "LIST", value_parser = parse_cases, requires = "rows_only")]
    cases: Option<CaseList>,
    /// Print the CSV rows of the cases (all, or --cases) to stdout in case order, without a
    /// header, and write no file (what a Dask task runs).
    #[arg(long)]
    rows_only: bool,
    /// Open OUT/cases.csv for an external runner: check it holds this campaign, keep its
    /// complete rows, print the cases still to run (one `I..J` range per line) and exit.
    #[arg(long, conflicts_with_all = ["rows_only", "report_only", "plan"])]
    todo: bool,
    /// Close OUT/cases.csv written by an external runner: every case must be there; rewrite it
    /// in case order, write summary.txt and report.html.
    #[arg(long, conflicts_with_all = ["rows_only", "plan"])]
    report_only: bool,
    /// With --report-only: cases the external runner ran, for the throughput line.
    #[arg(long, requires = "report_only", value_name = "N")]
    ran: Option<usize>,
    /// With --report-only: wall time of those cases [s].
    #[arg(long, requires = "ran", value_name = "SECONDS")]
    elapsed: Option<f64>,
    /// With --report-only: what ran them, for the throughput line (e.g. "2 Dask workers").
    #[arg(long, requires = "ran", value_name = "TEXT")]
    runner: Option<String>,
    /// FMU mode: the controller FMU (StratoController.fmu) against --plant-fmu.
    #[arg(long, value_name = "FMU", requires = "plant_fmu")]
    controller_fmu: Option<PathBuf>,
    /// FMU mode: a co-simulation plant FMU with the six x1 outputs and six force/torque inputs.
    #[arg(long, value_name = "FMU", requires = "controller_fmu")]
    plant_fmu: Option<PathBuf>,
    /// FMU mode: TOML table mapping the packaged airship's variable names to the plant's
    /// (e.g. `x = "pos_north"`, `"u.Fx" = "thrust_x"`).
    #[arg(long, value_name = "FILE", requires = "plant_fmu")]
    plant_names: Option<PathBuf>,
}

/// The case indices of `--cases`.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseList(Vec<u64>);

/// `--cases`: comma-separated indices and half-open ranges `I..J`.
fn parse_cases(text: &str) -> Result<CaseList, String> {
    let bad = |p: &str| format!("`{p}`: expected an index or a range I..J (I < J), comma-separated");
    let mut v = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        match part.split_once("..") {
            Some((a, b)) => {
                let (a, b) = (a.parse::<u64>().map_err(|_| bad(part))?, b.parse::<u64>().map_err(|_| bad(part))?);
                if a >= b {
                    return Err(bad(part));
                }
                v.extend(a..b);
            }
            None => v.push(part.parse::<u64>().map_err(|_| bad(part))?),
        }
    }
    Ok(CaseList(v))
}

/// Indices as `I..J` ranges, one per line.
fn ranges(indices: &[u64]) -> String {
    let mut out = String::new();
    let mut k = 0;
    while k < indices.len() {
        let start = indices[k];
        let mut end = start + 1;
        while k + 1 < indices.len() && indices[k + 1] == end {
            end += 1;
            k += 1;
        }
        out += &format!("{start}..{end}\n");
        k += 1;
    }
    out
}

/// What one invocation does.
#[derive(Debug, Clone, PartialEq)]
enum Mode {
    /// `--print-example`.
    PrintExample,
    /// `--plan`: the drawn cases as JSON lines.
    Plan,
    /// `--rows-only [--cases LIST]`: CSV rows on stdout, no file.
    RowsOnly(Option<Vec<u64>>),
    /// `--todo`: open OUT/cases.csv, print the cases still to run.
    Todo,
    /// `--report-only [--ran N --elapsed S --runner TEXT]`: close OUT/cases.csv.
    ReportOnly(Option<Throughput>),
    /// The native campaign.
    Run,
}

impl Mode {
    /// The mode the flags select (clap refused the combinations that conflict).
    fn of(a: &CampaignArgs) -> Self {
        if a.print_example {
            Mode::PrintExample
        } else if a.plan {
            Mode::Plan
        } else if a.rows_only {
            Mode::RowsOnly(a.cases.clone().map(|c| c.0))
        } else if a.todo {
            Mode::Todo
        } else if a.report_only {
            Mode::ReportOnly(a.ran.map(|cases| Throughput {
                cases,
                seconds: a.elapsed.unwrap_or(f64::NAN),
                on: a.runner.clone().unwrap_or_else(|| "an external runner".into()),
            }))
        } else {
            Mode::Run
        }
    }
}

/// The campaign of the file with the flags' overrides, validated.
fn config(a: &CampaignArgs) -> Result<CampaignConfig, Failure> {
    let path =
        a.config.as_deref().ok_or_else(|| Failure::Refused("needs a campaign file (try --print-example)".into()))?;
    let mut cfg = refused(super::load(path))?;
    cfg.runs = a.runs.unwrap_or(cfg.runs);
    cfg.seed = a.seed.unwrap_or(cfg.seed);
    cfg.override_controller(a.observer.map(ObserverArg::kind), a.omega_o);
    refused(cfg.validate())?;
    Ok(cfg)
}

/// FMU mode's pair, refused before anything runs if a case of `indices` cannot be expressed.
fn fmus(a: &CampaignArgs, cfg: &CampaignConfig, indices: &[u64], check: bool) -> Result<Option<FmuPair>, Failure> {
    let (Some(c), Some(p)) = (&a.controller_fmu, &a.plant_fmu) else {
        return Ok(None);
    };
    let pair = refused(FmuPair::load(c, p, a.plant_names.as_deref()))?;
    if check {
        let refusals: Vec<(u64, Vec<String>)> =
            indices.iter().map(|&i| (i, pair.refusal(&cfg.case(i)))).filter(|(_, why)| !why.is_empty()).collect();
        if let Some((i, why)) = refusals.first() {
            return Err(Failure::Refused(format!(
                "case {i} cannot run in FMU mode: {} ({} of {} cases)",
                why.join("; "),
                refusals.len(),
                indices.len()
            )));
        }
    }
    Ok(Some(pair))
}

/// `strato campaign`.
pub fn main(a: CampaignArgs) -> Result<(), Failure> {
    let mode = Mode::of(&a);
    if mode == Mode::PrintExample {
        emit(include_str!("../../campaign-example.toml"));
        return Ok(());
    }
    let cfg = config(&a)?;
    if mode == Mode::Plan {
        use std::io::Write;
        let mut out = std::io::stdout().lock();
        for i in 0..cfg.runs {
            // A closed pipe (`| head`) ends the listing quietly.
            if writeln!(out, "{}", run::plan_line(&cfg, &cfg.case(i))).is_err() {
                break;
            }
        }
        return Ok(());
    }
    let indices: Vec<u64> = match &mode {
        Mode::RowsOnly(Some(list)) => {
            if let Some(i) = list.iter().find(|i| **i >= cfg.runs) {
                return Err(Failure::Refused(format!(
                    "invalid --cases: case {i} is beyond the campaign (runs = {})",
                    cfg.runs
                )));
            }
            list.clone()
        }
        _ => (0..cfg.runs).collect(),
    };
    let fmus = fmus(&a, &cfg, &indices, !matches!(mode, Mode::ReportOnly(_)))?;
    if let Mode::RowsOnly(_) = mode {
        let rows = failed(run::rows(&cfg, &indices, a.jobs, fmus.as_ref()))?;
        emit(&rows.iter().map(|r| r.join(",") + "\n").collect::<String>());
        return Ok(());
    }
    let out = &a.out;
    std::fs::create_dir_all(out).map_err(|e| Failure::Refused(format!("{}: {e}", out.display())))?;
    let csv = out.join("cases.csv");
    let started = std::time::Instant::now();
    let (rows, speed) = match mode {
        Mode::Todo => {
            let (_, todo) = refused(run::prepare(&cfg, &csv, fmus.as_ref()))?;
            emit(&ranges(&todo));
            return Ok(());
        }
        Mode::ReportOnly(speed) => (refused(run::finish(&cfg, &csv, fmus.as_ref()))?, speed),
        _ => {
            let (rows, ran) = failed(run::run(&cfg, &csv, a.jobs, true, fmus.as_ref()))?;
            let threads = a.jobs.map_or_else(rayon::current_num_threads, |j| j.max(1));
            let speed =
                Throughput { cases: ran, seconds: started.elapsed().as_secs_f64(), on: format!("{threads} threads") };
            (rows, Some(speed))
        }
    };
    let header = run::header(&cfg);
    let name = a.config.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
    let text = report::summary(&cfg, &name, &header, &rows, speed.as_ref());
    failed(
        std::fs::write(out.join("summary.txt"), &text)
            .map_err(|e| e.to_string())
            .and_then(|_| report::write(out, &cfg, &header, &rows, &text)),
    )?;
    emit(&format!("{text}\nwrote {}, summary.txt and report.html\n", csv.display()));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(clap::Parser)]
    struct Top {
        #[command(flatten)]
        a: CampaignArgs,
    }

    fn mode(args: &[&str]) -> Mode {
        let mut v = vec!["campaign"];
        v.extend(args);
        Mode::of(&Top::try_parse_from(v).unwrap().a)
    }

    /// Every spelling users' scripts pass today selects the mode it always did, in the same
    /// order of precedence (`--print-example` before `--plan` before `--rows-only`).
    #[test]
    fn the_flags_of_today_select_their_modes() {
        assert_eq!(mode(&["--print-example"]), Mode::PrintExample);
        assert_eq!(mode(&["c.toml", "--print-example", "--plan"]), Mode::PrintExample);
        assert_eq!(mode(&["c.toml", "--plan"]), Mode::Plan);
        assert_eq!(mode(&["c.toml", "--plan", "--rows-only"]), Mode::Plan);
        assert_eq!(mode(&["c.toml", "--rows-only"]), Mode::RowsOnly(None));
        assert_eq!(mode(&["c.toml", "--rows-only", "--cases", "0..3,7"]), Mode::RowsOnly(Some(vec![0, 1, 2, 7])));
        assert_eq!(mode(&["c.toml", "--todo", "--out", "d"]), Mode::Todo);
        assert_eq!(mode(&["c.toml", "--report-only"]), Mode::ReportOnly(None));
        let m = mode(&["c.toml", "--report-only", "--ran", "4", "--elapsed", "2.5", "--runner", "2 Dask workers"]);
        assert_eq!(m, Mode::ReportOnly(Some(Throughput { cases: 4, seconds: 2.5, on: "2 Dask workers".into() })));
        assert_eq!(mode(&["c.toml", "--runs", "3", "--seed", "9", "--jobs", "1"]), Mode::Run);
    }

    /// The conflicts clap enforced before stay refused (a mode flag that cannot act).
    #[test]
    fn conflicting_and_dangling_flags_stay_refused() {
        for bad in [
            &["c.toml", "--todo", "--plan"][..],
            &["c.toml", "--todo", "--rows-only"],
            &["c.toml", "--report-only", "--rows-only"],
            &["c.toml", "--cases", "0..2"],
            &["c.toml", "--ran", "3"],
            &["c.toml", "--report-only", "--elapsed", "3"],
            &["c.toml", "--plant-fmu", "p.fmu"],
        ] {
            let mut v = vec!["campaign"];
            v.extend(bad);
            assert!(Top::try_parse_from(v).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn case_lists_and_ranges_round_trip() {
        assert_eq!(parse_cases("0..3, 5,7..9").unwrap().0, vec![0, 1, 2, 5, 7, 8]);
        assert!(parse_cases("3..3").is_err() && parse_cases("x").is_err());
        assert_eq!(ranges(&[0, 1, 2, 5, 7, 8]), "0..3\n5..6\n7..9\n");
    }
}
