//! The closed loop a campaign case runs on: core's Simulation, or the FMUs (cli/src/fmi/cosim.rs),
//! behind one trait so that both run with the same divergence check, criteria and row
//! (campaign/run.rs).
use strato_core::{Metrics, Simulation, Vector6};

/// A closed loop a campaign case runs on: core's Simulation, or the FMUs (cosim.rs).
pub trait Stepper {
    /// True once the scenario's duration is covered.
    fn is_finished(&self) -> bool;
    /// Current time t_k \[s\].
    fn time(&self) -> f64;
    /// Up to `n` more steps, passing (t_k, e1_k) of each to `sink`; a refused step says why.
    fn run_steps(&mut self, n: u64, sink: &mut dyn FnMut(f64, &Vector6)) -> Result<u64, String>;
    /// The metrics so far, with the current state as the final one.
    fn metrics(&mut self) -> Result<Metrics, String>;
}

impl Stepper for Simulation {
    fn is_finished(&self) -> bool {
        Simulation::is_finished(self)
    }
    fn time(&self) -> f64 {
        Simulation::time(self)
    }
    fn run_steps(&mut self, n: u64, sink: &mut dyn FnMut(f64, &Vector6)) -> Result<u64, String> {
        Simulation::run_steps(self, n, |s| sink(s.t, &s.e1)).map_err(|e| e.to_string())
    }
    fn metrics(&mut self) -> Result<Metrics, String> {
        Ok(Simulation::metrics(self))
    }
}
