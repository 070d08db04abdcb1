//! Mass, damping and stiffness matrices from the kinematics of the connection points, and the
//! static wheel loads from equilibrium under gravity.
//!
//! A point (x, y) of body b moves up by u = z_b + (y - y_b) theta_x,b - (x - x_b) theta_y,b
//! (z bounce up, theta_x roll lifting the left side, theta_y pitch lowering the front; (x_b, y_b)
//! the body's centre of gravity). A suspension's compression is u_lower - u_upper; with
//! a = row(upper) - row(lower) its energy is k (a^T q)^2 / 2, so K = sum k a a^T and
//! C = sum c a a^T. Tyres give g_j = row(tyre point). The mass matrix is diagonal in the bodies'
//! own DOFs (m, J_x, J_y about the centre of gravity).
//!
//! Fifth-wheel joints are eliminated exactly: the trailer's bounce (and its roll when locked) is
//! expressed through the other DOFs, q_full = T q, and every matrix is projected,
//! M = T^T M_full T etc. Static loads come from the full system with the joints as Lagrange
//! multipliers, K_rigid q = F_gravity, G q = 0.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::error::{VehicleError, VehicleResult};
use super::model::{JointRoll, Rotation, Vehicle};

/// A rigid-body motion of a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// Vertical translation of the centre of gravity, up positive (m). "Hop" for an axle.
    Bounce,
    /// Rotation about x, positive lifting the left side (rad). "Tramp" for an axle.
    Roll,
    /// Rotation about y, positive lowering the front (rad). "Wind-up" for an axle group.
    Pitch,
}

impl Motion {
    /// The motion's name on a sprung body (`bounce`, `roll`, `pitch`) or on an axle (`hop`,
    /// `tramp`, `wind-up`).
    pub fn name(self, on_axle: bool) -> &'static str {
        match (self, on_axle) {
            (Motion::Bounce, false) => "bounce",
            (Motion::Roll, false) => "roll",
            (Motion::Pitch, false) => "pitch",
            (Motion::Bounce, true) => "hop",
            (Motion::Roll, true) => "tramp",
            (Motion::Pitch, true) => "wind-up",
        }
    }
}

/// A degree of freedom of a vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleDof {
    /// Index of the body in [`Vehicle::bodies`].
    pub body: usize,
    /// The motion.
    pub motion: Motion,
    /// Display name, e.g. "body bounce", "front axle hop", "rear tandem wind-up".
    pub name: String,
}

/// A tyre as the interaction solver sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct TyreContact {
    /// The tyre's name.
    pub name: String,
    /// The axle body it belongs to (index in [`Vehicle::bodies`]).
    pub body: usize,
    /// Longitudinal position relative to the vehicle reference point, m (forward positive).
    pub x_m: f64,
    /// Lateral offset from the vehicle's centre line, m (left positive).
    pub y_m: f64,
    /// Road track (0 = left, 1 = right).
    pub track: usize,
    /// Stiffness k_j, N/m.
    pub stiffness_n_per_m: f64,
    /// Damping c_j, N s/m.
    pub damping_n_s_per_m: f64,
    /// Contact length for footprint averaging, m; `None` for point contact.
    pub footprint_length_m: Option<f64>,
    /// Static wheel load W_j, N (compression positive).
    pub static_load_n: f64,
    /// g_j: u_j = g_j^T q is the upward displacement (m) of the axle point above the tyre.
    pub displacement_map: DVector<f64>,
}

