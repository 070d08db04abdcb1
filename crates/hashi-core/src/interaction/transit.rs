//! Newmark time stepping of the coupled system with a Woodbury solve per step.

use nalgebra::{DMatrix, DVector};

use super::deck::Deck;
use crate::road::Surface;

/// Modal properties of the retained bridge modes.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalProperties {
    /// Circular frequencies ω_i (rad/s).
    pub circular_frequencies: Vec<f64>,
    /// Damping ratios h_i.
    pub damping_ratios: Vec<f64>,
}

/// A tyre as the transit sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitTyre {
    /// g_j: the upward displacement (m) of the axle point above the tyre is g_jᵀ q.
    pub displacement_map: DVector<f64>,
    /// k_j (N/m).
    pub stiffness: f64,
    /// c_j (N s/m).
    pub damping: f64,
    /// Static wheel load W_j (N, compression positive).
    pub static_load: f64,
    /// Position ahead of the vehicle's reference point (m).
    pub longitudinal_position: f64,
    /// Offset to the left of the vehicle's centre line (m).
    pub lateral_position: f64,
    /// Road track (0 = left, 1 = right).
    pub track: usize,
}

/// A linear vehicle: M_v, C_v, K_v (suspension only, DOFs from static equilibrium, up
/// positive) and its tyres. A vehicle with no DOFs and tyres of zero stiffness is a set of
/// moving constant forces W_j.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitVehicle {
    /// Mass matrix (kg, kg m²).
    pub mass: DMatrix<f64>,
    /// Damping matrix.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: DMatrix<f64>,
    /// Tyres.
    pub tyres: Vec<TransitTyre>,
}

impl TransitVehicle {
    /// A constant force `load` (N, downward) moving with no vehicle dynamics.
    pub fn moving_force(load: f64) -> TransitVehicle {
        TransitVehicle {
            mass: DMatrix::zeros(0, 0),
            damping: DMatrix::zeros(0, 0),
            stiffness: DMatrix::zeros(0, 0),
            tyres: vec![TransitTyre {
                displacement_map: DVector::zeros(0),
                stiffness: 0.0,
                damping: 0.0,
                static_load: load,
                longitudinal_position: 0.0,
                lateral_position: 0.0,
                track: 0,
            }],
        }
    }

    fn dof_count(&self) -> usize {
        self.mass.nrows()
    }
}

/// A vehicle in the traffic: where it is at t = 0 and how it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Traveller {
    /// The vehicle.
    pub vehicle: TransitVehicle,
    /// x (m) of the vehicle's reference point at t = 0 (negative: before the bridge).
    pub start_position: f64,
    /// Constant speed (m/s) along +x.
    pub speed: f64,
    /// y (m) of the vehicle's centre line (its transverse offset from the deck axis).
    pub lateral_offset: f64,
}

/// Options of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitOptions {
    /// Time step (s).
    pub time_step: f64,
    /// Number of steps after t = 0.
    pub steps: usize,
    /// Newmark β (1/4: average acceleration).
    pub beta: f64,
    /// Newmark γ (1/2).
    pub gamma: f64,
    /// Include the convective term c_j v ∂φ/∂x (true by default).
    pub convective: bool,
}

impl Default for TransitOptions {
    fn default() -> Self {
        TransitOptions { time_step: 1e-3, steps: 1000, beta: 0.25, gamma: 0.5, convective: true }
    }
}

/// Why a transit cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TransitError {
    /// A parameter is out of range.
    #[error("`{name}` is out of range: {value}")]
    InvalidParameter {
        /// The parameter.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A vehicle's matrices do not match its DOFs, or a tyre's map does not.
    #[error("vehicle {vehicle}: {message}")]
    InconsistentVehicle {
        /// Vehicle index in the traffic.
        vehicle: usize,
        /// What is wrong.
        message: String,
    },
    /// A vehicle block of the effective matrix is not positive definite.
    #[error("vehicle {vehicle}: its effective matrix a0 M + a1 C + K is not positive definite (check masses)")]
    SingularVehicle {
        /// Vehicle index.
        vehicle: usize,
    },
    /// The road profile does not cover a tyre's position.
    #[error("vehicle {vehicle}, tyre {tyre}: the road does not cover x = {x} m ({message})")]
    OffRoad {
        /// Vehicle index.
        vehicle: usize,
        /// Tyre index.
        tyre: usize,
        /// Position (m).
        x: f64,
        /// The road module's message.
        message: String,
    },
    /// The coupled system's capacitance matrix became singular.
    #[error("the coupled system is singular at t = {time} s")]
    SingularStep {
        /// Time (s).
        time: f64,
    },
}

