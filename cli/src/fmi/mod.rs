//! The FMI 2.0 co-simulation importer of FMU-mode campaigns (python/README.md, "FMU mode"): a
//! small FMI 2 loader ([`fmi2`]: unpack, read modelDescription.xml, load the binary, call it) and
//! the master that steps a controller FMU against a plant FMU for one campaign case ([`cosim`]).
pub mod cosim;
pub mod fmi2;
