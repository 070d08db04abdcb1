//! The finite-element model: nodes with six degrees of freedom, 3-D beams with end offsets,
//! flat shells (quadrilateral and triangle, see [`shell`]), six-direction spring links, supports, ties and rigid links, point masses, and assembly of
//! the constrained stiffness and mass matrices into faer sparse matrices.
//!
//! Conventions: SI units; global axes x along the bridge, y transverse to the left, z up.
//! Degrees of freedom at a node are ordered (ux, uy, uz, rx, ry, rz): translations in metres,
//! rotations in radians, right-handed about the global axes.
//!
//! Supports, ties and rigid links are *eliminated* (not penalised): every nodal DOF is expanded
//! into a linear combination of free equations by a [`DofMap`]; a fixed DOF expands to nothing.

mod assembly;
mod beam;
mod check;
mod dofmap;
mod error;
mod guyan;
mod loads;
mod model;
pub mod shell;
mod spring;
mod statics;

pub use assembly::{AssembledSystem, RestraintRow, assemble, beam_end_force_row, restraint_row, shell_resultant_row};
pub use beam::{
    BeamSection, Matrix12 as NalgebraMatrix12, beam_end_force_matrices, beam_global_matrices, beam_local_mass,
    beam_local_stiffness, beam_rotation, expand_rotation, offset_transform,
};
pub use check::{check_connectivity, check_stiffness};
pub use dofmap::DofMap;
pub use error::{Entity, ModelError};
pub use guyan::{GuyanReduction, guyan_reduce};
pub use loads::{
    AssembledLoads, BeamPointLoad, CaseSolution, LineLoad, LineLoadAxes, LoadCase, LoadError, PressureDirection,
    PressureLoad, PressureValue, Reaction, STANDARD_GRAVITY, Settlement, assemble_loads, beam_uniform_load_local,
    solve_load_cases,
};
pub use model::{
    Beam, Dof, DofSet, GroundSpring, MassKind, Model, NodeId, PointMass, RigidLink, SpringAxes, SpringLink, Support,
    Tie,
};
pub use shell::{
    MembranePrestress, ResultantOperator, Shell, ShellMaterial, ShellNodes, ShellResultant, ShellResultants,
    ShellSection, shell_global_matrices, shell_resultant_operator,
};
pub use spring::spring_global_stiffness;
pub use statics::{NodalLoad, StaticSolution, solve_static};
