//! Static counterparts of deck outputs by reciprocity (Maxwell-Betti): one static solve per
//! output gives its influence field, read at every tyre position by the same interpolation as
//! the contact. Static values are exact, not truncated to the retained modes.

use faer::Mat;

use super::deck::Deck;
use super::traffic::Traveller;
use super::transit::{ModalProperties, TransitResult};
use crate::fem::{AssembledSystem, RestraintRow};
use crate::linalg::{LinalgError, SparseFactor};

/// The influence field u = K⁻¹ ψ_out of a deck output (m/N over the model's equations): a unit
/// downward force at a deck point (x, y) produces −ψ(x, y)ᵀ u at the output.
#[derive(Clone, Debug, PartialEq)]
pub struct InfluenceField {
    field: Vec<f64>,
}

impl InfluenceField {
    /// Solves K u = ψ_out with a factorisation of the stiffness.
    pub fn new(factor: &SparseFactor, output: &[(usize, f64)]) -> InfluenceField {
        let mut rhs = Mat::<f64>::zeros(factor.dimension(), 1);
        for (equation, coefficient) in output {
            rhs[(*equation, 0)] += coefficient;
        }
        factor.solve_in_place(rhs.as_mut());
        InfluenceField { field: (0..factor.dimension()).map(|i| rhs[(i, 0)]).collect() }
    }

    /// The output (m) under a unit downward force at (x, y); 0 off the deck.
    pub fn unit_load_response(&self, deck: &dyn Deck, x: f64, y: f64) -> f64 {
        deck.distribution(x, y).map_or(0.0, |terms| -terms.iter().map(|(eq, c)| c * self.field[*eq]).sum::<f64>())
    }

    /// The static output history (m) under the static wheel loads of `traffic` at `times` (s).
    pub fn static_history(&self, deck: &dyn Deck, traffic: &[Traveller], times: &[f64]) -> Vec<f64> {
        load_history(traffic, times, &|vehicle, tyre, _| traffic[vehicle].vehicle.tyres[tyre].static_load, &|x, y| {
            self.unit_load_response(deck, x, y)
        })
    }
}

/// Σ over tyres of load(vehicle, tyre, step) × unit(x, y) at the tyre's position, per time.
fn load_history(
    traffic: &[Traveller],
    times: &[f64],
    load: &dyn Fn(usize, usize, usize) -> f64,
    unit: &dyn Fn(f64, f64) -> f64,
) -> Vec<f64> {
    times.iter().enumerate().map(|(step, time)| load_value(traffic, *time, &|v, t| load(v, t, step), unit)).collect()
}

/// Σ over tyres of load(vehicle, tyre) × unit(x, y) at the tyre's position at `time`, in
/// vehicle and tyre order (one step of [`load_history`]).
fn load_value(
    traffic: &[Traveller],
    time: f64,
    load: &dyn Fn(usize, usize) -> f64,
    unit: &dyn Fn(f64, f64) -> f64,
) -> f64 {
    let mut total = 0.0;
    for (v, traveller) in traffic.iter().enumerate() {
        for (t, tyre) in traveller.vehicle.tyres.iter().enumerate() {
            let (x, y) = traveller.tyre_position(tyre, time);
            let response = unit(x, y);
            if response != 0.0 {
                total += load(v, t) * response;
            }
        }
    }
    total
}

