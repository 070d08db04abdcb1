//! A vehicle standing on the deck as a static load case (`[[load_cases]] vehicles`, issue 20):
//! its static wheel loads spread to the deck's nodes as consistent nodal loads, checked against
//! closed forms on a beam and against the reciprocal (Maxwell-Betti) influence surface on a
//! girder bridge's shell deck.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use hashi_core::analytical::influence::{simply_supported_deflection, simply_supported_moment};
use hashi_core::fem::{Dof, assemble};
use hashi_core::interaction::{InfluenceField, stiffness_factor};
use hashi_core::vehicle::{assemble as assemble_vehicle, preset};
use hashi_engine::statics::{NamedLoadCase, StaticRequest, solve_statics};
use hashi_input::static_loads::parse_static_file;

fn relative(value: f64, reference: f64) -> f64 {
    ((value - reference) / reference).abs()
}

/// The three-axle truck's static wheel loads (N) and tyre (x ahead of the reference point, y
/// left of the centre line) in the vehicle frame, from its own assembly.
fn truck_tyres() -> Vec<(f64, f64, f64)> {
    let assembled = assemble_vehicle(&preset("kim2003-three-axle").unwrap()).unwrap();
    let transit = hashi_core::interaction::TransitVehicle::from_assembled(&assembled);
    transit.tyres.iter().map(|t| (t.static_load, t.longitudinal_position, t.lateral_position)).collect()
}

const BEAM: &str = r#"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 30
mass = "consistent"
supports = [{ kind = "pin" }, { kind = "roller" }]

[bridge.continuous_beam.section]
youngs_modulus_pa = 2.0e11
shear_modulus_pa = 8.0e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.05
second_moment_lateral_m4 = 1.0
torsion_constant_m4 = 0.02
mass_per_length_kg_per_m = 5000.0
rotary_inertia_kg_m2_per_m = 20000.0
"#;

