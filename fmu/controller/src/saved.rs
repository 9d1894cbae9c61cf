//! What an FMU state holds of the controller (fmu/README.md, "FMU state"): every value set and,
//! once built, core's controller state, as typed structs the one codec of `strato_fmi2::codec`
//! writes field by field in declaration order (the order is the layout).
use crate::model::{ControllerModel, HeldOutputs};
use crate::reference::ReferenceValues;
use crate::variables::SETTINGS;
use strato_core::{ControllerConfig, ControllerState, Freshness, ReferencePoint, Vector6};

/// What an FMU state holds of the controller: every value set (the configuration as core's
/// table lists it, the codes as set, y, the external reference and the freshness inputs), whether
/// the advisory was logged, and the controller once built.
#[derive(Debug, Clone, PartialEq)]
pub struct SavedController {
    /// The settings and the nominal model.
    pub config: ControllerConfig,
    /// The code settings as set (indexed like [`crate::variables::setting`]).
    pub codes: [i32; SETTINGS],
    /// reference_source as set.
    pub reference_source: i32,
    /// The hold and route parameters as set.
    pub reference_values: ReferenceValues,
    /// The measurement inputs.
    pub y: Vector6,
    /// The ref.* inputs.
    pub reference: ReferencePoint,
    /// position_fresh and attitude_fresh.
    pub fresh: Freshness,
    /// The sampling advisory was logged.
    pub advised: bool,
    /// hold_output as set.
    pub hold_output: bool,
    /// u and e1 held from the last sample (hold_output, no input set since).
    pub held: Option<HeldOutputs>,
    /// The core controller's state, once built (after initialisation).
    pub controller: Option<SavedTracking>,
}

/// A built controller's state: the a-priori estimate, the auxiliary system, per measurement group
/// the time since its last correction, and whether x1_hat was initialised from a measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavedTracking {
    /// x1_hat has been initialised.
    pub initialized: bool,
    /// core's controller state.
    pub state: ControllerState,
}

strato_fmi2::codec_struct!(SavedTracking { initialized: bool, state: ControllerState });
strato_fmi2::codec_struct!(SavedController {
    config: ControllerConfig,
    codes: [i32; SETTINGS],
    reference_source: i32,
    reference_values: ReferenceValues,
    y: Vector6,
    reference: ReferencePoint,
    fresh: Freshness,
    advised: bool,
    hold_output: bool,
    held: Option<HeldOutputs>,
    controller: Option<SavedTracking>,
});

impl SavedController {
    /// The saved form of `m`.
    pub fn of(m: &ControllerModel) -> Self {
        SavedController {
            config: m.config,
            codes: m.codes,
            reference_source: m.reference_source,
            reference_values: m.reference_values,
            y: m.y,
            reference: m.reference,
            fresh: m.fresh,
            advised: m.advised,
            hold_output: m.hold_output,
            held: m.held,
            controller: m
                .controller
                .as_ref()
                .map(|c| SavedTracking { initialized: c.is_initialized(), state: *c.state() }),
        }
    }

    /// The model this state saved; `Err` names what core refuses of it.
    pub fn restore(self) -> Result<ControllerModel, String> {
        let mut m = ControllerModel {
            config: self.config,
            codes: self.codes,
            reference_source: self.reference_source,
            reference_values: self.reference_values,
            y: self.y,
            reference: self.reference,
            fresh: self.fresh,
            controller: None,
            advised: self.advised,
            hold_output: self.hold_output,
            held: self.held,
        };
        if let Some(t) = self.controller {
            let mut c = m.build().map_err(|e| e.to_string())?;
            c.set_state(t.state, t.initialized).map_err(|e| e.to_string())?;
            m.controller = Some(c);
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Role;
    use strato_fmi2::codec::{Codec, Reader, Writer};
    use strato_fmi2::model::Model;

    #[test]
    fn the_saved_state_carries_the_last_interval_and_restores_it() {
        // The discrete observer's next correction uses the gains of the interval just predicted,
        // so a restored state without it would correct differently.
        let mut m = ControllerModel::new();
        m.initialize(0.0).unwrap();
        m.do_step(0.0, 0.015).unwrap();
        let saved = m.save();
        assert_eq!(saved.controller.unwrap().state.interval, [0.015; 2]);
        let mut w = Writer::default();
        saved.put(&mut w);
        let back = SavedController::take(&mut Reader::new(&w.bytes)).unwrap();
        assert_eq!(back, saved, "the codec round-trips the typed state");
        let mut back = ControllerModel::load(back).unwrap();
        assert_eq!(back.controller.as_ref().unwrap().state(), m.controller.as_ref().unwrap().state());
        // Continuing both from the same y gives the same command, bit for bit.
        let (a, b) = (m.get(Role::U(0), 0.015).unwrap(), back.get(Role::U(0), 0.015).unwrap());
        assert_eq!(a, b);
        // A non-finite controller state is refused by core when loaded.
        let mut bad = saved.clone();
        bad.controller.as_mut().unwrap().state.d_hat[2] = f64::NAN;
        assert!(ControllerModel::load(bad).unwrap_err().contains("non-finite"));
    }
}
