//! What an FMU state holds of the airship (fmu/README.md, "FMU state"): every value set, the plant
//! state and whether the plant was built, as typed structs the one codec of `strato_fmi2::codec`
//! writes field by field in declaration order (the order is the layout).
use crate::model::AirshipValues;
use crate::wind::WindValues;
use strato_core::{ModelParams, PlantState, Vector6};

/// What an FMU state holds of the airship: every value and whether the plant was built (after
/// initialisation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SavedAirship {
    /// Every value set and the plant state.
    pub values: AirshipValues,
    /// The plant was built.
    pub built: bool,
}

strato_fmi2::codec_struct!(AirshipValues {
    params: ModelParams,
    initial: [f64; 12],
    paper_disturbance: bool,
    max_step: f64,
    u: Vector6,
    d: Vector6,
    state: PlantState,
    wind: WindValues,
});
strato_fmi2::codec_struct!(SavedAirship { values: AirshipValues, built: bool });
