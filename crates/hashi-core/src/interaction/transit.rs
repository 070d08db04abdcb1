//! Newmark time stepping of the coupled system with a Woodbury solve per step.

use nalgebra::{DMatrix, DVector};

use super::deck::Deck;
use super::traffic::{TransitVehicle, Traveller};
use crate::road::Surface;

/// Modal properties of the retained bridge modes.
#[derive(Clone, Debug, PartialEq)]
pub struct ModalProperties {
    /// Circular frequencies ω_i (rad/s).
    pub circular_frequencies: Vec<f64>,
    /// Damping ratios h_i.
    pub damping_ratios: Vec<f64>,
}

/// The time-integration scheme (all second-order accurate, unconditionally stable for the
/// linear coupled system with constant coefficients).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Scheme {
    /// Newmark's method with β and γ (β = 1/4, γ = 1/2: average acceleration, no numerical
    /// damping; the default).
    Newmark {
        /// β.
        beta: f64,
        /// γ.
        gamma: f64,
    },
    /// Hilber-Hughes-Taylor α (Hilber, Hughes & Taylor 1977), α ∈ [−1/3, 0]: numerical damping
    /// of the high modes growing as α decreases; β = (1 − α)²/4, γ = 1/2 − α.
    Hht {
        /// α (≤ 0).
        alpha: f64,
    },
    /// Generalised-α (Chung & Hulbert 1993) with high-frequency spectral radius ρ∞ ∈ [0, 1]:
    /// α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = 1/2 − α_m + α_f, β = (1 − α_m + α_f)²/4.
    GeneralizedAlpha {
        /// ρ∞.
        spectral_radius: f64,
    },
}

impl Default for Scheme {
    fn default() -> Self {
        Scheme::Newmark { beta: 0.25, gamma: 0.5 }
    }
}

/// β, γ, α_m, α_f of a scheme in the generalised-α form
/// M x''_{n+1−α_m} + C x'_{n+1−α_f} + K x_{n+1−α_f} = F_{n+1−α_f}, x_{n+1−α} = (1−α) x_{n+1} + α x_n.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SchemeParameters {
    beta: f64,
    gamma: f64,
    alpha_m: f64,
    alpha_f: f64,
}

impl Scheme {
    fn parameters(self) -> Result<SchemeParameters, TransitError> {
        match self {
            Scheme::Newmark { beta, gamma } => {
                if !(beta.is_finite() && beta > 0.0) {
                    return Err(TransitError::InvalidParameter { name: "beta", value: beta });
                }
                if !(gamma.is_finite() && gamma >= 0.5) {
                    return Err(TransitError::InvalidParameter { name: "gamma", value: gamma });
                }
                Ok(SchemeParameters { beta, gamma, alpha_m: 0.0, alpha_f: 0.0 })
            }
            Scheme::Hht { alpha } => {
                if !(alpha.is_finite() && (-1.0 / 3.0..=0.0).contains(&alpha)) {
                    return Err(TransitError::InvalidParameter { name: "alpha", value: alpha });
                }
                Ok(SchemeParameters {
                    beta: (1.0 - alpha).powi(2) / 4.0,
                    gamma: 0.5 - alpha,
                    alpha_m: 0.0,
                    alpha_f: -alpha,
                })
            }
            Scheme::GeneralizedAlpha { spectral_radius: rho } => {
                if !(rho.is_finite() && (0.0..=1.0).contains(&rho)) {
                    return Err(TransitError::InvalidParameter { name: "spectral_radius", value: rho });
                }
                let alpha_m = (2.0 * rho - 1.0) / (rho + 1.0);
                let alpha_f = rho / (rho + 1.0);
                Ok(SchemeParameters {
                    beta: (1.0 - alpha_m + alpha_f).powi(2) / 4.0,
                    gamma: 0.5 - alpha_m + alpha_f,
                    alpha_m,
                    alpha_f,
                })
            }
        }
    }
}

/// How the linear system of each step is solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepSolver {
    /// The Woodbury identity on the diagonal-plus-blocks matrix and the rank-r tyre update:
    /// O(modes × tyres²) per step (the default).
    Woodbury,
    /// A dense LU factorisation of the whole coupled matrix at every step: O((modes + vehicle
    /// DOFs)³). A reference for tests and the baseline of the benchmark.
    Dense,
    /// The source's iterative scheme: per step, the vehicles are solved on the bridge
    /// displacements of the last iterate, then the bridge under the resulting wheel loads
    /// (block Gauss-Seidel), until the largest change is at most `tolerance` times the largest
    /// unknown.
    Iterative {
        /// ε (relative, dimensionless).
        tolerance: f64,
        /// Iterations allowed per step before [`TransitError::NotConverged`].
        max_iterations: usize,
    },
}

/// How a tyre meets the road (or the deck).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ContactModel {
    /// The source's model (Kim 2003; its list of assumptions, §2.4, is lost, and "tyres never
    /// leave the road" is the standard one): the tyre spring and dashpot act in tension as in
    /// compression, so a tyre never leaves the road and its wheel load can become negative
    /// ([`TransitResult::lift_off_steps`] counts those steps). The default.
    #[default]
    Linear,
    /// A tyre can leave the road: the contact force is P = W + k δ + c δ' while the tyre is on
    /// the road and 0 in flight (the wheel then moves under its suspension and gravity alone).
    /// A tyre on the road leaves it when P would become tensile; a tyre in flight lands when
    /// its spring is compressed again (W + k δ > 0) and the force it would exert is
    /// compressive, so the landing impact comes out of the dynamics. Each step is re-solved
    /// with the updated set of tyres on the road until the set is stable (at most
    /// [`MAX_CONTACT_PASSES`] solves; a step that does not settle is counted in
    /// [`TransitResult::unsettled_contact_steps`]). Tyres of zero stiffness (moving forces)
    /// always act.
    Unilateral,
}

/// The most solves of one step with [`ContactModel::Unilateral`] (the first plus re-solves
/// after changes of the set of tyres on the road).
pub const MAX_CONTACT_PASSES: usize = 20;

