//! What a transit records (`Recording`): with `Recording::Outputs` (what a study sample runs)
//! the transit keeps no modal history, only what its outputs need, and every summary figure and
//! history column is bit for bit the one `Recording::Everything` (what `hashi run` keeps) gives.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use hashi_engine::progress::Silent;
use hashi_engine::transit_run::{Recording, prepare_bridge, run_transit_recorded, transit_memory_bytes};
use hashi_input::scenario::load_scenario;

fn example(file: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(file)
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// The three-axle example has displacements on and off the axis, an acceleration, a support
/// reaction and a bending moment (the last two by the mode-acceleration method, which needs
/// each step's modal accelerations with its wheel loads); the study example's scenario has the
/// study's deck points.
#[test]
fn recording_only_the_outputs_keeps_no_modal_history_and_gives_the_same_bits() {
    for file in ["kim2003-ch4-three-axle-transit.toml", "kim2003-ch4-deck-impact-mcs-scenario.toml"] {
        let scenario = load_scenario(&example(file)).unwrap();
        let bridge = prepare_bridge(&scenario).unwrap();
        let everything = run_transit_recorded(&bridge, &scenario, Recording::Everything, &mut Silent).unwrap();
        let outputs = run_transit_recorded(&bridge, &scenario, Recording::Outputs, &mut Silent).unwrap();

        let (modes, rows) = (bridge.modes.count(), everything.times.len());
        let full = &everything.result;
        assert_eq!(full.modal_displacements.len(), rows * modes, "{file}");
        assert_eq!(full.modal_velocities.len(), rows * modes, "{file}");
        assert_eq!(full.modal_accelerations.len(), rows * modes, "{file}");
        let lean = &outputs.result;
        assert!(lean.modal_displacements.is_empty(), "{file}");
        assert!(lean.modal_velocities.is_empty(), "{file}");
        assert!(lean.modal_accelerations.is_empty(), "{file}");
        assert!(lean.projections.is_empty(), "{file}");
        let modal_bytes = |result: &hashi_engine::core::interaction::TransitResult| {
            8 * (result.modal_displacements.len() + result.modal_velocities.len() + result.modal_accelerations.len())
        };
        let (estimate_everything, estimate_outputs) = (
            transit_memory_bytes(&bridge, &scenario, Recording::Everything).unwrap(),
            transit_memory_bytes(&bridge, &scenario, Recording::Outputs).unwrap(),
        );
        println!(
            "{file}: {modes} modes, {rows} rows, {} outputs: modal histories held {} bytes (Everything) and {} bytes \
             (Outputs); estimated transit memory {estimate_everything:.0} and {estimate_outputs:.0} bytes",
            scenario.outputs.len(),
            modal_bytes(full),
            modal_bytes(lean),
        );
        assert_eq!(modal_bytes(full), 24 * rows * modes);
        assert_eq!(modal_bytes(lean), 0);
        assert!(estimate_outputs < estimate_everything, "{file}");

        assert!(same_bits(&everything.times, &outputs.times), "{file}");
        assert_eq!(everything.columns.len(), outputs.columns.len(), "{file}");
        for ((name, a), (other, b)) in everything.columns.iter().zip(&outputs.columns) {
            assert_eq!(name, other, "{file}");
            assert!(same_bits(a, b), "{file}: column `{name}` differs between the two recordings");
        }
        // Every figure of the summary, written as summary.json writes it (shortest exact form).
        assert_eq!(
            serde_json::to_string(&everything.summary).unwrap(),
            serde_json::to_string(&outputs.summary).unwrap(),
            "{file}"
        );
    }
    // The mode-acceleration outputs were among those compared.
    let scenario = load_scenario(&example("kim2003-ch4-three-axle-transit.toml")).unwrap();
    let kinds: Vec<&str> = scenario.outputs.iter().map(|output| output.quantity.name()).collect();
    assert!(kinds.contains(&"reaction") && kinds.contains(&"bending_moment"), "{kinds:?}");
}

/// Goal: the typed histories of a run (`RunOutcome::histories`, what the plots draw) are the
/// named columns of `histories.csv`, each under the name the column has (`NAME`, `NAME_static`,
/// a reaction's `NAME_quasi_static` and `NAME_inertia`, `VEHICLE_tyreI_load_n`): every output
/// has its dynamic part first, displacements and section forces their static counterpart, a
/// reaction all four parts, and every tyre of the summary its loads. The three-axle example
/// has a displacement, an acceleration, a reaction and a bending moment. Exact: the series are
/// the columns' own values.
#[test]
fn the_typed_histories_are_the_named_columns() {
    use hashi_engine::transit_run::{HistoryKind, OutputPart};
    let scenario = load_scenario(&example("kim2003-ch4-three-axle-transit.toml")).unwrap();
    let bridge = prepare_bridge(&scenario).unwrap();
    let outcome = run_transit_recorded(&bridge, &scenario, Recording::Outputs, &mut Silent).unwrap();
    assert_eq!(outcome.kinds.len(), outcome.columns.len());
    let histories = outcome.histories();
    assert_eq!(histories.times, outcome.times.as_slice());
    let column = |name: &str| outcome.columns.iter().find(|(n, _)| n == name).map(|(_, values)| values.as_slice());
    assert_eq!(histories.outputs.len(), scenario.outputs.len());
    for output in &scenario.outputs {
        let own = histories.output(&output.name).unwrap();
        let parts: Vec<OutputPart> = own.parts.iter().map(|(part, _)| *part).collect();
        let expected: &[OutputPart] = match output.quantity.name() {
            "reaction" => &[OutputPart::Dynamic, OutputPart::Static, OutputPart::QuasiStatic, OutputPart::Inertia],
            "velocity" | "acceleration" => &[OutputPart::Dynamic],
            _ => &[OutputPart::Dynamic, OutputPart::Static],
        };
        assert_eq!(parts, expected, "{}", output.name);
        for (part, values) in &own.parts {
            let name = format!("{}{}", output.name, part.suffix());
            assert_eq!(Some(*values), column(&name), "{name}");
            assert_eq!(outcome.output_history(&output.name, *part), Some(*values), "{name}");
        }
    }
    assert_eq!(histories.tyres.len(), outcome.summary.wheels.len());
    for wheel in &outcome.summary.wheels {
        let name = format!("{}_tyre{}_load_n", wheel.vehicle.replace([' ', ','], "_"), wheel.tyre);
        assert_eq!(histories.tyre(&wheel.vehicle, wheel.tyre), column(&name), "{name}");
    }
    // The vehicle DOF columns are typed too (and are not an output's or a tyre's).
    let dofs = outcome.kinds.iter().filter(|kind| matches!(kind, HistoryKind::VehicleDof { .. })).count();
    assert_eq!(
        dofs + histories.tyres.len() + histories.outputs.iter().map(|o| o.parts.len()).sum::<usize>(),
        outcome.columns.len()
    );
    assert!(dofs > 0);
}
