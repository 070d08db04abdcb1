//! Linear static analysis of a bridge model under named load cases and their factored
//! combinations (`hashi static`).
//!
//! One assembly and one Cholesky factorisation serve every load case
//! ([`hashi_core::fem::solve_load_cases`]); combinations are the factored sums of the cases'
//! results (superposition). Results per case and combination, in SI units and global axes
//! (x along the bridge, y to the left, z up):
//!
//! - at named points: displacements (m) and rotations (rad);
//! - at every DOF a support fixes: the reaction (N or N m, the force the support applies to the
//!   structure), and their sum (N) in x, y, z;
//! - per beam: the local end forces (N, V_y, V_z, T, M_y, M_z at end A, then at end B; N and
//!   N m, acting on the element, local axes) = K_l t u minus the element's own loads (line loads
//!   and self-weight), so exact for the Euler-Bernoulli beam under uniform loads;
//! - per shell: the stress resultants at the element centre (N/m, N m/m; reference axis the
//!   global x projected on the facet; see [`hashi_core::fem::ShellResultants`]).

use std::collections::BTreeMap;

use hashi_core::fem::{
    Dof, LoadCase, LoadError, Model, ModelError, NodeId, assemble, assemble_loads, beam_end_force_matrices,
    shell_resultant_operator, solve_load_cases,
};
use hashi_input::model_file::GeneratedBridge;
use hashi_input::scenario::{Quantity, Scenario, quantity_unit};
use serde::Serialize;

/// The layout version of `results.json`.
pub const STATIC_SCHEMA_VERSION: u32 = 1;

/// A named load case.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedLoadCase {
    /// Its name (unique in the request).
    pub name: String,
    /// The loads.
    pub case: LoadCase,
}

/// A named combination: factors on load cases (indices into [`StaticRequest::cases`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedCombination {
    /// Its name (unique among cases and combinations).
    pub name: String,
    /// (case index, factor) pairs.
    pub factors: Vec<(usize, f64)>,
}

/// What to solve and report.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StaticRequest {
    /// Load cases.
    pub cases: Vec<NamedLoadCase>,
    /// Combinations.
    pub combinations: Vec<NamedCombination>,
    /// Named output points (name, node).
    pub points: Vec<(String, NodeId)>,
    /// Report every beam's end forces.
    pub beam_forces: bool,
    /// Report every shell's stress resultants.
    pub shell_resultants: bool,
    /// Transit outputs to evaluate under every case and combination.
    pub outputs: Vec<StaticOutput>,
}

/// A transit output (`[[outputs]]` of a scenario) as a static case reads it, in the
/// transit's own definition and sign convention.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticOutput {
    /// Its name.
    pub name: String,
    /// Its quantity's scenario name (`displacement`, `reaction`, `bending_moment`, ...).
    pub quantity: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// How it is read from a solution.
    pub probe: OutputProbe,
}

/// How a [`StaticOutput`] is read from a static solution.
#[derive(Clone, Debug, PartialEq)]
pub enum OutputProbe {
    /// Σ weight × u[node][dof] (m): a deck point through the deck's interpolation, or a node.
    Displacement(Vec<(NodeId, Dof, f64)>),
    /// Σ of the reactions (N) at these restrained (node, DOF) of a support line.
    Reaction(Vec<(NodeId, Dof)>),
    /// `sign` × local end-force component `component` of beam `beam` at end `end` (0 = A, 1 =
    /// B) (N or N m).
    BeamEnd {
        /// The beam.
        beam: usize,
        /// 0 = A, 1 = B.
        end: usize,
        /// 0..6: N, V_y, V_z, T, M_y, M_z.
        component: usize,
        /// The transit's sign convention (sagging moment, V = R_A − loads to the left, tension).
        sign: f64,
    },
    /// `sign` × resultant `index` (in [`hashi_core::fem::ShellResultant::ALL`]'s order) of shell
    /// `shell` at its centre (N/m, N m/m).
    Shell {
        /// The shell.
        shell: usize,
        /// The resultant's index.
        index: usize,
        /// The deck's sign convention (sagging-positive plate moments, upward shear).
        sign: f64,
    },
}

