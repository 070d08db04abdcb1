//! Code live-load models placed on influence lines and surfaces for the worst effect: AASHTO
//! LRFD HL-93, EN 1991-2 Load Model 1 and the JSHB L loading.
//!
//! - [`models`]: the three models as typed data with their values and citations.
//! - [`line`]: piecewise-linear influence lines (the kernel): values, integrals, adverse parts.
//! - [`surface`]: an influence surface over the carriageway (lines at a grid of y).
//! - [`search`]: the worst placement of an axle group along a line (every vertex of the
//!   placement arrangement, both directions, a variable gap searched) and of a loaded window.
//! - [`design`]: lanes across the carriageway and the design static effect per code, maximum
//!   and minimum, with the governing placement (see its documentation for the transversal
//!   simplification).
//!
//! Units: SI (N, m, Pa). An influence value is the effect of a 1 N downward force in the
//! output's own unit and sign convention; loads are downward; effects carry the output's sign.

pub mod design;
pub mod line;
pub mod models;
pub mod search;
pub mod surface;

pub use design::{
    CodeDesign, DesignEffect, DistributedLoading, DynamicAllowance, LaneLoading, Sense, VehicleLoading, design_effects,
};
pub use line::PiecewiseLinear;
pub use models::{CodeModel, Hl93, JshbEffect, JshbLLoading, LiveLoadClass, LoadModel1};
pub use search::{AxleCounting, AxleGroup, AxlePlacement, Gap, worst_axle_placement, worst_window};
pub use surface::InfluenceSurface;

/// Why a live-load placement could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LiveLoadError {
    /// Too few stations, or values and stations of different lengths.
    #[error(
        "an influence line needs at least two stations and one value per station (got {count} stations, {values} values)"
    )]
    Stations {
        /// Stations given.
        count: usize,
        /// Values given.
        values: usize,
    },
    /// The stations do not increase.
    #[error("the stations of an influence line must increase strictly (station {index} does not)")]
    StationsNotIncreasing {
        /// The first station that does not.
        index: usize,
    },
    /// A station or value is not finite.
    #[error("station {index} of an influence line, or its value, is not a finite number")]
    NotFinite {
        /// The station.
        index: usize,
    },
    /// An axle group is malformed.
    #[error("axle group: {0}")]
    AxleGroup(&'static str),
    /// The carriageway is not a range of positive width.
    #[error("the carriageway y = {from_m} to {to_m} m is not a range of positive width")]
    Carriageway {
        /// Its first y (m).
        from_m: f64,
        /// Its last y (m).
        to_m: f64,
    },
    /// The carriageway cannot take one lane of the code.
    #[error("{code}: the carriageway is {width_m} m wide, narrower than one lane ({lane_m} m)")]
    CarriagewayNarrowerThanLane {
        /// The code.
        code: &'static str,
        /// Carriageway width (m).
        width_m: f64,
        /// The least width of a lane (m).
        lane_m: f64,
    },
    /// The lateral step is not a positive length.
    #[error("the lateral step {0} m is not a positive length")]
    LateralStep(f64),
    /// Too many notional lanes for the exact search of their numbering.
    #[error("{lanes} notional lanes: the numbering is searched for at most {limit}")]
    TooManyLanes {
        /// Lanes.
        lanes: usize,
        /// The limit.
        limit: usize,
    },
}
