//! Hashi core: the numerics and domain model of three-dimensional vehicle-bridge interaction.
//!
//! This crate does no file or terminal I/O. Units are SI throughout (N, m, kg, s, rad, Hz).
//! Global axes: x along the bridge (direction of travel of lane 1), y transverse to the left,
//! z up.
//!
//! Modules:
//! - [`fem`]: nodes, elements (3-D beam, spring link), supports, constraints, assembly.
//! - [`linalg`]: thin wrappers over faer's sparse Cholesky / LDLᵀ with probe checks.
//! - [`eigen`]: generalized symmetric eigen-analysis (dense and shift-invert block Lanczos)
//!   with a Sylvester inertia check.
//! - [`modal`]: damping models (Rayleigh, modal ratios).
//! - [`bridges`]: parametric bridge generators.
//! - [`interaction`]: the coupled vehicle-bridge transit (contact, Newmark with Woodbury).
//! - [`metrics`]: DIF, impact factor, DLC, correlation, envelopes.
//! - [`stats`]: design-code impact factors.
//! - [`montecarlo`]: the parallel, ordered, resumable runner of Monte Carlo studies; shards.
//! - [`signal`]: spectra, Welch PSD, 1/3-octave bands, ISO 2631 weighting, vibration levels.
//! - [`road`]: road-surface roughness, bumps, profiles and IRI.
//! - [`vehicle`]: linear multibody vehicles, presets, vehicles on a rigid road.
//! - [`live_loads`]: code live-load models (HL-93, LM1, JSHB L loading) placed on influence lines
//!   and surfaces for the worst effect.
//! - [`analytical`]: closed-form reference problems shared by tests, examples and users.

pub mod analytical;
pub mod bridges;
pub mod eigen;
pub mod fem;
pub mod interaction;
pub mod linalg;
pub mod live_loads;
pub mod metrics;
pub mod modal;
pub mod montecarlo;
pub mod road;
pub mod signal;
pub mod stats;
pub mod vehicle;
