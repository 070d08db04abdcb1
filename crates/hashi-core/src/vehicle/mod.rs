//! Vehicles (issue 3): linear multibody vehicles, their matrices and static wheel loads, modes,
//! presets (the source's 7-DOF and 8-DOF trucks, the Table 5-3 trucks, a tractor-semitrailer, a
//! quarter and a half car), vehicles from modal properties, and vehicles on a rigid road.
//!
//! # Conventions
//!
//! - **Units**: SI: kg, m, s, N, rad, Hz; inertias kg m^2; stiffness N/m; damping N s/m.
//! - **Vehicle frame**: x forward (the direction of travel), y to the left, z up; positions from
//!   the vehicle's reference point (the presets use the front axle on the centre line). A tyre
//!   at `x_m` is at road position `X_reference(t) + x_m`.
//! - **DOFs** q, measured from static equilibrium on a flat rigid road, per body in input order:
//!   bounce z (m, **up** positive), then roll theta_x (rad, positive lifting the left side), then
//!   pitch theta_y (rad, positive lowering the front), each only if the body has it. A point
//!   (x, y) of a body moves up by z + (y - y_cg) theta_x - (x - x_cg) theta_y. On a body with tyres
//!   (an axle) the same motions are called hop, tramp and wind-up. A trailer's bounce (and its
//!   roll, if locked) is eliminated by its fifth wheel.
//! - **The source's signs** (Kim 2003, eqs. 2.5-2.10, 2.18-2.25) are positive downward; its pitch
//!   (front down) equals ours, its roll and all its vertical displacements are of opposite sign:
//!   q_ours = S q_source with S = -1 for bounce, hop, roll, tramp and +1 for pitch and wind-up.
//! - **Wheel loads** are positive in compression; P_j = W_j + k_j delta_j + c_j delta_j' with
//!   delta_j = r_j - g_j^T q the extra tyre compression (r_j road elevation, up positive).
//! - **Spring convention**: a suspension element is one side of one axle group (its values are
//!   per side); a tyre element is one wheel position, one side of one axle, a single tyre or a
//!   dual set counted as one (its values are per wheel position). These are the coefficients of
//!   the individual terms of the source's energies (2.6)-(2.7); [`presets`] says why the source's
//!   tables are read this way.
//! - **Inertias** can be given; by default a body's mass is lumped at its supports in proportion
//!   to their static loads, which gives the source's J_x = m11 ly1^2, J_y = m11 lx1 lx2 (body),
//!   m12 ly2^2 (axle tramp), m22 ly3^2 and m22 lx3^2 (tandem tramp and wind-up).
//! - The transit solver uses [`AssembledVehicle`]: M_v, C_v, K_v (suspension only), and per tyre
//!   g_j, k_j, c_j, W_j, its position `x_m` relative to the reference point and lateral offset
//!   `y_m` ([`TyreContact`]).
//! - No panics on user input: every function returns [`VehicleError`].

pub mod assemble;
pub mod axle_load;
pub mod builder;
pub mod closed_form;
pub mod error;
pub mod from_modal;
pub mod modal;
pub mod model;
pub mod presets;
pub mod rigid_road;

pub use assemble::{AssembledVehicle, Motion, TyreContact, VehicleDof, assemble};
pub use axle_load::scale_axle_load;
pub use builder::{AxleGroup, RigidUnit, TractorSemitrailer};
pub use closed_form::{
    QuarterCarParameters, quarter_car_bounce_damping_ratio, quarter_car_eigenvalues, quarter_car_frequencies_hz,
    quarter_car_hop_damping_ratio, quarter_car_step_response, quarter_car_stiffnesses, quarter_car_transmissibility,
};
pub use error::{VehicleError, VehicleResult};
pub use from_modal::{
    DerivedAxleGroup, ModalAxleGroup, ModalTargets, minimum_unsprung_fraction, vehicle_from_modal_properties,
};
pub use modal::{
    EnergyShare, ModeLabel, VehicleModes, damping_ratio_from_decrement, generalized_eigen, logarithmic_decrement,
    modal_analysis,
};
pub use model::{
    Attachment, Body, Extent, FifthWheel, JointRoll, POSITION_TOLERANCE_M, Rotation, STANDARD_GRAVITY_M_PER_S2,
    Suspension, Tyre, Vehicle,
};
pub use presets::{PRESETS, PresetInfo, preset};
pub use rigid_road::{InitialState, LiftOff, RigidRoadOptions, RigidRoadResponse, run_on_rigid_road};