/// The assembled linear vehicle: q (the independent DOFs, from static equilibrium, up
/// positive) obeys M q'' + C q' + K q = sum_j g_j (k_j delta_j + c_j delta_j'), with
/// delta_j = road elevation under tyre j - g_j^T q (extra tyre compression, m).
#[derive(Debug, Clone, PartialEq)]
pub struct AssembledVehicle {
    /// The independent DOFs q, in order: per body, bounce, roll, pitch (those it has), bodies
    /// in input order; a trailer's bounce (and locked roll) is eliminated.
    pub dofs: Vec<VehicleDof>,
    /// All body DOFs before the joints are eliminated.
    pub full_dofs: Vec<VehicleDof>,
    /// T: full DOFs = T q (dimensionless or m/rad), full_dofs x dofs.
    pub transformation: DMatrix<f64>,
    /// Mass and inertia of each full DOF (kg for bounce, kg m^2 for roll and pitch).
    pub full_mass: Vec<f64>,
    /// Mass matrix M_v (kg, kg m, kg m^2), symmetric positive definite.
    pub mass: DMatrix<f64>,
    /// Suspension damping matrix C_v (N s/m, N s, N m s), without tyres.
    pub damping: DMatrix<f64>,
    /// Suspension stiffness matrix K_v (N/m, N, N m), without tyres.
    pub stiffness: DMatrix<f64>,
    /// The tyres.
    pub tyres: Vec<TyreContact>,
    /// Static force in each suspension, N (compression positive), in input order.
    pub suspension_static_forces_n: Vec<f64>,
    /// Static vertical force through each fifth wheel, N (on the trailer, up positive).
    pub joint_static_forces_n: Vec<f64>,
    /// Roll inertia used for each body, kg m^2 (`None` without roll freedom).
    pub roll_inertias_kg_m2: Vec<Option<f64>>,
    /// Pitch inertia used for each body, kg m^2 (`None` without pitch freedom).
    pub pitch_inertias_kg_m2: Vec<Option<f64>>,
    /// Whether each body is an axle (carries tyres).
    pub is_axle: Vec<bool>,
    /// Body names, in input order.
    pub body_names: Vec<String>,
    /// Gross weight, N.
    pub gross_weight_n: f64,
}

impl AssembledVehicle {
    /// Number of independent DOFs.
    pub fn dof_count(&self) -> usize {
        self.dofs.len()
    }

    /// Stiffness on a rigid road, K_v + sum_j k_j g_j g_j^T (N/m, N, N m).
    pub fn rigid_road_stiffness(&self) -> DMatrix<f64> {
        let mut stiffness = self.stiffness.clone();
        for tyre in &self.tyres {
            stiffness += tyre.stiffness_n_per_m * &tyre.displacement_map * tyre.displacement_map.transpose();
        }
        stiffness
    }

    /// Damping on a rigid road, C_v + sum_j c_j g_j g_j^T (N s/m, N s, N m s).
    pub fn rigid_road_damping(&self) -> DMatrix<f64> {
        let mut damping = self.damping.clone();
        for tyre in &self.tyres {
            damping += tyre.damping_n_s_per_m * &tyre.displacement_map * tyre.displacement_map.transpose();
        }
        damping
    }

    /// Static wheel loads W_j, N, in tyre order.
    pub fn static_wheel_loads_n(&self) -> Vec<f64> {
        self.tyres.iter().map(|tyre| tyre.static_load_n).collect()
    }

    /// The vehicle with every damper removed (C_v = 0, c_j = 0).
    pub fn without_damping(&self) -> AssembledVehicle {
        let mut undamped = self.clone();
        undamped.damping.fill(0.0);
        for tyre in &mut undamped.tyres {
            tyre.damping_n_s_per_m = 0.0;
        }
        undamped
    }
}

/// The kinematic row of a point: u = row^T q_full (m per unit DOF).
fn point_row(vehicle: &Vehicle, offsets: &[usize], body: usize, x_m: f64, y_m: f64, size: usize) -> DVector<f64> {
    let mut row = DVector::zeros(size);
    let owner = &vehicle.bodies[body];
    let mut index = offsets[body];
    row[index] = 1.0;
    if owner.roll.is_free() {
        index += 1;
        row[index] = y_m - owner.y_m;
    }
    if owner.pitch.is_free() {
        index += 1;
        row[index] = -(x_m - owner.x_m);
    }
    row
}

