//! The coupled vehicle-bridge transit: bridge in modal coordinates, all vehicle DOFs, tyre
//! contact through the deck's modal distribution vectors, one linear solve per time step.
//!
//! Equations (shared/spec/coupled-equations.md, z up, wheel loads positive in compression):
//! with x = [a; q₁; q₂; …], b_j = [φ_j; −g_j] and d_j = [∂φ_j/∂x; 0] for tyre j,
//!
//! M x'' + (C₀ + Σ c_j b_j b_jᵀ) x' + (K₀ + Σ k_j b_j b_jᵀ + Σ c_j v_j b_j d_jᵀ) x
//!     = −Σ [φ_j; 0] W_j − Σ b_j (k_j r_j + c_j v_j ∂r_j/∂x),
//!
//! M = blockdiag(I, M_v…), C₀ = blockdiag(diag(2 h ω), C_v…), K₀ = blockdiag(diag(ω²), K_v…),
//! r_j the road elevation under the tyre. The convective term c_j v_j b_j d_jᵀ (the bridge's
//! slope under a moving tyre) can be switched off to reproduce the source's equations; the
//! road's slope term v ∂r/∂x is the time derivative of the profile under the tyre and is always
//! kept. Wheel load: P_j = W_j + k_j δ_j + c_j δ'_j with δ_j = b_jᵀ x + r_j.
//!
//! Time stepping: Newmark's method (average acceleration by default). The effective matrix
//! A = A₀ + Σ b_j (s_j b_j + c_j v_j d_j)ᵀ, s_j = k_j + a₁ c_j, is A₀ (diagonal for the modes,
//! small dense blocks for the vehicles, factored once) plus a rank-r update, solved by the
//! Woodbury identity: O(modes × tyres²) per step, no factorisation of the coupled system.
//!
//! Tyre contact: linear (the source's; tyres never leave the road, wheel loads can become
//! negative) or unilateral ([`ContactModel::Unilateral`]: a tyre in tension leaves the road and
//! exerts no force until it lands; each step is re-solved until the set of tyres on the road is
//! stable, each re-solve costing the same O(modes × tyres²)).

mod deck;
mod mesh_deck;
mod statics;
mod traffic;
mod transit;

pub use deck::{BeamDeck, Deck, GridDeck};
pub use mesh_deck::{MeshDeck, MeshDeckError};
pub use statics::{InfluenceField, ReactionOutput, stiffness_factor};
pub use traffic::{Direction, SpeedProfile, TransitTyre, TransitVehicle, Traveller, critical_headway};
pub use transit::{
    ContactModel, MAX_CONTACT_PASSES, ModalProperties, ModalQuantity, Projection, RecordedStep, Recorder, Scheme,
    StepSolver, TransitError, TransitOptions, TransitResult, simulate, simulate_recorded, simulate_with_progress,
    superpose_step,
};
