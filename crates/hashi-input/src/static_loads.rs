//! Static load cases of a model or scenario file (`hashi static`): `[[load_cases]]` and
//! `[[combinations]]`, validated against the generated bridge into
//! [`hashi_core::fem::LoadCase`]s. Units SI, global axes x along the bridge, y left, z up.
//!
//! ```toml
//! [[load_cases]]
//! name = "dead"
//! self_weight = true                          # gravity (0, 0, -9.81) m/s² on all mass
//! # self_weight = { gravity_m_per_s2 = [0.0, 0.0, -9.81] }
//!
//! [[load_cases]]
//! name = "surfacing"
//! # traction (Pa per unit facet area) positive along `direction`: "normal" (the facet's +n),
//! # "global_x", "global_y", "global_z" or a vector [dx, dy, dz]; optional linear variation
//! # p(x) = value_pa + gradient_pa_per_m · x at the nodes (interpolated by the shape functions).
//! pressure = [{ group = "deck", value_pa = -2500.0, direction = "global_z" }]
//! # beams of a group ("all": every beam), force per length (N/m), axes "global" or "local":
//! line_loads = [{ group = "all", force_n_per_m = [0.0, 0.0, -1.0e4], axes = "global" }]
//! # at a named point (`point`), a model node (`node`, 0-based) or, on a continuous beam, the
//! # axis node nearest `x_m`; force (N) and moment (N m), global axes:
//! nodal_loads = [{ point = "centre", force_n = [0.0, 0.0, -1.0e5], moment_nm = [0.0, 0.0, 0.0] }]
//! # every node of bearing line / support group `support` (0-based) whose `dof` a support fixes:
//! settlements = [{ support = 1, dof = "uz", displacement_m = -0.01 }]  # or rotation_rad
//! # vehicles standing on the deck: static wheel loads at the tyres, spread as in transits;
//! # model as in [[vehicles]], position_m = x of the reference point, direction "increasing"
//! # (front towards +x, default) or "decreasing":
//! vehicles = [{ model = { kind = "preset", name = "kim2003-three-axle" }, position_m = 12.0,
//!               lateral_offset_m = 1.8 }]
//!
//! [[combinations]]
//! name = "ULS"
//! factors = { dead = 1.35, surfacing = 1.5 }
//! ```
//!
//! Group names: a mesh bridge's shell and beam groups, `deck` (the deck shells of a girder or
//! mesh bridge), `all` (every shell or beam). Named points: a mesh's `[[bridge.mesh.points]]`,
//! a girder bridge's output points, and on a continuous beam `span1-mid`, `span2-mid`, ...
//! (the axis node nearest each span's middle).

use std::collections::BTreeMap;
use std::path::Path;

use hashi_core::fem::{
    Dof, LineLoad, LineLoadAxes, LoadCase, Model, NodalLoad, NodeId, PressureDirection, PressureLoad, PressureValue,
    STANDARD_GRAVITY, Settlement,
};
use serde::Deserialize;

use hashi_core::fem::BeamPointLoad;
use hashi_core::interaction::{Deck, Direction, SpeedProfile, Traveller};

use crate::error::InputError;
use crate::model_file::{Context, GeneratedBridge};

/// A load case as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCaseInput {
    /// Its name.
    pub name: String,
    /// Gravity on all mass.
    pub self_weight: Option<SelfWeightInput>,
    /// Shell pressures.
    #[serde(default)]
    pub pressure: Vec<PressureInput>,
    /// Beam line loads.
    #[serde(default)]
    pub line_loads: Vec<LineLoadInput>,
    /// Nodal forces and moments.
    #[serde(default)]
    pub nodal_loads: Vec<NodalLoadInput>,
    /// Support settlements.
    #[serde(default)]
    pub settlements: Vec<SettlementInput>,
    /// Vehicles standing on the deck.
    #[serde(default)]
    pub vehicles: Vec<StandingVehicleInput>,
}

/// A vehicle standing on the deck as written: its static wheel loads W_j (N, downward) at its
/// tyres' contact points, each spread to the deck's nodes by the deck's own interpolation (the
/// distribution ψ a transit uses: Hermite on a beam axis with the eccentricity as a twisting
/// moment, bilinear on a girder bridge's deck grid, the shells' shape functions on a mesh
/// deck), as consistent nodal loads −W_j ψ.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StandingVehicleInput {
    /// The model, as in a scenario's `[[vehicles]]` (`moving_force`, `sprung_mass`, `preset`,
    /// `file`).
    pub model: crate::scenario::VehicleModelInput,
    /// x (m) of the vehicle's reference point (as a transit's `start_m` at t = 0).
    pub position_m: f64,
    /// y (m, left of +x positive) of its centre line.
    #[serde(default)]
    pub lateral_offset_m: f64,
    /// Which way it faces (default `increasing`: its front towards +x).
    #[serde(default)]
    pub direction: crate::scenario::DirectionInput,
}