/// A transit output's value under a case or combination.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputResult {
    /// The output's name.
    pub name: String,
    /// Its quantity.
    pub quantity: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// The value (SI, the transit's sign convention).
    pub value: f64,
}

/// Why a static analysis failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StaticError {
    /// The model is invalid or singular.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A load case's loads are invalid.
    #[error("load case `{case}`: {error}")]
    Load {
        /// The case.
        case: String,
        /// What is wrong.
        error: LoadError,
    },
    /// A combination names a case that does not exist.
    #[error("combination `{combination}`: load case {case} does not exist")]
    NoSuchCase {
        /// The combination.
        combination: String,
        /// The index asked.
        case: usize,
    },
    /// A point's node is not in the model.
    #[error("point `{point}`: node {node} does not exist")]
    NoSuchNode {
        /// The point.
        point: String,
        /// The node.
        node: NodeId,
    },
    /// No load case.
    #[error("no load case to solve")]
    NoCases,
}

/// Results at a named point.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PointResult {
    /// Its name.
    pub name: String,
    /// The model node (0-based).
    pub node: usize,
    /// (ux, uy, uz) (m, global axes, z up).
    pub displacement_m: [f64; 3],
    /// (rx, ry, rz) (rad, right-handed about the global axes).
    pub rotation_rad: [f64; 3],
}

/// A support reaction.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReactionResult {
    /// The model node (0-based).
    pub node: usize,
    /// The DOF (`ux` ... `rz`).
    pub dof: String,
    /// Force (N) or moment (N m) the support applies to the structure, global axes.
    pub value: f64,
}

/// A beam's end forces.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BeamForces {
    /// Index into the model's beams.
    pub beam: usize,
    /// (N, V_y, V_z, T, M_y, M_z) at end A (N, N m; on the element, local axes).
    pub end_a: [f64; 6],
    /// The same at end B.
    pub end_b: [f64; 6],
}

/// A shell's stress resultants at its centre.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ShellResult {
    /// Index into the model's shells.
    pub shell: usize,
    /// (N_x, N_y, N_xy) (N/m).
    pub membrane_forces: [f64; 3],
    /// (M_x, M_y, M_xy) (N m/m, ∫σ z dz: M_x > 0 stretches the +n face).
    pub bending_moments: [f64; 3],
    /// (Q_x, Q_y) (N/m), absent for triangles.
    pub transverse_shear: Option<[f64; 2]>,
}

/// The results of one load case or combination.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaseResult {
    /// Name of the case or combination.
    pub name: String,
    /// `case` or `combination`.
    pub kind: &'static str,
    /// Combinations: the factors by case name.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub factors: BTreeMap<String, f64>,
    /// Named points.
    pub points: Vec<PointResult>,
    /// Every support reaction.
    pub reactions: Vec<ReactionResult>,
    /// Sum of the reaction forces (N) in x, y, z.
    pub reaction_sum_n: [f64; 3],
    /// Sum of the applied forces (N) in x, y, z (nodal, pressure, line and gravity loads; for
    /// combinations the factored sum). Equilibrium: reaction_sum_n + applied_sum_n = 0.
    pub applied_sum_n: [f64; 3],
    /// Beam end forces (when asked).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub beam_forces: Vec<BeamForces>,
    /// Shell resultants (when asked).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub shell_resultants: Vec<ShellResult>,
    /// The transit outputs of a scenario file, as the transit defines them.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub outputs: Vec<OutputResult>,
    /// Relative residual of the solve (cases; for combinations the largest of their cases').
    pub relative_residual: f64,
    /// Every node's (ux, uy, uz, rx, ry, rz) (m, rad; global axes), for the VTK writer; not in
    /// `results.json` (the named points are).
    #[serde(skip)]
    pub nodal_displacements: Vec<[f64; 6]>,
}