/// A support reaction R (N or N m, the force of the support on the bridge along a global axis,
/// positive along the axis: an upward vertical reaction is positive) as a transit output.
///
/// Static and quasi-static parts by reciprocity: one static solve u = K⁻¹ k (k the
/// restrained DOF's row of K) gives R under a unit downward force at (x, y) as −ψᵀu plus the
/// share the support takes directly. The dynamic reaction by the mode-acceleration method
/// (exact static part, fast-converging modal inertia part):
/// R(t) = Σ_j P_j(t) h_R(x_j) − Σ_i r_i a''_i/ω_i² + Σ_i m_i a''_i,
/// with r_i = k·φ_i and m_i = m·φ_i (m the DOF's row of M). The modal damping is taken as
/// internal to the structure (within each mode proportional to stiffness, so the supports carry
/// its forces; no dashpots to ground): its terms cancel, and the reactions balance the wheel
/// loads and the bridge's inertia exactly, Σ R = Σ P_j + Σ (M D'')_z. The part due to the
/// bridge's inertia is R − Σ_j P_j h_R(x_j) (shared/spec/coupled-equations.md, "Reactions").
#[derive(Clone, Debug, PartialEq)]
pub struct ReactionOutput {
    influence: Vec<f64>,
    direct: Direct,
    modal_stiffness: Vec<f64>,
    modal_mass: Vec<f64>,
}

/// The part of a unit load that reaches the output without passing through the structure.
#[derive(Clone, Debug, PartialEq)]
enum Direct {
    None,
    /// Supports under deck nodes (node as the deck numbers it, component: 0 = uz, 2 = θx),
    /// their direct shares summed.
    Supports(Vec<(usize, usize)>),
    /// An end force of deck segment `segment`: the row of blockdiag(R) applied to the
    /// segment's own nodal load (the fixed-end share of a load on the segment).
    ElementEnd {
        segment: usize,
        rotation_row: [f64; 12],
    },
}

impl ReactionOutput {
    /// A section force of a beam deck as an output: the local end-force component of deck
    /// segment `segment` whose rows are `row` (`fem::beam_end_force_row`, with its
    /// `rotation_row`). Its influence line includes the fixed-end share of a load on the
    /// segment itself (the Hermite functions are the exact Euler-Bernoulli fixed-end shapes);
    /// dynamics by the same mode-acceleration method as reactions.
    pub fn section_force(
        row: &RestraintRow,
        factor: &SparseFactor,
        shapes: faer::MatRef<'_, f64>,
        segment: usize,
        rotation_row: [f64; 12],
    ) -> ReactionOutput {
        let mut output = ReactionOutput::new(row, factor, shapes, None);
        output.direct = Direct::ElementEnd { segment, rotation_row };
        output
    }

    /// From the restrained DOF's rows, the stiffness factor, the mass-normalised mode shapes
    /// (equations × modes) and, if the restrained DOF belongs to a deck axis node, that node's
    /// index and component (0 = uz, 2 = θx) for the load it takes directly.
    pub fn new(
        row: &RestraintRow,
        factor: &SparseFactor,
        shapes: faer::MatRef<'_, f64>,
        direct: Option<(usize, usize)>,
    ) -> ReactionOutput {
        let influence = InfluenceField::new(factor, &row.stiffness).field;
        let project = |terms: &[(usize, f64)], mode: usize| -> f64 {
            terms.iter().map(|(equation, value)| value * shapes[(*equation, mode)]).sum()
        };
        ReactionOutput {
            influence,
            direct: direct.map_or(Direct::None, |support| Direct::Supports(vec![support])),
            modal_stiffness: (0..shapes.ncols()).map(|mode| project(&row.stiffness, mode)).collect(),
            modal_mass: (0..shapes.ncols()).map(|mode| project(&row.mass, mode)).collect(),
        }
    }

    /// The same output for a reaction summed over several restrained DOFs (a support group),
    /// whose direct shares are those of the deck nodes `nodes` (node as the deck numbers it,
    /// component), replacing any direct share given to [`ReactionOutput::new`].
    pub fn with_direct_supports(mut self, nodes: Vec<(usize, usize)>) -> ReactionOutput {
        self.direct = if nodes.is_empty() { Direct::None } else { Direct::Supports(nodes) };
        self
    }

