//! Core's sampled controller alone (`TrackingController`), for a JavaScript loop that has its own
//! plant or its own sensors: the browser's counterpart of libstrato's `strato_controller`. One
//! step is core's sample (`TrackingController::step_fresh`: the output at (t, y) with the groups
//! of y that are new measurements, then the commit over the interval); nothing of the observer
//! or the law is here.
//!
//! Its configuration is read from a scenario (the TOML file's keys): `controller` with `model` as
//! its nominal model, `reference` (the helix to follow) and `dt` (the sample time). Unlike a
//! [`strato_core::Simulation`], the observer is always `controller.observer` (a controller alone
//! always samples: `measurement` does not apply).
use crate::scenario_json::scenario_from_json;
use strato_core::{ControlOutput, ControllerConfig, Freshness, Scenario, TrackingController, Vector6};

/// A running controller and what its last step output.
#[derive(Debug, Clone)]
pub struct LiveController {
    inner: TrackingController,
    sample_time: f64,
    last: Option<ControlOutput>,
}

impl LiveController {
    /// The controller of a scenario validated by core.
    pub fn new(scenario: &Scenario) -> Result<Self, String> {
        scenario.validate().map_err(|e| e.to_string())?;
        let config = ControllerConfig { nominal: scenario.model, ..scenario.controller };
        let reference = scenario.reference.source(&scenario.wind).map_err(|e| e.in_section("reference").to_string())?;
        let inner = TrackingController::with_reference(&config, reference)
            .map_err(|e| e.in_section("controller").to_string())?;
        Ok(Self { inner, sample_time: scenario.dt, last: None })
    }

    /// From a JSON scenario (`{}` = the paper's controller at its default sample time).
    pub fn from_json(text: &str) -> Result<Self, String> {
        Self::new(&scenario_from_json(text)?)
    }

    /// The core controller.
    pub fn controller(&self) -> &TrackingController {
        &self.inner
    }

    /// The configured sample time \[s\].
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// One sample: y (x, y, z \[m\], phi, theta, psi \[rad\]) measured at t, of which the `fresh`
    /// groups are new, held for h (the sample time if None). Returns sat(u). A refused sample
    /// (core's message) changes nothing.
    pub fn step(&mut self, t: f64, y: &[f64], fresh: Freshness, h: Option<f64>) -> Result<[f64; 6], String> {
        let y: [f64; 6] = y.try_into().map_err(|_| {
            format!("invalid y: expected 6 numbers (x, y, z [m], phi, theta, psi [rad]), got {}", y.len())
        })?;
        let h = h.unwrap_or(self.sample_time);
        let out = self.inner.step_fresh(t, &Vector6::from(y), fresh, h).map_err(|e| e.to_string())?;
        self.last = Some(out);
        Ok([out.u[0], out.u[1], out.u[2], out.u[3], out.u[4], out.u[5]])
    }

    /// What the last accepted step output (None before the first).
    pub fn last(&self) -> Option<&ControlOutput> {
        self.last.as_ref()
    }

    /// Back to the controller as built.
    pub fn reset(&mut self) {
        self.inner.reset();
        self.last = None;
    }

    /// Core's observer report at sample time h (the configured one if None) as JSON.
    pub fn observer_report_json(&self, h: Option<f64>) -> Result<String, String> {
        let h = h.unwrap_or(self.sample_time);
        if !(h > 0.0 && h.is_finite()) {
            return Err(format!("invalid sample time {h}: allowed > 0 s and finite"));
        }
        Ok(crate::observer_report::to_json(&self.inner.observer_report(h)))
    }
}

