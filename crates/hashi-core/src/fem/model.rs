//! The model: plain data describing nodes, elements, supports and constraints.
//!
//! A [`Model`] is built with its `add_*` methods, which only record data; [`Model::validate`]
//! checks it (indices, lengths, signs) and returns a [`ModelError`] naming the entity at fault.

use super::beam::BeamSection;
use super::error::{Entity, ModelError};
use super::shell::{Shell, ShellNodes, ShellSection};

/// Index of a node in a [`Model`] (its position in [`Model::nodes`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub usize);

impl std::fmt::Display for NodeId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// One of the six degrees of freedom of a node, in global axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Dof {
    /// Translation along global x (m).
    TranslationX,
    /// Translation along global y (m).
    TranslationY,
    /// Translation along global z, up positive (m).
    TranslationZ,
    /// Rotation about global x (rad).
    RotationX,
    /// Rotation about global y (rad).
    RotationY,
    /// Rotation about global z (rad).
    RotationZ,
}

impl Dof {
    /// All six DOFs in storage order.
    pub const ALL: [Dof; 6] =
        [Dof::TranslationX, Dof::TranslationY, Dof::TranslationZ, Dof::RotationX, Dof::RotationY, Dof::RotationZ];

    /// Position of this DOF in a node's block of six (0..6).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Short engineering name (`ux`, `uy`, `uz`, `rx`, `ry`, `rz`).
    pub fn short_name(self) -> &'static str {
        ["ux", "uy", "uz", "rx", "ry", "rz"][self.index()]
    }
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.short_name())
    }
}

/// A set of DOFs of one node (for supports and ties).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct DofSet(pub [bool; 6]);

impl DofSet {
    /// All six DOFs.
    pub const ALL: DofSet = DofSet([true; 6]);
    /// The three translations.
    pub const TRANSLATIONS: DofSet = DofSet([true, true, true, false, false, false]);
    /// The three rotations.
    pub const ROTATIONS: DofSet = DofSet([false, false, false, true, true, true]);
    /// No DOF.
    pub const NONE: DofSet = DofSet([false; 6]);

    /// A set from a list of DOFs.
    pub fn of(dofs: &[Dof]) -> DofSet {
        let mut set = DofSet::NONE;
        for dof in dofs {
            set.0[dof.index()] = true;
        }
        set
    }

    /// Whether `dof` is in the set.
    pub fn contains(self, dof: Dof) -> bool {
        self.0[dof.index()]
    }

    /// The DOFs in the set, in storage order.
    pub fn iter(self) -> impl Iterator<Item = Dof> {
        Dof::ALL.into_iter().filter(move |dof| self.contains(*dof))
    }
}

/// Mass discretisation of beam and shell elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MassKind {
    /// Half the element's mass and torsional inertia at each end; no rotary inertia for the
    /// bending rotations (the source's chapter-2 lumped mass).
    Lumped,
    /// The consistent mass of the cubic Hermite beam (Przemieniecki 1968, eq. 11.42).
    #[default]
    Consistent,
}

/// A 3-D Euler-Bernoulli beam between two nodes.
///
/// Local axes: x from end A to end B (after the offsets); local z is the component of
/// `orientation` normal to x; local y = z × x. `second_moment_y` resists bending in the local
/// x-z plane (the vertical plane for a horizontal beam with `orientation` = global z).
#[derive(Clone, Debug, PartialEq)]
pub struct Beam {
    /// End nodes A and B.
    pub nodes: [NodeId; 2],
    /// Section and material.
    pub section: BeamSection,
    /// A vector (global axes, any length) in the local x-z plane, not parallel to the axis.
    pub orientation: [f64; 3],
    /// Rigid end offsets (m, global axes): end A of the elastic beam sits at node A + offsets[0],
    /// end B at node B + offsets[1]. They model a girder axis below the deck nodes.
    pub offsets: [[f64; 3]; 2],
    /// Mass discretisation.
    pub mass: MassKind,
}

/// Axes in which a spring link's six stiffnesses act.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum SpringAxes {
    /// Global x, y, z.
    #[default]
    Global,
    /// Local axes: x along `x_axis`, z the component of `orientation` normal to it, y = z × x.
    Local {
        /// Direction of local x (global axes).
        x_axis: [f64; 3],
        /// A vector in the local x-z plane.
        orientation: [f64; 3],
    },
}

/// A six-direction spring between two nodes (the source's double node with springs, e.g. an
/// elastomeric bearing). It acts as a zero-length spring between the two nodes' DOFs.
#[derive(Clone, Debug, PartialEq)]
pub struct SpringLink {
    /// The two nodes joined.
    pub nodes: [NodeId; 2],
    /// Stiffness per direction: three translations (N/m), three rotations (N m/rad).
    pub stiffness: [f64; 6],
    /// Axes of the stiffnesses.
    pub axes: SpringAxes,
}

/// Six springs from a node to the ground, in global axes (N/m and N m/rad).
#[derive(Clone, Debug, PartialEq)]
pub struct GroundSpring {
    /// The node.
    pub node: NodeId,
    /// Stiffness per DOF: three translations (N/m), three rotations (N m/rad).
    pub stiffness: [f64; 6],
}

