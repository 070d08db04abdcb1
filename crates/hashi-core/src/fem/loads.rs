//! Static load cases: consistent nodal load vectors and their solution with prescribed support
//! settlements and support reactions.
//!
//! A [`LoadCase`] gathers, in SI units and global axes (x along the bridge, y to the left, z up):
//!
//! - **Self-weight**: a gravity vector g (m/s², global; [`STANDARD_GRAVITY`] = (0, 0, −9.81) by
//!   default, so down is −z) acting on all mass: beams, shells and point masses. The nodal load
//!   is f = M r, with r the rigid translation field r = (gx, gy, gz, 0, 0, 0) at every node and M
//!   the unconstrained global mass of every element. This is exact for consistent and lumped mass
//!   alike: both give the element's total mass m times g (M r sums each row of the mass over the
//!   translations), and for the consistent beam it is the consistent load of the uniform weight
//!   (with its fixed-end moments m g L²/12), because the consistent mass is ∫ρ Nᵢ Nⱼ and the
//!   Hermite functions reproduce a rigid translation.
//! - **Pressure** on shells: a traction p (Pa, force per unit facet area) along the facet's
//!   normal (the local z about which the nodes go counter-clockwise: positive along +n) or along a
//!   global direction (positive along it: a downward load on a deck is negative along global z).
//!   Uniform or varying: one value per node, interpolated as the element's own shape functions
//!   (bilinear on a quadrilateral, linear on a triangle). The consistent nodal forces
//!   fᵢ = ∫ Nᵢ p dA d are integrated exactly (2 × 2 Gauss points on the quadrilateral's
//!   projected facet; ∫ LᵢLⱼ dA = A (1 + δᵢⱼ)/12 on the triangle); translations only (no nodal
//!   moments, the usual choice for MITC4 and DKT). A warped quadrilateral's forces act at the
//!   projected corners and reach the nodes with the moments o × f of the element's rigid
//!   offsets o.
//! - **Line loads** on beams: a uniform force per unit elastic length (N/m) in global or local
//!   beam axes; consistent nodal loads: q L / 2 at each end and the fixed-end moments
//!   q L² / 12 (x-y plane: M_z = +q_y L²/12 at A, −q_y L²/12 at B; x-z plane, θy = −dw/dx:
//!   M_y = −q_z L²/12 at A, +q_z L²/12 at B), carried to the nodes through the rigid end
//!   offsets.
//! - **Nodal loads**: forces (N) and moments (N m), global axes.
//! - **Settlements**: a prescribed displacement (m) or rotation (rad) of a DOF that a support
//!   fixes. The free equations are solved with the coupling K_fp: K_ff u_f = f_f − K_fp u_p (done
//!   element by element on the unconstrained element matrices); followers of a settled node
//!   (ties, rigid links) move with it.
//!
//! [`solve_load_cases`] factors K once and solves all cases; reactions at every fixed DOF are
//! the element forces there minus the external load applied there, R = (K u − f)ₚ (forces on the
//! structure from the support, global axes, N or N m), with the forces of tie and rigid-link
//! followers carried to their leaders (so a bearing on a rigid link's leader collects them).

use faer::Mat;
use nalgebra::{Matrix3, SVector, Vector3};

use super::assembly::{AssembledSystem, visit_elements};
use super::beam::{beam_rotation, expand_rotation, offset_transform};
use super::check::check_stiffness;
use super::error::ModelError;
use super::model::{Dof, Model, NodeId};
use super::statics::NodalLoad;
use crate::linalg::SparseFactor;

/// Standard gravity (m/s², global axes, z up): (0, 0, −9.81).
pub const STANDARD_GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// The direction of a shell pressure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PressureDirection {
    /// Along each facet's own normal (+n, the local z about which its nodes go
    /// counter-clockwise).
    Normal,
    /// Along a fixed global direction (any length; normalised).
    Global([f64; 3]),
}

/// The magnitude of a shell pressure (Pa).
#[derive(Clone, Debug, PartialEq)]
pub enum PressureValue {
    /// The same value everywhere (Pa).
    Uniform(f64),
    /// One value per model node (Pa, indexed like [`Model::nodes`]), interpolated over each
    /// element by its shape functions.
    PerNode(Vec<f64>),
}

