//! `strato`: the paper's run, single scenarios, scenario files, robustness campaigns and tuning.
//! This file is the command line only: clap's definitions and the dispatch to each command's
//! module, whose result goes through the CLI's one exit mapping ([`exit`]).
mod args;
mod campaign;
mod exit;
mod fmi;
mod paper;
mod reference_table;
mod scenario_file;
mod simulate;
mod tune;

// The paths fmi/cosim.rs names (another change rewrites that file; the move left it as it was).
use campaign::stepper as campaign_run;
use fmi::fmi2;

use args::{parse_omega_o, LawArg, MeasurementArg, ObserverArg, PresetArg};
use clap::{Parser, Subcommand};
use exit::{emit, refused, Failure};
use std::path::PathBuf;
use std::process::ExitCode;

/// The exit status of every command, for `--help`.
const EXIT_STATUS: &str = "Exit status: 0 done; 1 the input was accepted but running or writing failed; \
                           2 the input was refused (a file, a flag, a value, a scenario core will not run \
                           to the end), nothing written but what the message says.";

#[derive(Parser)]
#[command(
    name = "strato",
    version,
    about = "Robust trajectory-tracking control of stratospheric airships (BNFTSMC + ESO)",
    after_help = EXIT_STATUS
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
    Campaign(campaign::command::CampaignArgs),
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

impl Command {
    /// The name in messages (`strato NAME: ...`).
    fn name(&self) -> &'static str {
        match self {
            Command::Paper { .. } => "paper",
            Command::Simulate { .. } => "simulate",
            Command::Campaign(_) => "campaign",
            Command::Tune(_) => "tune",
            Command::Score { .. } => "score",
            Command::Scenario { .. } => "scenario",
        }
    }
}

/// `strato simulate`: the scenario (a file, a campaign case or the paper's) with the flags applied.
fn simulate(
    scenario: Option<PathBuf>,
    case: Option<u64>,
    opts: simulate::Overrides,
    json: bool,
    csv: Option<PathBuf>,
) -> Result<(), Failure> {
    let base = match (case, scenario.as_deref()) {
        (Some(seed), Some(file)) => Some(refused(campaign::load(file))?.case_from_seed(0, seed).scenario),
        (Some(_), None) => return Err(Failure::Refused("--case needs the campaign file as SCENARIO".into())),
        // Validated with the flags applied: `--measurement sampled` makes a file with sensor
        // rates valid as run.
        (None, Some(file)) => Some(refused(scenario_file::read(file).and_then(|s| {
            let mut run = s;
            opts.apply(&mut run);
            run.validate().map_err(|e| scenario_file::ScenarioError(format!("{}: {e}", file.display())))?;
            Ok(s)
        }))?),
        (None, None) => None,
    };
    simulate::run(base.unwrap_or_default(), &opts, json, csv.as_deref())
}

/// `strato score`.
fn score(trace: Option<PathBuf>) -> Result<(), Failure> {
    use std::io::Read;
    let (text, origin) = match trace.as_deref().filter(|p| p.as_os_str() != "-") {
        Some(p) => (std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display())), p.display().to_string()),
        None => {
            let mut t = String::new();
            (std::io::stdin().read_to_string(&mut t).map(|_| t).map_err(|e| e.to_string()), "stdin".into())
        }
    };
    let m = refused(text.and_then(|t| simulate::score::score(&t, &origin)))?;
    emit(&format!("{}\n", simulate::json(&m)));
    Ok(())
}

/// `strato scenario`.
fn scenario(print_default: bool, check: Option<PathBuf>) -> Result<(), Failure> {
    if let Some(path) = check {
        refused(scenario_file::load(&path))?;
    } else if print_default {
        emit(&scenario_file::default_toml());
    } else {
        return Err(Failure::Refused("nothing to do (try --print-default)".into()));
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let name = cli.command.name();
    let result = match cli.command {
        Command::Paper { duration, dt, out, csv_interval, full_traces, observer, omega_o } => {
            let csv_interval = if full_traces { 0.0 } else { csv_interval };
            let observers = match observer {
                Some(o) => vec![o.kind()],
                None => vec![strato_core::ObserverKind::Discrete, strato_core::ObserverKind::Eso],
            };
            refused(paper::run(&paper::PaperOptions { duration, dt, out, csv_interval, observers, omega_o }))
                .map(|t| emit(&t))
        }
        Command::Simulate { scenario, law, preset, measurement, observer, omega_o, duration, dt, json, csv, case } => {
            let opts = simulate::Overrides {
                law: law.map(LawArg::law),
                preset: preset.map(PresetArg::preset),
                measurement: measurement.map(MeasurementArg::measurement),
                observer: observer.map(ObserverArg::kind),
                omega_o,
                duration,
                dt,
            };
            simulate(scenario, case, opts, json, csv)
        }
        Command::Campaign(args) => campaign::command::main(args),
        Command::Tune(args) => tune::main(args),
        Command::Score { trace } => score(trace),
        Command::Scenario { print_default, check } => scenario(print_default, check),
    };
    exit::finish(name, result)
}
