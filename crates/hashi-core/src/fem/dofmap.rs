//! The map from nodal DOFs to free equations, with supports, ties and rigid links eliminated.
//!
//! Every nodal DOF is a linear combination of free equations: a free DOF is one equation with
//! coefficient 1, a fixed DOF is the empty combination, a tied DOF is its leader's combination
//! and a DOF of a rigidly linked node is the rigid-body combination of its leader's DOFs.

use super::error::{Entity, ModelError};
use super::model::{Dof, Model, NodeId};

#[derive(Clone, Copy, Debug)]
enum Kind {
    Free,
    Fixed(Entity),
    Tied { leader: NodeId, entity: Entity },
    Rigid { leader: NodeId, arm: [f64; 3], entity: Entity },
}

impl Kind {
    fn entity(self) -> Option<Entity> {
        match self {
            Kind::Free => None,
            Kind::Fixed(entity) | Kind::Tied { entity, .. } | Kind::Rigid { entity, .. } => Some(entity),
        }
    }
}

/// Nodal DOFs expanded into free equations.
#[derive(Clone, Debug)]
pub struct DofMap {
    offsets: Vec<usize>,
    terms: Vec<(usize, f64)>,
    owners: Vec<(NodeId, Dof)>,
}

impl DofMap {
    /// Builds the map of a validated model. Errors: a DOF constrained twice, a cycle of ties or
    /// rigid links, or no free DOF at all.
    pub fn new(model: &Model) -> Result<DofMap, ModelError> {
        let slots = 6 * model.node_count();
        let mut kinds = vec![Kind::Free; slots];
        let mut set = |node: NodeId, dof: Dof, kind: Kind| -> Result<(), ModelError> {
            let slot = 6 * node.0 + dof.index();
            if let Some(first) = kinds[slot].entity() {
                let second = kind.entity().unwrap_or(first);
                return Err(ModelError::ConstrainedTwice { node, dof, first, second });
            }
            kinds[slot] = kind;
            Ok(())
        };
        for (index, support) in model.supports.iter().enumerate() {
            for dof in support.fixed.iter() {
                set(support.node, dof, Kind::Fixed(Entity::Support(index)))?;
            }
        }
        for (index, tie) in model.ties.iter().enumerate() {
            for dof in tie.dofs.iter() {
                set(tie.follower, dof, Kind::Tied { leader: tie.leader, entity: Entity::Tie(index) })?;
            }
        }
        for (index, link) in model.rigid_links.iter().enumerate() {
            let leader = model.position(link.leader);
            let follower = model.position(link.follower);
            let arm = [follower[0] - leader[0], follower[1] - leader[1], follower[2] - leader[2]];
            for dof in Dof::ALL {
                set(link.follower, dof, Kind::Rigid { leader: link.leader, arm, entity: Entity::RigidLink(index) })?;
            }
        }

        let mut owners = Vec::new();
        let mut equation_of = vec![usize::MAX; slots];
        for slot in 0..slots {
            if matches!(kinds[slot], Kind::Free) {
                equation_of[slot] = owners.len();
                owners.push((NodeId(slot / 6), Dof::ALL[slot % 6]));
            }
        }
        if owners.is_empty() {
            return Err(ModelError::NoFreeDof);
        }

        let mut resolver = Resolver {
            kinds: &kinds,
            equation_of: &equation_of,
            memo: vec![None; slots],
            visiting: vec![false; slots],
        };
        let mut offsets = Vec::with_capacity(slots + 1);
        let mut terms = Vec::new();
        offsets.push(0);
        for slot in 0..slots {
            let expansion = resolver.resolve(slot)?;
            terms.extend_from_slice(&expansion);
            offsets.push(terms.len());
        }
        Ok(DofMap { offsets, terms, owners })
    }

    /// Number of free equations.
    pub fn equation_count(&self) -> usize {
        self.owners.len()
    }

    /// Number of nodes the map covers.
    pub fn node_count(&self) -> usize {
        (self.offsets.len() - 1) / 6
    }

    /// The expansion of a nodal DOF: pairs (equation, coefficient); empty for a fixed DOF.
    pub fn expansion(&self, node: NodeId, dof: Dof) -> &[(usize, f64)] {
        let slot = 6 * node.0 + dof.index();
        &self.terms[self.offsets[slot]..self.offsets[slot + 1]]
    }

    /// The node and DOF that own a free equation.
    pub fn owner(&self, equation: usize) -> (NodeId, Dof) {
        self.owners[equation]
    }

    /// Nodal displacements (6 per node, global axes) from a vector of equation values.
    pub fn expand(&self, equations: &[f64]) -> Vec<[f64; 6]> {
        (0..self.node_count())
            .map(|node| {
                let mut values = [0.0; 6];
                for dof in Dof::ALL {
                    values[dof.index()] =
                        self.expansion(NodeId(node), dof).iter().map(|(eq, c)| c * equations[*eq]).sum();
                }
                values
            })
            .collect()
    }
}

struct Resolver<'a> {
    kinds: &'a [Kind],
    equation_of: &'a [usize],
    memo: Vec<Option<Vec<(usize, f64)>>>,
    visiting: Vec<bool>,
}

impl Resolver<'_> {
    fn resolve(&mut self, slot: usize) -> Result<Vec<(usize, f64)>, ModelError> {
        if let Some(done) = &self.memo[slot] {
            return Ok(done.clone());
        }
        if self.visiting[slot] {
            return Err(ModelError::ConstraintCycle { node: NodeId(slot / 6) });
        }
        self.visiting[slot] = true;
        let dof = slot % 6;
        let expansion = match self.kinds[slot] {
            Kind::Free => vec![(self.equation_of[slot], 1.0)],
            Kind::Fixed(_) => Vec::new(),
            Kind::Tied { leader, .. } => self.resolve(6 * leader.0 + dof)?,
            Kind::Rigid { leader, arm, .. } => {
                let base = 6 * leader.0;
                if dof >= 3 {
                    self.resolve(base + dof)?
                } else {
                    // u_f = u_l + θ_l × r: rows of −skew(r) applied to θ.
                    let [rx, ry, rz] = arm;
                    let rows = [[0.0, rz, -ry], [-rz, 0.0, rx], [ry, -rx, 0.0]];
                    let mut combined = self.resolve(base + dof)?;
                    for (rotation, coefficient) in rows[dof].iter().enumerate() {
                        if *coefficient != 0.0 {
                            for (equation, value) in self.resolve(base + 3 + rotation)? {
                                combined.push((equation, coefficient * value));
                            }
                        }
                    }
                    merge(combined)
                }
            }
        };
        self.visiting[slot] = false;
        self.memo[slot] = Some(expansion.clone());
        Ok(expansion)
    }
}

fn merge(mut terms: Vec<(usize, f64)>) -> Vec<(usize, f64)> {
    terms.sort_by_key(|(equation, _)| *equation);
    let mut merged: Vec<(usize, f64)> = Vec::with_capacity(terms.len());
    for (equation, value) in terms {
        match merged.last_mut() {
            Some((last, sum)) if *last == equation => *sum += value,
            _ => merged.push((equation, value)),
        }
    }
    merged
}