/// A pressure on a group of shells.
#[derive(Clone, Debug, PartialEq)]
pub struct PressureLoad {
    /// Indices into [`Model::shells`].
    pub shells: Vec<usize>,
    /// Magnitude (Pa, force per unit facet area), positive along `direction`.
    pub value: PressureValue,
    /// Direction.
    pub direction: PressureDirection,
}

/// Axes of a beam line load.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LineLoadAxes {
    /// Global x, y, z.
    #[default]
    Global,
    /// The beam's local axes (see [`super::Beam`]).
    Local,
}

/// A uniform line load on one beam.
#[derive(Clone, Debug, PartialEq)]
pub struct LineLoad {
    /// Index into [`Model::beams`].
    pub beam: usize,
    /// Force per unit length of the elastic beam (N/m), three components in `axes`.
    pub force_per_length: [f64; 3],
    /// Axes of the components.
    pub axes: LineLoadAxes,
}

/// A prescribed displacement of a supported DOF.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settlement {
    /// The node.
    pub node: NodeId,
    /// The DOF, which a support must fix.
    pub dof: Dof,
    /// Its value (m for translations, rad for rotations; global axes, z up: a settlement
    /// downward is negative).
    pub value: f64,
}

/// One static load case.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadCase {
    /// Gravity on all mass (m/s², global axes), if any.
    pub gravity: Option<[f64; 3]>,
    /// Shell pressures.
    pub pressures: Vec<PressureLoad>,
    /// Beam line loads.
    pub line_loads: Vec<LineLoad>,
    /// Nodal forces (N) and moments (N m).
    pub nodal_loads: Vec<NodalLoad>,
    /// Loads acting inside beam elements, as their consistent nodal loads.
    pub beam_point_loads: Vec<BeamPointLoad>,
    /// Prescribed support displacements.
    pub settlements: Vec<Settlement>,
}

/// A load acting inside a beam element, given by its consistent nodal load: N and N m in
/// global axes at the element's two nodes (ux, uy, uz, θx, θy, θz at A, then at B), e.g. a
/// wheel load spread by the element's own shape functions. It adds to the nodal forces, and its
/// local fixed-end share f_l (the solution of tᵀ f_l = nodal, t the element's rotation and
/// offset transformation, as for line loads) to the beam's fixed-end forces, so that the
/// beam's end forces K_l t u − f_l are those of the load where it acts (exact for the
/// Euler-Bernoulli element, whose Hermite functions are its fixed-end shapes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeamPointLoad {
    /// The beam (index into the model's beams).
    pub beam: usize,
    /// The consistent nodal load (N, N m, global axes).
    pub nodal: [f64; 12],
}

/// What is wrong with a load case; each variant names the element, node or load at fault.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// A load refers to a shell that does not exist.
    #[error("pressure {load}: shell {shell} does not exist (the model has {count} shells)")]
    NoSuchShell {
        /// The pressure load (0-based in the case).
        load: usize,
        /// The shell.
        shell: usize,
        /// Number of shells.
        count: usize,
    },
    /// A line load refers to a beam that does not exist.
    #[error("line load {load}: beam {beam} does not exist (the model has {count} beams)")]
    NoSuchBeam {
        /// The line load (0-based in the case).
        load: usize,
        /// The beam.
        beam: usize,
        /// Number of beams.
        count: usize,
    },
    /// A beam point load refers to a beam that does not exist.
    #[error("beam point load {load}: beam {beam} does not exist (the model has {count} beams)")]
    NoSuchLoadedBeam {
        /// The point load (0-based in the case).
        load: usize,
        /// The beam.
        beam: usize,
        /// Number of beams.
        count: usize,
    },
    /// A nodal load or settlement refers to a node that does not exist.
    #[error("{what} {load}: node {node} does not exist (the model has {count} nodes)")]
    NoSuchNode {
        /// `nodal load` or `settlement`.
        what: &'static str,
        /// The load (0-based in the case).
        load: usize,
        /// The node.
        node: NodeId,
        /// Number of nodes.
        count: usize,
    },
    /// A value is NaN or infinite.
    #[error("{what} {load}: a value is not a finite number")]
    NonFinite {
        /// `gravity`, `pressure`, `line load`, `nodal load` or `settlement`.
        what: &'static str,
        /// The load (0-based in the case; 0 for gravity).
        load: usize,
    },
    /// A pressure direction of zero length.
    #[error("pressure {load}: the direction has zero length")]
    ZeroDirection {
        /// The pressure load.
        load: usize,
    },
    /// Per-node pressure values whose count is not the model's node count.
    #[error("pressure {load}: {got} per-node values for a model of {expected} nodes")]
    PressureValueCount {
        /// The pressure load.
        load: usize,
        /// The model's node count.
        expected: usize,
        /// The values given.
        got: usize,
    },
    /// A settlement on a DOF that no support fixes.
    #[error("settlement {load}: node {node} DOF {dof} is not fixed by a support")]
    NotFixed {
        /// The settlement.
        load: usize,
        /// The node.
        node: NodeId,
        /// The DOF.
        dof: Dof,
    },
    /// Two settlements of the same DOF.
    #[error("settlement {load}: node {node} DOF {dof} is settled twice")]
    SettledTwice {
        /// The second settlement.
        load: usize,
        /// The node.
        node: NodeId,
        /// The DOF.
        dof: Dof,
    },
    /// The model itself is invalid or singular.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// A load case turned into nodal vectors.
