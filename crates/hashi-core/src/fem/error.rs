//! Errors of model validation, connectivity and stiffness checks.

use super::model::{Dof, NodeId};

/// An entity of a [`super::Model`], by kind and index, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Entity {
    /// A node.
    Node(usize),
    /// A beam element.
    Beam(usize),
    /// A spring link.
    Spring(usize),
    /// A spring to ground.
    GroundSpring(usize),
    /// A support.
    Support(usize),
    /// A tie.
    Tie(usize),
    /// A rigid link.
    RigidLink(usize),
    /// A point mass.
    PointMass(usize),
    /// A shell element.
    Shell(usize),
}

impl std::fmt::Display for Entity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Entity::Node(i) => write!(f, "node {i}"),
            Entity::Beam(i) => write!(f, "beam {i}"),
            Entity::Spring(i) => write!(f, "spring link {i}"),
            Entity::GroundSpring(i) => write!(f, "ground spring {i}"),
            Entity::Support(i) => write!(f, "support {i}"),
            Entity::Tie(i) => write!(f, "tie {i}"),
            Entity::RigidLink(i) => write!(f, "rigid link {i}"),
            Entity::PointMass(i) => write!(f, "point mass {i}"),
            Entity::Shell(i) => write!(f, "shell {i}"),
        }
    }
}