/// Histories of a transit, one row per time (t = 0 first).
#[derive(Clone, Debug, PartialEq)]
pub struct TransitResult {
    /// Times (s).
    pub times: Vec<f64>,
    /// Number of retained modes.
    pub modes: usize,
    /// Modal displacements a (row-major: steps × modes).
    pub modal_displacements: Vec<f64>,
    /// Modal velocities a'.
    pub modal_velocities: Vec<f64>,
    /// Modal accelerations a''.
    pub modal_accelerations: Vec<f64>,
    /// Per vehicle: DOF displacements (steps × DOFs, row-major), m or rad.
    pub vehicle_displacements: Vec<Vec<f64>>,
    /// Per vehicle: DOF accelerations (steps × DOFs).
    pub vehicle_accelerations: Vec<Vec<f64>>,
    /// Per vehicle: wheel loads P_j (N, steps × tyres).
    pub wheel_loads: Vec<Vec<f64>>,
    /// Per vehicle, per tyre: number of recorded steps with P_j < 0 (the tyre would lift off;
    /// the linear model keeps it in contact).
    pub lift_off_steps: Vec<Vec<usize>>,
}

impl TransitResult {
    /// Modal displacement of `mode` at step `step`.
    pub fn modal_displacement(&self, step: usize, mode: usize) -> f64 {
        self.modal_displacements[step * self.modes + mode]
    }

    /// A physical response y = Σ_i e_i a_i(t) for modal participation `participation` (e.g. the
    /// mode shapes' values at one DOF), from displacements, velocities or accelerations.
    pub fn superpose(&self, participation: &[f64], derivative: usize) -> Vec<f64> {
        let source = match derivative {
            0 => &self.modal_displacements,
            1 => &self.modal_velocities,
            _ => &self.modal_accelerations,
        };
        source.chunks(self.modes).map(|row| row.iter().zip(participation).map(|(a, e)| a * e).sum()).collect()
    }
}

struct Layout {
    modes: usize,
    offsets: Vec<usize>,
    size: usize,
}

/// Per-tyre quantities at one time.
struct Contact {
    b: Vec<f64>,
    /// ∂φ/∂x (modes) or empty when off the deck or convective terms are off.
    slope: Vec<f64>,
    road: f64,
    road_slope: f64,
    stiffness: f64,
    damping: f64,
    static_load: f64,
    speed: f64,
    on_deck: bool,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

struct System<'a> {
    deck: &'a dyn Deck,
    road: Option<&'a Surface>,
    traffic: &'a [Traveller],
    layout: Layout,
    omega: Vec<f64>,
    two_h_omega: Vec<f64>,
    convective: bool,
}

