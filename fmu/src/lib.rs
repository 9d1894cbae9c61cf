//! # strato-fmu
//!
//! The packager of the Strato FMUs (fmu/README.md): builds the two FMU libraries (the model
//! crates `fmu/controller` and `fmu/airship` over the FMI glue `fmu/fmi2`) for every platform whose
//! toolchain is present, and writes `target/fmu/<modelIdentifier>.fmu` and the closed loop
//! `target/fmu/StratoLoop.ssp`. Everything here runs at packaging time only: the XML writer,
//! the zip and `fmi-schema` never reach the shipped libraries.
//!
//! [`description`] writes modelDescription.xml from each model's variable table,
//! [`documentation`] the HTML page inside the FMU and the README tables, [`package`] the zip
//! and the platform list, [`ssp`] the SSP 1.0 system of the two FMUs.
pub mod description;
pub mod documentation;
pub mod package;
pub mod ssp;
