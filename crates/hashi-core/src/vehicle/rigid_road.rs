//! A vehicle alone on a rigid road (the source's chapter 3): time integration at constant speed
//! by Newmark's average-acceleration method (beta = 1/4, gamma = 1/2; unconditionally stable,
//! no numerical damping, period error about (omega dt)^2 / 12).
//!
//! Equations: M q'' + C_r q' + K_r q = sum_j g_j (k_j r_j + c_j v dr_j/dx), with
//! C_r = C_v + sum c_j g_j g_j^T, K_r = K_v + sum k_j g_j g_j^T, r_j the road elevation under
//! tyre j at X_j(t) = start_x + v t + x_j. Wheel loads P_j = W_j + k_j delta_j + c_j delta_j',
//! delta_j = r_j - g_j^T q. Tyres never leave the road (the model stays linear) but every step
//! with P_j < 0 is counted and reported in [`RigidRoadResponse::lift_offs`].

use nalgebra::{DMatrix, DVector};

use super::assemble::AssembledVehicle;
use super::error::{VehicleError, VehicleResult};
use crate::road::{Surface, TyreFootprint};

/// The initial state.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum InitialState {
    /// At rest in static equilibrium on the road under the tyres at t = 0 (q solves
    /// K_r q = sum g_j k_j r_j(0), q' = 0).
    #[default]
    StaticOnRoad,
    /// Given displacements (m, rad) and velocities (m/s, rad/s) of the vehicle's DOFs.
    Given {
        /// q(0).
        displacement: Vec<f64>,
        /// q'(0).
        velocity: Vec<f64>,
    },
}

/// Options of [`run_on_rigid_road`].
#[derive(Debug, Clone, PartialEq)]
pub struct RigidRoadOptions {
    /// Speed, m/s (>= 0).
    pub speed_m_per_s: f64,
    /// Position of the vehicle's reference point at t = 0, m (road x).
    pub start_x_m: f64,
    /// Time step, s (> 0).
    pub time_step_s: f64,
    /// Number of steps (the response has `step_count + 1` samples, t = 0 included).
    pub step_count: usize,
    /// Initial state.
    pub initial: InitialState,
}

/// Lift-off of one tyre: steps at which its load went into tension.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftOff {
    /// Tyre index (in the vehicle's tyre order).
    pub tyre: usize,
    /// The tyre's name.
    pub name: String,
    /// Number of samples with P_j < 0.
    pub samples: usize,
    /// Time of the first such sample, s.
    pub first_time_s: f64,
    /// Smallest load, N (negative).
    pub minimum_load_n: f64,
}

/// Histories of a run on a rigid road; every history has one value per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidRoadResponse {
    /// Sample times, s.
    pub time_s: Vec<f64>,
    /// Position of the reference point, m.
    pub reference_x_m: Vec<f64>,
    /// q per DOF (m, rad): `displacements[dof][sample]`.
    pub displacements: Vec<Vec<f64>>,
    /// q' per DOF (m/s, rad/s).
    pub velocities: Vec<Vec<f64>>,
    /// q'' per DOF (m/s^2, rad/s^2).
    pub accelerations: Vec<Vec<f64>>,
    /// Road elevation under each tyre, m (footprint-averaged where the tyre has a footprint).
    pub road_elevations_m: Vec<Vec<f64>>,
    /// Wheel load P_j of each tyre, N (compression positive).
    pub wheel_loads_n: Vec<Vec<f64>>,
    /// Tyres whose load went negative (lift-off, not modelled: the tyre stays on the road).
    pub lift_offs: Vec<LiftOff>,
}

