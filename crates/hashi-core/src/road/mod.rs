//! Road surfaces (issue 4): roughness spectra, random profiles, bumps and joints, measured
//! profiles, tyre-footprint smoothing, PSD analysis, ISO 8608 classes and the IRI.
//!
//! Conventions:
//! - Units: positions x and elevations z in m (z up positive), slopes in m/m, spatial
//!   frequencies n in cycles/m, PSDs in m^3 (= m^2 / (cycle/m)), IRI in m/km.
//! - x runs along the road in the direction of travel; a generated profile covers
//!   x from -approach length to the road length (the bridge starts at x = 0).
//! - Every PSD is **one-sided**: the elevation variance in a band is
//!   `integral from n_lower to n_upper of G(n) dn` (m^2). The source's spectrum (thesis eq. 4.1)
//!   is read as one-sided; see [`synthesis`] for the relation to its eq. 4.2 ("4 S dw").
//! - Randomness: a profile is a pure function of its parameters, a `seed` and a `stream`
//!   (`ChaCha8Rng::seed_from_u64(seed)` then `set_stream(stream)`), so Monte Carlo samples
//!   (one stream each) are bit-identical whatever the thread count.
//! - Tracks are indexed from 0; generated profiles have two, `left` (0) and `right` (1).
//! - No file I/O and no text parsing: a measured profile is a [`MeasuredProfile`] built from
//!   arrays (profile files are read into one by `hashi_input::road_profile_file`).
//! - The module never panics on user input; it returns [`RoadError`].
//!
//! Main entry points: [`RoadSpectrum`], [`generate_roughness`], [`Bump`], [`Surface`],
//! [`MeasuredProfile`], [`TyreFootprint`], [`welch_psd`], [`fit_iso_8608`],
//! [`international_roughness_index`], [`analyse_profile`].

pub mod analysis;
pub mod bumps;
pub mod error;
pub mod footprint;
pub mod iri;
pub mod measured;
pub mod profile;
pub mod psd;
mod special;
pub mod surface;
pub mod synthesis;

pub use analysis::{
    AnalysisOptions, IsoFit, PsdEstimate, TrackAnalysis, analyse_profile, fit_iso_8608, root_mean_square, welch_psd,
};
pub use bumps::{Bump, BumpShape, BumpTracks};
pub use error::{RoadError, RoadResult};
pub use footprint::{TyreFootprint, moving_average};
pub use iri::{
    IriOptions, IriResult, IriSegment, QuarterCar, StateTransition, international_roughness_index, iri_per_track,
    state_transition_matrices,
};
pub use measured::MeasuredProfile;
pub use profile::Profile;
pub use psd::{ISO_DEFAULT_WAVINESS, ISO_REFERENCE_FREQUENCY_CYCLES_PER_M, IsoClass, RoadSpectrum, SpectralAlpha};
pub use surface::Surface;
pub use synthesis::{
    Amplitudes, CoherenceModel, FrequencyBand, RoughnessParameters, SynthesisMethod, TrackCorrelation,
    generate_roughness,
};