/// `self_weight = true` or `{ gravity_m_per_s2 = [gx, gy, gz] }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum SelfWeightInput {
    /// Standard gravity (0, 0, −9.81) m/s² when true.
    Flag(bool),
    /// A gravity vector.
    Gravity(GravityInput),
}

/// A gravity vector as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GravityInput {
    /// (gx, gy, gz) (m/s², global axes).
    pub gravity_m_per_s2: [f64; 3],
}

/// A pressure direction as written: a name or a vector.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum DirectionInput {
    /// `normal`, `global_x`, `global_y`, `global_z`.
    Named(String),
    /// A global vector.
    Vector([f64; 3]),
}

fn default_direction() -> DirectionInput {
    DirectionInput::Named("normal".to_string())
}

/// A pressure as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressureInput {
    /// The shell group.
    pub group: String,
    /// Traction (Pa) along `direction` (at the global origin if a gradient is given).
    pub value_pa: f64,
    /// Direction (default `normal`).
    #[serde(default = "default_direction")]
    pub direction: DirectionInput,
    /// Linear variation (Pa/m, global axes).
    pub gradient_pa_per_m: Option<[f64; 3]>,
}

fn default_group() -> String {
    "all".to_string()
}

/// Axes of a line load as written.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxesInput {
    /// Global.
    #[default]
    Global,
    /// The beam's local axes.
    Local,
}

/// A line load as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineLoadInput {
    /// The beam group (default `all`).
    #[serde(default = "default_group")]
    pub group: String,
    /// Force per length (N/m).
    pub force_n_per_m: [f64; 3],
    /// Axes (default `global`).
    #[serde(default)]
    pub axes: AxesInput,
}

/// A nodal load as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodalLoadInput {
    /// A named point.
    pub point: Option<String>,
    /// A model node (0-based).
    pub node: Option<usize>,
    /// On a continuous beam: the axis node nearest this x (m).
    pub x_m: Option<f64>,
    /// Force (N), global axes.
    #[serde(default)]
    pub force_n: [f64; 3],
    /// Moment (N m), global axes.
    #[serde(default)]
    pub moment_nm: [f64; 3],
}

/// A settlement as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SettlementInput {
    /// Bearing line or support group (0-based).
    pub support: usize,
    /// `ux` ... `rz`.
    pub dof: String,
    /// For translations (m).
    pub displacement_m: Option<f64>,
    /// For rotations (rad).
    pub rotation_rad: Option<f64>,
}

/// A combination as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CombinationInput {
    /// Its name.
    pub name: String,
    /// Factor per load-case name.
    pub factors: BTreeMap<String, f64>,
}

/// A validated static input.
#[derive(Clone, Debug)]
pub struct StaticInput {
    /// Title.
    pub title: String,
    /// The bridge.
    pub bridge: GeneratedBridge,
    /// (name, loads) per case.
    pub cases: Vec<(String, LoadCase)>,
    /// (name, (case index, factor)) per combination.
    pub combinations: Vec<(String, Vec<(usize, f64)>)>,
    /// Named output points.
    pub points: Vec<(String, NodeId)>,
    /// Whether the file is a scenario (it has `[[vehicles]]`), whose `[[outputs]]` a static
    /// analysis reports too.
    pub scenario: bool,
}

/// The top-level keys a static file may have besides a model file's or a scenario's.
#[derive(Clone, Debug, Deserialize)]
struct StaticKeys {
    #[serde(default)]
    title: String,
    #[serde(default)]
    load_cases: Vec<LoadCaseInput>,
    #[serde(default)]
    combinations: Vec<CombinationInput>,
}

/// Reads a model or scenario file with `[[load_cases]]`.
pub fn load_static_file(path: &Path) -> Result<StaticInput, InputError> {
    let source = crate::error::read_input(path)?;
    parse_static_file(path, &source)
}

