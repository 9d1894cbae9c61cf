//! `strato`: the paper's run, single scenarios, scenario files and robustness campaigns.
mod campaign;
mod fmi;
mod paper;
mod scenario_file;
mod simulate;
mod tune;

// The paths fmi/cosim.rs names (another change rewrites that file; the move left it as it was).
use campaign::run as campaign_run;
use fmi::fmi2;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "strato",
    version,
    about = "Robust trajectory-tracking control of stratospheric airships (BNFTSMC + ESO)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum LawArg {
    Bnftsmc,
    Bsmc,
}

#[derive(Clone, Copy, ValueEnum)]
enum PresetArg {
    Strato80,
    Haa230,
}

#[derive(Clone, Copy, ValueEnum)]
enum MeasurementArg {
    Continuous,
    Sampled,
}

#[derive(Clone, Copy, ValueEnum)]
enum ObserverArg {
    /// The paper's continuous-time ESO integrated over each held sample.
    Eso,
    /// The discrete-time ESO (the default of sampled runs).
    Discrete,
}

impl ObserverArg {
    fn kind(self) -> strato_core::ObserverKind {
        match self {
            ObserverArg::Eso => strato_core::ObserverKind::Eso,
            ObserverArg::Discrete => strato_core::ObserverKind::Discrete,
        }
    }
}

/// `--omega-o`: one number for all six channels, or six comma-separated ones (x, y, z, phi,
/// theta, psi). Only the syntax is checked here; the range (> 0) is the scenario's check, so the
/// message is the same as for the file key.
fn parse_omega_o(text: &str) -> Result<[f64; 6], String> {
    let bad = || format!("`{text}`: expected one number or six comma-separated numbers [rad/s]");
    let v: Vec<f64> = text.split(',').map(|p| p.trim().parse::<f64>().map_err(|_| bad())).collect::<Result<_, _>>()?;
    match v.len() {
        1 => Ok([v[0]; 6]),
        6 => Ok([v[0], v[1], v[2], v[3], v[4], v[5]]),
        _ => Err(bad()),
    }
}

/// The case indices of `--cases`.
#[derive(Clone)]
struct CaseList(Vec<u64>);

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