/// Assembles a vehicle (validating it first).
pub fn assemble(vehicle: &Vehicle) -> VehicleResult<AssembledVehicle> {
    vehicle.validate()?;
    let is_axle: Vec<bool> = (0..vehicle.bodies.len()).map(|body| vehicle.is_axle(body)).collect();
    let mut full_dofs = Vec::new();
    let mut offsets = Vec::new();
    for (index, body) in vehicle.bodies.iter().enumerate() {
        offsets.push(full_dofs.len());
        let mut motions = vec![Motion::Bounce];
        if body.roll.is_free() {
            motions.push(Motion::Roll);
        }
        if body.pitch.is_free() {
            motions.push(Motion::Pitch);
        }
        for motion in motions {
            full_dofs.push(VehicleDof {
                body: index,
                motion,
                name: format!("{} {}", body.name, motion.name(is_axle[index])),
            });
        }
    }
    let size = full_dofs.len();
    let row = |body: usize, x_m: f64, y_m: f64| point_row(vehicle, &offsets, body, x_m, y_m, size);

    // Constraints: one row of G per constraint, and the dependent DOF's expression.
    let mut constraint_rows: Vec<DVector<f64>> = Vec::new();
    let mut dependent: Vec<(usize, DVector<f64>)> = Vec::new();
    for joint in &vehicle.joints {
        let trailer = joint.trailer.body;
        let tractor = joint.tractor.body;
        let trailer_row = row(trailer, joint.trailer.x_m, joint.trailer.y_m);
        let tractor_row = row(tractor, joint.tractor.x_m, joint.tractor.y_m);
        let constraint = &trailer_row - &tractor_row;
        let bounce = offsets[trailer];
        let mut expression = -&constraint;
        expression[bounce] += 1.0;
        dependent.push((bounce, expression));
        constraint_rows.push(constraint);
        if joint.roll == JointRoll::Locked {
            let trailer_roll = offsets[trailer] + 1;
            let tractor_roll = offsets[tractor] + 1;
            let mut constraint = DVector::zeros(size);
            constraint[trailer_roll] = 1.0;
            constraint[tractor_roll] = -1.0;
            let mut expression = DVector::zeros(size);
            expression[tractor_roll] = 1.0;
            dependent.push((trailer_roll, expression));
            constraint_rows.push(constraint);
        }
    }
    let is_dependent = |index: usize| dependent.iter().any(|(d, _)| *d == index);
    // Resolve chains (a trailer on a trailer) by repeated substitution.
    let mut resolved = dependent.clone();
    for _ in 0..=dependent.len() {
        let snapshot = resolved.clone();
        for (_, expression) in resolved.iter_mut() {
            for (index, other) in &snapshot {
                let coefficient = expression[*index];
                if coefficient != 0.0 {
                    expression[*index] = 0.0;
                    *expression += coefficient * other;
                }
            }
        }
    }
    if resolved.iter().any(|(_, expression)| (0..size).any(|i| is_dependent(i) && expression[i] != 0.0)) {
        return Err(VehicleError::InvalidJoint {
            joint: vehicle.joints.first().map(|j| j.name.clone()).unwrap_or_default(),
            reason: "the joints form a cycle".to_string(),
        });
    }
    let independent: Vec<usize> = (0..size).filter(|i| !is_dependent(*i)).collect();
    let mut transformation = DMatrix::zeros(size, independent.len());
    for (column, full) in independent.iter().enumerate() {
        transformation[(*full, column)] = 1.0;
    }
    for (full, expression) in &resolved {
        for (column, other) in independent.iter().enumerate() {
            transformation[(*full, column)] = expression[*other];
        }
    }
    let dofs: Vec<VehicleDof> = independent.iter().map(|i| full_dofs[*i].clone()).collect();
    let reduced = independent.len();

    // Stiffness and damping.
    let mut full_stiffness = DMatrix::zeros(size, size);
    let mut full_damping = DMatrix::zeros(size, size);
    let mut suspension_rows = Vec::new();
    for suspension in &vehicle.suspensions {
        let a = row(suspension.upper.body, suspension.upper.x_m, suspension.upper.y_m)
            - row(suspension.lower.body, suspension.lower.x_m, suspension.lower.y_m);
        full_stiffness += suspension.stiffness_n_per_m * &a * a.transpose();
        full_damping += suspension.damping_n_s_per_m * &a * a.transpose();
        suspension_rows.push(a);
    }
    let tyre_rows: Vec<DVector<f64>> =
        vehicle.tyres.iter().map(|t| row(t.attachment.body, t.attachment.x_m, t.attachment.y_m)).collect();
    let mut full_rigid_stiffness = full_stiffness.clone();
    for (tyre, g) in vehicle.tyres.iter().zip(&tyre_rows) {
        full_rigid_stiffness += tyre.stiffness_n_per_m * g * g.transpose();
    }
    let stiffness = transformation.transpose() * &full_stiffness * &transformation;
    let damping = transformation.transpose() * &full_damping * &transformation;
    let rigid_stiffness = transformation.transpose() * &full_rigid_stiffness * &transformation;

    // Mechanism check on the rigid road.
    let eigen = SymmetricEigen::try_new(rigid_stiffness.clone(), 1e-14, 10_000)
        .ok_or(VehicleError::Numerical { what: "symmetric eigen-decomposition of the stiffness" })?;
    let largest = eigen.eigenvalues.iter().fold(0.0_f64, |a, b| a.max(b.abs()));
    if let Some((weakest, smallest)) =
        eigen.eigenvalues.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, v)| (i, *v))
        && smallest <= 1e-10 * largest
    {
        let vector = eigen.eigenvectors.column(weakest);
        let dominant = (0..reduced).max_by(|a, b| vector[*a].abs().total_cmp(&vector[*b].abs())).unwrap_or(0);
        return Err(VehicleError::Mechanism { dof: dofs[dominant].name.clone(), eigenvalue: smallest });
    }

    // Statics with Lagrange multipliers for the joints.
    let gravity = vehicle.gravity_m_per_s2;
    let constraints = constraint_rows.len();
    let mut saddle = DMatrix::zeros(size + constraints, size + constraints);
    saddle.view_mut((0, 0), (size, size)).copy_from(&full_rigid_stiffness);
    for (index, constraint) in constraint_rows.iter().enumerate() {
        for i in 0..size {
            saddle[(size + index, i)] = constraint[i];
            saddle[(i, size + index)] = constraint[i];
        }
    }
    let mut load = DVector::zeros(size + constraints);
    for (index, body) in vehicle.bodies.iter().enumerate() {
        load[offsets[index]] = -body.mass_kg * gravity;
    }
    let solution =
        saddle.lu().solve(&load).ok_or(VehicleError::Numerical { what: "static equilibrium under gravity" })?;
    let static_displacement = solution.rows(0, size).into_owned();
    let tyre_loads: Vec<f64> = vehicle
        .tyres
        .iter()
        .zip(&tyre_rows)
        .map(|(tyre, g)| -tyre.stiffness_n_per_m * g.dot(&static_displacement))
        .collect();
    for (tyre, load) in vehicle.tyres.iter().zip(&tyre_loads) {
        if *load < 0.0 {
            return Err(VehicleError::TyreInTension { tyre: tyre.name.clone(), load_n: *load });
        }
    }
    let suspension_forces: Vec<f64> = vehicle
        .suspensions
        .iter()
        .zip(&suspension_rows)
        .map(|(suspension, a)| -suspension.stiffness_n_per_m * a.dot(&static_displacement))
        .collect();
    // Kingpin force on the trailer (up): minus the multiplier of its vertical constraint.
    let mut joint_forces = Vec::new();
    let mut constraint_index = 0;
    for joint in &vehicle.joints {
        joint_forces.push(-solution[size + constraint_index]);
        constraint_index += if joint.roll == JointRoll::Locked { 2 } else { 1 };
    }

    // Inertias (explicit or the source's default) and the mass matrix.
    let mut full_mass = vec![0.0; size];
    let mut roll_inertias = Vec::new();
    let mut pitch_inertias = Vec::new();
    for (index, body) in vehicle.bodies.iter().enumerate() {
        let mut supports: Vec<(f64, f64, f64)> = Vec::new();
        for (suspension, force) in vehicle.suspensions.iter().zip(&suspension_forces) {
            if suspension.upper.body == index {
                supports.push((*force, suspension.upper.x_m, suspension.upper.y_m));
            }
        }
        for (tyre, force) in vehicle.tyres.iter().zip(&tyre_loads) {
            if tyre.attachment.body == index {
                supports.push((*force, tyre.attachment.x_m, tyre.attachment.y_m));
            }
        }
        for (joint, force) in vehicle.joints.iter().zip(&joint_forces) {
            if joint.trailer.body == index {
                supports.push((*force, joint.trailer.x_m, joint.trailer.y_m));
            }
        }
        let total: f64 = supports.iter().map(|s| s.0).sum();
        let lumped = |arm: &dyn Fn(&(f64, f64, f64)) -> f64| -> f64 {
            if total > 0.0 {
                body.mass_kg * supports.iter().map(|s| s.0 * arm(s).powi(2)).sum::<f64>() / total
            } else {
                0.0
            }
        };
        let inertia = |rotation: Rotation, default: f64, motion: &'static str| -> VehicleResult<Option<f64>> {
            match rotation {
                Rotation::Absent => Ok(None),
                Rotation::Inertia(value) => Ok(Some(value)),
                Rotation::DefaultInertia => {
                    let scale = body.mass_kg * POSITION_SCALE_M2;
                    if default > scale {
                        Ok(Some(default))
                    } else {
                        Err(VehicleError::MissingInertia { body: body.name.clone(), motion })
                    }
                }
            }
        };
        let roll = inertia(body.roll, lumped(&|s| s.2 - body.y_m), "roll")?;
        let pitch = inertia(body.pitch, lumped(&|s| s.1 - body.x_m), "pitch")?;
        let mut position = offsets[index];
        full_mass[position] = body.mass_kg;
        if let Some(value) = roll {
            position += 1;
            full_mass[position] = value;
        }
        if let Some(value) = pitch {
            position += 1;
            full_mass[position] = value;
        }
        roll_inertias.push(roll);
        pitch_inertias.push(pitch);
    }
    let full_mass_matrix = DMatrix::from_diagonal(&DVector::from_column_slice(&full_mass));
    let mass = transformation.transpose() * &full_mass_matrix * &transformation;

    let tyres = vehicle
        .tyres
        .iter()
        .zip(&tyre_rows)
        .zip(&tyre_loads)
        .map(|((tyre, g), load)| TyreContact {
            name: tyre.name.clone(),
            body: tyre.attachment.body,
            x_m: tyre.attachment.x_m,
            y_m: tyre.attachment.y_m,
            track: tyre.track,
            stiffness_n_per_m: tyre.stiffness_n_per_m,
            damping_n_s_per_m: tyre.damping_n_s_per_m,
            footprint_length_m: tyre.footprint_length_m,
            static_load_n: *load,
            displacement_map: transformation.transpose() * g,
        })
        .collect();
    Ok(AssembledVehicle {
        dofs,
        full_dofs,
        transformation,
        full_mass,
        mass,
        damping,
        stiffness,
        tyres,
        suspension_static_forces_n: suspension_forces,
        joint_static_forces_n: joint_forces,
        roll_inertias_kg_m2: roll_inertias,
        pitch_inertias_kg_m2: pitch_inertias,
        is_axle,
        body_names: vehicle.bodies.iter().map(|b| b.name.clone()).collect(),
        gross_weight_n: vehicle.gross_weight_n(),
    })
}

/// A default inertia below m x this (m^2) counts as missing (supports on one line).
const POSITION_SCALE_M2: f64 = 1e-9;

impl Vehicle {
    /// Assembles the vehicle: see [`assemble`].
    pub fn assemble(&self) -> VehicleResult<AssembledVehicle> {
        assemble(self)
    }
}