#[derive(Clone, Debug, PartialEq)]
pub struct AssembledLoads {
    /// External nodal forces (N) and moments (N m), six per node, global axes.
    pub forces: Vec<[f64; 6]>,
    /// Prescribed displacements (m, rad), six per node, global axes: the settlements and the
    /// motion of their followers; zero elsewhere.
    pub prescribed: Vec<[f64; 6]>,
    /// Per beam, its equivalent nodal loads in local axes at the elastic ends (N, N m; order
    /// N, V_y, V_z, T, M_y, M_z at A, then at B): the line loads' and the self-weight's
    /// fixed-end forces. A beam's end forces are K_l t u − this.
    pub beam_fixed_end: Vec<[f64; 12]>,
}

/// The consistent local load vector (12 components, local axes at the elastic ends) of a
/// uniform line load `q` (N/m, local axes) on a beam of elastic length `length` (m).
pub fn beam_uniform_load_local(q: [f64; 3], length: f64) -> [f64; 12] {
    let half = 0.5 * length;
    let twelfth = length * length / 12.0;
    [
        q[0] * half,
        q[1] * half,
        q[2] * half,
        0.0,
        -q[2] * twelfth,
        q[1] * twelfth,
        q[0] * half,
        q[1] * half,
        q[2] * half,
        0.0,
        q[2] * twelfth,
        -q[1] * twelfth,
    ]
}

fn finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// Order of the constraint followers: every follower after its leader (leaders first), by
/// depth in the chains of ties and rigid links (cycles are rejected by [`super::DofMap`]).
fn follower_order(model: &Model) -> Vec<(usize, bool)> {
    // (constraint index, is rigid link); depth of a node = 1 + depth of its leader.
    let node_count = model.node_count();
    let mut leader_of: Vec<Vec<usize>> = vec![Vec::new(); node_count];
    for tie in &model.ties {
        leader_of[tie.follower.0].push(tie.leader.0);
    }
    for link in &model.rigid_links {
        leader_of[link.follower.0].push(link.leader.0);
    }
    let mut depth = vec![usize::MAX; node_count];
    fn depth_of(node: usize, leader_of: &[Vec<usize>], depth: &mut [usize], guard: usize) -> usize {
        if depth[node] != usize::MAX {
            return depth[node];
        }
        let value = if guard == 0 {
            0
        } else {
            leader_of[node].iter().map(|l| 1 + depth_of(*l, leader_of, depth, guard - 1)).max().unwrap_or(0)
        };
        depth[node] = value;
        value
    }
    let guard = model.ties.len() + model.rigid_links.len();
    let mut order: Vec<(usize, usize, bool)> = Vec::new();
    for (index, tie) in model.ties.iter().enumerate() {
        order.push((depth_of(tie.follower.0, &leader_of, &mut depth, guard), index, false));
    }
    for (index, link) in model.rigid_links.iter().enumerate() {
        order.push((depth_of(link.follower.0, &leader_of, &mut depth, guard), index, true));
    }
    order.sort_by_key(|(d, index, rigid)| (*d, *rigid, *index));
    order.into_iter().map(|(_, index, rigid)| (index, rigid)).collect()
}

fn rigid_arm(model: &Model, leader: NodeId, follower: NodeId) -> Vector3<f64> {
    Vector3::from(model.position(follower)) - Vector3::from(model.position(leader))
}