/// Fixed DOFs of a node (prescribed zero displacement).
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// The node.
    pub node: NodeId,
    /// DOFs held at zero.
    pub fixed: DofSet,
}

/// Chosen DOFs of a `follower` node equal those of a `leader` node (two coincident nodes: a pin
/// ties the translations and leaves the rotations free; a roller ties a subset).
#[derive(Clone, Debug, PartialEq)]
pub struct Tie {
    /// The node whose DOFs are kept.
    pub leader: NodeId,
    /// The node whose DOFs are eliminated.
    pub follower: NodeId,
    /// The DOFs tied.
    pub dofs: DofSet,
}

/// A rigid link: all six DOFs of `follower` follow `leader` as a rigid body,
/// u_f = u_l + θ_l × (x_f − x_l), θ_f = θ_l.
#[derive(Clone, Debug, PartialEq)]
pub struct RigidLink {
    /// The node whose DOFs are kept.
    pub leader: NodeId,
    /// The node whose DOFs are eliminated.
    pub follower: NodeId,
}

/// A lumped mass at a node.
#[derive(Clone, Debug, PartialEq)]
pub struct PointMass {
    /// The node.
    pub node: NodeId,
    /// Translational mass (kg), the same in x, y and z.
    pub mass: f64,
    /// Rotary inertias about global x, y, z through the node (kg m²).
    pub rotary_inertia: [f64; 3],
}

/// A finite-element model.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Model {
    /// Node coordinates (m, global axes).
    pub nodes: Vec<[f64; 3]>,
    /// Beam elements.
    pub beams: Vec<Beam>,
    /// Spring links between two nodes.
    pub springs: Vec<SpringLink>,
    /// Springs to ground.
    pub ground_springs: Vec<GroundSpring>,
    /// Supports.
    pub supports: Vec<Support>,
    /// Ties between coincident nodes.
    pub ties: Vec<Tie>,
    /// Rigid links.
    pub rigid_links: Vec<RigidLink>,
    /// Point masses.
    pub point_masses: Vec<PointMass>,
    /// Flat shell elements (quadrilaterals and triangles).
    pub shells: Vec<Shell>,
}

/// Distance below which two nodes count as coincident for a [`Tie`], relative to the model's
/// size (largest coordinate extent).
const COINCIDENCE_TOLERANCE: f64 = 1e-9;

impl Model {
    /// An empty model.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a node at `position` (m) and returns its id.
    pub fn add_node(&mut self, position: [f64; 3]) -> NodeId {
        self.nodes.push(position);
        NodeId(self.nodes.len() - 1)
    }

    /// Adds a beam without end offsets.
    pub fn add_beam(
        &mut self,
        nodes: [NodeId; 2],
        section: BeamSection,
        orientation: [f64; 3],
        mass: MassKind,
    ) -> usize {
        self.beams.push(Beam { nodes, section, orientation, offsets: [[0.0; 3]; 2], mass });
        self.beams.len() - 1
    }

    /// Adds a flat shell (a quadrilateral or a triangle, nodes in order round its boundary;
    /// see [`ShellNodes`]) and returns its index in [`Model::shells`].
    pub fn add_shell(&mut self, nodes: ShellNodes, section: ShellSection, mass: MassKind) -> usize {
        self.shells.push(Shell { nodes, section, mass });
        self.shells.len() - 1
    }

    /// Fixes `fixed` DOFs of `node`.
    pub fn add_support(&mut self, node: NodeId, fixed: DofSet) -> usize {
        self.supports.push(Support { node, fixed });
        self.supports.len() - 1
    }

    /// Position of a node (m). Panics only if `node` is out of range, which
    /// [`Model::validate`] rules out.
    pub fn position(&self, node: NodeId) -> [f64; 3] {
        self.nodes[node.0]
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Largest extent of the node cloud along any axis (m); 1 for an empty or one-node model.
    pub fn size(&self) -> f64 {
        let mut extent: f64 = 0.0;
        for axis in 0..3 {
            let (low, high) = self
                .nodes
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| (l.min(p[axis]), h.max(p[axis])));
            if high > low {
                extent = extent.max(high - low);
            }
        }
        if extent > 0.0 { extent } else { 1.0 }
    }

    /// Total translational mass (kg) of elements and point masses.
    pub fn total_mass(&self) -> f64 {
        let beams: f64 = self
            .beams
            .iter()
            .map(|beam| {
                let length = super::beam::elastic_length(self, beam);
                beam.section.mass_per_length * length
            })
            .sum();
        let points: f64 = self.point_masses.iter().map(|point| point.mass).sum();
        let shells: f64 = self.shells.iter().map(|shell| super::shell::shell_mass(self, shell)).sum();
        beams + points + shells
    }