/// Source: Timoshenko & Young, *Theory of Structures*, 2nd ed. (1965), § 2.5 (deflection of a
/// simply supported beam under a point load) and the uniform shaft under a point torque, by
/// superposition over the truck's tyres (Maxwell-Betti).
///
/// ```text
///          W3 W2    W1         (three-axle truck, reference point at x = 14.6 m,
///          |  |     |           centre line 1.2 m left of the axis)
///   =====================================  EI = 2e11 x 0.05 N m², GJ = 8e10 x 0.02 N m²
///   ^                                   o  L = 30 m, 30 Euler-Bernoulli elements
///   x = 0          x = 15 (output)      x = 30
/// ```
///
/// Goal: the mid-span deflection equals Σ W_j δ(a_j, L/2), the mid-span twist the shaft's
/// Σ T_j θ(a_j, L/2) with T_j = −W_j e (the eccentric wheel load's torque about +x), and the
/// mid-span bending moment Σ W_j M(a_j, L/2), read as the end moment of the element [14, 15] m,
/// which holds the front tyre (so its fixed-end share counts), equal and opposite to that of
/// [15, 16] m; the applied force sum is −Σ W_j and the vertical reactions carry Σ W_j. The tyres
/// fall inside elements (not on nodes): Hermite elements under their consistent loads give
/// exact nodal deflections and end forces, linear twist elements exact nodal twists, so the
/// tolerance is round-off (1e-9 relative).
#[test]
fn timoshenko_young_standing_three_axle_truck_on_a_simply_supported_beam() {
    let (position, offset) = (14.6, 1.2);
    let text = format!(
        "{BEAM}\n[[load_cases]]\nname = \"truck\"\nvehicles = [{{ model = {{ kind = \"preset\", name = \
         \"kim2003-three-axle\" }}, position_m = {position}, lateral_offset_m = {offset} }}]\n"
    );
    let input = parse_static_file(Path::new("standing.toml"), &text).unwrap();
    let run = solve_statics(
        input.bridge.model(),
        "truck",
        &StaticRequest {
            cases: input.cases.into_iter().map(|(name, case)| NamedLoadCase { name, case }).collect(),
            points: input.points,
            beam_forces: true,
            ..Default::default()
        },
    )
    .unwrap();
    let model = input.bridge.model();
    let case = &run.results[0];
    let midspan = case.points.iter().find(|p| p.name == "span1-mid").unwrap();
    let (length, ei, gj) = (30.0, 2.0e11 * 0.05, 8.0e10 * 0.02);
    let tyres = truck_tyres();
    let total: f64 = tyres.iter().map(|t| t.0).sum();
    let deflection: f64 =
        tyres.iter().map(|(w, x, _)| w * simply_supported_deflection(length, ei, position + x, 15.0)).sum();
    let twist_at =
        |a: f64, x: f64| if x <= a { (length - a) * x / (length * gj) } else { a * (length - x) / (length * gj) };
    let twist: f64 = tyres.iter().map(|(w, x, y)| -w * (offset + y) * twist_at(position + x, 15.0)).sum();
    assert!(
        relative(-midspan.displacement_m[2], deflection) < 1e-9,
        "{:?} against {deflection}",
        midspan.displacement_m
    );
    assert!(relative(midspan.rotation_rad[0], twist) < 1e-9, "{:?} against {twist}", midspan.rotation_rad);
    let moment: f64 = tyres.iter().map(|(w, x, _)| w * simply_supported_moment(length, position + x, 15.0)).sum();
    let element = |a: f64, b: f64| {
        let index = model
            .beams
            .iter()
            .position(|beam| {
                let (pa, pb) = (model.position(beam.nodes[0])[0], model.position(beam.nodes[1])[0]);
                (pa - a).abs() < 1e-9 && (pb - b).abs() < 1e-9
            })
            .unwrap();
        &case.beam_forces[index]
    };
    let (left, right) = (element(14.0, 15.0).end_b[4], element(15.0, 16.0).end_a[4]);
    assert!(position + tyres[0].1 > 14.0 && position + tyres[0].1 < 15.0, "the front tyre is in [14, 15] m");
    assert!(relative(left.abs(), moment) < 1e-9, "{left} against {moment}");
    assert!((left + right).abs() < 1e-9 * moment, "{left} and {right}");
    assert!(relative(-case.applied_sum_n[2], total) < 1e-12, "{:?} against {total}", case.applied_sum_n);
    assert!(relative(case.reaction_sum_n[2], total) < 1e-9, "{:?} against {total}", case.reaction_sum_n);
}

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name)
}

