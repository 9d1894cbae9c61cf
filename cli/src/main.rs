//! `strato`: the paper's run, single scenarios and scenario files (issue 2).
mod csv;
mod figures;
mod paper;
mod report;
mod scenario_file;
mod simulate;
mod table;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "strato", version, about = "Robust trajectory-tracking control of stratospheric airships (BNFTSMC + ESO)")]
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

#[derive(Subcommand)]
enum Command {
    /// The paper's scenario: Table 2 (both laws, continuous and sampled), CSVs, figures 4-17, report.html.
    Paper {
        /// Simulated time [s].
        #[arg(long, default_value_t = 200.0)]
        duration: f64,
        /// Step and sample time [s].
        #[arg(long, default_value_t = 0.001)]
        dt: f64,
        /// Output folder.
        #[arg(long, default_value = "out/paper")]
        out: PathBuf,
        /// Interval between CSV rows [s]; 0 writes every step.
        #[arg(long, default_value_t = 0.01)]
        csv_interval: f64,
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
        /// Simulated time [s].
        #[arg(long)]
        duration: Option<f64>,
        /// Step and sample time [s].
        #[arg(long)]
        dt: Option<f64>,
        /// Print the metrics as one JSON object.
        #[arg(long)]
        json: bool,
        /// Also write every sample to this CSV file.
        #[arg(long)]
        csv: Option<PathBuf>,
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Paper { duration, dt, out, csv_interval } => {
            match paper::run(&paper::PaperOptions { duration, dt, out, csv_interval }) {
                Ok(text) => {
                    print!("{text}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("strato paper: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Command::Simulate { scenario, law, preset, measurement, duration, dt, json, csv } => {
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
                duration,
                dt,
            };
            simulate::run(scenario.as_deref(), &opts, json, csv.as_deref())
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
                print!("{}", scenario_file::default_toml());
                ExitCode::SUCCESS
            } else {
                eprintln!("strato scenario: nothing to do (try --print-default)");
                ExitCode::from(2)
            }
        }
    }
}
