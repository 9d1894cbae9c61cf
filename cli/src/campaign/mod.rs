//! Robustness campaigns (docs/scenario.md, "Campaigns"): the campaign file and its cases
//! ([`config`], with what it can vary in [`vary`] and the tune's `[objective]` in [`objective`]),
//! running the cases natively or through the FMUs ([`run`], on a [`stepper`]), the summary and report ([`report`]),
//! and the `strato campaign` command that selects among them ([`command`]). Modules here depend
//! on each other in that order only (cli/tests/module_layers.rs).
pub mod command;
pub mod config;
pub mod objective;
pub mod report;
pub mod run;
pub mod stepper;
pub mod vary;

pub use config::{case_seed, load, CampaignConfig, Case, Setup};
