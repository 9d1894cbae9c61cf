//! CMA-ES with IPOP restarts as an ask/tell machine, on the `cmaes` crate.
//!
//! The crate's `CMAES::next()` samples a generation, evaluates it through its own objective
//! function and updates; it has no ask/tell and its state does not serialise. Seeded, it is
//! deterministic, so the ask/tell here is a replay: [`next`] rebuilds every run from the tune's
//! seed and feeds it the objective values already told (by evaluation index); the first
//! generation that holds an untold candidate is returned as the asks. The optimizer state is thus
//! a pure function of (settings, told values): a resumed or a Dask-driven tune sees exactly the
//! candidates a local, uninterrupted one does. Replaying costs a few matrix updates per
//! generation (dimension ~20), nothing beside the simulations.
//!
//! Restarts (IPOP, Auger and Hansen 2005): when a run meets one of the crate's termination
//! criteria, the next starts with twice the population, from the best candidate so far (not a
//! random point: a tune starts from gains that already work) with the initial step size.
use cmaes::{CMAESOptions, DVector};
use std::cell::RefCell;
use std::collections::BTreeMap;
use strato_core::noise::SplitMix64;

/// What the optimizer needs to know of the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Dimension of the internal coordinates.
    pub dim: usize,
    /// The first run's mean.
    pub start: Vec<f64>,
    /// Initial step size in internal units.
    pub sigma0: f64,
    /// Evaluations allowed.
    pub budget: u64,
    /// The tune's seed.
    pub seed: u64,
}

/// A candidate to evaluate.
#[derive(Debug, Clone, PartialEq)]
pub struct Ask {
    /// Evaluation index (0-based, across runs).
    pub index: u64,
    /// Generation (across runs).
    pub generation: u64,
    /// Restart run (0: the first).
    pub run: u32,
    /// Internal coordinates.
    pub z: Vec<f64>,
}

/// A told evaluation: its point and its (finite) objective value.
#[derive(Debug, Clone, PartialEq)]
pub struct Told {
    /// Internal coordinates the candidate had when asked.
    pub z: Vec<f64>,
    /// Objective value (minimised).
    pub value: f64,
}

/// What the tune does next.
#[derive(Debug, Clone, PartialEq)]
pub enum Next {
    /// Evaluate these (the untold candidates of the current generation, within the budget).
    Evaluate(Vec<Ask>),
    /// The budget is spent.
    Done,
}

/// A generation as replayed, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Generation {
    /// Generation (across runs).
    pub generation: u64,
    /// Restart run.
    pub run: u32,
    /// Population size.
    pub lambda: usize,
    /// Step size sigma when it was sampled.
    pub sigma: f64,
}

struct Feed<'a> {
    told: &'a BTreeMap<u64, Told>,
    budget: u64,
    next_index: u64,
    generation: u64,
    run: u32,
    asks: Vec<Ask>,
    /// A candidate at or beyond the budget was sampled in this generation.
    over_budget: bool,
    mismatch: Option<u64>,
    best: Option<(f64, Vec<f64>)>,
}

fn run_seed(seed: u64, run: u32) -> u64 {
    SplitMix64(seed ^ (u64::from(run) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15)).next_u64()
}

