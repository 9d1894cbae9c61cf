//! The control laws (docs/control.md): BNFTSMC with its nonsingular fast terminal sliding
//! surface ([`bnftsmc`]; "BNFTSMC with anti-windup", paper eqs. 37-50) and its anti-windup
//! auxiliary system ([`auxiliary`]; paper eq. 40), the BSMC baseline ([`bsmc`]; "BSMC
//! baseline"), the switching functions ([`switching`]; "Switching function and boundary layer"),
//! actuator saturation ([`saturation`]; "Saturation"), what the tracking error is formed from
//! ([`error_source`]) and the law a controller applies as one value ([`control_law`]).
pub mod auxiliary;
pub mod bnftsmc;
pub mod bsmc;
pub mod control_law;
pub mod error_source;
pub mod saturation;
pub mod switching;