/// Turns a load case into nodal vectors. The model must be valid ([`Model::validate`]).
pub fn assemble_loads(model: &Model, case: &LoadCase) -> Result<AssembledLoads, LoadError> {
    let node_count = model.node_count();
    let mut forces = vec![[0.0; 6]; node_count];
    let mut beam_fixed_end = vec![[0.0; 12]; model.beams.len()];

    if let Some(g) = case.gravity {
        if !finite(&g) {
            return Err(LoadError::NonFinite { what: "gravity", load: 0 });
        }
        let mut visit = |nodes: &[NodeId], _k: &[f64], m: Option<&[f64]>| {
            let Some(m) = m else { return };
            let size = 6 * nodes.len();
            let mut r = vec![0.0; size];
            for node in 0..nodes.len() {
                r[6 * node..6 * node + 3].copy_from_slice(&g);
            }
            for a in 0..size {
                let value: f64 = (0..size).map(|b| m[a + size * b] * r[b]).sum();
                forces[nodes[a / 6].0][a % 6] += value;
            }
        };
        visit_elements(model, &mut visit)?;
        for (index, beam) in model.beams.iter().enumerate() {
            let Some((_, m_local_t, _)) = super::beam::beam_end_force_matrices(model, beam) else {
                return Err(ModelError::OrientationParallelToAxis { entity: super::Entity::Beam(index) }.into());
            };
            let mut r = SVector::<f64, 12>::zeros();
            for axis in 0..3 {
                r[axis] = g[axis];
                r[6 + axis] = g[axis];
            }
            let local = m_local_t * r;
            for (target, value) in beam_fixed_end[index].iter_mut().zip(local.iter()) {
                *target += value;
            }
        }
    }

    for (load, pressure) in case.pressures.iter().enumerate() {
        let direction = match pressure.direction {
            PressureDirection::Normal => None,
            PressureDirection::Global(d) => {
                if !finite(&d) {
                    return Err(LoadError::NonFinite { what: "pressure", load });
                }
                let v = Vector3::from(d);
                let norm = v.norm();
                if norm <= 0.0 {
                    return Err(LoadError::ZeroDirection { load });
                }
                Some(v / norm)
            }
        };
        match &pressure.value {
            PressureValue::Uniform(p) if !p.is_finite() => return Err(LoadError::NonFinite { what: "pressure", load }),
            PressureValue::PerNode(values) if values.len() != node_count => {
                return Err(LoadError::PressureValueCount { load, expected: node_count, got: values.len() });
            }
            PressureValue::PerNode(values) if !finite(values) => {
                return Err(LoadError::NonFinite { what: "pressure", load });
            }
            _ => {}
        }
        for &index in &pressure.shells {
            let shell = model.shells.get(index).ok_or(LoadError::NoSuchShell {
                load,
                shell: index,
                count: model.shells.len(),
            })?;
            let nodes = shell.nodes.as_slice();
            let positions = super::shell::shell_positions(model, shell);
            let frame = super::shell::shell_frame(&positions)
                .map_err(|error| LoadError::Model(super::shell::geometry_error(index, error)))?;
            let normal: Vector3<f64> = frame.rotation.row(2).transpose();
            let d = direction.unwrap_or(normal);
            let values: Vec<f64> = match &pressure.value {
                PressureValue::Uniform(p) => vec![*p; nodes.len()],
                PressureValue::PerNode(values) => nodes.iter().map(|node| values[node.0]).collect(),
            };
            let magnitudes = consistent_pressure(&frame.local, &frame.area, &values);
            for (corner, node) in nodes.iter().enumerate() {
                let f = d * magnitudes[corner];
                // Rigid offset from the node to its projected corner: o = −h n; moment o × f.
                let o = -normal * frame.heights[corner];
                let moment = o.cross(&f);
                let target = &mut forces[node.0];
                for axis in 0..3 {
                    target[axis] += f[axis];
                    target[3 + axis] += moment[axis];
                }
            }
        }
    }

    for (load, line) in case.line_loads.iter().enumerate() {
        if !finite(&line.force_per_length) {
            return Err(LoadError::NonFinite { what: "line load", load });
        }
        let beam = model.beams.get(line.beam).ok_or(LoadError::NoSuchBeam {
            load,
            beam: line.beam,
            count: model.beams.len(),
        })?;
        let ends = model.end_positions(beam);
        let rotation: Matrix3<f64> =
            beam_rotation(&ends, beam.orientation).ok_or(LoadError::Model(ModelError::OrientationParallelToAxis {
                entity: super::Entity::Beam(line.beam),
            }))?;
        let length = super::model::distance(ends[0], ends[1]);
        let q_local = match line.axes {
            LineLoadAxes::Local => Vector3::from(line.force_per_length),
            LineLoadAxes::Global => rotation * Vector3::from(line.force_per_length),
        };
        let local = beam_uniform_load_local([q_local[0], q_local[1], q_local[2]], length);
        let t = expand_rotation(&rotation) * offset_transform(&beam.offsets);
        let nodal = t.transpose() * SVector::<f64, 12>::from_column_slice(&local);
        for component in 0..12 {
            forces[beam.nodes[component / 6].0][component % 6] += nodal[component];
            beam_fixed_end[line.beam][component] += local[component];
        }
    }

    for (load, point) in case.beam_point_loads.iter().enumerate() {
        if !finite(&point.nodal) {
            return Err(LoadError::NonFinite { what: "beam point load", load });
        }
        let beam = model.beams.get(point.beam).ok_or(LoadError::NoSuchLoadedBeam {
            load,
            beam: point.beam,
            count: model.beams.len(),
        })?;
        let ends = model.end_positions(beam);
        let singular =
            || LoadError::Model(ModelError::OrientationParallelToAxis { entity: super::Entity::Beam(point.beam) });
        let rotation: Matrix3<f64> = beam_rotation(&ends, beam.orientation).ok_or_else(singular)?;
        let t = expand_rotation(&rotation) * offset_transform(&beam.offsets);
        let nodal = SVector::<f64, 12>::from_column_slice(&point.nodal);
        let local = t.transpose().lu().solve(&nodal).ok_or_else(singular)?;
        for component in 0..12 {
            forces[beam.nodes[component / 6].0][component % 6] += nodal[component];
            beam_fixed_end[point.beam][component] += local[component];
        }
    }

    for (load, nodal) in case.nodal_loads.iter().enumerate() {
        if nodal.node.0 >= node_count {
            return Err(LoadError::NoSuchNode { what: "nodal load", load, node: nodal.node, count: node_count });
        }
        if !finite(&nodal.components) {
            return Err(LoadError::NonFinite { what: "nodal load", load });
        }
        for (target, value) in forces[nodal.node.0].iter_mut().zip(nodal.components) {
            *target += value;
        }
    }

    let mut prescribed = vec![[0.0; 6]; node_count];
    let mut settled = vec![[false; 6]; node_count];
    for (load, settlement) in case.settlements.iter().enumerate() {
        let (node, dof) = (settlement.node, settlement.dof);
        if node.0 >= node_count {
            return Err(LoadError::NoSuchNode { what: "settlement", load, node, count: node_count });
        }
        if !settlement.value.is_finite() {
            return Err(LoadError::NonFinite { what: "settlement", load });
        }
        let fixed = model.supports.iter().any(|support| support.node == node && support.fixed.contains(dof));
        if !fixed {
            return Err(LoadError::NotFixed { load, node, dof });
        }
        if settled[node.0][dof.index()] {
            return Err(LoadError::SettledTwice { load, node, dof });
        }
        settled[node.0][dof.index()] = true;
        prescribed[node.0][dof.index()] = settlement.value;
    }
    if !case.settlements.is_empty() {
        // Followers move with their leaders' prescribed motion (leaders first).
        for (index, rigid) in follower_order(model) {
            if rigid {
                let link = &model.rigid_links[index];
                let leader = prescribed[link.leader.0];
                let theta = Vector3::new(leader[3], leader[4], leader[5]);
                let motion = theta.cross(&rigid_arm(model, link.leader, link.follower));
                let target = &mut prescribed[link.follower.0];
                for axis in 0..3 {
                    target[axis] = leader[axis] + motion[axis];
                    target[3 + axis] = leader[3 + axis];
                }
            } else {
                let tie = &model.ties[index];
                for dof in tie.dofs.iter() {
                    prescribed[tie.follower.0][dof.index()] = prescribed[tie.leader.0][dof.index()];
                }
            }
        }
    }
    Ok(AssembledLoads { forces, prescribed, beam_fixed_end })
}