/// Parses model-file or scenario text with `[[load_cases]]`; `path` names it in errors.
pub fn parse_static_file(path: &Path, source: &str) -> Result<StaticInput, InputError> {
    // The bridge part as a model file or a scenario (both accept `load_cases` and
    // `combinations`); a scenario's traffic is not needed for statics and not validated here.
    let document: toml::Table = crate::error::parse_toml(path, source)?;
    let context = Context { file: path, source };
    let keys: StaticKeys = crate::error::parse_toml(path, source)?;
    let bridge = if document.contains_key("vehicles") {
        let file: crate::scenario::ScenarioFile = crate::error::parse_toml(path, source)?;
        crate::model_file::validate_model_bridge(&context, &file.bridge, &file.modes, file.damping.as_ref())?.0
    } else {
        crate::model_file::parse_model_file(path, source)?.bridge
    };
    if keys.load_cases.is_empty() {
        return Err(context.error("load_cases", "no `[[load_cases]]`: give at least one load case"));
    }
    let points = named_points(&bridge);
    // Built on the first standing vehicle (without modes: for its nodal weights alone).
    let mut deck: Option<Box<dyn Deck>> = None;
    let mut cases = Vec::with_capacity(keys.load_cases.len());
    for (index, input) in keys.load_cases.iter().enumerate() {
        let base = format!("load_cases[{index}]");
        crate::scenario::check_identifier(&context, &format!("{base}.name"), &input.name, "a load case")?;
        if input.name.is_empty() || cases.iter().any(|(name, _): &(String, LoadCase)| *name == input.name) {
            return Err(context.error(
                &format!("{base}.name"),
                format!("load case names must be unique and non-empty: `{}`", input.name),
            ));
        }
        let mut case = validate_case(&context, &base, input, &bridge, &points)?;
        for (vehicle_index, vehicle) in input.vehicles.iter().enumerate() {
            let field = format!("{base}.vehicles[{vehicle_index}]");
            let deck = match &deck {
                Some(deck) => deck,
                None => deck.insert(static_deck(&context, &bridge)?),
            };
            standing_vehicle_loads(&context, &field, vehicle, &bridge, deck.as_ref(), &mut case)?;
        }
        cases.push((input.name.clone(), case));
    }
    let mut combinations = Vec::with_capacity(keys.combinations.len());
    for (index, input) in keys.combinations.iter().enumerate() {
        let base = format!("combinations[{index}]");
        crate::scenario::check_identifier(&context, &format!("{base}.name"), &input.name, "a combination")?;
        let taken = cases.iter().any(|(name, _)| *name == input.name)
            || combinations.iter().any(|(name, _): &(String, Vec<(usize, f64)>)| *name == input.name);
        if input.name.is_empty() || taken {
            return Err(context.error(
                &format!("{base}.name"),
                format!(
                    "combination names must be non-empty and differ from every case and combination: `{}`",
                    input.name
                ),
            ));
        }
        if input.factors.is_empty() {
            return Err(context.error(&format!("{base}.factors"), "give at least one factor"));
        }
        let mut factors = Vec::new();
        for (name, factor) in &input.factors {
            let field = format!("{base}.factors.{name}");
            let Some(case) = cases.iter().position(|(case, _)| case == name) else {
                let known: Vec<&str> = cases.iter().map(|(name, _)| name.as_str()).collect();
                return Err(context.error(&field, format!("no load case `{name}` (cases: {})", known.join(", "))));
            };
            if !factor.is_finite() {
                return Err(context.error(&field, "the factor must be a finite number"));
            }
            factors.push((case, *factor));
        }
        combinations.push((input.name.clone(), factors));
    }
    let scenario = document.contains_key("vehicles");
    Ok(StaticInput { title: keys.title, bridge, cases, combinations, points, scenario })
}

/// The bridge's named points: mesh points, girder output points, or the mid-span axis nodes of
/// a continuous beam (`span1-mid`, ...).
pub fn named_points(bridge: &GeneratedBridge) -> Vec<(String, NodeId)> {
    match bridge {
        GeneratedBridge::Mesh(mesh) => mesh.output_points.iter().map(|(name, node)| (name.clone(), *node)).collect(),
        GeneratedBridge::Girder(girder) => {
            girder.output_points.iter().map(|(name, node)| (name.clone(), *node)).collect()
        }
        GeneratedBridge::Beam(beam) => beam
            .support_positions
            .windows(2)
            .enumerate()
            .map(|(span, ends)| (format!("span{}-mid", span + 1), nearest_axis_node(beam, 0.5 * (ends[0] + ends[1]))))
            .collect(),
    }
}

