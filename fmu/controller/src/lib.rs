//! # strato-controller-fmu
//!
//! The StratoController FMU (fmu/README.md): the paper's sampled-data BNFTSMC (or the BSMC
//! baseline) with its observer, as an FMI 2.0 co-simulation model over the shared glue
//! `strato-fmi2`. One file per part of the model: its [`variables`] (what each FMI variable
//! stands for, and the table), its behaviour ([`model`]: one communication step is core's sampled
//! step), the [`reference`](mod@reference) it follows, what it logs at initialisation ([`report`]) and its
//! [`saved`] state. With the `export` feature (how package-fmus builds the FMU's library) the
//! crate's cdylib exports the 34 FMI 2.0 co-simulation functions of [`ControllerModel`] and
//! nothing else.
pub mod model;
pub mod reference;
pub mod report;
pub mod saved;
pub mod variables;

pub use model::{ControllerModel, HeldOutputs};
pub use saved::{SavedController, SavedTracking};
pub use variables::{Role, FRESH_INPUTS, SETTINGS};

#[cfg(feature = "export")]
mod exports {
    strato_fmi2::export_fmi2!(crate::ControllerModel);
}