// The doc comments are clap's help text, where units are written as `[s]`, not as links.
#[allow(rustdoc::broken_intra_doc_links)]
#[derive(Subcommand)]
enum Command {
    /// The paper's scenario: Table 2 (continuous), the "As deployed" table and figure (sampled, both
    /// observers, 5 Hz to 5 kHz), CSVs, figures 4-18, report.html.
    Paper {
        /// Simulated time [s].
        #[arg(long, default_value_t = 200.0, allow_negative_numbers = true)]
        duration: f64,
        /// Step of the continuous analysis (Table 2) [s]; the sampled runs use their own rates.
        #[arg(long, default_value_t = 0.001, allow_negative_numbers = true)]
        dt: f64,
        /// Output folder.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Interval between CSV rows [s]; 0 writes every step. The default keeps the six CSVs
        /// near 1.5 MB each (every signal of every step is --full-traces).
        #[arg(long, default_value_t = 0.2, allow_negative_numbers = true)]
        csv_interval: f64,
        /// Write every step of every CSV run (about 0.75 GB for the 200 s paper run).
        #[arg(long, conflicts_with = "csv_interval")]
        full_traces: bool,
        /// Only this observer in the sampled runs (default: both).
        #[arg(long, value_enum)]
        observer: Option<ObserverArg>,
        /// Discrete-observer bandwidth of the sampled runs [rad/s]: one number or six comma-separated.
        #[arg(long, value_name = "W", value_parser = parse_omega_o, allow_negative_numbers = true)]
        omega_o: Option<[f64; 6]>,
    },
    /// One closed-loop run of a scenario (the paper's by default).
    Simulate {
        /// Scenario file (TOML; see `strato scenario --print-default`).
        scenario: Option<PathBuf>,
        /// Control law.
        #[arg(long, value_enum)]
        law: Option<LawArg>,
        /// Airship parameter preset (plant and nominal model).
        #[arg(long, value_enum)]
        preset: Option<PresetArg>,
        /// Measurement mode.
        #[arg(long, value_enum)]
        measurement: Option<MeasurementArg>,
        /// Observer of a sampled run (continuous measurement integrates the paper's ESO).
        #[arg(long, value_enum)]
        observer: Option<ObserverArg>,
        /// Discrete-observer bandwidth [rad/s]: one number for all six channels, or six comma-separated.
        #[arg(long, value_name = "W", value_parser = parse_omega_o, allow_negative_numbers = true)]
        omega_o: Option<[f64; 6]>,
        // Negative numbers are values, so that the scenario's validator names the range.
        /// Simulated time [s].
        #[arg(long, allow_negative_numbers = true)]
        duration: Option<f64>,
        /// Step and sample time [s].
        #[arg(long, allow_negative_numbers = true)]
        dt: Option<f64>,
        /// Print the metrics as one JSON object.
        #[arg(long)]
        json: bool,
        /// Also write every sample to this CSV file.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Replay one case of a campaign: SCENARIO is then the campaign file, SEED the case seed.
        #[arg(long, value_name = "SEED")]
        case: Option<u64>,
    },
    /// A Monte Carlo robustness campaign over a campaign file.
    Campaign {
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
    },
    /// Tune one law's gains on a campaign file (CMA-ES with restarts; docs/scenario.md, "Tuning").
    Tune(tune::TuneArgs),
    /// Core's metrics of a closed loop run elsewhere, from its trace (a CSV: t, h, e1 and sat(u)
    /// per sample, then a final row of t_end and e1 with u empty; `simulate --csv` writes one),
    /// printed as the JSON of `simulate --json`.
    #[command(after_help = simulate::score::FORMAT)]
    Score {
        /// The trace (`-` or absent: standard input).
        trace: Option<PathBuf>,
    },
    /// Scenario files.
    Scenario {
        /// Print the full default scenario as commented TOML.
        #[arg(long)]
        print_default: bool,
        /// Check a scenario file and exit 0 if it is valid.
        #[arg(long)]
        check: Option<PathBuf>,
    },
}