/// The bridge's deck for static wheel loads (no modes).
fn static_deck(context: &Context<'_>, bridge: &GeneratedBridge) -> Result<Box<dyn Deck>, InputError> {
    bridge.deck_without_modes().map_err(|error| match error {
        crate::model_file::DeckError::Model(error) => context.error("bridge", error.to_string()),
        error => context.error("bridge.mesh.deck_group", error.to_string()),
    })
}

/// Adds to `case` the consistent nodal loads of a standing vehicle's static wheel loads (see
/// [`StandingVehicleInput`]): on a beam bridge as a point load inside the axis element holding
/// the tyre (so that element's end forces include its fixed-end share), on shell decks as
/// nodal loads. A tyre off the deck or outside its carriageway is an error naming the tyre and
/// where it is.
fn standing_vehicle_loads(
    context: &Context<'_>,
    field: &str,
    input: &StandingVehicleInput,
    bridge: &GeneratedBridge,
    deck: &dyn Deck,
    case: &mut LoadCase,
) -> Result<(), InputError> {
    check_finite(context, &format!("{field}.position_m"), &[input.position_m])?;
    check_finite(context, &format!("{field}.lateral_offset_m"), &[input.lateral_offset_m])?;
    let model = crate::scenario::vehicle_model(context, &input.model, &|key| format!("{field}.{key}"))?;
    let direction = match input.direction {
        crate::scenario::DirectionInput::Increasing => Direction::Increasing,
        crate::scenario::DirectionInput::Decreasing => Direction::Decreasing,
    };
    let traveller = Traveller {
        vehicle: model.transit_vehicle(),
        start_position: input.position_m,
        speed: SpeedProfile::Constant(0.0),
        direction,
        lateral_offset: input.lateral_offset_m,
    };
    let names = model.tyre_names();
    let mut loads: BTreeMap<usize, [f64; 6]> = BTreeMap::new();
    for (index, tyre) in traveller.vehicle.tyres.iter().enumerate() {
        let (x, y) = traveller.tyre_position(tyre, 0.0);
        let name = names.get(index).map_or_else(|| format!("{index}"), |name| name.clone());
        let off = |why: String| {
            context.error(&format!("{field}.position_m"), format!("tyre `{name}` at x = {x} m, y = {y} m is {why}"))
        };
        if let Some((lower, upper)) = deck.extent_y()
            && !(y >= lower && y <= upper)
        {
            return Err(off(format!("outside the carriageway y = {lower}..{upper} m")));
        }
        let (first, last) = deck.extent_x();
        let off_deck = || off(format!("off the deck (x = {first}..{last} m)"));
        if let GeneratedBridge::Beam(beam) = bridge {
            let (segment, weights) = deck.element_weights(x, y).ok_or_else(off_deck)?;
            let ends = [beam.axis_nodes[segment], beam.axis_nodes[segment + 1]];
            let index = beam.model.beams.iter().position(|b| b.nodes == ends).ok_or_else(off_deck)?;
            case.beam_point_loads.push(BeamPointLoad { beam: index, nodal: weights.map(|w| -tyre.static_load * w) });
            continue;
        }
        for (node, dof, weight) in deck.nodal_weights(x, y).ok_or_else(off_deck)? {
            loads.entry(node.0).or_default()[dof.index()] -= tyre.static_load * weight;
        }
    }
    case.nodal_loads.extend(loads.into_iter().map(|(node, components)| NodalLoad { node: NodeId(node), components }));
    Ok(())
}

fn nearest_axis_node(beam: &hashi_core::bridges::BeamBridge, x: f64) -> NodeId {
    let mut best = beam.axis_nodes[0];
    for node in &beam.axis_nodes {
        if (beam.model.position(*node)[0] - x).abs() < (beam.model.position(best)[0] - x).abs() {
            best = *node;
        }
    }
    best
}

fn shells_of(bridge: &GeneratedBridge, group: &str) -> Option<Vec<usize>> {
    let model = bridge.model();
    if group == "all" {
        return Some((0..model.shells.len()).collect());
    }
    if let GeneratedBridge::Mesh(mesh) = bridge
        && let Some(g) = mesh.group_names.iter().position(|name| name == group)
    {
        let shells: Vec<usize> = (0..mesh.shell_groups.len()).filter(|s| mesh.shell_groups[*s] == g).collect();
        if !shells.is_empty() {
            return Some(shells);
        }
    }
    if group == "deck" {
        return bridge.deck_shells().map(|shells| shells.to_vec());
    }
    None
}