/// Options of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransitOptions {
    /// Time step (s).
    pub time_step: f64,
    /// Number of steps after t = 0.
    pub steps: usize,
    /// Time-integration scheme.
    pub scheme: Scheme,
    /// Linear solver of each step.
    pub solver: StepSolver,
    /// Include the convective term c_j v ∂φ/∂x (true by default).
    pub convective: bool,
    /// Tyre contact: linear (never leaves the road; the default) or unilateral.
    pub tyre_contact: ContactModel,
}

impl Default for TransitOptions {
    fn default() -> Self {
        TransitOptions {
            time_step: 1e-3,
            steps: 1000,
            scheme: Scheme::default(),
            solver: StepSolver::Woodbury,
            convective: true,
            tyre_contact: ContactModel::Linear,
        }
    }
}

/// A modal quantity of the bridge.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModalQuantity {
    /// Modal displacements a.
    Displacement,
    /// Modal velocities a'.
    Velocity,
    /// Modal accelerations a''.
    Acceleration,
}

/// One physical response y(t) = eᵀ a(t) (or of a', a'') that a transit records.
#[derive(Clone, Debug, PartialEq)]
pub struct Projection {
    /// The modal participation e (e.g. the mode shapes at one DOF; units of y per modal
    /// coordinate), one value per retained mode.
    pub participation: Vec<f64>,
    /// Which modal history it projects.
    pub quantity: ModalQuantity,
}

/// What a transit keeps of the bridge's modal response at every step. Vehicle DOF histories
/// and wheel loads are always kept.
pub enum Recorder<'a> {
    /// Every modal displacement, velocity and acceleration (3 × steps × modes values).
    Everything,
    /// Only these projections (one value per step each, in [`TransitResult::projections`]);
    /// the modal histories stay empty. Memory: steps × projections instead of 3 × steps × modes.
    Projections(&'a [Projection]),
    /// Nothing of the modal response: each recorded step (t = 0 first) is handed to this
    /// callback, which keeps what it needs (e.g. responses that combine the modal state with
    /// the wheel loads, as the mode-acceleration method does). The modal histories and
    /// [`TransitResult::projections`] stay empty.
    Steps(&'a mut dyn FnMut(&RecordedStep<'_>)),
}

impl std::fmt::Debug for Recorder<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Recorder::Everything => f.write_str("Everything"),
            Recorder::Projections(projections) => f.debug_tuple("Projections").field(projections).finish(),
            Recorder::Steps(_) => f.write_str("Steps(..)"),
        }
    }
}

/// One recorded step of a transit, as [`Recorder::Steps`] sees it.
#[derive(Clone, Copy, Debug)]
pub struct RecordedStep<'a> {
    /// The row's index (0 at t = 0).
    pub step: usize,
    /// Time (s).
    pub time: f64,
    /// Modal displacements a (one per retained mode).
    pub modal_displacements: &'a [f64],
    /// Modal velocities a'.
    pub modal_velocities: &'a [f64],
    /// Modal accelerations a''.
    pub modal_accelerations: &'a [f64],
    /// Wheel loads P_j (N, compression positive), every tyre of the traffic in order (vehicle
    /// by vehicle), as one row of [`TransitResult::wheel_loads`] each.
    pub wheel_loads: &'a [f64],
}

/// A physical response y = Σ_i e_i a_i at one step: the modal participation `participation`
/// (e.g. the mode shapes' values at one DOF) against one step's modal values `modal`, summed
/// in mode order (the sum [`TransitResult::superpose`] makes at every step).
pub fn superpose_step(participation: &[f64], modal: &[f64]) -> f64 {
    modal.iter().zip(participation).map(|(a, e)| a * e).sum()
}

/// Why a transit cannot run.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TransitError {
    /// The progress callback asked the transit to stop, after this step.
    #[error("the transit was cancelled after step {step}")]
    Cancelled {
        /// The last step done.
        step: usize,
    },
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
    /// A tyre runs over the deck outside its transverse extent.
    #[error("vehicle {vehicle}, tyre {tyre}: its path y = {y} m is off the deck (y from {lower} to {upper} m)")]
    OffDeck {
        /// Vehicle index.
        vehicle: usize,
        /// Tyre index.
        tyre: usize,
        /// The tyre's y (m).
        y: f64,
        /// The deck's lowest y (m).
        lower: f64,
        /// The deck's highest y (m).
        upper: f64,
    },
    /// The iterative scheme did not converge.
    #[error("the iterative scheme did not converge in {iterations} iterations at t = {time} s (change {change:.3e})")]
    NotConverged {
        /// Time (s).
        time: f64,
        /// Iterations made.
        iterations: usize,
        /// The last relative change.
        change: f64,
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
    /// Per vehicle: DOF velocities (steps × DOFs), m/s or rad/s.
    pub vehicle_velocities: Vec<Vec<f64>>,
    /// Per vehicle: DOF accelerations (steps × DOFs).
    pub vehicle_accelerations: Vec<Vec<f64>>,
    /// Per vehicle: wheel loads P_j (N, steps × tyres).
    pub wheel_loads: Vec<Vec<f64>>,
    /// Per vehicle, per tyre: number of recorded steps with P_j < 0, the steps in tension (the
    /// tyre would lift off; the linear model keeps it in contact). Always 0 with
    /// [`ContactModel::Unilateral`], whose wheel loads are never negative.
    pub lift_off_steps: Vec<Vec<usize>>,
    /// Per vehicle, per tyre: number of recorded steps (after t = 0) at whose end the tyre is
    /// off the road ([`ContactModel::Unilateral`]; 0 with the linear contact).
    pub airborne_steps: Vec<Vec<usize>>,
    /// Per vehicle, per tyre: time off the road, s (`airborne_steps` × time step).
    pub airborne_time: Vec<Vec<f64>>,
    /// Per vehicle, per tyre: how many times the tyre left the road.
    pub lift_off_events: Vec<Vec<usize>>,
    /// Steps whose set of tyres on the road did not settle within [`MAX_CONTACT_PASSES`]
    /// solves (the last solve is kept) with [`ContactModel::Unilateral`].
    pub unsettled_contact_steps: usize,
    /// Time of the first such step (s), to locate it.
    pub first_unsettled_contact_time: Option<f64>,
    /// The most solves any step needed for its contact set (1 with the linear contact).
    pub max_contact_passes: usize,
    /// The most iterations any step needed ([`StepSolver::Iterative`]; 1 for direct solvers).
    pub max_iterations: usize,
    /// Per projection of [`Recorder::Projections`]: its history (one value per recorded step);
    /// empty with [`Recorder::Everything`].
    pub projections: Vec<Vec<f64>>,
}