    /// R (N) under a unit downward force at (x, y).
    pub fn unit_load_response(&self, deck: &dyn Deck, x: f64, y: f64) -> f64 {
        let Some(terms) = deck.distribution(x, y) else {
            return 0.0;
        };
        let through_structure = -terms.iter().map(|(eq, c)| c * self.influence[*eq]).sum::<f64>();
        let direct = match &self.direct {
            Direct::None => 0.0,
            Direct::Supports(nodes) => {
                nodes.iter().map(|(node, component)| deck.direct_weight(x, y, *node, *component)).sum()
            }
            Direct::ElementEnd { segment, rotation_row } => match deck.element_weights(x, y) {
                // f = K t u + M t ü − R F_e with F_e = −ψ for a unit downward force.
                Some((on, weights)) if on == *segment => {
                    rotation_row.iter().zip(weights).map(|(r, w)| r * w).sum::<f64>()
                }
                _ => 0.0,
            },
        };
        through_structure + direct
    }

    /// R under the static wheel loads W_j, at `times`.
    pub fn static_history(&self, deck: &dyn Deck, traffic: &[Traveller], times: &[f64]) -> Vec<f64> {
        load_history(traffic, times, &|vehicle, tyre, _| traffic[vehicle].vehicle.tyres[tyre].static_load, &|x, y| {
            self.unit_load_response(deck, x, y)
        })
    }

    /// R under the transit's wheel loads P_j(t) applied statically.
    pub fn quasi_static_history(&self, deck: &dyn Deck, traffic: &[Traveller], result: &TransitResult) -> Vec<f64> {
        let load = |vehicle: usize, tyre: usize, step: usize| {
            let tyres = traffic[vehicle].vehicle.tyres.len();
            result.wheel_loads[vehicle][step * tyres + tyre]
        };
        load_history(traffic, &result.times, &load, &|x, y| self.unit_load_response(deck, x, y))
    }

    /// R at one time (s) under the wheel loads `wheel_loads` (N, every tyre of `traffic` in
    /// order) applied statically: one step of [`ReactionOutput::quasi_static_history`], the same
    /// sum in the same order.
    pub fn quasi_static_value(&self, deck: &dyn Deck, traffic: &[Traveller], time: f64, wheel_loads: &[f64]) -> f64 {
        let firsts: Vec<usize> = traffic
            .iter()
            .scan(0, |first, traveller| {
                let this = *first;
                *first += traveller.vehicle.tyres.len();
                Some(this)
            })
            .collect();
        load_value(traffic, time, &|vehicle, tyre| wheel_loads[firsts[vehicle] + tyre], &|x, y| {
            self.unit_load_response(deck, x, y)
        })
    }

    /// The dynamic reaction R(t) by the mode-acceleration method, given the quasi-static one.
    pub fn dynamic_history(&self, modal: &ModalProperties, result: &TransitResult, quasi_static: &[f64]) -> Vec<f64> {
        let m = result.modes;
        quasi_static
            .iter()
            .enumerate()
            .map(|(step, qs)| self.dynamic_value(modal, *qs, &result.modal_accelerations[step * m..(step + 1) * m]))
            .collect()
    }

    /// The dynamic reaction at one step by the mode-acceleration method, from its quasi-static
    /// value and the step's modal accelerations (one step of [`ReactionOutput::dynamic_history`]).
    pub fn dynamic_value(&self, modal: &ModalProperties, quasi_static: f64, modal_accelerations: &[f64]) -> f64 {
        // With the damping of mode i taken as internal (stiffness-proportional within the mode,
        // c·φ_i = (2 h_i/ω_i) k·φ_i), the damping terms of D and of the support's own damping
        // force cancel, leaving only the inertia correction.
        let mut value = quasi_static;
        for (i, acceleration) in modal_accelerations.iter().enumerate() {
            let omega = modal.circular_frequencies[i];
            value -= self.modal_stiffness[i] * acceleration / (omega * omega);
            value += self.modal_mass[i] * acceleration;
        }
        value
    }
}

/// The Cholesky factor of the model's stiffness, for influence fields.
pub fn stiffness_factor(system: &AssembledSystem) -> Result<SparseFactor, LinalgError> {
    SparseFactor::cholesky(system.stiffness.as_ref())
}