/// Prints to stdout; a closed pipe (`| head`) is not an error.
fn emit(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Paper { duration, dt, out, csv_interval, full_traces, observer, omega_o } => {
            let csv_interval = if full_traces { 0.0 } else { csv_interval };
            let observers = match observer {
                Some(o) => vec![o.kind()],
                None => vec![strato_core::ObserverKind::Discrete, strato_core::ObserverKind::Eso],
            };
            match paper::run(&paper::PaperOptions { duration, dt, out, csv_interval, observers, omega_o }) {
                Ok(text) => {
                    emit(&text);
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("strato paper: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Simulate { scenario, law, preset, measurement, observer, omega_o, duration, dt, json, csv, case } => {
            let opts = simulate::Overrides {
                law: law.map(|l| match l {
                    LawArg::Bnftsmc => strato_core::Law::Bnftsmc,
                    LawArg::Bsmc => strato_core::Law::Bsmc,
                }),
                preset: preset.map(|p| match p {
                    PresetArg::Strato80 => strato_core::Preset::Strato80,
                    PresetArg::Haa230 => strato_core::Preset::Haa230,
                }),
                measurement: measurement.map(|m| match m {
                    MeasurementArg::Continuous => strato_core::Measurement::Continuous,
                    MeasurementArg::Sampled => strato_core::Measurement::Sampled,
                }),
                observer: observer.map(ObserverArg::kind),
                omega_o,
                duration,
                dt,
            };
            let base = match (case, scenario.as_deref()) {
                (Some(seed), Some(file)) => match campaign::load(file) {
                    Ok(c) => Some(c.case_from_seed(0, seed).scenario),
                    Err(e) => {
                        eprintln!("strato: {e}");
                        return ExitCode::from(2);
                    }
                },
                (Some(_), None) => {
                    eprintln!("strato: --case needs the campaign file as SCENARIO");
                    return ExitCode::from(2);
                }
                // Validated with the flags applied: `--measurement sampled` makes a file with sensor
                // rates valid as run.
                (None, Some(file)) => match scenario_file::read(file).and_then(|s| {
                    let mut run = s;
                    opts.apply(&mut run);
                    run.validate().map_err(|e| scenario_file::ScenarioError(format!("{}: {e}", file.display())))?;
                    Ok(s)
                }) {
                    Ok(s) => Some(s),
                    Err(e) => {
                        eprintln!("strato: {e}");
                        return ExitCode::from(2);
                    }
                },
                (None, None) => None,
            };
            simulate::run(base.unwrap_or_default(), &opts, json, csv.as_deref())
        }
        Command::Campaign {
            config,
            runs,
            seed,
            out,
            jobs,
            observer,
            omega_o,
            print_example,
            plan,
            cases,
            rows_only,
            todo,
            report_only,
            ran,
            elapsed,
            runner,
            controller_fmu,
            plant_fmu,
            plant_names,
        } => {
            if print_example {
                emit(include_str!("../campaign-example.toml"));
                return ExitCode::SUCCESS;
            }
            let mut cfg = match config.as_deref().map(campaign::load) {
                Some(Ok(c)) => c,
                Some(Err(e)) => {
                    eprintln!("strato: {e}");
                    return ExitCode::from(2);
                }
                None => {
                    eprintln!("strato campaign: needs a campaign file (try --print-example)");
                    return ExitCode::from(2);
                }
            };
            cfg.runs = runs.unwrap_or(cfg.runs);
            cfg.seed = seed.unwrap_or(cfg.seed);
            cfg.override_controller(observer.map(ObserverArg::kind), omega_o);
            if let Err(e) = cfg.validate() {
                eprintln!("strato campaign: {e}");
                return ExitCode::from(2);
            }
            if plan {
                use std::io::Write;
                let mut out = std::io::stdout().lock();
                for i in 0..cfg.runs {
                    // A closed pipe (`| head`) ends the listing quietly.
                    if writeln!(out, "{}", campaign::plan_line(&cfg, &cfg.case(i))).is_err() {
                        break;
                    }
                }
                return ExitCode::SUCCESS;
            }
            let fmus = match (&controller_fmu, &plant_fmu) {
                (Some(c), Some(p)) => match fmi::cosim::FmuPair::load(c, p, plant_names.as_deref()) {
                    Ok(pair) => Some(pair),
                    Err(e) => {
                        eprintln!("strato campaign: {e}");
                        return ExitCode::from(2);
                    }
                },
                _ => None,
            };
            let indices: Vec<u64> = match cases.map(|c| c.0) {
                Some(list) => {
                    if let Some(i) = list.iter().find(|i| **i >= cfg.runs) {
                        eprintln!(
                            "strato campaign: invalid --cases: case {i} is beyond the campaign (runs = {})",
                            cfg.runs
                        );
                        return ExitCode::from(2);
                    }
                    list
                }
                None => (0..cfg.runs).collect(),
            };
            // FMU mode refuses the campaign before anything runs if a case cannot be expressed.
            if let Some(pair) = &fmus {
                if !report_only {
                    let refused: Vec<(u64, Vec<String>)> = indices
                        .iter()
                        .map(|&i| (i, pair.refusal(&cfg.case(i))))
                        .filter(|(_, why)| !why.is_empty())
                        .collect();
                    if let Some((i, why)) = refused.first() {
                        eprintln!(
                            "strato campaign: case {i} cannot run in FMU mode: {} ({} of {} cases)",
                            why.join("; "),
                            refused.len(),
                            indices.len()
                        );
                        return ExitCode::from(2);
                    }
                }
            }
            if rows_only {
                return match campaign::run::rows(&cfg, &indices, jobs, fmus.as_ref()) {
                    Ok(rows) => {
                        let text: String = rows.iter().map(|r| r.join(",") + "\n").collect();
                        emit(&text);
                        ExitCode::SUCCESS
                    }
                    Err(e) => {
                        eprintln!("strato campaign: {e}");
                        ExitCode::from(1)
                    }
                };
            }
            if let Err(e) = std::fs::create_dir_all(&out) {
                eprintln!("strato: {}: {e}", out.display());
                return ExitCode::from(2);
            }
            let csv = out.join("cases.csv");
            if todo {
                return match campaign::run::prepare(&cfg, &csv, fmus.as_ref()) {
                    Ok((_, todo)) => {
                        emit(&ranges(&todo));
                        ExitCode::SUCCESS
                    }
                    Err(e) => {
                        eprintln!("strato campaign: {e}");
                        ExitCode::from(2)
                    }
                };
            }
            let started = std::time::Instant::now();
            let (rows, speed) = if report_only {
                match campaign::run::finish(&cfg, &csv, fmus.as_ref()) {
                    Ok(rows) => {
                        let speed = ran.map(|cases| campaign::report::Throughput {
                            cases,
                            seconds: elapsed.unwrap_or(f64::NAN),
                            on: runner.clone().unwrap_or_else(|| "an external runner".into()),
                        });
                        (rows, speed)
                    }
                    Err(e) => {
                        eprintln!("strato campaign: {e}");
                        return ExitCode::from(2);
                    }
                }
            } else {
                match campaign::run::run(&cfg, &csv, jobs, true, fmus.as_ref()) {
                    Ok((rows, ran)) => {
                        let threads = jobs.map_or_else(rayon::current_num_threads, |j| j.max(1));
                        let speed = campaign::report::Throughput {
                            cases: ran,
                            seconds: started.elapsed().as_secs_f64(),
                            on: format!("{threads} threads"),
                        };
                        (rows, Some(speed))
                    }
                    Err(e) => {
                        eprintln!("strato campaign: {e}");
                        return ExitCode::from(1);
                    }
                }
            };
            let header = campaign::run::header(&cfg);
            let name = config.as_ref().map(|p| p.display().to_string()).unwrap_or_default();
            let text = campaign::report::summary(&cfg, &name, &header, &rows, speed.as_ref());
            let write = std::fs::write(out.join("summary.txt"), &text)
                .map_err(|e| e.to_string())
                .and_then(|_| campaign::report::write(&out, &cfg, &header, &rows, &text));
            if let Err(e) = write {
                eprintln!("strato campaign: {e}");
                return ExitCode::from(1);
            }
            emit(&format!("{text}\nwrote {}, summary.txt and report.html\n", csv.display()));
            ExitCode::SUCCESS
        }
        Command::Tune(args) => tune::main(args),
        Command::Score { trace } => {
            use std::io::Read;
            let (text, origin) = match trace.as_deref().filter(|p| p.as_os_str() != "-") {
                Some(p) => {
                    (std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display())), p.display().to_string())
                }
                None => {
                    let mut t = String::new();
                    (std::io::stdin().read_to_string(&mut t).map(|_| t).map_err(|e| e.to_string()), "stdin".into())
                }
            };
            match text.and_then(|t| simulate::score::score(&t, &origin)) {
                Ok(m) => {
                    emit(&format!("{}\n", simulate::json(&m)));
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("strato score: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Scenario { print_default, check } => {
            if let Some(path) = check {
                return match scenario_file::load(&path) {
                    Ok(_) => ExitCode::SUCCESS,
                    Err(e) => {
                        eprintln!("strato: {e}");
                        ExitCode::from(2)
                    }
                };
            }
            if print_default {
                emit(&scenario_file::default_toml());
                ExitCode::SUCCESS
            } else {
                eprintln!("strato scenario: nothing to do (try --print-default)");
                ExitCode::from(2)
            }
        }
    }
}
