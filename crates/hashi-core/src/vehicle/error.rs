//! Errors of the vehicle module.

use thiserror::Error;

use crate::road::RoadError;

/// An error of the vehicle module. Every variant names the entity (body, suspension, tyre,
/// joint, axle group, option) and the field at fault.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum VehicleError {
    /// A numeric value is out of its valid range (or not finite).
    #[error("{entity}: `{field}` = {value}: {reason}")]
    InvalidValue {
        /// The entity, e.g. "body `tractor`" or "tyre `front left`".
        entity: String,
        /// The field, as in the API.
        field: &'static str,
        /// The value given (in the field's documented unit).
        value: f64,
        /// What the valid range is.
        reason: &'static str,
    },
    /// The vehicle has no bodies or no tyres.
    #[error("vehicle `{vehicle}` has no {what}")]
    Empty {
        /// The vehicle's name.
        vehicle: String,
        /// "bodies" or "tyres".
        what: &'static str,
    },
    /// An attachment names a body index that does not exist.
    #[error("{entity}: `{field}` refers to body {body}, but the vehicle has {body_count} bodies")]
    UnknownBody {
        /// The entity holding the reference.
        entity: String,
        /// The field holding the reference.
        field: &'static str,
        /// The body index given (0-based).
        body: usize,
        /// Number of bodies.
        body_count: usize,
    },
    /// A point (tyre, suspension end, joint) is not on the body it is attached to: outside the
    /// body's extent, or off its centre line in a direction in which it cannot rotate.
    #[error("{entity}: the point (x = {x_m} m, y = {y_m} m) is outside body `{body}`: {reason}")]
    PointOutsideBody {
        /// The entity whose point is at fault.
        entity: String,
        /// The body's name.
        body: String,
        /// Longitudinal position of the point, m.
        x_m: f64,
        /// Lateral position of the point, m.
        y_m: f64,
        /// Why it is outside.
        reason: String,
    },
    /// Two entities of the same kind share a name.
    #[error("two {kind} are named `{name}`")]
    DuplicateName {
        /// "bodies", "suspensions", "tyres" or "joints".
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A fifth-wheel joint that cannot be built.
    #[error("joint `{joint}`: {reason}")]
    InvalidJoint {
        /// The joint's name.
        joint: String,
        /// What is wrong.
        reason: String,
    },
    /// A default inertia cannot be derived (the body's supports are all on one line).
    #[error(
        "body `{body}`: no default {motion} inertia (its supports carry no lever arm); give `{motion}_inertia_kg_m2` explicitly"
    )]
    MissingInertia {
        /// The body's name.
        body: String,
        /// "roll" or "pitch".
        motion: &'static str,
    },
    /// The vehicle on a rigid road is a mechanism: some motion meets no spring.
    #[error(
        "the vehicle is not restrained on a rigid road: the motion `{dof}` meets no spring (smallest stiffness eigenvalue {eigenvalue:.3e})"
    )]
    Mechanism {
        /// The DOF with most of the unrestrained motion.
        dof: String,
        /// The smallest eigenvalue of the stiffness on a rigid road (N/m or N m/rad).
        eigenvalue: f64,
    },
    /// A tyre is in tension under the vehicle's own weight (centre of gravity outside the axles).
    #[error("tyre `{tyre}` carries a static load of {load_n:.1} N (tension): the weight is not between the axles")]
    TyreInTension {
        /// The tyre's name.
        tyre: String,
        /// Its static load, N (negative).
        load_n: f64,
    },
    /// Modal targets that no spring and dashpot values can meet.
    #[error("axle group `{group}`: {reason}")]
    UnreachableTarget {
        /// The axle group's name.
        group: String,
        /// Why.
        reason: String,
    },
    /// An axle-load change that a payload over the axle cannot make alone (the body carrying
    /// the axle rests on more supports than statics determines, or the axle is not suspended
    /// from one body).
    #[error("axle `{axle}`: {reason}")]
    AxleLoadNotAdjustable {
        /// The axle body's name.
        axle: String,
        /// Why.
        reason: String,
    },
    /// A vector of the wrong length (initial state, DOF selection).
    #[error("`{name}` has {found} entries, expected {expected}")]
    WrongLength {
        /// The argument.
        name: &'static str,
        /// Its length.
        found: usize,
        /// The expected length (the number of vehicle DOFs).
        expected: usize,
    },
    /// A tyre's road track does not exist on the surface.
    #[error("tyre `{tyre}` runs on track {track}, but the road surface has {track_count} tracks")]
    TrackMissing {
        /// The tyre's name.
        tyre: String,
        /// The track index (0-based).
        track: usize,
        /// Tracks available.
        track_count: usize,
    },
    /// No preset of that name.
    #[error("no vehicle preset named `{name}` (available: {available})")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The preset names, comma-separated.
        available: String,
    },
    /// A dense decomposition failed to converge (should not happen for valid vehicles).
    #[error("numerical failure: {what}")]
    Numerical {
        /// What failed.
        what: &'static str,
    },
    /// An error of the road surface (a tyre ran off the sampled profile, ...).
    #[error("road surface: {0}")]
    Road(#[from] RoadError),
}

/// Result type of the vehicle module.
pub type VehicleResult<T> = Result<T, VehicleError>;

/// Checks that `value` is finite and strictly positive.
pub(crate) fn require_positive(entity: &str, field: &'static str, value: f64) -> VehicleResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(VehicleError::InvalidValue { entity: entity.to_string(), field, value, reason: "must be finite and > 0" })
    }
}

/// Checks that `value` is finite and not negative.
pub(crate) fn require_non_negative(entity: &str, field: &'static str, value: f64) -> VehicleResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(VehicleError::InvalidValue { entity: entity.to_string(), field, value, reason: "must be finite and >= 0" })
    }
}

/// Checks that `value` is finite.
pub(crate) fn require_finite(entity: &str, field: &'static str, value: f64) -> VehicleResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(VehicleError::InvalidValue { entity: entity.to_string(), field, value, reason: "must be finite" })
    }
}