/// The results of a static analysis.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StaticResults {
    /// [`STATIC_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Title of the model.
    pub title: String,
    /// Units of every quantity, by field name.
    pub units: BTreeMap<&'static str, &'static str>,
    /// Number of free equations solved.
    pub equations: usize,
    /// The load cases, then the combinations.
    pub results: Vec<CaseResult>,
    /// The scenario's outputs that have no static value (velocities and accelerations).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub outputs_without_static_value: Vec<String>,
}

impl StaticResults {
    /// The result named `name` (case or combination).
    pub fn get(&self, name: &str) -> Option<&CaseResult> {
        self.results.iter().find(|result| result.name == name)
    }
}

impl CaseResult {
    /// The result at point `name`.
    pub fn point(&self, name: &str) -> Option<&PointResult> {
        self.points.iter().find(|point| point.name == name)
    }

    /// The reaction at `node`, `dof`, if that DOF is fixed.
    pub fn reaction(&self, node: NodeId, dof: Dof) -> Option<f64> {
        self.reactions.iter().find(|r| r.node == node.0 && r.dof == dof.short_name()).map(|r| r.value)
    }
}

fn units() -> BTreeMap<&'static str, &'static str> {
    BTreeMap::from([
        ("displacement_m", "m"),
        ("rotation_rad", "rad"),
        ("reactions.value", "N (ux, uy, uz) or N m (rx, ry, rz)"),
        ("reaction_sum_n", "N"),
        ("applied_sum_n", "N"),
        ("beam_forces", "N (N, V_y, V_z) and N m (T, M_y, M_z), local axes"),
        ("membrane_forces", "N/m"),
        ("bending_moments", "N m/m"),
        ("transverse_shear", "N/m"),
    ])
}