impl System<'_> {
    fn contacts(&self, time: f64) -> Result<Vec<Contact>, TransitError> {
        let m = self.layout.modes;
        let mut contacts = Vec::new();
        let mut phi = vec![0.0; m];
        let mut slope = vec![0.0; m];
        for (v, traveller) in self.traffic.iter().enumerate() {
            let reference = traveller.start_position + traveller.speed * time;
            for (t, tyre) in traveller.vehicle.tyres.iter().enumerate() {
                let x = reference + tyre.longitudinal_position;
                let y = traveller.lateral_offset + tyre.lateral_position;
                let mut b = vec![0.0; self.layout.size];
                let on_deck = self.deck.modal_vectors(x, y, &mut phi, &mut slope);
                if on_deck {
                    b[..m].copy_from_slice(&phi);
                }
                let offset = self.layout.offsets[v];
                for (k, g) in tyre.displacement_map.iter().enumerate() {
                    b[offset + k] = -g;
                }
                let (road, road_slope) = match self.road {
                    None => (0.0, 0.0),
                    Some(surface) => {
                        let off = |error: crate::road::RoadError| TransitError::OffRoad {
                            vehicle: v,
                            tyre: t,
                            x,
                            message: error.to_string(),
                        };
                        (surface.elevation(tyre.track, x).map_err(off)?, surface.slope(tyre.track, x).map_err(off)?)
                    }
                };
                contacts.push(Contact {
                    b,
                    slope: if on_deck && self.convective { slope.clone() } else { Vec::new() },
                    road,
                    road_slope,
                    stiffness: tyre.stiffness,
                    damping: tyre.damping,
                    static_load: tyre.static_load,
                    speed: traveller.speed,
                    on_deck,
                });
            }
        }
        Ok(contacts)
    }

    /// F(t) = −Σ [φ; 0] W − Σ b (k r + c v r_x).
    fn load(&self, contacts: &[Contact]) -> Vec<f64> {
        let m = self.layout.modes;
        let mut force = vec![0.0; self.layout.size];
        for contact in contacts {
            if contact.on_deck {
                for i in 0..m {
                    force[i] -= contact.b[i] * contact.static_load;
                }
            }
            let scale = contact.stiffness * contact.road + contact.damping * contact.speed * contact.road_slope;
            for (f, b) in force.iter_mut().zip(&contact.b) {
                *f -= b * scale;
            }
        }
        force
    }

    /// y ← M x (block diagonal).
    fn mass_times(&self, x: &[f64]) -> Vec<f64> {
        self.block_times(x, |_| 1.0, |vehicle| &vehicle.mass)
    }

    /// C₀ x + Σ c b (bᵀ x).
    fn damping_times(&self, x: &[f64], contacts: &[Contact]) -> Vec<f64> {
        let mut y = self.block_times(x, |i| self.two_h_omega[i], |vehicle| &vehicle.damping);
        for contact in contacts {
            if contact.damping != 0.0 {
                let scale = contact.damping * dot(&contact.b, x);
                for (value, b) in y.iter_mut().zip(&contact.b) {
                    *value += scale * b;
                }
            }
        }
        y
    }

    /// K₀ x + Σ k b (bᵀ x) + Σ c v b (dᵀ x).
    fn stiffness_times(&self, x: &[f64], contacts: &[Contact]) -> Vec<f64> {
        let m = self.layout.modes;
        let mut y = self.block_times(x, |i| self.omega[i] * self.omega[i], |vehicle| &vehicle.stiffness);
        for contact in contacts {
            let mut scale = contact.stiffness * dot(&contact.b, x);
            if !contact.slope.is_empty() {
                scale += contact.damping * contact.speed * dot(&contact.slope, &x[..m]);
            }
            if scale != 0.0 {
                for (value, b) in y.iter_mut().zip(&contact.b) {
                    *value += scale * b;
                }
            }
        }
        y
    }

    fn block_times(
        &self,
        x: &[f64],
        modal: impl Fn(usize) -> f64,
        block: impl Fn(&TransitVehicle) -> &DMatrix<f64>,
    ) -> Vec<f64> {
        let m = self.layout.modes;
        let mut y = vec![0.0; self.layout.size];
        for i in 0..m {
            y[i] = modal(i) * x[i];
        }
        for (traveller, offset) in self.traffic.iter().zip(&self.layout.offsets) {
            let matrix = block(&traveller.vehicle);
            let n = matrix.nrows();
            for r in 0..n {
                y[offset + r] = (0..n).map(|c| matrix[(r, c)] * x[offset + c]).sum();
            }
        }
        y
    }

    fn wheel_loads(&self, contacts: &[Contact], x: &[f64], velocity: &[f64]) -> Vec<f64> {
        let m = self.layout.modes;
        contacts
            .iter()
            .map(|c| {
                let delta = dot(&c.b, x) + c.road;
                let mut rate = dot(&c.b, velocity) + c.speed * c.road_slope;
                if !c.slope.is_empty() {
                    rate += c.speed * dot(&c.slope, &x[..m]);
                }
                c.static_load + c.stiffness * delta + c.damping * rate
            })
            .collect()
    }
}

/// Block-diagonal inverse of A₀ = a₀ M + a₁ C₀ + K₀ (or of M alone).
struct BlockInverse {
    modal: Vec<f64>,
    vehicles: Vec<Option<nalgebra::Cholesky<f64, nalgebra::Dyn>>>,
}

impl BlockInverse {
    fn apply(&self, layout: &Layout, x: &mut [f64]) {
        for (value, inverse) in x.iter_mut().zip(&self.modal) {
            *value *= inverse;
        }
        for (block, offset) in self.vehicles.iter().zip(&layout.offsets) {
            if let Some(cholesky) = block {
                let n = cholesky.l_dirty().nrows();
                let solution = cholesky.solve(&DVector::from_column_slice(&x[*offset..offset + n]));
                x[*offset..offset + n].copy_from_slice(solution.as_slice());
            }
        }
    }
}