/// Integrates the vehicle over `surface`.
pub fn run_on_rigid_road(
    vehicle: &AssembledVehicle,
    surface: &Surface,
    options: &RigidRoadOptions,
) -> VehicleResult<RigidRoadResponse> {
    let invalid = |field: &'static str, value: f64, reason: &'static str| VehicleError::InvalidValue {
        entity: "rigid-road options".to_string(),
        field,
        value,
        reason,
    };
    if !(options.speed_m_per_s.is_finite() && options.speed_m_per_s >= 0.0) {
        return Err(invalid("speed_m_per_s", options.speed_m_per_s, "must be finite and >= 0"));
    }
    if !(options.time_step_s.is_finite() && options.time_step_s > 0.0) {
        return Err(invalid("time_step_s", options.time_step_s, "must be finite and > 0"));
    }
    if !options.start_x_m.is_finite() {
        return Err(invalid("start_x_m", options.start_x_m, "must be finite"));
    }
    let n = vehicle.dof_count();
    let speed = options.speed_m_per_s;
    let dt = options.time_step_s;
    // The surface each tyre sees (footprint-smoothed copies, one per distinct length).
    let mut smoothed: Vec<(f64, Surface)> = Vec::new();
    for tyre in &vehicle.tyres {
        if tyre.track >= surface.track_count() {
            return Err(VehicleError::TrackMissing {
                tyre: tyre.name.clone(),
                track: tyre.track,
                track_count: surface.track_count(),
            });
        }
        if let Some(length) = tyre.footprint_length_m
            && !smoothed.iter().any(|(l, _)| *l == length)
        {
            let profile = TyreFootprint { contact_length_m: length }.smooth(surface.profile())?;
            smoothed.push((length, Surface::from_profile(profile)));
        }
    }
    let surface_of = |index: usize| -> &Surface {
        match vehicle.tyres[index].footprint_length_m {
            Some(length) => smoothed.iter().find(|(l, _)| *l == length).map_or(surface, |(_, s)| s),
            None => surface,
        }
    };
    let road = |time: f64| -> VehicleResult<(Vec<f64>, Vec<f64>)> {
        let reference = options.start_x_m + speed * time;
        let mut elevations = Vec::with_capacity(vehicle.tyres.len());
        let mut rates = Vec::with_capacity(vehicle.tyres.len());
        for (index, tyre) in vehicle.tyres.iter().enumerate() {
            let x = reference + tyre.x_m;
            let seen = surface_of(index);
            elevations.push(seen.elevation(tyre.track, x)?);
            rates.push(speed * seen.slope(tyre.track, x)?);
        }
        Ok((elevations, rates))
    };
    let force = |elevations: &[f64], rates: &[f64]| -> DVector<f64> {
        let mut force = DVector::zeros(n);
        for (j, tyre) in vehicle.tyres.iter().enumerate() {
            force +=
                (tyre.stiffness_n_per_m * elevations[j] + tyre.damping_n_s_per_m * rates[j]) * &tyre.displacement_map;
        }
        force
    };
    let mass = &vehicle.mass;
    let damping = vehicle.rigid_road_damping();
    let stiffness = vehicle.rigid_road_stiffness();

    let (elevations, rates) = road(0.0)?;
    let force0 = force(&elevations, &rates);
    let (mut q, mut v) = match &options.initial {
        InitialState::StaticOnRoad => {
            let mut static_force = DVector::zeros(n);
            for (j, tyre) in vehicle.tyres.iter().enumerate() {
                static_force += tyre.stiffness_n_per_m * elevations[j] * &tyre.displacement_map;
            }
            let q = stiffness
                .clone()
                .cholesky()
                .ok_or(VehicleError::Numerical { what: "Cholesky factor of the rigid-road stiffness" })?
                .solve(&static_force);
            (q, DVector::zeros(n))
        }
        InitialState::Given { displacement, velocity } => {
            if displacement.len() != n {
                return Err(VehicleError::WrongLength { name: "displacement", found: displacement.len(), expected: n });
            }
            if velocity.len() != n {
                return Err(VehicleError::WrongLength { name: "velocity", found: velocity.len(), expected: n });
            }
            (DVector::from_column_slice(displacement), DVector::from_column_slice(velocity))
        }
    };
    let mass_factor = mass.clone().cholesky().ok_or(VehicleError::Numerical { what: "Cholesky factor of the mass" })?;
    let mut a = mass_factor.solve(&(&force0 - &damping * &v - &stiffness * &q));

    let (a0, a1) = (4.0 / (dt * dt), 2.0 / dt);
    let effective: DMatrix<f64> = &stiffness + a0 * mass + a1 * &damping;
    let effective_factor =
        effective.cholesky().ok_or(VehicleError::Numerical { what: "Cholesky factor of the effective stiffness" })?;

    let samples = options.step_count + 1;
    let tyres = vehicle.tyres.len();
    let mut response = RigidRoadResponse {
        time_s: Vec::with_capacity(samples),
        reference_x_m: Vec::with_capacity(samples),
        displacements: vec![Vec::with_capacity(samples); n],
        velocities: vec![Vec::with_capacity(samples); n],
        accelerations: vec![Vec::with_capacity(samples); n],
        road_elevations_m: vec![Vec::with_capacity(samples); tyres],
        wheel_loads_n: vec![Vec::with_capacity(samples); tyres],
        lift_offs: Vec::new(),
    };
    let mut record = |time: f64, q: &DVector<f64>, v: &DVector<f64>, a: &DVector<f64>, r: &[f64], rate: &[f64]| {
        response.time_s.push(time);
        response.reference_x_m.push(options.start_x_m + speed * time);
        for i in 0..n {
            response.displacements[i].push(q[i]);
            response.velocities[i].push(v[i]);
            response.accelerations[i].push(a[i]);
        }
        for (j, tyre) in vehicle.tyres.iter().enumerate() {
            let compression = r[j] - tyre.displacement_map.dot(q);
            let compression_rate = rate[j] - tyre.displacement_map.dot(v);
            let load =
                tyre.static_load_n + tyre.stiffness_n_per_m * compression + tyre.damping_n_s_per_m * compression_rate;
            response.road_elevations_m[j].push(r[j]);
            response.wheel_loads_n[j].push(load);
        }
    };
    record(0.0, &q, &v, &a, &elevations, &rates);
    for step in 1..samples {
        let time = step as f64 * dt;
        let (elevations, rates) = road(time)?;
        let load = force(&elevations, &rates);
        let right = load + mass * (a0 * &q + (4.0 / dt) * &v + &a) + &damping * (a1 * &q + &v);
        let q_next = effective_factor.solve(&right);
        let a_next = a0 * (&q_next - &q) - (4.0 / dt) * &v - &a;
        let v_next = &v + 0.5 * dt * (&a + &a_next);
        q = q_next;
        v = v_next;
        a = a_next;
        record(time, &q, &v, &a, &elevations, &rates);
    }
    for (j, tyre) in vehicle.tyres.iter().enumerate() {
        let loads = &response.wheel_loads_n[j];
        let negative: Vec<usize> = (0..loads.len()).filter(|i| loads[*i] < 0.0).collect();
        if let Some(first) = negative.first() {
            response.lift_offs.push(LiftOff {
                tyre: j,
                name: tyre.name.clone(),
                samples: negative.len(),
                first_time_s: response.time_s[*first],
                minimum_load_n: loads.iter().fold(f64::INFINITY, |m, l| m.min(*l)),
            });
        }
    }
    Ok(response)
}
