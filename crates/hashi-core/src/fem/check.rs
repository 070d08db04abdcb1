//! Connectivity and stiffness checks: unconnected nodes, unsupported parts and mechanisms,
//! each reported with the node (and DOF) at fault.

use super::assembly::AssembledSystem;
use super::error::ModelError;
use super::model::{Model, NodeId};
use crate::linalg::{LinalgError, SparseFactor, diagonal};

/// Pivot of L D Lᵀ (relative to the DOF's diagonal stiffness) below which a DOF counts as a
/// mechanism. Round-off on a truly singular matrix leaves ratios near 1e-16 × condition; real
/// structures with soft bearings under stiff girders stay above 1e-9.
pub const MECHANISM_PIVOT_RATIO: f64 = 1e-11;

fn find(parent: &mut [usize], mut node: usize) -> usize {
    while parent[node] != node {
        parent[node] = parent[parent[node]];
        node = parent[node];
    }
    node
}

/// Checks that every node is touched by an element, spring, support or constraint, and that
/// every connected part has a support or a spring to ground.
pub fn check_connectivity(model: &Model) -> Result<(), ModelError> {
    let n = model.node_count();
    let mut parent: Vec<usize> = (0..n).collect();
    let mut touched = vec![false; n];
    let mut grounded = vec![false; n];
    let union = |parent: &mut Vec<usize>, a: NodeId, b: NodeId| {
        let (ra, rb) = (find(parent, a.0), find(parent, b.0));
        if ra != rb {
            parent[ra.max(rb)] = ra.min(rb);
        }
    };
    let pairs = model
        .beams
        .iter()
        .map(|beam| beam.nodes)
        .chain(model.springs.iter().map(|spring| spring.nodes))
        .chain(model.ties.iter().map(|tie| [tie.leader, tie.follower]))
        .chain(model.rigid_links.iter().map(|link| [link.leader, link.follower]));
    for [a, b] in pairs {
        touched[a.0] = true;
        touched[b.0] = true;
        union(&mut parent, a, b);
    }
    for shell in &model.shells {
        let nodes = shell.nodes.as_slice();
        for pair in nodes.windows(2) {
            touched[pair[0].0] = true;
            touched[pair[1].0] = true;
            union(&mut parent, pair[0], pair[1]);
        }
    }
    for support in &model.supports {
        touched[support.node.0] = true;
        if support.fixed.iter().next().is_some() {
            grounded[support.node.0] = true;
        }
    }
    for spring in &model.ground_springs {
        touched[spring.node.0] = true;
        if spring.stiffness.iter().any(|k| *k > 0.0) {
            grounded[spring.node.0] = true;
        }
    }
    if let Some(node) = touched.iter().position(|t| !t) {
        return Err(ModelError::UnconnectedNode { node: NodeId(node) });
    }
    let mut part_grounded = vec![false; n];
    let mut part_size = vec![0usize; n];
    for node in 0..n {
        let root = find(&mut parent, node);
        part_grounded[root] |= grounded[node];
        part_size[root] += 1;
    }
    for node in 0..n {
        let root = find(&mut parent, node);
        if !part_grounded[root] {
            return Err(ModelError::UnsupportedPart { node: NodeId(root), node_count: part_size[root] });
        }
    }
    Ok(())
}

/// Factors K as L D Lᵀ and reports a mechanism (a pivot that vanishes relative to its DOF's
/// diagonal stiffness) with the node and DOF at fault.
pub fn check_stiffness(system: &AssembledSystem) -> Result<(), ModelError> {
    let owner = |equation: usize| system.dofs.owner(equation);
    // DOFs that nothing stiffens at all (a zero diagonal) are reported together.
    let diagonal = diagonal(system.stiffness.as_ref());
    let unstiffened: Vec<usize> =
        (0..diagonal.len()).filter(|i| diagonal[*i].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)).collect();
    if let Some(first) = unstiffened.first() {
        let (node, dof) = owner(*first);
        return Err(ModelError::Mechanism { node, dof, pivot_ratio: 0.0, singular_count: unstiffened.len() });
    }
    let factor = match SparseFactor::ldlt(system.stiffness.as_ref()) {
        Ok(factor) => factor,
        Err(LinalgError::ZeroPivot { index }) => {
            let (node, dof) = owner(index);
            return Err(ModelError::Mechanism { node, dof, pivot_ratio: 0.0, singular_count: 1 });
        }
        Err(LinalgError::ProbeFailed { .. }) => {
            // A failed probe on K itself means K is numerically singular; locate it by pivots.
            return Err(
                locate_mechanism(system).unwrap_or(ModelError::Linalg(LinalgError::ProbeFailed { residual: f64::NAN }))
            );
        }
        Err(error) => return Err(error.into()),
    };
    match worst_pivot(system, &factor) {
        Some(error) => Err(error),
        None => Ok(()),
    }
}

fn locate_mechanism(system: &AssembledSystem) -> Option<ModelError> {
    // Factor again without the probe by shifting nothing: reuse the pivot scan on a factor that
    // may be inaccurate but still shows where the pivots collapse.
    let factor = SparseFactor::ldlt_unchecked(system.stiffness.as_ref()).ok()?;
    worst_pivot(system, &factor)
}

fn worst_pivot(system: &AssembledSystem, factor: &SparseFactor) -> Option<ModelError> {
    let diagonal = diagonal(system.stiffness.as_ref());
    let forward = factor.forward_permutation();
    let mut worst: Option<(usize, f64)> = None;
    let mut singular_count = 0;
    for (position, pivot) in factor.pivots().into_iter().enumerate() {
        let equation = forward[position];
        let scale = diagonal[equation];
        let ratio = if scale > 0.0 { pivot / scale } else { 0.0 };
        if ratio < MECHANISM_PIVOT_RATIO || !ratio.is_finite() {
            singular_count += 1;
            if worst.is_none_or(|(_, r)| ratio < r) {
                worst = Some((equation, ratio));
            }
        }
    }
    worst.map(|(equation, pivot_ratio)| {
        let (node, dof) = system.dofs.owner(equation);
        ModelError::Mechanism { node, dof, pivot_ratio, singular_count }
    })
}
