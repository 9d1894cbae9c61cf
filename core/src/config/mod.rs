//! Configuration, the bottom of the crate's layers (docs/ARCHITECTURE.md): the controller's
//! settings as a plain value ([`controller`]; docs/control.md, "Defaults and allowed ranges";
//! paper Table 1), the parameter tables every boundary reads ([`schema`]: one row per setting of
//! the controller, the model, the wind and the atmosphere) and the validation of each
//! configuration type against its table (`validation`; docs/model.md, "Validity of the
//! parameters"), the plant setup with its rows ([`plant`]: initial state, max_step) and the tables'
//! units ([`units`]). The
//! types sit below the tables, the tables read them, and validation reads both.
pub mod controller;
pub mod plant;
pub mod schema;
pub mod units;
mod validation;