/// ∫ Nᵢ p dA (N/m × m = N per unit traction direction) at the corners of a facet with local
/// corner coordinates `local` (m) and nodal pressures `values` (Pa): exact for the bilinear
/// (quadrilateral) or linear (triangle) interpolation of p.
fn consistent_pressure(local: &[[f64; 2]], area: &f64, values: &[f64]) -> Vec<f64> {
    if local.len() == 3 {
        let total: f64 = values.iter().sum();
        return (0..3).map(|i| area * (total + values[i]) / 12.0).collect();
    }
    const CORNERS: [[f64; 2]; 4] = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]];
    const G: f64 = 0.577_350_269_189_625_8;
    let mut out = vec![0.0; 4];
    for eta in [-G, G] {
        for xi in [-G, G] {
            let mut n = [0.0; 4];
            let mut j = [[0.0; 2]; 2];
            for (i, [xi_i, eta_i]) in CORNERS.iter().enumerate() {
                n[i] = 0.25 * (1.0 + xi * xi_i) * (1.0 + eta * eta_i);
                let dxi = 0.25 * xi_i * (1.0 + eta * eta_i);
                let deta = 0.25 * eta_i * (1.0 + xi * xi_i);
                for c in 0..2 {
                    j[0][c] += dxi * local[i][c];
                    j[1][c] += deta * local[i][c];
                }
            }
            let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
            let p: f64 = (0..4).map(|i| n[i] * values[i]).sum();
            for i in 0..4 {
                out[i] += n[i] * p * det;
            }
        }
    }
    out
}

