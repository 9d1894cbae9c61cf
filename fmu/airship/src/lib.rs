//! # strato-airship-fmu
//!
//! The StratoAirship FMU (fmu/README.md): the 6-DOF airship plant of docs/model.md with the
//! paper's disturbance, for closed-loop co-simulation with StratoController, as an FMI 2.0
//! co-simulation model over the shared glue `strato-fmi2`. One file per part of the model: its
//! [`variables`] (what each FMI variable stands for, and the table), its behaviour ([`model`]:
//! one communication step is core's `Plant::advance`), its [`wind`] (the inputs and the field's
//! parameters) and its [`saved`] state. With the `export`
//! feature (how package-fmus builds the FMU's library) the crate's cdylib exports the 34 FMI 2.0
//! co-simulation functions of [`AirshipModel`] and nothing else.
pub mod model;
pub mod saved;
pub mod variables;
pub mod wind;

pub use model::{AirshipModel, AirshipValues};
pub use saved::SavedAirship;
pub use variables::{Role, BODY, INITIAL};

#[cfg(feature = "export")]
mod exports {
    strato_fmi2::export_fmi2!(crate::AirshipModel);
}
