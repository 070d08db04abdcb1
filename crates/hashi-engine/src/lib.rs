//! Hashi's application layer: what turns validated inputs (`hashi-input`) into results with
//! the numerics of `hashi-core`. It prepares bridges (assembly, modes, static counterparts),
//! runs transits and rides, Monte Carlo studies (draw, run, resume, shard, merge, summarise) and
//! comparisons, and returns typed results; writing them is `hashi-output`'s job, so nothing here
//! depends on plotting, VTK or image crates.

pub mod compare;
pub mod influence;
pub mod modes;
pub mod progress;
pub mod ride;
pub mod road;
mod samples_csv;
pub mod spectra;
pub mod statics;
pub mod study;
pub mod study_design;
pub mod threads;
pub mod transit_run;
pub mod vehicle;
pub mod warning;

/// The numerics the engine runs on, re-exported so that a program built on the engine (the
/// command-line program, the Python package) needs no other Hashi crate for their types.
pub use hashi_core as core;
/// The input layer the engine reads, re-exported for the same reason.
pub use hashi_input as input;