impl TransitResult {
    /// True if a wheel load was negative at some recorded step (only with
    /// [`ContactModel::Linear`]): the linear contact then held a tyre that would have left the
    /// road, so every response of the run is affected, not only that wheel load.
    pub fn has_tension(&self) -> bool {
        self.lift_off_steps.iter().flatten().any(|steps| *steps > 0)
    }

    /// True if a tyre was off the road at some recorded step ([`ContactModel::Unilateral`]).
    pub fn has_flight(&self) -> bool {
        self.airborne_steps.iter().flatten().any(|steps| *steps > 0)
    }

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
        source.chunks(self.modes).map(|row| superpose_step(participation, row)).collect()
    }
}

struct Layout {
    modes: usize,
    offsets: Vec<usize>,
    size: usize,
}

/// Per-tyre quantities at one time. The tyre's column of the coupling is
/// b = [φ (modes, on the deck); −g at the vehicle's DOFs] with g the tyre's displacement map;
/// it is never formed at full length: every product goes through φ and g. The buffers are
/// made once per transit and refilled at every step.
struct Contact<'a> {
    /// φ at the tyre (m per unit modal coordinate), valid when `on_deck`.
    phi: Vec<f64>,
    /// ∂φ/∂x (1/m per unit modal coordinate), valid when `has_slope`.
    slope: Vec<f64>,
    /// g: the tyre's displacement map over its vehicle's DOFs.
    map: &'a [f64],
    /// The vehicle's first equation in the coupled system.
    offset: usize,
    road: f64,
    road_slope: f64,
    stiffness: f64,
    damping: f64,
    static_load: f64,
    /// dx/dt of the tyre (m/s, signed).
    speed: f64,
    on_deck: bool,
    /// On the deck with convective terms on.
    has_slope: bool,
    /// On the road (always with the linear contact); a tyre off the road exerts no force.
    touching: bool,
    /// The tyre can leave the road (unilateral contact and a tyre spring).
    can_lift: bool,
}

impl Contact<'_> {
    /// bᵀ x.
    fn b_dot(&self, x: &[f64]) -> f64 {
        let modal = if self.on_deck { dot(&self.phi, &x[..self.phi.len()]) } else { 0.0 };
        modal + self.vehicle_dot(x)
    }

    /// The vehicle part of bᵀ x: −gᵀ x_v.
    fn vehicle_dot(&self, x: &[f64]) -> f64 {
        -dot(self.map, &x[self.offset..self.offset + self.map.len()])
    }

    /// dᵀ x with d = [∂φ/∂x; 0] (zero without convective terms or off the deck).
    fn slope_dot(&self, x: &[f64]) -> f64 {
        if self.has_slope { dot(&self.slope, &x[..self.slope.len()]) } else { 0.0 }
    }

    /// y ← y + s b.
    fn add_b(&self, y: &mut [f64], s: f64) {
        if self.on_deck {
            for (value, phi) in y.iter_mut().zip(&self.phi) {
                *value += s * phi;
            }
        }
        self.add_vehicle(y, s);
    }

    /// y ← y + s b over the vehicle's DOFs only.
    fn add_vehicle(&self, y: &mut [f64], s: f64) {
        for (value, g) in y[self.offset..self.offset + self.map.len()].iter_mut().zip(self.map) {
            *value -= s * g;
        }
    }

    /// b at full length (for the dense reference solve only).
    fn full_b(&self, size: usize) -> Vec<f64> {
        let mut b = vec![0.0; size];
        self.add_b(&mut b, 1.0);
        b
    }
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
    unilateral: bool,
}