fn beams_of(bridge: &GeneratedBridge, group: &str) -> Option<Vec<usize>> {
    let model = bridge.model();
    if group == "all" {
        return Some((0..model.beams.len()).collect());
    }
    if let GeneratedBridge::Mesh(mesh) = bridge
        && let Some(g) = mesh.group_names.iter().position(|name| name == group)
    {
        let beams: Vec<usize> = (0..mesh.beam_groups.len()).filter(|b| mesh.beam_groups[*b] == g).collect();
        if !beams.is_empty() {
            return Some(beams);
        }
    }
    None
}

fn support_line_nodes(bridge: &GeneratedBridge, line: usize) -> Option<Vec<NodeId>> {
    let mut nodes = match bridge {
        GeneratedBridge::Beam(beam) => vec![*beam.support_nodes.get(line)?],
        GeneratedBridge::Girder(girder) => girder.bearing_nodes.get(line)?.clone(),
        GeneratedBridge::Mesh(mesh) => mesh.support_nodes.get(line)?.clone(),
    };
    // A bearing modelled as a spring to a fixed ground node: the ground node settles.
    let model = bridge.model();
    let grounds: Vec<NodeId> = model
        .springs
        .iter()
        .filter_map(|spring| {
            if nodes.contains(&spring.nodes[0]) {
                Some(spring.nodes[1])
            } else if nodes.contains(&spring.nodes[1]) {
                Some(spring.nodes[0])
            } else {
                None
            }
        })
        .collect();
    nodes.extend(grounds);
    Some(nodes)
}

fn parse_dof(name: &str) -> Option<Dof> {
    Dof::ALL.into_iter().find(|dof| dof.short_name() == name)
}

fn check_finite(context: &Context<'_>, field: &str, values: &[f64]) -> Result<(), InputError> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(context.error(field, "values must be finite numbers"))
    }
}

