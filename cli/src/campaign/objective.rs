//! The `[objective]` table of a campaign file (docs/scenario.md, "Tuning"): the weights of the
//! terms `strato tune` sums per case and the penalties of failed and stopped cases. A campaign
//! checks it and ignores it; the tune's value of a candidate is cli/src/tune/objective.rs.
use serde::{Deserialize, Serialize};

/// Weights of the objective (every one >= 0) and the penalties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Objective {
    /// RMS |zeta_e| over t >= criteria.after \[m\].
    pub rms_position: f64,
    /// RMS |gamma_e| over t >= criteria.after \[rad\].
    pub rms_attitude: f64,
    /// IAE of |zeta_e| over the run \[m s\].
    pub iae_position: f64,
    /// IAE of |gamma_e| \[rad s\].
    pub iae_attitude: f64,
    /// ITAE of |zeta_e| \[m s^2\].
    pub itae_position: f64,
    /// ITAE of |gamma_e| \[rad s^2\].
    pub itae_attitude: f64,
    /// ISE of the applied force \[N^2 s\].
    pub ise_force: f64,
    /// ISE of the applied torque \[N^2 m^2 s\].
    pub ise_torque: f64,
    /// Peak |sat(u)| of the force channels \[N\].
    pub peak_force: f64,
    /// Peak |sat(u)| of the torque channels \[N m\].
    pub peak_torque: f64,
    /// Total variation per second of the forces, summed over channels \[N/s\] (chattering).
    pub tv_force: f64,
    /// Total variation per second of the torques \[N m/s\].
    pub tv_torque: f64,
    /// Added for a case that finishes but misses the criteria.
    pub failed_penalty: f64,
    /// The value of a case that stops early (and of every case of a refused candidate).
    pub diverged_penalty: f64,
}

impl Default for Objective {
    fn default() -> Self {
        Self {
            rms_position: 1.0,
            rms_attitude: 0.0,
            iae_position: 0.0,
            iae_attitude: 0.0,
            itae_position: 0.0,
            itae_attitude: 0.0,
            ise_force: 0.0,
            ise_torque: 0.0,
            peak_force: 0.0,
            peak_torque: 0.0,
            tv_force: 0.0,
            tv_torque: 0.0,
            failed_penalty: 10.0,
            diverged_penalty: 1000.0,
        }
    }
}

/// A weighted term of the objective, in the table's order (the order of the sum).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Term {
    /// `rms_position`.
    RmsPosition,
    /// `rms_attitude`.
    RmsAttitude,
    /// `iae_position`.
    IaePosition,
    /// `iae_attitude`.
    IaeAttitude,
    /// `itae_position`.
    ItaePosition,
    /// `itae_attitude`.
    ItaeAttitude,
    /// `ise_force`.
    IseForce,
    /// `ise_torque`.
    IseTorque,
    /// `peak_force`.
    PeakForce,
    /// `peak_torque`.
    PeakTorque,
    /// `tv_force`.
    TvForce,
    /// `tv_torque`.
    TvTorque,
}

impl Term {
    /// Every term, in the table's order.
    pub const ALL: [Term; 12] = [
        Term::RmsPosition,
        Term::RmsAttitude,
        Term::IaePosition,
        Term::IaeAttitude,
        Term::ItaePosition,
        Term::ItaeAttitude,
        Term::IseForce,
        Term::IseTorque,
        Term::PeakForce,
        Term::PeakTorque,
        Term::TvForce,
        Term::TvTorque,
    ];

    /// Its key in the `[objective]` table.
    pub fn key(self) -> &'static str {
        match self {
            Term::RmsPosition => "rms_position",
            Term::RmsAttitude => "rms_attitude",
            Term::IaePosition => "iae_position",
            Term::IaeAttitude => "iae_attitude",
            Term::ItaePosition => "itae_position",
            Term::ItaeAttitude => "itae_attitude",
            Term::IseForce => "ise_force",
            Term::IseTorque => "ise_torque",
            Term::PeakForce => "peak_force",
            Term::PeakTorque => "peak_torque",
            Term::TvForce => "tv_force",
            Term::TvTorque => "tv_torque",
        }
    }
}

impl Objective {
    /// The weight of a term.
    pub fn weight(&self, t: Term) -> f64 {
        match t {
            Term::RmsPosition => self.rms_position,
            Term::RmsAttitude => self.rms_attitude,
            Term::IaePosition => self.iae_position,
            Term::IaeAttitude => self.iae_attitude,
            Term::ItaePosition => self.itae_position,
            Term::ItaeAttitude => self.itae_attitude,
            Term::IseForce => self.ise_force,
            Term::IseTorque => self.ise_torque,
            Term::PeakForce => self.peak_force,
            Term::PeakTorque => self.peak_torque,
            Term::TvForce => self.tv_force,
            Term::TvTorque => self.tv_torque,
        }
    }

    /// Every weight and penalty finite and >= 0, at least one weight > 0; the error names the key.
    pub fn validate(&self) -> Result<(), String> {
        let bad = |k: &str, v: f64| format!("invalid objective.{k} = {v}: allowed a finite number >= 0");
        for t in Term::ALL {
            let v = self.weight(t);
            if !(v >= 0.0 && v.is_finite()) {
                return Err(bad(t.key(), v));
            }
        }
        for (k, v) in [("failed_penalty", self.failed_penalty), ("diverged_penalty", self.diverged_penalty)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(bad(k, v));
            }
        }
        if Term::ALL.iter().all(|t| self.weight(*t) == 0.0) {
            return Err(format!(
                "invalid objective: every weight is 0; give one of {} a weight > 0",
                Term::ALL.iter().map(|t| t.key()).collect::<Vec<_>>().join(", ")
            ));
        }
        Ok(())
    }

    /// "1 x RMS |zeta_e| (t >= 60 s) + 10 per failed case + 1000 per diverged case".
    pub fn describe(&self, after: f64) -> String {
        let mut parts: Vec<String> = Term::ALL
            .iter()
            .filter(|t| self.weight(**t) != 0.0)
            .map(|&t| match t {
                Term::RmsPosition => format!("{} x RMS |zeta_e| (t >= {after} s)", self.weight(t)),
                Term::RmsAttitude => format!("{} x RMS |gamma_e| (t >= {after} s)", self.weight(t)),
                _ => format!("{} x {}", self.weight(t), t.key()),
            })
            .collect();
        parts.push(format!("{} per failed case", self.failed_penalty));
        parts.push(format!("{} per diverged case", self.diverged_penalty));
        format!("mean over cases of {}", parts.join(" + "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The serde keys, Term::key and Term::ALL agree: every key of the table is a term or a
    /// penalty, in the struct's order (the order of the sum).
    #[test]
    fn the_terms_are_the_table_keys_in_order() {
        let v = toml::Value::try_from(Objective::default()).unwrap();
        let keys: Vec<&String> = v.as_table().unwrap().keys().collect();
        let mut expected: Vec<&str> = Term::ALL.iter().map(|t| t.key()).collect();
        expected.extend(["failed_penalty", "diverged_penalty"]);
        let mut sorted = expected.clone();
        sorted.sort();
        assert_eq!(keys, sorted);
        let o = Objective { tv_torque: 7.0, ..Objective::default() };
        assert_eq!(o.weight(Term::TvTorque), 7.0);
    }
}