/// A freshness mask as libstrato takes it: bit 0 position, bit 1 attitude (3 = both, today's
/// behaviour). Anything else is refused rather than truncated.
pub fn freshness(mask: f64) -> Result<Freshness, String> {
    if mask.fract() == 0.0 && (0.0..=3.0).contains(&mask) {
        Ok(Freshness::from_bits(mask as u32))
    } else {
        Err(format!("invalid fresh = {mask}: allowed 0, 1 (position), 2 (attitude) or 3 (both)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use strato_core::{Measurement, Simulation};

    /// A 10 Hz GNSS (noiseless, so that y is the sampled truth) under a 100 Hz loop.
    fn multi_rate() -> Scenario {
        let mut s = Scenario { measurement: Measurement::Sampled, dt: 0.01, duration: 20.0, ..Scenario::default() };
        s.sensors.position_rate = 10.0;
        s
    }

    #[test]
    fn a_loop_with_freshness_reproduces_cores_multi_rate_simulation_bit_for_bit() {
        // The simulation holds the last fix between position measurements and tells the
        // controller which groups are new; a JS loop doing the same through this binding must
        // command exactly the same u.
        let s = multi_rate();
        let mut sim = Simulation::new(&s).unwrap();
        let mut c = LiveController::new(&s).unwrap();
        let mut held = [0.0; 6];
        let mut k = 0u64;
        sim.run(|sample| {
            // A fix every tenth sample (10 Hz at 100 Hz), from k = 0.
            let fix = k / 10 * 10 == k;
            let groups = if fix { 0..6 } else { 3..6 };
            held[groups.clone()].copy_from_slice(&sample.x1.as_slice()[groups]);
            let fresh = if fix { 3.0 } else { 2.0 };
            let u = c.step(sample.t, &held, freshness(fresh).unwrap(), None).unwrap();
            assert_eq!(u, <[f64; 6]>::from(sample.u), "u at step {k}");
            assert_eq!(c.last().unwrap().d_hat, sample.d_hat);
            k += 1;
        })
        .unwrap();
        assert_eq!(k, 2000);
    }

    #[test]
    fn stale_position_differs_from_fresh() {
        // The mask reaches core: a stale position is not corrected.
        let s = multi_rate();
        let y = [-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0];
        let mut a = LiveController::new(&s).unwrap();
        let mut b = a.clone();
        a.step(0.0, &y, Freshness::ALL, None).unwrap();
        b.step(0.0, &y, Freshness::ALL, None).unwrap();
        let y1 = [-39.9, 460.1, -19960.0, 0.0, 0.0, 0.0];
        let fresh = a.step(0.01, &y1, Freshness::ALL, None).unwrap();
        let stale = b.step(0.01, &y1, freshness(2.0).unwrap(), None).unwrap();
        assert_ne!(fresh, stale);
    }

    #[test]
    fn bad_input_is_refused_and_changes_nothing() {
        let mut c = LiveController::from_json(r#"{"dt": 0.01}"#).unwrap();
        let y = [-40.0, 460.0, -19960.0, 0.0, 0.0, 0.0];
        c.step(0.0, &y, Freshness::ALL, None).unwrap();
        let before = *c.controller().state();
        for bad in [-1.0, 4.0, 1.5, f64::NAN] {
            assert!(freshness(bad).unwrap_err().starts_with(&format!("invalid fresh = {bad}: allowed 0, 1")));
        }
        assert_eq!(
            c.step(0.01, &y[..5], Freshness::ALL, None).unwrap_err(),
            "invalid y: expected 6 numbers (x, y, z [m], phi, theta, psi [rad]), got 5"
        );
        let nan = [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert!(c.step(0.01, &nan, Freshness::ALL, None).unwrap_err().contains('y'));
        assert!(c.step(0.01, &y, Freshness::ALL, Some(0.0)).is_err());
        assert_eq!(*c.controller().state(), before);
        assert!(c.observer_report_json(Some(-1.0)).unwrap_err().contains("sample time -1"));
        let e = LiveController::from_json(r#"{"controller": {"measurement_noise": -1}}"#).unwrap_err();
        assert!(e.starts_with("invalid controller.measurement_noise[1] = -1: allowed >= 0"), "{e}");
    }

    #[test]
    fn the_observer_is_the_configured_one_and_reports_declared_gains() {
        // The scenario's default measurement is continuous (the paper's ESO in a Simulation), but
        // a controller alone samples with controller.observer: the discrete observer.
        let c =
            LiveController::from_json(r#"{"controller": {"measurement_noise": [0.4, 0.4, 0.4, 0, 0, 0]}}"#).unwrap();
        assert_eq!(c.controller().config().observer, strato_core::ObserverKind::Discrete);
        let r: serde_json::Value = serde_json::from_str(&c.observer_report_json(Some(0.01)).unwrap()).unwrap();
        assert_eq!(r["channels"][0]["declared_noise"], true);
        assert_eq!(r["channels"][3]["declared_noise"], false);
        let want = c.controller().observer_report(0.01);
        assert_eq!(r["channels"][0]["l1"], want.gains.l1[0]);
    }
}