fn validate_case(
    context: &Context<'_>,
    base: &str,
    input: &LoadCaseInput,
    bridge: &GeneratedBridge,
    points: &[(String, NodeId)],
) -> Result<LoadCase, InputError> {
    let model: &Model = bridge.model();
    let mut case = LoadCase::default();
    match &input.self_weight {
        None | Some(SelfWeightInput::Flag(false)) => {}
        Some(SelfWeightInput::Flag(true)) => case.gravity = Some(STANDARD_GRAVITY),
        Some(SelfWeightInput::Gravity(g)) => {
            check_finite(context, &format!("{base}.self_weight.gravity_m_per_s2"), &g.gravity_m_per_s2)?;
            case.gravity = Some(g.gravity_m_per_s2);
        }
    }
    for (index, pressure) in input.pressure.iter().enumerate() {
        let field = format!("{base}.pressure[{index}]");
        let shells = shells_of(bridge, &pressure.group).ok_or_else(|| {
            context.error(&format!("{field}.group"), format!("no shell group `{}` in this bridge", pressure.group))
        })?;
        if shells.is_empty() {
            return Err(context.error(&format!("{field}.group"), format!("group `{}` has no shells", pressure.group)));
        }
        check_finite(context, &format!("{field}.value_pa"), &[pressure.value_pa])?;
        let direction = match &pressure.direction {
            DirectionInput::Named(name) => match name.as_str() {
                "normal" => PressureDirection::Normal,
                "global_x" => PressureDirection::Global([1.0, 0.0, 0.0]),
                "global_y" => PressureDirection::Global([0.0, 1.0, 0.0]),
                "global_z" => PressureDirection::Global([0.0, 0.0, 1.0]),
                other => {
                    return Err(context.error(
                        &format!("{field}.direction"),
                        format!(
                            "unknown direction `{other}`: use normal, global_x, global_y, global_z or [dx, dy, dz]"
                        ),
                    ));
                }
            },
            DirectionInput::Vector(v) => {
                check_finite(context, &format!("{field}.direction"), v)?;
                if v.iter().all(|c| *c == 0.0) {
                    return Err(context.error(&format!("{field}.direction"), "the direction vector is zero"));
                }
                PressureDirection::Global(*v)
            }
        };
        let value = match pressure.gradient_pa_per_m {
            None => PressureValue::Uniform(pressure.value_pa),
            Some(gradient) => {
                check_finite(context, &format!("{field}.gradient_pa_per_m"), &gradient)?;
                PressureValue::PerNode(
                    model
                        .nodes
                        .iter()
                        .map(|p| pressure.value_pa + gradient[0] * p[0] + gradient[1] * p[1] + gradient[2] * p[2])
                        .collect(),
                )
            }
        };
        case.pressures.push(PressureLoad { shells, value, direction });
    }
    for (index, line) in input.line_loads.iter().enumerate() {
        let field = format!("{base}.line_loads[{index}]");
        let beams = beams_of(bridge, &line.group).ok_or_else(|| {
            context.error(&format!("{field}.group"), format!("no beam group `{}` in this bridge", line.group))
        })?;
        if beams.is_empty() {
            return Err(context.error(&format!("{field}.group"), "this bridge has no beams"));
        }
        check_finite(context, &format!("{field}.force_n_per_m"), &line.force_n_per_m)?;
        let axes = match line.axes {
            AxesInput::Global => LineLoadAxes::Global,
            AxesInput::Local => LineLoadAxes::Local,
        };
        case.line_loads.extend(beams.into_iter().map(|beam| LineLoad {
            beam,
            force_per_length: line.force_n_per_m,
            axes,
        }));
    }
    for (index, nodal) in input.nodal_loads.iter().enumerate() {
        let field = format!("{base}.nodal_loads[{index}]");
        let node = match (&nodal.point, nodal.node, nodal.x_m) {
            (Some(point), None, None) => {
                points.iter().find(|(name, _)| name == point).map(|(_, node)| *node).ok_or_else(|| {
                    let known: Vec<&str> = points.iter().map(|(name, _)| name.as_str()).collect();
                    context
                        .error(&format!("{field}.point"), format!("no point `{point}` (points: {})", known.join(", ")))
                })?
            }
            (None, Some(node), None) => {
                if node >= model.node_count() {
                    return Err(context.error(
                        &format!("{field}.node"),
                        format!(
                            "node {node} does not exist (the model has {} nodes, numbered from 0)",
                            model.node_count()
                        ),
                    ));
                }
                NodeId(node)
            }
            (None, None, Some(x)) => match bridge {
                GeneratedBridge::Beam(beam) if x.is_finite() => nearest_axis_node(beam, x),
                GeneratedBridge::Beam(_) => return Err(context.error(&format!("{field}.x_m"), "must be finite")),
                _ => {
                    return Err(
                        context.error(&format!("{field}.x_m"), "`x_m` is for continuous beams: use `point` or `node`")
                    );
                }
            },
            _ => return Err(context.error(&field, "give exactly one of `point`, `node` or `x_m`")),
        };
        let components = [
            nodal.force_n[0],
            nodal.force_n[1],
            nodal.force_n[2],
            nodal.moment_nm[0],
            nodal.moment_nm[1],
            nodal.moment_nm[2],
        ];
        check_finite(context, &field, &components)?;
        case.nodal_loads.push(NodalLoad { node, components });
    }
    for (index, settlement) in input.settlements.iter().enumerate() {
        let field = format!("{base}.settlements[{index}]");
        let dof = parse_dof(&settlement.dof).ok_or_else(|| {
            context.error(
                &format!("{field}.dof"),
                format!("unknown DOF `{}`: use ux, uy, uz, rx, ry or rz", settlement.dof),
            )
        })?;
        let value = match (dof.index() < 3, settlement.displacement_m, settlement.rotation_rad) {
            (true, Some(value), None) | (false, None, Some(value)) => value,
            (true, _, _) => {
                return Err(context.error(&field, "a translation takes `displacement_m` (and no `rotation_rad`)"));
            }
            (false, _, _) => {
                return Err(context.error(&field, "a rotation takes `rotation_rad` (and no `displacement_m`)"));
            }
        };
        check_finite(context, &field, &[value])?;
        let nodes = support_line_nodes(bridge, settlement.support).ok_or_else(|| {
            context.error(
                &format!("{field}.support"),
                format!(
                    "no support {} (the bridge has {}, numbered from 0)",
                    settlement.support,
                    bridge.support_positions().len()
                ),
            )
        })?;
        let fixed: Vec<NodeId> = nodes
            .into_iter()
            .filter(|node| model.supports.iter().any(|support| support.node == *node && support.fixed.contains(dof)))
            .collect();
        if fixed.is_empty() {
            return Err(context.error(
                &format!("{field}.dof"),
                format!(
                    "no node of support {} has `{}` fixed: only a fixed DOF can settle",
                    settlement.support, settlement.dof
                ),
            ));
        }
        for node in fixed {
            if !case.settlements.iter().any(|s| s.node == node && s.dof == dof) {
                case.settlements.push(Settlement { node, dof, value });
            }
        }
    }
    Ok(case)
}
