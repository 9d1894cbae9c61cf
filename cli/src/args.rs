//! The flag values several commands share (law, preset, measurement, observer, `--omega-o`),
//! each a clap value that maps to core's enum: the commands match on enums, never on the text.
use strato_core::{Law, Measurement, ObserverKind, Preset};

/// `--law`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum LawArg {
    /// The paper's BNFTSMC.
    Bnftsmc,
    /// The BSMC baseline.
    Bsmc,
}

impl LawArg {
    /// Core's law.
    pub fn law(self) -> Law {
        match self {
            LawArg::Bnftsmc => Law::Bnftsmc,
            LawArg::Bsmc => Law::Bsmc,
        }
    }
}

/// `--preset`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum PresetArg {
    /// The paper-scale 80 m airship (the default).
    Strato80,
    /// A large high-altitude airship: the saturation stress case.
    Haa230,
}

impl PresetArg {
    /// Core's preset.
    pub fn preset(self) -> Preset {
        match self {
            PresetArg::Strato80 => Preset::Strato80,
            PresetArg::Haa230 => Preset::Haa230,
        }
    }
}

/// `--measurement`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum MeasurementArg {
    /// The paper's analysis: plant, observer and auxiliary system in one RK4 step.
    Continuous,
    /// A digital controller with sample-and-hold.
    Sampled,
}

impl MeasurementArg {
    /// Core's measurement mode.
    pub fn measurement(self) -> Measurement {
        match self {
            MeasurementArg::Continuous => Measurement::Continuous,
            MeasurementArg::Sampled => Measurement::Sampled,
        }
    }
}

/// `--observer`.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ObserverArg {
    /// The paper's continuous-time ESO integrated over each held sample.
    Eso,
    /// The discrete-time ESO (the default of sampled runs).
    Discrete,
}

impl ObserverArg {
    /// Core's observer kind.
    pub fn kind(self) -> ObserverKind {
        match self {
            ObserverArg::Eso => ObserverKind::Eso,
            ObserverArg::Discrete => ObserverKind::Discrete,
        }
    }
}

/// `--omega-o`: one number for all six channels, or six comma-separated ones (x, y, z, phi,
/// theta, psi). Only the syntax is checked here; the range (> 0) is the scenario's check, so the
/// message is the same as for the file key.
pub fn parse_omega_o(text: &str) -> Result<[f64; 6], String> {
    let bad = || format!("`{text}`: expected one number or six comma-separated numbers [rad/s]");
    let v: Vec<f64> = text.split(',').map(|p| p.trim().parse::<f64>().map_err(|_| bad())).collect::<Result<_, _>>()?;
    match v.len() {
        1 => Ok([v[0]; 6]),
        6 => Ok([v[0], v[1], v[2], v[3], v[4], v[5]]),
        _ => Err(bad()),
    }
}