/// Invariant (Maxwell-Betti reciprocity): on the chapter-4 three-girder bridge's shell deck
/// (examples/kim2003-ch4-three-girder.toml), the deflection of the middle girder's mid-span
/// deck node under the truck standing 1.0 m left of the axis, facing −x, equals Σ W_j η(x_j,
/// y_j), with η the influence surface of that deflection from one reciprocal solve K u = ψ_out
/// read at each tyre (the path `hashi influence` and every DIF use). The two paths share only
/// the stiffness and the deck's bilinear interpolation; tolerance round-off (1e-9 relative).
#[test]
fn maxwell_betti_standing_truck_on_a_girder_deck_equals_its_influence_surface_sum() {
    let path = example("kim2003-ch4-three-girder.toml");
    let source = std::fs::read_to_string(&path).unwrap();
    let (position, offset) = (21.0, 1.0);
    let text = format!(
        "{source}\n[[load_cases]]\nname = \"truck\"\nvehicles = [{{ model = {{ kind = \"preset\", name = \
         \"kim2003-three-axle\" }}, position_m = {position}, lateral_offset_m = {offset}, direction = \
         \"decreasing\" }}]\n"
    );
    let input = parse_static_file(&path, &text).unwrap();
    let hashi_input::model_file::GeneratedBridge::Girder(girder) = &input.bridge else { panic!("a girder bridge") };
    let model = input.bridge.model();
    // The deck grid node nearest (20.2, 0).
    let node = *girder
        .deck_nodes
        .iter()
        .flatten()
        .min_by(|a, b| {
            let d = |n: &hashi_core::fem::NodeId| {
                let p = model.position(*n);
                (p[0] - 20.2).hypot(p[1])
            };
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    let run = solve_statics(
        model,
        "truck",
        &StaticRequest {
            cases: input.cases.into_iter().map(|(name, case)| NamedLoadCase { name, case }).collect(),
            points: vec![("deck".to_string(), node)],
            ..Default::default()
        },
    )
    .unwrap();
    let direct = run.results[0].points[0].displacement_m[2];

    let system = assemble(model).unwrap();
    let factor = stiffness_factor(&system).unwrap();
    let field = InfluenceField::new(&factor, system.dofs.expansion(node, Dof::TranslationZ));
    let no_modes = faer::Mat::<f64>::zeros(system.dofs.equation_count(), 0);
    let deck = input.bridge.deck(&system.dofs, no_modes.as_ref()).unwrap();
    // Facing −x: a tyre x ahead of the reference point is at position − x, y left of the
    // centre line at offset − y. η is the deflection under a unit downward force (negative).
    let reciprocal: f64 = truck_tyres()
        .iter()
        .map(|(w, x, y)| w * field.unit_load_response(deck.as_ref(), position - x, offset - y))
        .sum();
    assert!(direct < 0.0, "the deck moves down under the truck: {direct}");
    assert!(relative(direct, reciprocal) < 1e-9, "direct {direct} against reciprocal {reciprocal}");
}

/// A tyre off the deck (the truck's rear beyond x = 0) is refused, naming the field, the tyre
/// and where it is.
#[test]
fn a_standing_vehicle_off_the_deck_is_a_located_error() {
    let text = format!(
        "{BEAM}\n[[load_cases]]\nname = \"truck\"\nvehicles = [{{ model = {{ kind = \"preset\", name = \
         \"kim2003-three-axle\" }}, position_m = 0.5 }}]\n"
    );
    let error = parse_static_file(Path::new("standing.toml"), &text).unwrap_err().to_string();
    assert!(error.contains("standing.toml"), "{error}");
    assert!(error.contains("load_cases[0].vehicles[0].position_m"), "{error}");
    assert!(error.contains("off the deck"), "{error}");
}

/// Source: Timoshenko & Young (1965), § 2.5, as above, read through a scenario's own
/// `[[outputs]]` (issue 20: static results at the output definitions transits use).
///
/// Goal: `run_static_file` on a scenario reports each output under the standing truck in the
/// transit's definition and sign convention: the mid-span displacement (up positive: −Σ W_j δ),
/// the reaction of the first support (upward on the bridge positive: Σ W_j (L − a_j)/L) and the
/// sagging mid-span moment (Σ W_j M(a_j, L/2)), with the front tyre inside the element left of
/// mid-span; a combination scales them; an acceleration output is listed as having no static
/// value. Tolerance: round-off (1e-9 relative), as above.
#[test]
fn timoshenko_young_a_scenarios_outputs_under_a_standing_truck() {
    let position = 14.6;
    let text = format!(
        "{BEAM}\n[[vehicles]]\nname = \"f\"\nspeed_kmh = 36.0\nmodel = {{ kind = \"moving_force\", load_n = 1.0 }}\n\n\
         [[outputs]]\nname = \"deflection\"\nx_m = 15.0\n\n[[outputs]]\nname = \"left_reaction\"\n\
         quantity = \"reaction\"\nsupport = 0\n\n[[outputs]]\nname = \"moment\"\nx_m = 15.0\n\
         quantity = \"bending_moment\"\n\n[[outputs]]\nname = \"shaking\"\nx_m = 15.0\nquantity = \"acceleration\"\n\n\
         [[load_cases]]\nname = \"truck\"\nvehicles = [{{ model = {{ kind = \"preset\", name = \"kim2003-three-axle\" }}, \
         position_m = {position} }}]\n\n[[combinations]]\nname = \"factored\"\nfactors = {{ truck = 1.5 }}\n"
    );
    let folder = std::env::temp_dir().join(format!("hashi-static-outputs-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    let run = hashi_engine::statics::run_static_file(&path).unwrap();
    std::fs::remove_dir_all(&folder).unwrap();
    let (length, ei) = (30.0, 2.0e11 * 0.05);
    let tyres = truck_tyres();
    let deflection: f64 =
        tyres.iter().map(|(w, x, _)| w * simply_supported_deflection(length, ei, position + x, 15.0)).sum();
    let reaction: f64 = tyres.iter().map(|(w, x, _)| w * (length - position - x) / length).sum();
    let moment: f64 = tyres.iter().map(|(w, x, _)| w * simply_supported_moment(length, position + x, 15.0)).sum();
    for (result, factor) in [("truck", 1.0), ("factored", 1.5)] {
        let outputs = &run.results.get(result).unwrap().outputs;
        let value = |name: &str| outputs.iter().find(|o| o.name == name).unwrap().value;
        assert!(relative(value("deflection"), -factor * deflection) < 1e-9, "{result}: {}", value("deflection"));
        assert!(relative(value("left_reaction"), factor * reaction) < 1e-9, "{result}: {}", value("left_reaction"));
        assert!(relative(value("moment"), factor * moment) < 1e-9, "{result}: {} against {moment}", value("moment"));
        assert!(outputs.iter().all(|o| o.name != "shaking"));
    }
    assert_eq!(run.results.outputs_without_static_value, vec!["shaking".to_string()]);
}

/// Invariant (two paths to one static reaction): on the chapter-4 three-girder shell model
/// (examples/kim2003-ch4-design-loads-girder.toml), the middle girder's bearing reaction under
/// a 1 N force standing on the deck, from the direct solve (reactions as K u − f at the fixed
/// DOFs, followers carried to their leaders), equals the transit's static counterpart (the
/// reciprocal influence field plus the share of a load on deck nodes that follow the bearing
/// through rigid links). Points: over the bearing's cell (x = 0.5 m, where a load on the deck
/// nodes at x = 0 reaches the bearing directly, which the reciprocal field alone missed: it
/// gave 0.504 instead of 1.009), off the girder near it, at mid-span and near the far end.
/// Tolerance: round-off of two solves (1e-9 of the largest value, 1 N).
#[test]
fn a_girder_bearing_reaction_by_the_direct_solve_equals_the_transits_static_counterpart() {
    let source = std::fs::read_to_string(example("kim2003-ch4-design-loads-girder.toml")).unwrap();
    let points = [(0.5, 0.0), (0.3, -2.65), (0.7, 1.2), (20.2, 1.0), (40.0, 2.65)];
    let mut text = source.replace("up_to_hz = 30.0", "count = 2");
    let cut = text.find("[[load_cases]]").unwrap();
    text.truncate(cut);
    for (index, (x, y)) in points.iter().enumerate() {
        text.push_str(&format!(
            "[[load_cases]]\nname = \"p{index}\"\nvehicles = [{{ model = {{ kind = \"moving_force\", load_n = 1.0 }}, \
             position_m = {x}, lateral_offset_m = {y} }}]\n\n"
        ));
    }
    let folder = std::env::temp_dir().join(format!("hashi-girder-bearing-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    let path = folder.join("girder.toml");
    std::fs::write(&path, &text).unwrap();
    let run = hashi_engine::statics::run_static_file(&path).unwrap();
    let scenario = hashi_input::scenario::load_scenario(&path).unwrap();
    std::fs::remove_dir_all(&folder).unwrap();
    let bridge = hashi_engine::transit_run::prepare_bridge(&scenario).unwrap();
    let output = scenario.outputs.iter().find(|o| o.name == "g2_bearing").unwrap();
    let response = hashi_engine::transit_run::static_response(&bridge, &scenario, output).unwrap().unwrap();
    for (index, (x, y)) in points.iter().enumerate() {
        let direct = run.results.get(&format!("p{index}")).unwrap().outputs.iter().find(|o| o.name == "g2_bearing");
        let direct = direct.unwrap().value;
        let counterpart = response.unit_load_response(bridge.deck.as_ref(), *x, *y);
        assert!((direct - counterpart).abs() < 1e-9, "at ({x}, {y}): direct {direct}, transit's static {counterpart}");
    }
}