/// A support reaction: the force (N) or moment (N m) the support applies to the structure at a
/// fixed DOF, global axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reaction {
    /// The node.
    pub node: NodeId,
    /// The DOF.
    pub dof: Dof,
    /// The value (N or N m).
    pub value: f64,
}

/// The solution of one load case.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseSolution {
    /// Nodal displacements (m) and rotations (rad), six per node, global axes (settlements
    /// included).
    pub displacements: Vec<[f64; 6]>,
    /// Reactions at every DOF fixed by a support, in the order of [`Model::supports`] and
    /// [`Dof::ALL`] (a DOF fixed by two supports once).
    pub reactions: Vec<Reaction>,
    /// Relative residual ‖K u − f‖ / ‖f‖ of the solve over the free equations (0 for a zero
    /// load).
    pub relative_residual: f64,
}

/// Solves all load cases on one Cholesky factorisation of `system` (assembled from `model`):
/// displacements with the settlements, and the support reactions.
pub fn solve_load_cases(
    model: &Model,
    system: &AssembledSystem,
    cases: &[AssembledLoads],
) -> Result<Vec<CaseSolution>, LoadError> {
    check_stiffness(system)?;
    let node_count = model.node_count();
    let n = system.dofs.equation_count();
    // Right-hand sides: f − K u_p, through the DOF map.
    let mut nodal_rhs: Vec<Vec<[f64; 6]>> = cases.iter().map(|case| case.forces.clone()).collect();
    let with_settlements: Vec<usize> =
        (0..cases.len()).filter(|c| cases[*c].prescribed.iter().flatten().any(|v| *v != 0.0)).collect();
    if !with_settlements.is_empty() {
        apply_stiffness(model, &with_settlements, |case| &cases[case].prescribed, &mut nodal_rhs, -1.0)?;
    }
    let mut rhs = Mat::<f64>::zeros(n, cases.len());
    for (case, nodal) in nodal_rhs.iter().enumerate() {
        for (node, values) in nodal.iter().enumerate() {
            for dof in Dof::ALL {
                for (equation, coefficient) in system.dofs.expansion(NodeId(node), dof) {
                    rhs[(*equation, case)] += coefficient * values[dof.index()];
                }
            }
        }
    }
    let factor = SparseFactor::cholesky(system.stiffness.as_ref()).map_err(ModelError::from)?;
    let mut solution = rhs.clone();
    factor.solve_in_place(solution.as_mut());
    let product = crate::linalg::symmetric_product(system.stiffness.as_ref(), solution.as_ref());
    let mut displacements = Vec::with_capacity(cases.len());
    let mut residuals = Vec::with_capacity(cases.len());
    for (case, loads) in cases.iter().enumerate() {
        let column: Vec<f64> = (0..n).map(|i| solution[(i, case)]).collect();
        let mut u = system.dofs.expand(&column);
        for (node, values) in u.iter_mut().enumerate() {
            for (value, prescribed) in values.iter_mut().zip(loads.prescribed[node]) {
                *value += prescribed;
            }
        }
        displacements.push(u);
        let (mut difference, mut norm) = (0.0, 0.0);
        for i in 0..n {
            difference += (product[(i, case)] - rhs[(i, case)]).powi(2);
            norm += rhs[(i, case)].powi(2);
        }
        residuals.push(if norm > 0.0 { (difference / norm).sqrt() } else { 0.0 });
    }
    // Residual forces K u − f at every nodal DOF, then followers' carried to their leaders.
    let mut residual: Vec<Vec<[f64; 6]>> =
        cases.iter().map(|case| case.forces.iter().map(|f| f.map(|v| -v)).collect()).collect();
    let all: Vec<usize> = (0..cases.len()).collect();
    apply_stiffness(model, &all, |case| &displacements[case], &mut residual, 1.0)?;
    let order = follower_order(model);
    for forces in residual.iter_mut() {
        for &(index, rigid) in order.iter().rev() {
            if rigid {
                let link = &model.rigid_links[index];
                let follower = std::mem::take(&mut forces[link.follower.0]);
                let f = Vector3::new(follower[0], follower[1], follower[2]);
                let moment = rigid_arm(model, link.leader, link.follower).cross(&f);
                let target = &mut forces[link.leader.0];
                for axis in 0..3 {
                    target[axis] += follower[axis];
                    target[3 + axis] += follower[3 + axis] + moment[axis];
                }
            } else {
                let tie = &model.ties[index];
                for dof in tie.dofs.iter() {
                    let value = std::mem::take(&mut forces[tie.follower.0][dof.index()]);
                    forces[tie.leader.0][dof.index()] += value;
                }
            }
        }
    }
    let mut fixed: Vec<(NodeId, Dof)> = Vec::new();
    let mut seen = vec![[false; 6]; node_count];
    for support in &model.supports {
        for dof in support.fixed.iter() {
            if !seen[support.node.0][dof.index()] {
                seen[support.node.0][dof.index()] = true;
                fixed.push((support.node, dof));
            }
        }
    }
    Ok(displacements
        .into_iter()
        .zip(residuals)
        .zip(residual)
        .map(|((displacements, relative_residual), forces)| CaseSolution {
            reactions: fixed
                .iter()
                .map(|&(node, dof)| Reaction { node, dof, value: forces[node.0][dof.index()] })
                .collect(),
            displacements,
            relative_residual,
        })
        .collect())
}