/// Runs the transit from t = 0 for `options.steps` steps. Bridge at rest and undeformed at
/// t = 0; each vehicle in static equilibrium on the road under it at t = 0 (it should start
/// off the bridge).
pub fn simulate(
    deck: &dyn Deck,
    modal: &ModalProperties,
    road: Option<&Surface>,
    traffic: &[Traveller],
    options: &TransitOptions,
) -> Result<TransitResult, TransitError> {
    let dt = options.time_step;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TransitError::InvalidParameter { name: "time_step", value: dt });
    }
    if !(options.beta > 0.0 && options.gamma >= 0.5) {
        return Err(TransitError::InvalidParameter { name: "beta", value: options.beta });
    }
    let m = modal.circular_frequencies.len();
    if deck.mode_count() != m || modal.damping_ratios.len() != m {
        return Err(TransitError::InvalidParameter { name: "modes", value: deck.mode_count() as f64 });
    }
    let mut offsets = Vec::with_capacity(traffic.len());
    let mut size = m;
    for (index, traveller) in traffic.iter().enumerate() {
        let vehicle = &traveller.vehicle;
        let n = vehicle.dof_count();
        if vehicle.mass.ncols() != n
            || vehicle.damping.shape() != (n, n)
            || vehicle.stiffness.shape() != (n, n)
            || vehicle.tyres.iter().any(|t| t.displacement_map.len() != n)
        {
            return Err(TransitError::InconsistentVehicle {
                vehicle: index,
                message: "matrix or tyre-map sizes differ".into(),
            });
        }
        if !traveller.speed.is_finite() || !traveller.start_position.is_finite() {
            return Err(TransitError::InvalidParameter { name: "speed", value: traveller.speed });
        }
        offsets.push(size);
        size += n;
    }
    let layout = Layout { modes: m, offsets, size };
    let omega = modal.circular_frequencies.clone();
    let two_h_omega: Vec<f64> = omega.iter().zip(&modal.damping_ratios).map(|(w, h)| 2.0 * h * w).collect();
    let system = System { deck, road, traffic, layout, omega, two_h_omega, convective: options.convective };
    let layout = &system.layout;

    let (beta, gamma) = (options.beta, options.gamma);
    let a0 = 1.0 / (beta * dt * dt);
    let a1 = gamma / (beta * dt);
    let a2 = 1.0 / (beta * dt);
    let a3 = 1.0 / (2.0 * beta) - 1.0;
    let a4 = gamma / beta - 1.0;
    let a5 = dt / 2.0 * (gamma / beta - 2.0);

    let factor_blocks = |scale_mass: f64,
                         scale_damping: f64,
                         scale_stiffness: f64|
     -> Result<BlockInverse, TransitError> {
        let modal_inverse = (0..m)
            .map(|i| {
                1.0 / (scale_mass + scale_damping * system.two_h_omega[i] + scale_stiffness * system.omega[i].powi(2))
            })
            .collect();
        let mut vehicles = Vec::new();
        for (index, traveller) in traffic.iter().enumerate() {
            let v = &traveller.vehicle;
            if v.dof_count() == 0 {
                vehicles.push(None);
                continue;
            }
            let matrix = &v.mass * scale_mass + &v.damping * scale_damping + &v.stiffness * scale_stiffness;
            vehicles.push(Some(matrix.cholesky().ok_or(TransitError::SingularVehicle { vehicle: index })?));
        }
        Ok(BlockInverse { modal: modal_inverse, vehicles })
    };
    let effective = factor_blocks(a0, a1, 1.0)?;
    let mass_inverse = factor_blocks(1.0, 0.0, 0.0)?;

    // Initial state: bridge at rest; vehicles in static equilibrium on the road at t = 0:
    // (K_v + Σ k g gᵀ) q = Σ g k r.
    let mut x = vec![0.0; size];
    let contacts = system.contacts(0.0)?;
    {
        let mut tyre = 0;
        for (index, traveller) in traffic.iter().enumerate() {
            let v = &traveller.vehicle;
            let n = v.dof_count();
            let mut stiffness = v.stiffness.clone();
            let mut force = DVector::zeros(n);
            for t in &v.tyres {
                let contact = &contacts[tyre];
                stiffness += &t.displacement_map * t.displacement_map.transpose() * t.stiffness;
                force += &t.displacement_map * (t.stiffness * contact.road);
                tyre += 1;
            }
            if n > 0 {
                let q = stiffness.cholesky().ok_or(TransitError::SingularVehicle { vehicle: index })?.solve(&force);
                x[layout.offsets[index]..layout.offsets[index] + n].copy_from_slice(q.as_slice());
            }
        }
    }
    let mut velocity = vec![0.0; size];
    let mut acceleration = {
        let load = system.load(&contacts);
        let kx = system.stiffness_times(&x, &contacts);
        let mut residual: Vec<f64> = load.iter().zip(&kx).map(|(f, k)| f - k).collect();
        mass_inverse.apply(layout, &mut residual);
        residual
    };

    let mut result = TransitResult {
        times: Vec::with_capacity(options.steps + 1),
        modes: m,
        modal_displacements: Vec::with_capacity((options.steps + 1) * m),
        modal_velocities: Vec::with_capacity((options.steps + 1) * m),
        modal_accelerations: Vec::with_capacity((options.steps + 1) * m),
        vehicle_displacements: vec![Vec::new(); traffic.len()],
        vehicle_accelerations: vec![Vec::new(); traffic.len()],
        wheel_loads: vec![Vec::new(); traffic.len()],
        lift_off_steps: traffic.iter().map(|t| vec![0; t.vehicle.tyres.len()]).collect(),
    };
    let record = |result: &mut TransitResult, time: f64, x: &[f64], v: &[f64], a: &[f64], loads: &[f64]| {
        result.times.push(time);
        result.modal_displacements.extend_from_slice(&x[..m]);
        result.modal_velocities.extend_from_slice(&v[..m]);
        result.modal_accelerations.extend_from_slice(&a[..m]);
        let mut tyre = 0;
        for (index, traveller) in traffic.iter().enumerate() {
            let (offset, n) = (layout.offsets[index], traveller.vehicle.dof_count());
            result.vehicle_displacements[index].extend_from_slice(&x[offset..offset + n]);
            result.vehicle_accelerations[index].extend_from_slice(&a[offset..offset + n]);
            for t in 0..traveller.vehicle.tyres.len() {
                result.wheel_loads[index].push(loads[tyre]);
                if loads[tyre] < 0.0 {
                    result.lift_off_steps[index][t] += 1;
                }
                tyre += 1;
            }
        }
    };
    let loads = system.wheel_loads(&contacts, &x, &velocity);
    record(&mut result, 0.0, &x, &velocity, &acceleration, &loads);

    for step in 1..=options.steps {
        let time = step as f64 * dt;
        let contacts = system.contacts(time)?;
        let load = system.load(&contacts);
        let history_mass: Vec<f64> = (0..size).map(|i| a0 * x[i] + a2 * velocity[i] + a3 * acceleration[i]).collect();
        let history_damping: Vec<f64> =
            (0..size).map(|i| a1 * x[i] + a4 * velocity[i] + a5 * acceleration[i]).collect();
        let mass_part = system.mass_times(&history_mass);
        let damping_part = system.damping_times(&history_damping, &contacts);
        let rhs: Vec<f64> = (0..size).map(|i| load[i] + mass_part[i] + damping_part[i]).collect();

        // Woodbury: A = A₀ + B Yᵀ with columns b_j and y_j = s_j b_j + c_j v d_j.
        let mut z = rhs;
        effective.apply(layout, &mut z);
        let active: Vec<&Contact> = contacts.iter().filter(|c| c.stiffness != 0.0 || c.damping != 0.0).collect();
        let r = active.len();
        let next = if r == 0 {
            z
        } else {
            let mut columns_z = Vec::with_capacity(r);
            for contact in &active {
                let mut column = contact.b.clone();
                effective.apply(layout, &mut column);
                columns_z.push(column);
            }
            let y_dot = |contact: &Contact, vector: &[f64]| -> f64 {
                let s = contact.stiffness + a1 * contact.damping;
                let mut value = s * dot(&contact.b, vector);
                if !contact.slope.is_empty() {
                    value += contact.damping * contact.speed * dot(&contact.slope, &vector[..m]);
                }
                value
            };
            let mut capacitance = DMatrix::<f64>::identity(r, r);
            let mut projected = DVector::<f64>::zeros(r);
            for (row, contact) in active.iter().enumerate() {
                for (column, zc) in columns_z.iter().enumerate() {
                    capacitance[(row, column)] += y_dot(contact, zc);
                }
                projected[row] = y_dot(contact, &z);
            }
            let correction = capacitance.lu().solve(&projected).ok_or(TransitError::SingularStep { time })?;
            for (column, zc) in columns_z.iter().enumerate() {
                let weight = correction[column];
                for (value, c) in z.iter_mut().zip(zc) {
                    *value -= weight * c;
                }
            }
            z
        };
        let next_acceleration: Vec<f64> =
            (0..size).map(|i| a0 * (next[i] - x[i]) - a2 * velocity[i] - a3 * acceleration[i]).collect();
        for i in 0..size {
            velocity[i] += dt * ((1.0 - gamma) * acceleration[i] + gamma * next_acceleration[i]);
        }
        x = next;
        acceleration = next_acceleration;
        let loads = system.wheel_loads(&contacts, &x, &velocity);
        record(&mut result, time, &x, &velocity, &acceleration, &loads);
    }
    Ok(result)
}
