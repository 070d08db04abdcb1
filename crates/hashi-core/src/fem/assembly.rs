//! Assembly of the constrained stiffness and mass matrices into faer sparse matrices.
//!
//! Both matrices are stored in full (both triangles), so that they can be multiplied directly
//! and factored reading the lower triangle.

use faer::sparse::{SparseColMat, Triplet};

use super::beam::beam_global_matrices;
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

    fn finish(self) -> Result<SparseColMat<usize, f64>, LinalgError> {
        let n = self.dofs.equation_count();
        SparseColMat::try_new_from_triplets(n, n, &self.triplets)
            .map_err(|error| LinalgError::Structure(format!("{error:?}")))
    }
}

/// A callback receiving an element's nodes and global stiffness and mass (column-major).
pub(super) type ElementVisitor<'a> = dyn FnMut(&[NodeId], &[f64], Option<&[f64]>) + 'a;

/// Calls `visit(nodes, stiffness, mass)` for every element's global matrices (column-major,
/// 6 DOFs per node in `nodes` order; `mass` is `None` for massless elements). Point masses and
/// ground springs are one-node elements.
pub(super) fn visit_elements(model: &Model, visit: &mut ElementVisitor<'_>) -> Result<(), ModelError> {
    for (index, beam) in model.beams.iter().enumerate() {
        let (k, m) = beam_global_matrices(model, beam)
            .ok_or(ModelError::OrientationParallelToAxis { entity: Entity::Beam(index) })?;
        visit(&beam.nodes, k.as_slice(), Some(m.as_slice()));
    }
    for (index, shell) in model.shells.iter().enumerate() {
        let positions = super::shell::shell_positions(model, shell);
        let (k, m) = super::shell::shell_global_matrices(&positions, &shell.section, shell.mass)
            .map_err(|error| super::shell::geometry_error(index, error))?;
        visit(shell.nodes.as_slice(), k.as_slice(), Some(m.as_slice()));
    }
    for (index, spring) in model.springs.iter().enumerate() {
        let k = spring_global_stiffness(spring)
            .ok_or(ModelError::OrientationParallelToAxis { entity: Entity::Spring(index) })?;
        visit(&spring.nodes, k.as_slice(), None);
    }
    for spring in &model.ground_springs {
        let mut k = [0.0; 36];
        for dof in 0..6 {
            k[dof + 6 * dof] = spring.stiffness[dof];
        }
        visit(&[spring.node], &k, None);
    }
    for point in &model.point_masses {
        let mut m = [0.0; 36];
        for dof in 0..3 {
            m[dof + 6 * dof] = point.mass;
            m[(dof + 3) + 6 * (dof + 3)] = point.rotary_inertia[dof];
        }
        visit(&[point.node], &[0.0; 36], Some(&m));
    }
    Ok(())
}

/// Validates `model`, builds its [`DofMap`] and assembles K and M.
pub fn assemble(model: &Model) -> Result<AssembledSystem, ModelError> {
    model.validate()?;
    let dofs = DofMap::new(model)?;
    let mut stiffness = Collector { dofs: &dofs, triplets: Vec::new() };
    let mut mass = Collector { dofs: &dofs, triplets: Vec::new() };
    visit_elements(model, &mut |nodes, k, m| {
        let size = 6 * nodes.len();
        stiffness.add(nodes, k, size);
        if let Some(m) = m {
            mass.add(nodes, m, size);
        }
    })?;
    let stiffness = stiffness.finish()?;
    let mass = mass.finish()?;
    Ok(AssembledSystem { dofs, stiffness, mass })
}

/// The rows of the unconstrained K and M belonging to one restrained DOF, over the free
/// equations: the reaction there (N or N m, on the structure, along the global axis) is
/// R = kᵀ D + mᵀ D'' − F, with D the equations' displacements and F the external load applied
/// directly at that DOF.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RestraintRow {
    /// (equation, K entry), duplicates summed.
    pub stiffness: Vec<(usize, f64)>,
    /// (equation, M entry), duplicates summed.
    pub mass: Vec<(usize, f64)>,
}

