//! # strato-wasm
//!
//! The browser boundary of Strato: `strato_core::Simulation` compiled to WebAssembly and
//! wrapped for JavaScript by `wasm-bindgen`. Thin by design: it translates JSON scenarios and
//! setter calls into a [`strato_core::Scenario`], lets core validate and run it, and hands the
//! samples back as one `Float64Array` per batch. No control logic lives here.
//!
//! * [`scenario_json`]: a scenario from JSON with the TOML file's keys, and deep patches of it,
//! * [`live_simulation`]: the run the page drives (scenario, simulation, sample batches, setters),
//!   plain Rust so that it is tested natively,
//! * [`live_controller`]: core's sampled controller alone, stepped with a freshness mask (which
//!   groups of y are new measurements), for a JavaScript loop with its own plant,
//! * [`observer_report`]: the discrete observer's effective gains and poles as JSON,
//! * [`parameters`]: every controller setting and model parameter of core's tables
//!   (`strato_core::schema`), set, read and listed by key,
//! * [`bindings`]: the `#[wasm_bindgen]` JavaScript API over it.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod bindings;
pub mod live_controller;
pub mod live_simulation;
pub mod observer_report;
pub mod parameters;
pub mod scenario_json;

pub use live_controller::LiveController;
pub use live_simulation::LiveSimulation;