/// The next candidates of the tune, given every evaluation told so far, and the generations
/// replayed (for the report).
pub fn next(settings: &Settings, told: &BTreeMap<u64, Told>) -> Result<(Next, Vec<Generation>), String> {
    if settings.dim == 0 {
        return Err("nothing to tune (no parameters)".into());
    }
    let lambda0 = 4 + (3.0 * (settings.dim as f64).ln()).floor() as usize;
    let feed = RefCell::new(Feed {
        told,
        budget: settings.budget,
        next_index: 0,
        generation: 0,
        run: 0,
        asks: Vec::new(),
        over_budget: false,
        mismatch: None,
        best: None,
    });
    let mut generations = Vec::new();
    let mut run = 0u32;
    loop {
        let mean = match (&feed.borrow().best, run) {
            (Some((_, z)), r) if r > 0 => z.clone(),
            _ => settings.start.clone(),
        };
        let lambda = lambda0 << run.min(10);
        let objective = |z: &DVector<f64>| -> f64 {
            let mut f = feed.borrow_mut();
            let index = f.next_index;
            f.next_index += 1;
            if index >= f.budget {
                f.over_budget = true;
                return 0.0;
            }
            let z: Vec<f64> = z.iter().copied().collect();
            match f.told.get(&index) {
                Some(t) => {
                    // Bit-for-bit: a told point that differs means another tune's state.
                    if t.z.len() != z.len() || t.z.iter().zip(&z).any(|(a, b)| a.to_bits() != b.to_bits()) {
                        f.mismatch.get_or_insert(index);
                    }
                    if !matches!(&f.best, Some((v, _)) if *v <= t.value) {
                        f.best = Some((t.value, z));
                    }
                    t.value
                }
                None => {
                    let (generation, run) = (f.generation, f.run);
                    f.asks.push(Ask { index, generation, run, z });
                    // A placeholder: this generation is discarded once its asks are known.
                    0.0
                }
            }
        };
        let mut cma = CMAESOptions::new(mean, settings.sigma0)
            .population_size(lambda)
            .seed(run_seed(settings.seed, run))
            .build(objective)
            .map_err(|e| format!("CMA-ES options: {e:?}"))?;
        feed.borrow_mut().run = run;
        loop {
            let sigma = cma.sigma();
            let terminated = cma.next();
            let mut f = feed.borrow_mut();
            if let Some(i) = f.mismatch {
                return Err(format!(
                    "evaluation {i} of the saved state is not the candidate this tune asks for (another seed, \
                     campaign or parameter list wrote it)"
                ));
            }
            generations.push(Generation { generation: f.generation, run, lambda, sigma });
            f.generation += 1;
            if !f.asks.is_empty() {
                return Ok((Next::Evaluate(std::mem::take(&mut f.asks)), generations));
            }
            if f.over_budget {
                generations.pop();
                return Ok((Next::Done, generations));
            }
            if terminated.is_some() {
                break;
            }
        }
        run += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(settings: &Settings, f: impl Fn(&[f64]) -> f64) -> BTreeMap<u64, Told> {
        let mut told = BTreeMap::new();
        while let (Next::Evaluate(asks), _) = next(settings, &told).unwrap() {
            for a in asks {
                told.insert(a.index, Told { value: f(&a.z), z: a.z });
            }
        }
        told
    }

    #[test]
    fn finds_the_minimum_of_a_shifted_ellipsoid_within_the_budget() {
        let s = Settings { dim: 4, start: vec![0.0; 4], sigma0: 1.0, budget: 1500, seed: 7 };
        let f = |z: &[f64]| z.iter().enumerate().map(|(i, v)| (i as f64 + 1.0) * (v - 1.5).powi(2)).sum::<f64>();
        let told = drive(&s, f);
        assert_eq!(told.len(), 1500);
        let best = told.values().min_by(|a, b| a.value.total_cmp(&b.value)).unwrap();
        assert!(best.value < 1e-8, "{}", best.value);
        assert!(best.z.iter().all(|v| (v - 1.5).abs() < 1e-4), "{:?}", best.z);
    }

    #[test]
    fn restarts_when_a_run_terminates_and_spends_exactly_the_budget() {
        // A flat function ends a run at once (tol_fun_hist): the budget goes to restarts.
        let s = Settings { dim: 3, start: vec![0.0; 3], sigma0: 0.5, budget: 200, seed: 1 };
        let told = drive(&s, |_| 1.0);
        assert_eq!(told.len(), 200);
        let (_, generations) = next(&s, &told).unwrap();
        assert!(generations.iter().any(|g| g.run > 0), "no restart");
    }

    #[test]
    fn a_foreign_state_is_refused() {
        let s = Settings { dim: 2, start: vec![0.0; 2], sigma0: 1.0, budget: 20, seed: 1 };
        let mut told = drive(&s, |z| z[0] * z[0]);
        told.get_mut(&3).unwrap().z[0] += 1e-12;
        assert!(next(&s, &told).unwrap_err().contains("evaluation 3"));
    }
}