/// The [`RestraintRow`] of DOF `dof` of `node`, which must be fixed by a [`super::Support`]
/// (otherwise [`ModelError::NotRestrained`]).
pub fn restraint_row(model: &Model, dofs: &DofMap, node: NodeId, dof: Dof) -> Result<RestraintRow, ModelError> {
    let fixed = model.supports.iter().any(|support| support.node == node && support.fixed.contains(dof));
    if !fixed || !dofs.expansion(node, dof).is_empty() {
        return Err(ModelError::NotRestrained { node, dof });
    }
    // A force along a translation reaches a rigid link's leader unchanged from its followers
    // (their moments add r × F to the leader's rotations only), so a support on a leader (a
    // girder bridge's bearing under the flange) collects its followers' element forces too.
    let followers: Vec<NodeId> = if dof.index() < 3 {
        model.rigid_links.iter().filter(|link| link.leader == node).map(|link| link.follower).collect()
    } else {
        if model.rigid_links.iter().any(|link| link.leader == node) {
            return Err(ModelError::NotRestrained { node, dof });
        }
        Vec::new()
    };
    let mut stiffness = std::collections::BTreeMap::<usize, f64>::new();
    let mut mass = std::collections::BTreeMap::<usize, f64>::new();
    visit_elements(model, &mut |nodes, k, m| {
        let size = 6 * nodes.len();
        for (position, element_node) in nodes.iter().enumerate() {
            if *element_node != node && !followers.contains(element_node) {
                continue;
            }
            let row = 6 * position + dof.index();
            for column in 0..size {
                let expansion = dofs.expansion(nodes[column / 6], Dof::ALL[column % 6]);
                for (equation, coefficient) in expansion {
                    let value = k[row + size * column];
                    if value != 0.0 {
                        *stiffness.entry(*equation).or_default() += coefficient * value;
                    }
                    if let Some(m) = m {
                        let value = m[row + size * column];
                        if value != 0.0 {
                            *mass.entry(*equation).or_default() += coefficient * value;
                        }
                    }
                }
            }
        }
    })?;
    Ok(RestraintRow { stiffness: stiffness.into_iter().collect(), mass: mass.into_iter().collect() })
}

/// The rows over the free equations giving local end-force component `component` (0-5: N,
/// V_y, V_z, T, M_y, M_z) at end `end` (0 = A, 1 = B) of beam `beam` from the equations'
/// displacements (`stiffness`) and accelerations (`mass`), without the beam's own loads (see
/// [`beam_end_force_matrices`](super::beam_end_force_matrices)), and the row of blockdiag(R)
/// that turns the beam's nodal loads (global) into that component.
pub fn beam_end_force_row(
    model: &Model,
    dofs: &DofMap,
    beam: usize,
    end: usize,
    component: usize,
) -> Result<(RestraintRow, [f64; 12]), ModelError> {
    let element = model.beams.get(beam).ok_or(ModelError::NodeOutOfRange {
        entity: Entity::Beam(beam),
        node: NodeId(usize::MAX),
        node_count: model.node_count(),
    })?;
    let (k, m, r) = super::beam::beam_end_force_matrices(model, element)
        .ok_or(ModelError::OrientationParallelToAxis { entity: Entity::Beam(beam) })?;
    let row = 6 * end.min(1) + component.min(5);
    let mut stiffness = std::collections::BTreeMap::<usize, f64>::new();
    let mut mass = std::collections::BTreeMap::<usize, f64>::new();
    for column in 0..12 {
        for (equation, coefficient) in dofs.expansion(element.nodes[column / 6], Dof::ALL[column % 6]) {
            *stiffness.entry(*equation).or_default() += coefficient * k[(row, column)];
            *mass.entry(*equation).or_default() += coefficient * m[(row, column)];
        }
    }
    let mut rotation_row = [0.0; 12];
    for (column, value) in rotation_row.iter_mut().enumerate() {
        *value = r[(row, column)];
    }
    Ok((RestraintRow { stiffness: stiffness.into_iter().collect(), mass: mass.into_iter().collect() }, rotation_row))
}

/// The resultant `resultant` (N/m or N m/m; signs and axes in [`super::shell::ShellResultant`])
/// at the centre of shell `shell` as a row over the free equations: value = rowᵀ D. Returned as
/// a [`RestraintRow`] with only its `stiffness` part (the resultant has no inertia term), so
/// that the reaction machinery (influence fields, mode-acceleration dynamics) serves it.
/// The reference axis x_r is the projection of `reference_axis` (global) on the shell's plane.
pub fn shell_resultant_row(
    model: &Model,
    dofs: &DofMap,
    shell: usize,
    resultant: super::shell::ShellResultant,
    reference_axis: [f64; 3],
) -> Result<RestraintRow, ModelError> {
    let element = model
        .shells
        .get(shell)
        .ok_or(ModelError::NoSuchElement { entity: Entity::Shell(shell), count: model.shells.len() })?;
    let positions = super::shell::shell_positions(model, element);
    let operator = super::shell::shell_resultant_operator(&positions, &element.section, reference_axis)
        .map_err(|error| super::shell::geometry_error(shell, error))?;
    let row = operator.row(resultant).ok_or(ModelError::NoTransverseShear { shell })?;
    let mut stiffness = std::collections::BTreeMap::<usize, f64>::new();
    for (column, coefficient) in row.iter().enumerate() {
        let node = element.nodes.as_slice()[column / 6];
        for (equation, weight) in dofs.expansion(node, Dof::ALL[column % 6]) {
            *stiffness.entry(*equation).or_default() += weight * coefficient;
        }
    }
    Ok(RestraintRow { stiffness: stiffness.into_iter().filter(|(_, value)| *value != 0.0).collect(), mass: Vec::new() })
}