/// What is wrong with a model. Every variant names the entity, node or DOF at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// An entity refers to a node that does not exist.
    #[error("{entity} refers to node {} but the model has {node_count} nodes", node.0)]
    NodeOutOfRange {
        /// The entity.
        entity: Entity,
        /// The missing node.
        node: NodeId,
        /// Number of nodes in the model.
        node_count: usize,
    },
    /// A node coordinate is NaN or infinite.
    #[error("node {} has a non-finite coordinate", node.0)]
    NonFiniteCoordinate {
        /// The node.
        node: NodeId,
    },
    /// A numeric field is NaN or infinite.
    #[error("{entity}: field `{field}` is not a finite number")]
    NonFiniteValue {
        /// The entity.
        entity: Entity,
        /// The field.
        field: &'static str,
    },
    /// A beam whose elastic length (between its offset ends) is zero.
    #[error("beam {beam} has zero length ({length:e} m between its ends)")]
    ZeroLengthBeam {
        /// The beam.
        beam: usize,
        /// Its length (m).
        length: f64,
    },
    /// A section property that must be positive is not.
    #[error("{entity}: section property `{property}` must be positive, got {value}")]
    NonPositiveSectionProperty {
        /// The entity.
        entity: Entity,
        /// The property.
        property: &'static str,
        /// Its value.
        value: f64,
    },
    /// A negative mass or inertia.
    #[error("{entity}: `{field}` is negative ({value})")]
    NegativeMass {
        /// The entity.
        entity: Entity,
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A negative spring stiffness.
    #[error("{entity}: stiffness in direction {direction} is negative ({value})")]
    NegativeStiffness {
        /// The entity.
        entity: Entity,
        /// The direction.
        direction: Dof,
        /// Its value.
        value: f64,
    },
    /// The orientation vector is parallel to the element axis (or zero).
    #[error("{entity}: orientation vector is zero or parallel to the element axis")]
    OrientationParallelToAxis {
        /// The entity.
        entity: Entity,
    },
    /// An element or constraint joins a node to itself.
    #[error("{entity} joins node {} to itself", node.0)]
    SelfConnected {
        /// The entity.
        entity: Entity,
        /// The node.
        node: NodeId,
    },
    /// The two nodes of a tie are not at the same point.
    #[error("tie {tie}: its nodes are {distance:e} m apart; a tie joins coincident nodes (use a rigid link)")]
    TieNodesNotCoincident {
        /// The tie.
        tie: usize,
        /// Distance between the nodes (m).
        distance: f64,
    },
    /// A DOF is eliminated by two constraints, or is both supported and a follower.
    #[error("node {} DOF {dof} is constrained twice (by {first} and {second})", node.0)]
    ConstrainedTwice {
        /// The node.
        node: NodeId,
        /// The DOF.
        dof: Dof,
        /// The first constraint.
        first: Entity,
        /// The second constraint.
        second: Entity,
    },
    /// Ties or rigid links form a cycle.
    #[error("ties or rigid links form a cycle through node {}", node.0)]
    ConstraintCycle {
        /// A node on the cycle.
        node: NodeId,
    },
    /// A node that no element, spring, support or constraint touches.
    #[error("node {} is not connected to any element, spring or support", node.0)]
    UnconnectedNode {
        /// The node.
        node: NodeId,
    },
    /// A connected part of the model with no support and no spring to ground.
    #[error("a part of the model with {node_count} nodes (including node {}) has no support: it can move freely", node.0)]
    UnsupportedPart {
        /// One node of the part (the lowest-numbered).
        node: NodeId,
        /// Number of nodes in the part.
        node_count: usize,
    },
    /// The stiffness matrix is singular: a mechanism.
    #[error(
        "the stiffness is singular: node {node} DOF {dof} forms a mechanism (pivot {pivot_ratio:.2e} of its diagonal); \
         add a support, a spring or an element that restrains it"
    )]
    Mechanism {
        /// The node.
        node: NodeId,
        /// The DOF.
        dof: Dof,
        /// Pivot divided by the diagonal stiffness of that DOF.
        pivot_ratio: f64,
        /// Number of DOFs found singular in all.
        singular_count: usize,
    },
    /// A reaction was asked at a DOF that no support fixes.
    #[error("node {node} DOF {dof} is not fixed by a support, so it has no reaction")]
    NotRestrained {
        /// The node.
        node: NodeId,
        /// The DOF.
        dof: Dof,
    },
    /// A shell whose (projected) area is zero or negligible.
    #[error("shell {shell} has zero area ({area:e} m²)")]
    ZeroAreaShell {
        /// The shell.
        shell: usize,
        /// Its area (m²).
        area: f64,
    },
    /// A shell with a corner collinear with its neighbours or re-entrant (a non-convex or
    /// clockwise quadrilateral, repeated positions).
    #[error(
        "shell {shell}: corner {corner} (0-based) is collinear with its neighbours or re-entrant; \
         nodes must go round a convex polygon"
    )]
    DegenerateShell {
        /// The shell.
        shell: usize,
        /// The corner (0-based position in the shell's node list).
        corner: usize,
    },
    /// A quadrilateral whose corners lie too far from one plane.
    #[error("shell {shell} is warped: corners {warp:.3} of the shorter diagonal off the mean plane (limit {limit})")]
    WarpedShell {
        /// The shell.
        shell: usize,
        /// Largest distance of a corner from the mean plane / shorter diagonal.
        warp: f64,
        /// The accepted limit.
        limit: f64,
    },
    /// A material or prestress axis of a shell is zero or normal to the shell's plane.
    #[error("shell {shell}: `{field}` is zero or normal to the shell's plane")]
    AxisNormalToShell {
        /// The shell.
        shell: usize,
        /// The field.
        field: &'static str,
    },
    /// Material constants that do not give a positive-definite material.
    #[error("{entity}: invalid material: {reason}")]
    InvalidMaterial {
        /// The entity.
        entity: Entity,
        /// What is wrong.
        reason: &'static str,
    },
    /// An element index beyond those of the model.
    #[error("{entity} does not exist (the model has {count} of its kind)")]
    NoSuchElement {
        /// The missing element.
        entity: Entity,
        /// How many elements of that kind the model has.
        count: usize,
    },
    /// A transverse shear force was asked of a triangle (a Kirchhoff DKT plate has none).
    #[error("shell {shell} is a triangle (DKT, a Kirchhoff plate): it has no transverse shear force")]
    NoTransverseShear {
        /// The shell.
        shell: usize,
    },
    /// The model has no free DOF.
    #[error("the model has no free degree of freedom")]
    NoFreeDof,
    /// A linear-algebra failure that is not a property of the model.
    #[error("linear algebra failed: {0}")]
    Linalg(#[from] crate::linalg::LinalgError),
}