    /// Checks indices, coordinates, lengths, section properties, masses, stiffnesses and
    /// constraints. Connectivity and stiffness singularity are checked separately
    /// ([`super::check_connectivity`], [`super::check_stiffness`]).
    pub fn validate(&self) -> Result<(), ModelError> {
        for (index, position) in self.nodes.iter().enumerate() {
            if position.iter().any(|c| !c.is_finite()) {
                return Err(ModelError::NonFiniteCoordinate { node: NodeId(index) });
            }
        }
        let check_node = |entity: Entity, node: NodeId| -> Result<(), ModelError> {
            if node.0 >= self.nodes.len() {
                Err(ModelError::NodeOutOfRange { entity, node, node_count: self.nodes.len() })
            } else {
                Ok(())
            }
        };
        // The model size is computed once (it is a pass over all nodes: once per beam made
        // validation quadratic in the model size).
        let coincidence = COINCIDENCE_TOLERANCE * self.size();
        for (index, beam) in self.beams.iter().enumerate() {
            let entity = Entity::Beam(index);
            check_node(entity, beam.nodes[0])?;
            check_node(entity, beam.nodes[1])?;
            beam.section.validate(entity)?;
            if beam.offsets.iter().flatten().any(|c| !c.is_finite()) {
                return Err(ModelError::NonFiniteValue { entity, field: "offsets" });
            }
            let length = super::beam::elastic_length(self, beam);
            if length <= coincidence {
                return Err(ModelError::ZeroLengthBeam { beam: index, length });
            }
            if super::beam::beam_rotation(&self.end_positions(beam), beam.orientation).is_none() {
                return Err(ModelError::OrientationParallelToAxis { entity });
            }
        }
        for (index, shell) in self.shells.iter().enumerate() {
            super::shell::validate_shell(self, index, shell)?;
        }
        for (index, spring) in self.springs.iter().enumerate() {
            let entity = Entity::Spring(index);
            check_node(entity, spring.nodes[0])?;
            check_node(entity, spring.nodes[1])?;
            if spring.nodes[0] == spring.nodes[1] {
                return Err(ModelError::SelfConnected { entity, node: spring.nodes[0] });
            }
            check_stiffnesses(entity, &spring.stiffness)?;
            if let SpringAxes::Local { x_axis, orientation } = spring.axes {
                let ends = [[0.0; 3], x_axis];
                if super::beam::beam_rotation(&ends, orientation).is_none() {
                    return Err(ModelError::OrientationParallelToAxis { entity });
                }
            }
        }
        for (index, spring) in self.ground_springs.iter().enumerate() {
            let entity = Entity::GroundSpring(index);
            check_node(entity, spring.node)?;
            check_stiffnesses(entity, &spring.stiffness)?;
        }
        for (index, support) in self.supports.iter().enumerate() {
            check_node(Entity::Support(index), support.node)?;
        }
        let tolerance = COINCIDENCE_TOLERANCE * self.size();
        for (index, tie) in self.ties.iter().enumerate() {
            let entity = Entity::Tie(index);
            check_node(entity, tie.leader)?;
            check_node(entity, tie.follower)?;
            if tie.leader == tie.follower {
                return Err(ModelError::SelfConnected { entity, node: tie.leader });
            }
            let distance = distance(self.position(tie.leader), self.position(tie.follower));
            if distance > tolerance {
                return Err(ModelError::TieNodesNotCoincident { tie: index, distance });
            }
        }
        for (index, link) in self.rigid_links.iter().enumerate() {
            let entity = Entity::RigidLink(index);
            check_node(entity, link.leader)?;
            check_node(entity, link.follower)?;
            if link.leader == link.follower {
                return Err(ModelError::SelfConnected { entity, node: link.leader });
            }
        }
        for (index, point) in self.point_masses.iter().enumerate() {
            let entity = Entity::PointMass(index);
            check_node(entity, point.node)?;
            for (field, value) in [
                ("mass", point.mass),
                ("rotary_inertia_x", point.rotary_inertia[0]),
                ("rotary_inertia_y", point.rotary_inertia[1]),
                ("rotary_inertia_z", point.rotary_inertia[2]),
            ] {
                if !value.is_finite() {
                    return Err(ModelError::NonFiniteValue { entity, field });
                }
                if value < 0.0 {
                    return Err(ModelError::NegativeMass { entity, field, value });
                }
            }
        }
        Ok(())
    }

    /// Positions (m) of the two ends of a beam's elastic part (node + offset).
    pub fn end_positions(&self, beam: &Beam) -> [[f64; 3]; 2] {
        let mut ends = [[0.0; 3]; 2];
        for end in 0..2 {
            let node = self.nodes[beam.nodes[end].0];
            for axis in 0..3 {
                ends[end][axis] = node[axis] + beam.offsets[end][axis];
            }
        }
        ends
    }
}

fn check_stiffnesses(entity: Entity, stiffness: &[f64; 6]) -> Result<(), ModelError> {
    for (direction, value) in Dof::ALL.into_iter().zip(stiffness) {
        if !value.is_finite() {
            return Err(ModelError::NonFiniteValue { entity, field: "stiffness" });
        }
        if *value < 0.0 {
            return Err(ModelError::NegativeStiffness { entity, direction, value: *value });
        }
    }
    Ok(())
}

/// Euclidean distance between two points (m).
pub(crate) fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}
