//! Static counterparts of deck outputs by reciprocity (Maxwell-Betti): one static solve per
//! output gives its influence field, read at every tyre position by the same interpolation as
//! the contact. Static values are exact, not truncated to the retained modes.

use faer::Mat;

use super::deck::BeamDeck;
use super::traffic::Traveller;
use crate::fem::AssembledSystem;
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
    pub fn unit_load_response(&self, deck: &BeamDeck, x: f64, y: f64) -> f64 {
        deck.distribution(x, y).map_or(0.0, |terms| -terms.iter().map(|(eq, c)| c * self.field[*eq]).sum::<f64>())
    }

    /// The static output history (m) under the static wheel loads of `traffic` at `times` (s).
    pub fn static_history(&self, deck: &BeamDeck, traffic: &[Traveller], times: &[f64]) -> Vec<f64> {
        times
            .iter()
            .map(|time| {
                traffic
                    .iter()
                    .map(|traveller| {
                        traveller
                            .vehicle
                            .tyres
                            .iter()
                            .map(|tyre| {
                                let (x, y) = traveller.tyre_position(tyre, *time);
                                tyre.static_load * self.unit_load_response(deck, x, y)
                            })
                            .sum::<f64>()
                    })
                    .sum()
            })
            .collect()
    }
}

/// The Cholesky factor of the model's stiffness, for influence fields.
pub fn stiffness_factor(system: &AssembledSystem) -> Result<SparseFactor, LinalgError> {
    SparseFactor::cholesky(system.stiffness.as_ref())
}