impl<'a> System<'a> {
    /// Buffers for every tyre's contact (filled by [`System::fill_contacts`]).
    fn new_contacts(&self) -> Vec<Contact<'a>> {
        let m = self.layout.modes;
        let mut contacts = Vec::new();
        for (v, traveller) in self.traffic.iter().enumerate() {
            for tyre in &traveller.vehicle.tyres {
                contacts.push(Contact {
                    phi: vec![0.0; m],
                    slope: vec![0.0; m],
                    map: tyre.displacement_map.as_slice(),
                    offset: self.layout.offsets[v],
                    road: 0.0,
                    road_slope: 0.0,
                    stiffness: tyre.stiffness,
                    damping: tyre.damping,
                    static_load: tyre.static_load,
                    speed: 0.0,
                    on_deck: false,
                    has_slope: false,
                    touching: true,
                    can_lift: self.unilateral && tyre.stiffness > 0.0,
                });
            }
        }
        contacts
    }

    /// The contacts at `time`, written into buffers from [`System::new_contacts`].
    fn fill_contacts(&self, time: f64, contacts: &mut [Contact<'a>]) -> Result<(), TransitError> {
        let mut index = 0;
        for (v, traveller) in self.traffic.iter().enumerate() {
            let velocity = traveller.velocity(time);
            for (t, tyre) in traveller.vehicle.tyres.iter().enumerate() {
                let (x, y) = traveller.tyre_position(tyre, time);
                let contact = &mut contacts[index];
                index += 1;
                contact.on_deck = self.deck.modal_vectors(x, y, &mut contact.phi, &mut contact.slope);
                contact.has_slope = contact.on_deck && self.convective;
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
                contact.road = road;
                contact.road_slope = road_slope;
                contact.speed = velocity;
            }
        }
        Ok(())
    }

    /// F(t) = −Σ [φ; 0] W − Σ b (k r + c v r_x), written into `force`; a tyre off the road
    /// adds −g W to its vehicle instead (its static load is no longer carried).
    fn load(&self, contacts: &[Contact<'_>], force: &mut [f64]) {
        let m = self.layout.modes;
        force.fill(0.0);
        for contact in contacts {
            if !contact.touching {
                contact.add_vehicle(force, contact.static_load);
                continue;
            }
            if contact.on_deck {
                for i in 0..m {
                    force[i] -= contact.phi[i] * contact.static_load;
                }
            }
            let scale = contact.stiffness * contact.road + contact.damping * contact.speed * contact.road_slope;
            contact.add_b(force, -scale);
        }
    }

    /// y ← M x (block diagonal).
    fn mass_times(&self, x: &[f64], y: &mut [f64]) {
        self.block_times(x, |_| 1.0, |vehicle| &vehicle.mass, y);
    }

    /// y ← C₀ x + Σ c b (bᵀ x).
    fn damping_times(&self, x: &[f64], contacts: &[Contact<'_>], y: &mut [f64]) {
        self.block_times(x, |i| self.two_h_omega[i], |vehicle| &vehicle.damping, y);
        for contact in contacts {
            if contact.damping != 0.0 && contact.touching {
                contact.add_b(y, contact.damping * contact.b_dot(x));
            }
        }
    }

    /// y ← K₀ x + Σ k b (bᵀ x) + Σ c v b (dᵀ x).
    fn stiffness_times(&self, x: &[f64], contacts: &[Contact<'_>], y: &mut [f64]) {
        self.block_times(x, |i| self.omega[i] * self.omega[i], |vehicle| &vehicle.stiffness, y);
        for contact in contacts.iter().filter(|c| c.touching) {
            let scale = contact.stiffness * contact.b_dot(x) + contact.damping * contact.speed * contact.slope_dot(x);
            if scale != 0.0 {
                contact.add_b(y, scale);
            }
        }
    }

    fn block_times(
        &self,
        x: &[f64],
        modal: impl Fn(usize) -> f64,
        block: impl Fn(&TransitVehicle) -> &DMatrix<f64>,
        y: &mut [f64],
    ) {
        let m = self.layout.modes;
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
    }

    /// P_j = W_j + k (bᵀ x + r) + c (bᵀ v + v r_x + v dᵀ x) (0 off the road), into `loads`.
    fn wheel_loads(&self, contacts: &[Contact<'_>], x: &[f64], velocity: &[f64], loads: &mut [f64]) {
        for (load, c) in loads.iter_mut().zip(contacts) {
            *load = if c.touching { c.linear_force(x, velocity).1 } else { 0.0 };
        }
    }

    /// Unilateral contact: which tyres are on the road at the end of a step solved to `x`,
    /// `velocity` with the set in `contacts` (written into `wanted`); true if it changed.
    fn contact_set(&self, contacts: &[Contact<'_>], x: &[f64], velocity: &[f64], wanted: &mut [bool]) -> bool {
        let mut changed = false;
        for (want, c) in wanted.iter_mut().zip(contacts) {
            *want = if c.can_lift {
                let (spring, force) = c.linear_force(x, velocity);
                if c.touching { force >= 0.0 } else { spring > 0.0 && force > 0.0 }
            } else {
                true
            };
            changed |= *want != c.touching;
        }
        changed
    }
}

impl Contact<'_> {
    /// (W + k δ, W + k δ + c δ') of the tyre in contact at state `x`, `velocity`.
    fn linear_force(&self, x: &[f64], velocity: &[f64]) -> (f64, f64) {
        let delta = self.b_dot(x) + self.road;
        let rate = self.b_dot(velocity) + self.speed * self.road_slope + self.speed * self.slope_dot(x);
        (self.static_load + self.stiffness * delta, self.static_load + self.stiffness * delta + self.damping * rate)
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
        self.apply_vehicles(layout, x);
    }

    /// Applies only the vehicle blocks (the modal part of `x` is left as it is), in place.
    fn apply_vehicles(&self, layout: &Layout, x: &mut [f64]) {
        for (block, offset) in self.vehicles.iter().zip(&layout.offsets) {
            if let Some(cholesky) = block {
                let n = cholesky.l_dirty().nrows();
                let mut part = nalgebra::DVectorViewMut::from_slice(&mut x[*offset..offset + n], n);
                cholesky.solve_mut(&mut part);
            }
        }
    }

    /// A_v⁻¹ g for one vehicle block (empty for a vehicle without DOFs).
    fn vehicle_solve(&self, vehicle: usize, g: &[f64]) -> Vec<f64> {
        match &self.vehicles[vehicle] {
            Some(cholesky) => {
                let mut part = DVector::from_column_slice(g);
                cholesky.solve_mut(&mut part);
                part.as_slice().to_vec()
            }
            None => Vec::new(),
        }
    }
}

/// Vectors of one step, made once per transit.
struct StepBuffers {
    history_mass: Vec<f64>,
    history_damping: Vec<f64>,
    mass_part: Vec<f64>,
    damping_part: Vec<f64>,
    damping_now: Vec<f64>,
    stiffness_now: Vec<f64>,
    rhs: Vec<f64>,
    next_acceleration: Vec<f64>,
}

impl StepBuffers {
    fn new(size: usize) -> StepBuffers {
        let zeros = || vec![0.0; size];
        StepBuffers {
            history_mass: zeros(),
            history_damping: zeros(),
            mass_part: zeros(),
            damping_part: zeros(),
            damping_now: zeros(),
            stiffness_now: zeros(),
            rhs: zeros(),
            next_acceleration: zeros(),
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
    simulate_with_progress(deck, modal, road, traffic, options, &mut |_| std::ops::ControlFlow::Continue(()))
}

/// [`simulate`], calling `progress(step)` after every step (for progress bars); `progress`
/// returning `Break` stops the transit with [`TransitError::Cancelled`].
pub fn simulate_with_progress(
    deck: &dyn Deck,
    modal: &ModalProperties,
    road: Option<&Surface>,
    traffic: &[Traveller],
    options: &TransitOptions,
    progress: &mut dyn FnMut(usize) -> std::ops::ControlFlow<()>,
) -> Result<TransitResult, TransitError> {
    simulate_recorded(deck, modal, road, traffic, options, Recorder::Everything, progress)
}

/// [`simulate_with_progress`] keeping what `recorder` says of the modal response.
pub fn simulate_recorded(
    deck: &dyn Deck,
    modal: &ModalProperties,
    road: Option<&Surface>,
    traffic: &[Traveller],
    options: &TransitOptions,
    mut recorder: Recorder<'_>,
    progress: &mut dyn FnMut(usize) -> std::ops::ControlFlow<()>,
) -> Result<TransitResult, TransitError> {
    let dt = options.time_step;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(TransitError::InvalidParameter { name: "time_step", value: dt });
    }
    let SchemeParameters { beta, gamma, alpha_m, alpha_f } = options.scheme.parameters()?;
    if let StepSolver::Iterative { tolerance, max_iterations } = options.solver {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(TransitError::InvalidParameter { name: "tolerance", value: tolerance });
        }
        if max_iterations == 0 {
            return Err(TransitError::InvalidParameter { name: "max_iterations", value: 0.0 });
        }
    }
    let m = modal.circular_frequencies.len();
    if deck.mode_count() != m || modal.damping_ratios.len() != m {
        return Err(TransitError::InvalidParameter { name: "modes", value: deck.mode_count() as f64 });
    }
    if let Recorder::Projections(projections) = &recorder
        && let Some(bad) = projections.iter().find(|p| p.participation.len() != m)
    {
        return Err(TransitError::InvalidParameter {
            name: "projection participation",
            value: bad.participation.len() as f64,
        });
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
        if !traveller.start_position.is_finite() || !traveller.lateral_offset.is_finite() {
            return Err(TransitError::InvalidParameter { name: "start_position", value: traveller.start_position });
        }
        if let Some((lower, upper)) = deck.extent_y() {
            for (tyre_index, tyre) in vehicle.tyres.iter().enumerate() {
                let y = traveller.tyre_position(tyre, 0.0).1;
                if !(y >= lower && y <= upper) {
                    return Err(TransitError::OffDeck { vehicle: index, tyre: tyre_index, y, lower, upper });
                }
            }
        }
        offsets.push(size);
        size += n;
    }
    let layout = Layout { modes: m, offsets, size };
    let omega = modal.circular_frequencies.clone();
    let two_h_omega: Vec<f64> = omega.iter().zip(&modal.damping_ratios).map(|(w, h)| 2.0 * h * w).collect();
    let unilateral = options.tyre_contact == ContactModel::Unilateral;
    let system = System { deck, road, traffic, layout, omega, two_h_omega, convective: options.convective, unilateral };
    let layout = &system.layout;

    // Newmark constants, and the weights of the generalised-α form (see `SchemeParameters`).
    let a0 = 1.0 / (beta * dt * dt);
    let a1 = gamma / (beta * dt);
    let a2 = 1.0 / (beta * dt);
    let a3 = 1.0 / (2.0 * beta) - 1.0;
    let a4 = gamma / beta - 1.0;
    let a5 = dt / 2.0 * (gamma / beta - 2.0);
    let weights = Weights { mass: (1.0 - alpha_m) * a0, damping: (1.0 - alpha_f) * a1, stiffness: 1.0 - alpha_f };

    let factor_blocks = |scale_mass: f64,
                         scale_damping: f64,
                         scale_stiffness: f64,
                         with_tyres: bool|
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
            let mut matrix = &v.mass * scale_mass + &v.damping * scale_damping + &v.stiffness * scale_stiffness;
            if with_tyres {
                for tyre in &v.tyres {
                    let s = scale_stiffness * tyre.stiffness + scale_damping * tyre.damping;
                    matrix += &tyre.displacement_map * tyre.displacement_map.transpose() * s;
                }
            }
            vehicles.push(Some(matrix.cholesky().ok_or(TransitError::SingularVehicle { vehicle: index })?));
        }
        Ok(BlockInverse { modal: modal_inverse, vehicles })
    };
    let effective = factor_blocks(weights.mass, weights.damping, weights.stiffness, false)?;
    let mass_inverse = factor_blocks(1.0, 0.0, 0.0, false)?;
    let splitting = match options.solver {
        StepSolver::Iterative { .. } => Some(factor_blocks(weights.mass, weights.damping, weights.stiffness, true)?),
        _ => None,
    };

    // Initial state: bridge at rest; vehicles in static equilibrium on the road at t = 0:
    // (K_v + Σ k g gᵀ) q = Σ g k r.
    let mut x = vec![0.0; size];
    let mut contacts = system.new_contacts();
    let mut next_contacts = system.new_contacts();
    system.fill_contacts(0.0, &mut contacts)?;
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
    let mut load = vec![0.0; size];
    let mut next_load = vec![0.0; size];
    system.load(&contacts, &mut load);
    let mut buffers = StepBuffers::new(size);
    let mut acceleration = {
        let kx = &mut buffers.stiffness_now;
        system.stiffness_times(&x, &contacts, kx);
        let mut residual: Vec<f64> = load.iter().zip(kx.iter()).map(|(f, k)| f - k).collect();
        mass_inverse.apply(layout, &mut residual);
        residual
    };
    let mut next = vec![0.0; size];
    let mut woodbury = WoodburyWorkspace::new(&system, &effective);

    let (modal_capacity, projection_count) = match &recorder {
        Recorder::Everything => ((options.steps + 1) * m, 0),
        Recorder::Projections(projections) => (0, projections.len()),
        Recorder::Steps(_) => (0, 0),
    };
    let mut result = TransitResult {
        times: Vec::with_capacity(options.steps + 1),
        modes: m,
        modal_displacements: Vec::with_capacity(modal_capacity),
        modal_velocities: Vec::with_capacity(modal_capacity),
        modal_accelerations: Vec::with_capacity(modal_capacity),
        vehicle_displacements: vec![Vec::new(); traffic.len()],
        vehicle_velocities: vec![Vec::new(); traffic.len()],
        vehicle_accelerations: vec![Vec::new(); traffic.len()],
        wheel_loads: vec![Vec::new(); traffic.len()],
        lift_off_steps: traffic.iter().map(|t| vec![0; t.vehicle.tyres.len()]).collect(),
        airborne_steps: traffic.iter().map(|t| vec![0; t.vehicle.tyres.len()]).collect(),
        airborne_time: Vec::new(),
        lift_off_events: traffic.iter().map(|t| vec![0; t.vehicle.tyres.len()]).collect(),
        unsettled_contact_steps: 0,
        first_unsettled_contact_time: None,
        max_contact_passes: 1,
        max_iterations: 1,
        projections: (0..projection_count).map(|_| Vec::with_capacity(options.steps + 1)).collect(),
    };
    let mut record = |result: &mut TransitResult, time: f64, x: &[f64], v: &[f64], a: &[f64], loads: &[f64]| {
        let step = result.times.len();
        result.times.push(time);
        match &mut recorder {
            Recorder::Everything => {
                result.modal_displacements.extend_from_slice(&x[..m]);
                result.modal_velocities.extend_from_slice(&v[..m]);
                result.modal_accelerations.extend_from_slice(&a[..m]);
            }
            Recorder::Projections(projections) => {
                for (history, projection) in result.projections.iter_mut().zip(projections.iter()) {
                    let source = match projection.quantity {
                        ModalQuantity::Displacement => x,
                        ModalQuantity::Velocity => v,
                        ModalQuantity::Acceleration => a,
                    };
                    history.push(dot(&projection.participation, &source[..m]));
                }
            }
            Recorder::Steps(callback) => callback(&RecordedStep {
                step,
                time,
                modal_displacements: &x[..m],
                modal_velocities: &v[..m],
                modal_accelerations: &a[..m],
                wheel_loads: loads,
            }),
        }
        let mut tyre = 0;
        for (index, traveller) in traffic.iter().enumerate() {
            let (offset, n) = (layout.offsets[index], traveller.vehicle.dof_count());
            result.vehicle_displacements[index].extend_from_slice(&x[offset..offset + n]);
            result.vehicle_velocities[index].extend_from_slice(&v[offset..offset + n]);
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
    let mut loads = vec![0.0; contacts.len()];
    system.wheel_loads(&contacts, &x, &velocity, &mut loads);
    record(&mut result, 0.0, &x, &velocity, &acceleration, &loads);

    let mut next_velocity = vec![0.0; size];
    let mut wanted = vec![true; contacts.len()];
    for step in 1..=options.steps {
        let time = step as f64 * dt;
        system.fill_contacts(time, &mut next_contacts)?;
        // The step starts from the tyres on the road at its beginning.
        for (next_contact, contact) in next_contacts.iter_mut().zip(&contacts) {
            next_contact.touching = contact.touching;
        }
        // Right-hand side of the generalised-α step (α_m = α_f = 0: Newmark):
        // (1−α_f) F_{n+1} + α_f (F_n − C_n v_n − K_n x_n) − α_m M a_n
        //   + (1−α_m) M (a0 x_n + a2 v_n + a3 a_n) + (1−α_f) C_{n+1} (a1 x_n + a4 v_n + a5 a_n).
        let StepBuffers {
            history_mass,
            history_damping,
            mass_part,
            damping_part,
            damping_now,
            stiffness_now,
            rhs,
            next_acceleration,
        } = &mut buffers;
        for i in 0..size {
            history_mass[i] =
                (1.0 - alpha_m) * (a0 * x[i] + a2 * velocity[i] + a3 * acceleration[i]) - alpha_m * acceleration[i];
            history_damping[i] = (1.0 - alpha_f) * (a1 * x[i] + a4 * velocity[i] + a5 * acceleration[i]);
        }
        system.mass_times(history_mass, mass_part);
        if alpha_f != 0.0 {
            system.damping_times(&velocity, &contacts, damping_now);
            system.stiffness_times(&x, &contacts, stiffness_now);
        }
        // One solve with the linear contact; with the unilateral contact, re-solves while the
        // set of tyres on the road changes (the parts that depend on it are recomputed).
        let mut passes = 0;
        loop {
            passes += 1;
            system.load(&next_contacts, next_load.as_mut_slice());
            system.damping_times(history_damping, &next_contacts, damping_part);
            for i in 0..size {
                rhs[i] = (1.0 - alpha_f) * next_load[i] + mass_part[i] + damping_part[i];
            }
            if alpha_f != 0.0 {
                for i in 0..size {
                    rhs[i] += alpha_f * (load[i] - damping_now[i] - stiffness_now[i]);
                }
            }

            let iterations = match options.solver {
                StepSolver::Woodbury => {
                    next.copy_from_slice(rhs);
                    woodbury.solve(&system, &effective, &weights, &next_contacts, &mut next, time)?;
                    1
                }
                StepSolver::Dense => {
                    next = dense_solve(&system, &weights, &next_contacts, rhs, time)?;
                    1
                }
                StepSolver::Iterative { tolerance, max_iterations } => {
                    let splitting = splitting.as_ref().ok_or(TransitError::SingularStep { time })?;
                    let settings = IterationSettings { tolerance, max_iterations, time };
                    let (solution, iterations) =
                        iterative_solve(&system, splitting, &weights, &next_contacts, rhs, &x, settings)?;
                    next = solution;
                    iterations
                }
            };
            result.max_iterations = result.max_iterations.max(iterations);
            for i in 0..size {
                next_acceleration[i] = a0 * (next[i] - x[i]) - a2 * velocity[i] - a3 * acceleration[i];
                next_velocity[i] = velocity[i] + dt * ((1.0 - gamma) * acceleration[i] + gamma * next_acceleration[i]);
            }
            if !unilateral || !system.contact_set(&next_contacts, &next, &next_velocity, &mut wanted) {
                break;
            }
            if passes == MAX_CONTACT_PASSES {
                result.unsettled_contact_steps += 1;
                result.first_unsettled_contact_time.get_or_insert(time);
                break;
            }
            for (contact, want) in next_contacts.iter_mut().zip(&wanted) {
                contact.touching = *want;
            }
        }
        result.max_contact_passes = result.max_contact_passes.max(passes);
        std::mem::swap(&mut x, &mut next);
        std::mem::swap(&mut velocity, &mut next_velocity);
        std::mem::swap(&mut acceleration, next_acceleration);
        std::mem::swap(&mut contacts, &mut next_contacts);
        std::mem::swap(&mut load, &mut next_load);
        if unilateral {
            let mut tyre = 0;
            for (index, traveller) in traffic.iter().enumerate() {
                for t in 0..traveller.vehicle.tyres.len() {
                    if !contacts[tyre].touching {
                        result.airborne_steps[index][t] += 1;
                        if next_contacts[tyre].touching {
                            result.lift_off_events[index][t] += 1;
                        }
                    }
                    tyre += 1;
                }
            }
        }
        system.wheel_loads(&contacts, &x, &velocity, &mut loads);
        record(&mut result, time, &x, &velocity, &acceleration, &loads);
        if progress(step).is_break() {
            return Err(TransitError::Cancelled { step });
        }
    }
    result.airborne_time =
        result.airborne_steps.iter().map(|tyres| tyres.iter().map(|steps| *steps as f64 * dt).collect()).collect();
    Ok(result)
}

/// The weights of M, C and K in the effective matrix of a step.
struct Weights {
    mass: f64,
    damping: f64,
    stiffness: f64,
}

impl Weights {
    /// y_j · v for the tyre's column y_j = (w_k k_j + w_c c_j) b_j + w_k c_j v_j d_j.
    fn tyre_row_dot(&self, contact: &Contact<'_>, vector: &[f64]) -> f64 {
        let s = self.stiffness * contact.stiffness + self.damping * contact.damping;
        s * contact.b_dot(vector) + self.stiffness * contact.damping * contact.speed * contact.slope_dot(vector)
    }
}

/// A tyre with a spring or a dashpot on the road (a rank of the step's update).
fn is_active(contact: &Contact<'_>) -> bool {
    (contact.stiffness != 0.0 || contact.damping != 0.0) && contact.touching
}

/// The Woodbury solve of A x = rhs with A = A₀ + Σ_j b_j y_jᵀ (one rank per tyre), in buffers
/// made once per transit. With z_j = A₀⁻¹ b_j = [D φ_j; −A_v⁻¹ g_j] (D the modal diagonal of
/// A₀⁻¹), only the r × m modal parts D φ_j change from step to step: the vehicle parts
/// A_v⁻¹ g_j are constant and formed once, and the capacitance I + Yᵀ Z costs r² m for its
/// modal part (φ_i · D φ_j, ∂φ_i/∂x · D φ_j) plus the constant vehicle terms g_iᵀ A_v⁻¹ g_j of
/// tyres on one vehicle.
struct WoodburyWorkspace {
    /// Per tyre: A_v⁻¹ g (its vehicle's DOFs).
    vehicle_columns: Vec<Vec<f64>>,
    /// Per pair of tyres on one vehicle (row-major over all tyres): g_iᵀ A_v⁻¹ g_j; 0 otherwise.
    vehicle_coupling: Vec<f64>,
    /// Indices of the active tyres of this step.
    active: Vec<usize>,
    /// D φ_j per active tyre (active × modes, row-major).
    modal_columns: Vec<f64>,
    /// The capacitance (active², row-major) and the projected right-hand side.
    capacitance: Vec<f64>,
    projected: Vec<f64>,
}

impl WoodburyWorkspace {
    fn new(system: &System<'_>, effective: &BlockInverse) -> WoodburyWorkspace {
        let mut maps: Vec<(usize, &[f64])> = Vec::new();
        for (v, traveller) in system.traffic.iter().enumerate() {
            for tyre in &traveller.vehicle.tyres {
                maps.push((v, tyre.displacement_map.as_slice()));
            }
        }
        let vehicle_columns: Vec<Vec<f64>> = maps.iter().map(|(v, g)| effective.vehicle_solve(*v, g)).collect();
        let tyres = maps.len();
        let mut vehicle_coupling = vec![0.0; tyres * tyres];
        for i in 0..tyres {
            for j in 0..tyres {
                if maps[i].0 == maps[j].0 {
                    vehicle_coupling[i * tyres + j] = dot(maps[i].1, &vehicle_columns[j]);
                }
            }
        }
        let m = system.layout.modes;
        WoodburyWorkspace {
            vehicle_columns,
            vehicle_coupling,
            active: Vec::with_capacity(tyres),
            modal_columns: vec![0.0; tyres * m],
            capacitance: vec![0.0; tyres * tyres],
            projected: vec![0.0; tyres],
        }
    }

    /// Overwrites `x` (the right-hand side on entry) with the solution.
    fn solve(
        &mut self,
        system: &System<'_>,
        effective: &BlockInverse,
        weights: &Weights,
        contacts: &[Contact<'_>],
        x: &mut [f64],
        time: f64,
    ) -> Result<(), TransitError> {
        let layout = &system.layout;
        let m = layout.modes;
        let tyres = contacts.len();
        effective.apply(layout, x);
        self.active.clear();
        self.active.extend((0..tyres).filter(|j| is_active(&contacts[*j])));
        let r = self.active.len();
        if r == 0 {
            return Ok(());
        }
        for (row, &j) in self.active.iter().enumerate() {
            let column = &mut self.modal_columns[row * m..(row + 1) * m];
            if contacts[j].on_deck {
                for ((value, phi), inverse) in column.iter_mut().zip(&contacts[j].phi).zip(&effective.modal) {
                    *value = phi * inverse;
                }
            } else {
                column.fill(0.0);
            }
        }
        for (row, &i) in self.active.iter().enumerate() {
            let contact = &contacts[i];
            let s = weights.stiffness * contact.stiffness + weights.damping * contact.damping;
            let convective = weights.stiffness * contact.damping * contact.speed;
            for (column, &j) in self.active.iter().enumerate() {
                let z_modal = &self.modal_columns[column * m..(column + 1) * m];
                let mut b_dot_z = self.vehicle_coupling[i * tyres + j];
                if contact.on_deck && contacts[j].on_deck {
                    b_dot_z += dot(&contact.phi, z_modal);
                }
                let mut value = s * b_dot_z;
                if contact.has_slope && contacts[j].on_deck {
                    value += convective * dot(&contact.slope, z_modal);
                }
                self.capacitance[row * r + column] = value + if row == column { 1.0 } else { 0.0 };
            }
            self.projected[row] = weights.tyre_row_dot(contact, x);
        }
        if !solve_small(&mut self.capacitance[..r * r], &mut self.projected[..r], r) {
            return Err(TransitError::SingularStep { time });
        }
        for (column, &j) in self.active.iter().enumerate() {
            let weight = self.projected[column];
            if contacts[j].on_deck {
                for (value, z) in x[..m].iter_mut().zip(&self.modal_columns[column * m..(column + 1) * m]) {
                    *value -= weight * z;
                }
            }
            // The vehicle part of z_j is −A_v⁻¹ g_j.
            let offset = contacts[j].offset;
            for (value, z) in x[offset..offset + self.vehicle_columns[j].len()].iter_mut().zip(&self.vehicle_columns[j])
            {
                *value += weight * z;
            }
        }
        Ok(())
    }
}

/// Solves the r × r system `matrix` (row-major) in place by Gaussian elimination with partial
/// pivoting, overwriting `rhs` with the solution; `false` if a pivot is zero.
fn solve_small(matrix: &mut [f64], rhs: &mut [f64], r: usize) -> bool {
    for k in 0..r {
        let pivot_row = (k..r).max_by(|a, b| matrix[a * r + k].abs().total_cmp(&matrix[b * r + k].abs())).unwrap_or(k);
        if matrix[pivot_row * r + k] == 0.0 || !matrix[pivot_row * r + k].is_finite() {
            return false;
        }
        if pivot_row != k {
            for c in 0..r {
                matrix.swap(k * r + c, pivot_row * r + c);
            }
            rhs.swap(k, pivot_row);
        }
        let pivot = matrix[k * r + k];
        for row in k + 1..r {
            let factor = matrix[row * r + k] / pivot;
            if factor != 0.0 {
                for c in k..r {
                    matrix[row * r + c] -= factor * matrix[k * r + c];
                }
                rhs[row] -= factor * rhs[k];
            }
        }
    }
    for k in (0..r).rev() {
        let mut value = rhs[k];
        for c in k + 1..r {
            value -= matrix[k * r + c] * rhs[c];
        }
        rhs[k] = value / matrix[k * r + k];
    }
    true
}

/// A x = rhs with A formed densely and factored by LU (the reference and benchmark baseline).
fn dense_solve(
    system: &System<'_>,
    weights: &Weights,
    contacts: &[Contact<'_>],
    rhs: &[f64],
    time: f64,
) -> Result<Vec<f64>, TransitError> {
    let layout = &system.layout;
    let (m, size) = (layout.modes, layout.size);
    let mut matrix = DMatrix::<f64>::zeros(size, size);
    for i in 0..m {
        matrix[(i, i)] =
            weights.mass + weights.damping * system.two_h_omega[i] + weights.stiffness * system.omega[i].powi(2);
    }
    for (traveller, offset) in system.traffic.iter().zip(&layout.offsets) {
        let v = &traveller.vehicle;
        let block = &v.mass * weights.mass + &v.damping * weights.damping + &v.stiffness * weights.stiffness;
        matrix.view_mut((*offset, *offset), block.shape()).copy_from(&block);
    }
    for contact in contacts.iter().filter(|c| is_active(c)) {
        let s = weights.stiffness * contact.stiffness + weights.damping * contact.damping;
        let b = contact.full_b(size);
        for (i, bi) in b.iter().enumerate() {
            if *bi == 0.0 {
                continue;
            }
            for (j, bj) in b.iter().enumerate() {
                matrix[(i, j)] += s * bi * bj;
            }
            if contact.has_slope {
                let scale = weights.stiffness * contact.damping * contact.speed * bi;
                for (j, dj) in contact.slope.iter().enumerate() {
                    matrix[(i, j)] += scale * dj;
                }
            }
        }
    }
    let solution = matrix.lu().solve(&DVector::from_column_slice(rhs)).ok_or(TransitError::SingularStep { time })?;
    Ok(solution.as_slice().to_vec())
}

struct IterationSettings {
    tolerance: f64,
    max_iterations: usize,
    time: f64,
}

/// N v = (A − P) v, with P the block diagonal of A (bridge modes; each vehicle with all its
/// tyre springs and dashpots, also of tyres off the road, which A lacks): the bridge-tyre
/// coupling the iterative scheme lags.
fn coupling_times(system: &System<'_>, weights: &Weights, contacts: &[Contact<'_>], vector: &[f64]) -> Vec<f64> {
    let mut y = vec![0.0; system.layout.size];
    for contact in contacts.iter().filter(|c| c.stiffness != 0.0 || c.damping != 0.0) {
        let s = weights.stiffness * contact.stiffness + weights.damping * contact.damping;
        let vehicle_part = s * contact.vehicle_dot(vector);
        if contact.touching {
            let full = weights.tyre_row_dot(contact, vector);
            contact.add_b(&mut y, full);
        }
        contact.add_vehicle(&mut y, -vehicle_part);
    }
    y
}

/// The source's iterative scheme: block Gauss-Seidel on the step's system, vehicles first.
fn iterative_solve(
    system: &System<'_>,
    splitting: &BlockInverse,
    weights: &Weights,
    contacts: &[Contact],
    rhs: &[f64],
    start: &[f64],
    settings: IterationSettings,
) -> Result<(Vec<f64>, usize), TransitError> {
    let layout = &system.layout;
    let m = layout.modes;
    let mut current = start.to_vec();
    let mut change = f64::INFINITY;
    for iteration in 1..=settings.max_iterations {
        // Vehicles on the bridge displacements of the last iterate.
        let coupling = coupling_times(system, weights, contacts, &current);
        let mut next: Vec<f64> = rhs.iter().zip(&coupling).map(|(r, c)| r - c).collect();
        splitting.apply_vehicles(layout, &mut next);
        // The bridge under the loads of the updated vehicles.
        let mut mixed = current[..m].to_vec();
        mixed.extend_from_slice(&next[m..]);
        let coupling = coupling_times(system, weights, contacts, &mixed);
        for i in 0..m {
            next[i] = (rhs[i] - coupling[i]) * splitting.modal[i];
        }
        let largest = next.iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
        let difference = next.iter().zip(&current).fold(0.0_f64, |acc, (a, b)| acc.max((a - b).abs()));
        change = if largest > 0.0 { difference / largest } else { difference };
        current = next;
        if change <= settings.tolerance {
            return Ok((current, iteration));
        }
    }
    Err(TransitError::NotConverged { time: settings.time, iterations: settings.max_iterations, change })
}
