//! Linear static analysis: K u = f by sparse Cholesky.

use faer::Mat;

use super::assembly::AssembledSystem;
use super::check::check_stiffness;
use super::error::ModelError;
use super::model::{Dof, NodeId};
use crate::linalg::SparseFactor;

/// Forces (N) and moments (N m) at a node, global axes, ordered like [`Dof::ALL`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NodalLoad {
    /// The loaded node.
    pub node: NodeId,
    /// (Fx, Fy, Fz, Mx, My, Mz).
    pub components: [f64; 6],
}

/// The result of a static solve.
#[derive(Clone, Debug)]
pub struct StaticSolution {
    /// Nodal displacements (m) and rotations (rad), six per node, global axes.
    pub displacements: Vec<[f64; 6]>,
    /// Relative residual ‖K u − f‖ / ‖f‖ of the solve.
    pub relative_residual: f64,
}

impl StaticSolution {
    /// Displacement of `node` in `dof` (m or rad).
    pub fn displacement(&self, node: NodeId, dof: Dof) -> f64 {
        self.displacements[node.0][dof.index()]
    }
}

/// Solves K u = f for one or more load cases sharing a factorisation. Loads on fixed DOFs go
/// to the supports. A mechanism is reported with the node and DOF at fault.
pub fn solve_static(
    system: &AssembledSystem,
    load_cases: &[Vec<NodalLoad>],
) -> Result<Vec<StaticSolution>, ModelError> {
    check_stiffness(system)?;
    let factor = SparseFactor::cholesky(system.stiffness.as_ref())?;
    let n = system.dofs.equation_count();
    let mut rhs = Mat::<f64>::zeros(n, load_cases.len());
    for (case, loads) in load_cases.iter().enumerate() {
        for load in loads {
            for dof in Dof::ALL {
                for (equation, coefficient) in system.dofs.expansion(load.node, dof) {
                    rhs[(*equation, case)] += coefficient * load.components[dof.index()];
                }
            }
        }
    }
    let mut solution = rhs.clone();
    factor.solve_in_place(solution.as_mut());
    let product = crate::linalg::symmetric_product(system.stiffness.as_ref(), solution.as_ref());
    Ok((0..load_cases.len())
        .map(|case| {
            let column: Vec<f64> = (0..n).map(|i| solution[(i, case)]).collect();
            let mut difference = 0.0;
            let mut norm = 0.0;
            for i in 0..n {
                difference += (product[(i, case)] - rhs[(i, case)]).powi(2);
                norm += rhs[(i, case)].powi(2);
            }
            let relative_residual = if norm > 0.0 { (difference / norm).sqrt() } else { 0.0 };
            StaticSolution { displacements: system.dofs.expand(&column), relative_residual }
        })
        .collect())
}
