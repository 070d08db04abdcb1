//! Assembly of the constrained stiffness and mass matrices into faer sparse matrices.
//!
//! Both matrices are stored in full (both triangles), so that they can be multiplied directly
//! and factored reading the lower triangle.

use faer::sparse::{SparseColMat, Triplet};

use super::beam::{Matrix12, beam_global_matrices};
use super::dofmap::DofMap;
use super::error::{Entity, ModelError};
use super::model::{Dof, Model, NodeId};
use super::spring::spring_global_stiffness;
use crate::linalg::LinalgError;

/// The assembled system: stiffness K (N/m, N, N m by DOF pair) and mass M (kg, kg m, kg m²)
/// over the free equations of `dofs`.
#[derive(Clone, Debug)]
pub struct AssembledSystem {
    /// The map from nodal DOFs to equations.
    pub dofs: DofMap,
    /// Stiffness matrix (full symmetric storage).
    pub stiffness: SparseColMat<usize, f64>,
    /// Mass matrix (full symmetric storage).
    pub mass: SparseColMat<usize, f64>,
}

struct Collector<'a> {
    dofs: &'a DofMap,
    triplets: Vec<Triplet<usize, usize, f64>>,
}

impl Collector<'_> {
    /// Adds an element matrix whose rows/columns are the six DOFs of each node in `nodes`.
    fn add(&mut self, nodes: &[NodeId], matrix: &[f64], size: usize) {
        for a in 0..size {
            let expansion_a = self.dofs.expansion(nodes[a / 6], Dof::ALL[a % 6]);
            if expansion_a.is_empty() {
                continue;
            }
            for b in 0..size {
                let value = matrix[a + size * b];
                if value == 0.0 {
                    continue;
                }
                let expansion_b = self.dofs.expansion(nodes[b / 6], Dof::ALL[b % 6]);
                for (row, coefficient_row) in expansion_a {
                    for (column, coefficient_column) in expansion_b {
                        self.triplets.push(Triplet::new(*row, *column, coefficient_row * coefficient_column * value));
                    }
                }
            }
        }
    }

    fn add12(&mut self, nodes: [NodeId; 2], matrix: &Matrix12) {
        self.add(&nodes, matrix.as_slice(), 12);
    }

    fn finish(self) -> Result<SparseColMat<usize, f64>, LinalgError> {
        let n = self.dofs.equation_count();
        SparseColMat::try_new_from_triplets(n, n, &self.triplets)
            .map_err(|error| LinalgError::Structure(format!("{error:?}")))
    }
}

/// Validates `model`, builds its [`DofMap`] and assembles K and M.
pub fn assemble(model: &Model) -> Result<AssembledSystem, ModelError> {
    model.validate()?;
    let dofs = DofMap::new(model)?;
    let mut stiffness = Collector { dofs: &dofs, triplets: Vec::new() };
    let mut mass = Collector { dofs: &dofs, triplets: Vec::new() };
    for (index, beam) in model.beams.iter().enumerate() {
        let (k, m) = beam_global_matrices(model, beam)
            .ok_or(ModelError::OrientationParallelToAxis { entity: Entity::Beam(index) })?;
        stiffness.add12(beam.nodes, &k);
        mass.add12(beam.nodes, &m);
    }
    for (index, shell) in model.shells.iter().enumerate() {
        let positions = super::shell::shell_positions(model, shell);
        let (k, m) = super::shell::shell_global_matrices(&positions, &shell.section, shell.mass)
            .map_err(|error| super::shell::geometry_error(index, error))?;
        let nodes = shell.nodes.as_slice();
        stiffness.add(nodes, k.as_slice(), k.nrows());
        mass.add(nodes, m.as_slice(), m.nrows());
    }
    for (index, spring) in model.springs.iter().enumerate() {
        let k = spring_global_stiffness(spring)
            .ok_or(ModelError::OrientationParallelToAxis { entity: Entity::Spring(index) })?;
        stiffness.add12(spring.nodes, &k);
    }
    for spring in &model.ground_springs {
        let mut k = [0.0; 36];
        for dof in 0..6 {
            k[dof + 6 * dof] = spring.stiffness[dof];
        }
        stiffness.add(&[spring.node], &k, 6);
    }
    for point in &model.point_masses {
        let mut m = [0.0; 36];
        for dof in 0..3 {
            m[dof + 6 * dof] = point.mass;
            m[(dof + 3) + 6 * (dof + 3)] = point.rotary_inertia[dof];
        }
        mass.add(&[point.node], &m, 6);
    }
    let stiffness = stiffness.finish()?;
    let mass = mass.finish()?;
    Ok(AssembledSystem { dofs, stiffness, mass })
}