/// Solves every load case of `request` on `model` (one factorisation) and forms the
/// combinations by superposition.
pub fn solve_statics(model: &Model, title: &str, request: &StaticRequest) -> Result<StaticResults, StaticError> {
    if request.cases.is_empty() {
        return Err(StaticError::NoCases);
    }
    for (name, node) in &request.points {
        if node.0 >= model.node_count() {
            return Err(StaticError::NoSuchNode { point: name.clone(), node: *node });
        }
    }
    for combination in &request.combinations {
        if let Some((case, _)) = combination.factors.iter().find(|(case, _)| *case >= request.cases.len()) {
            return Err(StaticError::NoSuchCase { combination: combination.name.clone(), case: *case });
        }
    }
    let system = assemble(model)?;
    let loads = request
        .cases
        .iter()
        .map(|named| {
            assemble_loads(model, &named.case).map_err(|error| StaticError::Load { case: named.name.clone(), error })
        })
        .collect::<Result<Vec<_>, _>>()?;
    // The loads were checked case by case above; the solve itself fails only on the model.
    let solutions = solve_load_cases(model, &system, &loads).map_err(|error| match error {
        LoadError::Model(error) => StaticError::Model(error),
        error => StaticError::Load { case: "(all cases)".to_string(), error },
    })?;

    // Element operators once.
    let needs_beams = request.outputs.iter().any(|o| matches!(o.probe, OutputProbe::BeamEnd { .. }));
    let needs_shells = request.outputs.iter().any(|o| matches!(o.probe, OutputProbe::Shell { .. }));
    let beam_matrices = if request.beam_forces || needs_beams {
        model
            .beams
            .iter()
            .enumerate()
            .map(|(index, beam)| {
                beam_end_force_matrices(model, beam)
                    .map(|(k, _, _)| k)
                    .ok_or(ModelError::OrientationParallelToAxis { entity: hashi_core::fem::Entity::Beam(index) })
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        Vec::new()
    };
    let shell_operators = if request.shell_resultants || needs_shells {
        model
            .shells
            .iter()
            .enumerate()
            .map(|(index, shell)| {
                let positions: Vec<[f64; 3]> = shell.nodes.as_slice().iter().map(|n| model.position(*n)).collect();
                shell_resultant_operator(&positions, &shell.section, [1.0, 0.0, 0.0]).map_err(|_| {
                    StaticError::Model(ModelError::AxisNormalToShell {
                        shell: index,
                        field: "reference axis (global x)",
                    })
                })
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        Vec::new()
    };

    let mut results = Vec::with_capacity(request.cases.len() + request.combinations.len());
    for ((named, solution), assembled) in request.cases.iter().zip(&solutions).zip(&loads) {
        let u = &solution.displacements;
        let points = request
            .points
            .iter()
            .map(|(name, node)| {
                let d = u[node.0];
                PointResult {
                    name: name.clone(),
                    node: node.0,
                    displacement_m: [d[0], d[1], d[2]],
                    rotation_rad: [d[3], d[4], d[5]],
                }
            })
            .collect();
        let reactions: Vec<ReactionResult> = solution
            .reactions
            .iter()
            .map(|r| ReactionResult { node: r.node.0, dof: r.dof.short_name().to_string(), value: r.value })
            .collect();
        let mut applied_sum_n = [0.0; 3];
        for f in &assembled.forces {
            for axis in 0..3 {
                applied_sum_n[axis] += f[axis];
            }
        }
        let beam_forces: Vec<BeamForces> = beam_matrices
            .iter()
            .enumerate()
            .map(|(index, k)| {
                let beam = &model.beams[index];
                let ue: [f64; 12] = std::array::from_fn(|c| u[beam.nodes[c / 6].0][c % 6]);
                let f: [f64; 12] = std::array::from_fn(|r| (0..12).map(|c| k[(r, c)] * ue[c]).sum());
                let fixed = assembled.beam_fixed_end[index];
                BeamForces {
                    beam: index,
                    end_a: std::array::from_fn(|c| f[c] - fixed[c]),
                    end_b: std::array::from_fn(|c| f[6 + c] - fixed[6 + c]),
                }
            })
            .collect();
        let shell_resultants: Vec<ShellResult> = shell_operators
            .iter()
            .enumerate()
            .map(|(index, operator)| {
                let ue: Vec<f64> = model.shells[index].nodes.as_slice().iter().flat_map(|n| u[n.0]).collect();
                let r = operator.apply(&ue);
                ShellResult {
                    shell: index,
                    membrane_forces: r.membrane_forces,
                    bending_moments: r.bending_moments,
                    transverse_shear: r.transverse_shear,
                }
            })
            .collect();
        let outputs = request
            .outputs
            .iter()
            .map(|output| OutputResult {
                name: output.name.clone(),
                quantity: output.quantity,
                unit: output.unit,
                value: probe_value(&output.probe, u, &reactions, &beam_forces, &shell_resultants),
            })
            .collect();
        let (beam_forces, shell_resultants) = (
            if request.beam_forces { beam_forces } else { Vec::new() },
            if request.shell_resultants { shell_resultants } else { Vec::new() },
        );
        results.push(CaseResult {
            name: named.name.clone(),
            kind: "case",
            factors: BTreeMap::new(),
            points,
            reaction_sum_n: reaction_sum(&reactions),
            reactions,
            applied_sum_n,
            beam_forces,
            shell_resultants,
            outputs,
            relative_residual: solution.relative_residual,
            nodal_displacements: u.clone(),
        });
    }
    for combination in &request.combinations {
        results.push(combine(&results[..request.cases.len()], combination, request));
    }
    Ok(StaticResults {
        schema_version: STATIC_SCHEMA_VERSION,
        title: title.to_string(),
        units: units(),
        equations: system.dofs.equation_count(),
        results,
        outputs_without_static_value: Vec::new(),
    })
}

/// The value of `probe` from a case's displacements, reactions and element results.
fn probe_value(
    probe: &OutputProbe,
    u: &[[f64; 6]],
    reactions: &[ReactionResult],
    beams: &[BeamForces],
    shells: &[ShellResult],
) -> f64 {
    match probe {
        OutputProbe::Displacement(weights) => weights.iter().map(|(node, dof, w)| w * u[node.0][dof.index()]).sum(),
        OutputProbe::Reaction(dofs) => reactions
            .iter()
            .filter(|r| dofs.iter().any(|(node, dof)| r.node == node.0 && r.dof == dof.short_name()))
            .map(|r| r.value)
            .sum(),
        OutputProbe::BeamEnd { beam, end, component, sign } => {
            let forces = &beams[*beam];
            sign * if *end == 0 { forces.end_a[*component] } else { forces.end_b[*component] }
        }
        OutputProbe::Shell { shell, index, sign } => {
            let r = &shells[*shell];
            let all = [
                r.membrane_forces[0],
                r.membrane_forces[1],
                r.membrane_forces[2],
                r.bending_moments[0],
                r.bending_moments[1],
                r.bending_moments[2],
                r.transverse_shear.map_or(f64::NAN, |q| q[0]),
                r.transverse_shear.map_or(f64::NAN, |q| q[1]),
            ];
            sign * all[*index]
        }
    }
}

fn reaction_sum(reactions: &[ReactionResult]) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for r in reactions {
        match r.dof.as_str() {
            "ux" => sum[0] += r.value,
            "uy" => sum[1] += r.value,
            "uz" => sum[2] += r.value,
            _ => {}
        }
    }
    sum
}

/// The factored sum of the cases' results.
fn combine(cases: &[CaseResult], combination: &NamedCombination, request: &StaticRequest) -> CaseResult {
    let mut out = CaseResult {
        name: combination.name.clone(),
        kind: "combination",
        factors: BTreeMap::new(),
        points: cases[0]
            .points
            .iter()
            .map(|p| PointResult { displacement_m: [0.0; 3], rotation_rad: [0.0; 3], ..p.clone() })
            .collect(),
        reactions: cases[0].reactions.iter().map(|r| ReactionResult { value: 0.0, ..r.clone() }).collect(),
        reaction_sum_n: [0.0; 3],
        applied_sum_n: [0.0; 3],
        beam_forces: cases[0]
            .beam_forces
            .iter()
            .map(|b| BeamForces { end_a: [0.0; 6], end_b: [0.0; 6], ..b.clone() })
            .collect(),
        shell_resultants: cases[0]
            .shell_resultants
            .iter()
            .map(|s| ShellResult {
                membrane_forces: [0.0; 3],
                bending_moments: [0.0; 3],
                transverse_shear: s.transverse_shear.map(|_| [0.0; 2]),
                ..s.clone()
            })
            .collect(),
        outputs: cases[0].outputs.iter().map(|o| OutputResult { value: 0.0, ..o.clone() }).collect(),
        relative_residual: 0.0,
        nodal_displacements: vec![[0.0; 6]; cases[0].nodal_displacements.len()],
    };
    fn add<const N: usize>(target: &mut [f64; N], source: &[f64; N], factor: f64) {
        for (t, s) in target.iter_mut().zip(source) {
            *t += factor * s;
        }
    }
    for &(index, factor) in &combination.factors {
        let case = &cases[index];
        *out.factors.entry(request.cases[index].name.clone()).or_default() += factor;
        for (target, source) in out.points.iter_mut().zip(&case.points) {
            add(&mut target.displacement_m, &source.displacement_m, factor);
            add(&mut target.rotation_rad, &source.rotation_rad, factor);
        }
        for (target, source) in out.reactions.iter_mut().zip(&case.reactions) {
            target.value += factor * source.value;
        }
        add(&mut out.reaction_sum_n, &case.reaction_sum_n, factor);
        add(&mut out.applied_sum_n, &case.applied_sum_n, factor);
        for (target, source) in out.beam_forces.iter_mut().zip(&case.beam_forces) {
            add(&mut target.end_a, &source.end_a, factor);
            add(&mut target.end_b, &source.end_b, factor);
        }
        for (target, source) in out.shell_resultants.iter_mut().zip(&case.shell_resultants) {
            add(&mut target.membrane_forces, &source.membrane_forces, factor);
            add(&mut target.bending_moments, &source.bending_moments, factor);
            if let (Some(t), Some(s)) = (target.transverse_shear.as_mut(), source.transverse_shear.as_ref()) {
                add(t, s, factor);
            }
        }
        for (target, source) in out.outputs.iter_mut().zip(&case.outputs) {
            target.value += factor * source.value;
        }
        out.relative_residual = out.relative_residual.max(case.relative_residual);
        for (target, source) in out.nodal_displacements.iter_mut().zip(&case.nodal_displacements) {
            add(target, source, factor);
        }
    }
    out
}

/// A solved static file: its bridge (for the VTK writer) and the results.
#[derive(Clone, Debug)]
pub struct StaticRun {
    /// The bridge the file describes.
    pub bridge: hashi_input::model_file::GeneratedBridge,
    /// The results of its cases and combinations.
    pub results: StaticResults,
}

/// Reads a model or scenario file with `[[load_cases]]` and solves it (beam forces and shell
/// resultants included).
pub fn run_static_file(path: &std::path::Path) -> Result<StaticRun, StaticFileError> {
    let input = hashi_input::static_loads::load_static_file(path)?;
    let (outputs, outputs_without_static_value) = if input.scenario {
        static_outputs(&hashi_input::scenario::load_scenario(path)?)?
    } else {
        (Vec::new(), Vec::new())
    };
    let request = StaticRequest {
        cases: input.cases.into_iter().map(|(name, case)| NamedLoadCase { name, case }).collect(),
        combinations: input
            .combinations
            .into_iter()
            .map(|(name, factors)| NamedCombination { name, factors })
            .collect(),
        points: input.points,
        beam_forces: true,
        shell_resultants: true,
        outputs,
    };
    let mut results = solve_statics(input.bridge.model(), &input.title, &request)?;
    results.outputs_without_static_value = outputs_without_static_value;
    Ok(StaticRun { bridge: input.bridge, results })
}

/// The scenario's `[[outputs]]` as static probes, in the transit's definitions (see
/// `transit_run::static_response`), and the names of those without a static value
/// (velocities and accelerations).
pub fn static_outputs(scenario: &Scenario) -> Result<(Vec<StaticOutput>, Vec<String>), StaticError> {
    let model = scenario.bridge.model();
    let deck = scenario.bridge.deck_without_modes().ok();
    let mut outputs = Vec::new();
    let mut without = Vec::new();
    for output in &scenario.outputs {
        let quantity = output.quantity.name();
        let probe = match (output.quantity, &scenario.bridge) {
            (Quantity::Velocity | Quantity::Acceleration, _) => None,
            (_, bridge) if output.support.is_some() => output.support.map(|at| {
                let (_, restrained) = crate::transit_run::restrained_supports(bridge, at);
                OutputProbe::Reaction(restrained.into_iter().map(|(_, node)| (node, at.dof)).collect())
            }),
            (Quantity::Displacement, _) => match output.node {
                Some((node, dof)) => Some(OutputProbe::Displacement(vec![(node, dof, 1.0)])),
                None => {
                    deck.as_ref().and_then(|deck| deck.nodal_weights(output.x, output.y)).map(OutputProbe::Displacement)
                }
            },
            (Quantity::DeckResultant(resultant), _) => output.shell.map(|shell| OutputProbe::Shell {
                shell,
                index: resultant.index(),
                sign: crate::transit_run::deck_resultant_sign(model, shell, resultant),
            }),
            (quantity, GeneratedBridge::Beam(beam)) => output.section.and_then(|(segment, end)| {
                let (component, sign) = crate::transit_run::section_component(quantity, end);
                let ends = [beam.axis_nodes[segment], beam.axis_nodes[segment + 1]];
                let index = model.beams.iter().position(|b| b.nodes == ends)?;
                Some(OutputProbe::BeamEnd { beam: index, end, component, sign })
            }),
            (quantity, _) => output.member.map(|(beam, end)| {
                let (component, sign) = crate::transit_run::section_component(quantity, end);
                OutputProbe::BeamEnd { beam, end, component, sign }
            }),
        };
        match probe {
            Some(probe) => {
                outputs.push(StaticOutput { name: output.name.clone(), quantity, unit: quantity_unit(quantity), probe })
            }
            None => without.push(output.name.clone()),
        }
    }
    Ok((outputs, without))
}

/// A static file that could not be read or solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StaticFileError {
    /// The file is invalid (located).
    #[error(transparent)]
    Input(#[from] hashi_input::InputError),
    /// The analysis failed.
    #[error(transparent)]
    Static(#[from] StaticError),
}