/// Adds `sign` × K_e u_e of every element to `targets[case]` for the cases listed, with u the
/// nodal field `field(case)`.
fn apply_stiffness<'a>(
    model: &Model,
    which: &[usize],
    field: impl Fn(usize) -> &'a Vec<[f64; 6]>,
    targets: &mut [Vec<[f64; 6]>],
    sign: f64,
) -> Result<(), ModelError> {
    let mut visit = |nodes: &[NodeId], k: &[f64], _m: Option<&[f64]>| {
        let size = 6 * nodes.len();
        for &case in which {
            let u = field(case);
            let local: Vec<f64> = (0..size).map(|b| u[nodes[b / 6].0][b % 6]).collect();
            if local.iter().all(|v| *v == 0.0) {
                continue;
            }
            for a in 0..size {
                let value: f64 = (0..size).map(|b| k[a + size * b] * local[b]).sum();
                targets[case][nodes[a / 6].0][a % 6] += sign * value;
            }
        }
    };
    visit_elements(model, &mut visit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quadrilateral_pressure_integrates_to_the_force_and_first_moment() {
        // A 2 × 1 rectangle with p = x (Pa): total force ∫ x dA = 2, centroid x̄ = 4/3.
        let local = [[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]];
        let values = [-1.0, 1.0, 1.0, -1.0].map(|v: f64| v + 1.0); // p = x + 1 on x ∈ [-1, 1]
        let f = consistent_pressure(&local, &2.0, &values);
        let total: f64 = f.iter().sum();
        assert!((total - 2.0).abs() < 1e-14, "{f:?}");
        // ∫ (x + 1) x dA = ∫ x² dA = (2/3) × 1
        let first: f64 = f.iter().zip(&local).map(|(f, p)| f * p[0]).sum();
        assert!((first - 2.0 / 3.0).abs() < 1e-14, "{f:?}");
    }

    #[test]
    fn triangle_uniform_pressure_is_a_third_per_corner() {
        let f = consistent_pressure(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], &0.5, &[3.0, 3.0, 3.0]);
        for value in f {
            assert!((value - 0.5).abs() < 1e-15);
        }
    }
}
