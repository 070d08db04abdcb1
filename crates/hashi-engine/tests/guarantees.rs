//! The guarantees of issue 15 (`docs/guarantees.md`): each input that used to run silently
//! into a wrong result is refused with its file, line and field, or the run stops with the
//! step and quantity at fault.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::path::Path;

use hashi_engine::transit_run::{RunError, prepare_bridge, run_transit};
use hashi_engine::warning::Warning;
use hashi_input::InputError;
use hashi_input::scenario::{Scenario, VehicleModel, load_scenario, parse_scenario};

/// A 30 m simply supported beam (first bending 4.0 Hz), a moving force and one output.
const BEAM: &str = r#"
[bridge.continuous_beam]
spans_m = [30.0]
elements_per_span = 10
supports = [{ kind = "pin" }, { kind = "roller" }]

[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 0.05
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 120.0

[modes]
up_to_hz = 60.0

[[vehicles]]
name = "force"
speed_kmh = 72.0
model = { kind = "moving_force", load_n = 1.0e5 }

[road]
spacing_m = 0.01

[[outputs]]
name = "midspan"
x_m = 15.0
"#;

fn parse(source: &str) -> Result<Scenario, InputError> {
    parse_scenario(Path::new("scenario.toml"), source)
}

/// Writes the scenario to a file of its own and loads it (errors found after reading are
/// located in the file on disk).
fn load(source: &str, name: &str) -> Scenario {
    let directory = std::env::temp_dir().join(format!("hashi-guarantees-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let path = directory.join("scenario.toml");
    std::fs::write(&path, source).unwrap();
    load_scenario(&path).unwrap_or_else(|error| panic!("{error}"))
}

fn refused(source: &str) -> InputError {
    match parse(source) {
        Ok(_) => panic!("the scenario should be refused"),
        Err(error) => error,
    }
}

/// The base scenario itself is accepted (so each refusal below is due to its one change).
#[test]
fn the_base_scenario_is_accepted() {
    parse(BEAM).unwrap_or_else(|error| panic!("{error}"));
}

/// Issue 15, bullet 5: a keyless variant with an extra key is refused with the valid key, at
/// its line, as every other unknown key is (it used to be ignored): a roller with a spring
/// stiffness, a pin, a fixed support, and the Woodbury and dense solvers with a tolerance.
#[test]
fn keyless_variants_refuse_extra_keys() {
    let cases = [
        (
            r#"supports = [{ kind = "pin" }, { kind = "roller" }]"#,
            r#"supports = [{ kind = "pin" }, { kind = "roller", translational_n_per_m = [1.0, 1.0, 1.0] }]"#,
            "translational_n_per_m",
            5,
        ),
        (
            r#"supports = [{ kind = "pin" }, { kind = "roller" }]"#,
            r#"supports = [{ kind = "pin", stiffness = 1.0 }, { kind = "roller" }]"#,
            "stiffness",
            5,
        ),
        (
            r#"supports = [{ kind = "pin" }, { kind = "roller" }]"#,
            r#"supports = [{ kind = "fixed", rotational_nm_per_rad = [1.0, 1.0, 1.0] }, { kind = "roller" }]"#,
            "rotational_nm_per_rad",
            5,
        ),
        ("[road]", "[analysis]\nsolver = { kind = \"woodbury\", tolerance = 1e-6 }\n[road]", "tolerance", 26),
        ("[road]", "[analysis]\nsolver = { kind = \"dense\", max_iterations = 3 }\n[road]", "max_iterations", 26),
    ];
    for (old, new, key, line) in cases {
        let error = refused(&BEAM.replacen(old, new, 1));
        assert!(error.message.contains(&format!("unknown field `{key}`")), "{error}");
        assert!(error.message.contains("expected `kind`"), "{error}");
        assert_eq!(error.line, Some(line), "{error}");
    }
    // Without the extra key each of them is accepted.
    for kind in ["woodbury", "dense"] {
        parse(&BEAM.replacen("[road]", &format!("[analysis]\nsolver = {{ kind = \"{kind}\" }}\n[road]"), 1))
            .unwrap_or_else(|error| panic!("{error}"));
    }
}

/// Runs a scenario's transit (bridge prepared here).
fn run(scenario: &Scenario) -> Result<hashi_engine::transit_run::RunOutcome, RunError> {
    let bridge = prepare_bridge(scenario).unwrap_or_else(|error| panic!("{error}"));
    run_transit(&bridge, scenario, &mut hashi_engine::progress::Silent)
}

fn run_refused(scenario: &Scenario) -> RunError {
    match run(scenario) {
        Ok(_) => panic!("the run should be refused"),
        Err(error) => error,
    }
}

/// The scenario with a half-sine bump of `length` m at x = 10 m.
fn with_bump(source: &str, length: f64) -> String {
    source.replacen(
        "spacing_m = 0.01",
        &format!("spacing_m = 0.01\nbumps = [{{ shape = \"half_sine\", start_m = 10.0, height_m = 0.01, length_m = {length} }}]"),
        1,
    )
}

/// Issue 15, bullet 1: a road spacing at or above a bump's length deleted the bump without a
/// word. Fewer than 10 samples over any bump's length are refused at `road.spacing_m`, with
/// the largest spacing that works; exactly 10 are accepted.
#[test]
fn a_road_spacing_that_cannot_resolve_a_bump_is_refused_with_the_spacing_that_works() {
    let bumpy = with_bump(BEAM, 0.4);
    for spacing in ["0.4", "1.0", "0.05"] {
        let error = refused(&bumpy.replacen("spacing_m = 0.01", &format!("spacing_m = {spacing}"), 1));
        assert_eq!(error.field.as_deref(), Some("road.spacing_m"), "{error}");
        assert_eq!(error.line, Some(26), "{error}");
        assert!(error.message.contains("use spacing_m <= 0.04 m"), "{error}");
        assert!(error.message.contains("bump 0 (0.4 m long)"), "{error}");
    }
    parse(&bumpy.replacen("spacing_m = 0.01", "spacing_m = 0.04", 1)).unwrap_or_else(|error| panic!("{error}"));
    // A step has no length to resolve.
    let step = BEAM.replacen(
        "spacing_m = 0.01",
        "spacing_m = 1.0\nbumps = [{ shape = \"step\", start_m = 10.0, height_m = 0.01 }]",
        1,
    );
    parse(&step).unwrap_or_else(|error| panic!("{error}"));
}

/// Issue 15, bullet 1: a time step that crosses a bump in fewer than 4 steps, or that gives
/// the highest retained mode fewer than 2 steps per period, is refused before the run at
/// `analysis.time_step_s` with a step that works; between that and 10 steps it is a warning.
#[test]
fn a_time_step_that_misses_a_bump_or_the_highest_mode_is_refused() {
    // One mode (4.0 Hz): 0.01 s gives 25 steps per period; the 0.5 m bump at 72 km/h lasts
    // 0.025 s: 2.5 steps, refused.
    let one_mode = with_bump(BEAM, 0.5).replacen("up_to_hz = 60.0", "count = 1", 1);
    let with_step = |step: &str| one_mode.replacen("[road]", &format!("[analysis]\ntime_step_s = {step}\n[road]"), 1);
    let error = run_refused(&load(&with_step("0.01"), "bump-step"));
    let RunError::Input(error) = error else { panic!("{error}") };
    assert_eq!(error.field.as_deref(), Some("analysis.time_step_s"), "{error}");
    assert_eq!(error.line, Some(26), "{error}");
    assert!(error.message.contains("2.50 steps over the passage of the shortest bump"), "{error}");
    assert!(error.message.contains("use time_step_s <= 2.500e-3 s"), "{error}");
    // 0.004 s: 6.25 steps, a warning.
    let outcome = run(&parse(&with_step("0.004")).unwrap()).unwrap_or_else(|error| panic!("{error}"));
    assert!(
        outcome.summary.warnings.iter().any(|warning| matches!(
            warning,
            Warning::CoarseStepForBump { steps_per_passage, .. } if (steps_per_passage - 6.25).abs() < 1e-9
        ) && warning.to_string().contains("6.25 steps over the passage")),
        "{:?}",
        outcome.summary.warnings
    );
    // Modes up to 60 Hz with 0.02 s: at most 1/(0.02 x f) < 2 steps per period of the highest mode.
    let many_modes = BEAM.replacen("[road]", "[analysis]\ntime_step_s = 0.02\n[road]", 1);
    let error = run_refused(&load(&many_modes, "mode-step"));
    let RunError::Input(error) = error else { panic!("{error}") };
    assert_eq!(error.field.as_deref(), Some("analysis.time_step_s"), "{error}");
    assert!(error.message.contains("steps per period of the highest retained mode"), "{error}");
    assert!(error.message.contains("or retain fewer modes (up to 25.00 Hz)"), "{error}");
    // The automatic step passes both checks.
    let outcome = run(&parse(&with_bump(BEAM, 0.5)).unwrap()).unwrap_or_else(|error| panic!("{error}"));
    assert!(outcome.summary.warnings.is_empty(), "{:?}", outcome.summary.warnings);
}

/// Issue 15, bullet 3: 1e300 passed the finiteness checks and wrote NaN. Every number of a
/// TOML input must be zero or of magnitude 1e-30 to 1e16; `inf` and `nan` are refused too;
/// the error names the field and its line.
#[test]
fn numbers_beyond_the_accepted_range_are_refused_where_they_are_written() {
    let cases = [
        ("load_n = 1.0e5", "load_n = 1.0e300", "vehicles[0].model.load_n", 23),
        ("load_n = 1.0e5", "load_n = inf", "vehicles[0].model.load_n", 23),
        ("load_n = 1.0e5", "load_n = nan", "vehicles[0].model.load_n", 23),
        ("area_m2 = 0.1", "area_m2 = 1.0e-300", "bridge.continuous_beam.section.area_m2", 10),
        ("spans_m = [30.0]", "spans_m = [30.0, -2.0e17]", "bridge.continuous_beam.spans_m[1]", 3),
    ];
    for (old, new, field, line) in cases {
        let error = refused(&BEAM.replacen(old, new, 1));
        assert_eq!(error.field.as_deref(), Some(field), "{error}");
        assert_eq!(error.line, Some(line), "{error}");
        assert!(error.message.contains("outside the range Hashi accepts"), "{error}");
    }
    // The bounds themselves are accepted (the beam then fails on its own checks, not on them).
    parse(&BEAM.replacen("load_n = 1.0e5", "load_n = 1.0e16", 1)).unwrap_or_else(|error| panic!("{error}"));
}

/// Issue 15, bullet 3: a beam with zero mass per length reported DIF 2.0. Mass that carries
/// the traffic must be positive: the beam's, a girder bridge's steel and concrete, a mesh
/// deck's shells.
#[test]
fn massless_load_carrying_members_are_refused() {
    let error = refused(&BEAM.replacen("mass_per_length_kg_per_m = 800.0", "mass_per_length_kg_per_m = 0.0", 1));
    assert_eq!(error.field.as_deref(), Some("bridge.continuous_beam.section.mass_per_length_kg_per_m"), "{error}");
    assert_eq!(error.line, Some(14), "{error}");
    let girder = std::fs::read_to_string("tests/data/two-girder-bridge-20m.toml").unwrap();
    let error = hashi_input::parse_model_file(
        Path::new("bridge.toml"),
        &girder.replacen("density_kg_per_m3 = 2500.0", "density_kg_per_m3 = 0.0", 1),
    )
    .expect_err("a massless concrete deck is refused");
    assert_eq!(error.field.as_deref(), Some("bridge.girder_bridge.concrete.density_kg_per_m3"), "{error}");
    assert!(error.line.is_some(), "{error}");
    let mesh = std::fs::read_to_string(MESH_SCENARIO).unwrap();
    let error = parse_scenario(
        Path::new(MESH_SCENARIO),
        &mesh.replacen("density_kg_per_m3 = 2500.0", "density_kg_per_m3 = 0.0", 1),
    )
    .expect_err("a massless mesh deck is refused");
    assert_eq!(error.field.as_deref(), Some("bridge.mesh.shells[0].material.density_kg_per_m3"), "{error}");
}

/// The shipped transit over a Gmsh deck (10 m x 8 m: y from -4 to 4 m).
const MESH_SCENARIO: &str = "../../examples/gmsh-plate-deck-transit.toml";

/// Issue 15, bullet 3: an output at y = 50 m on an 8 m wide mesh deck read zeros, and a
/// vehicle 100 m off a beam bridge's axis ran. Every tyre path and deck output must lie on the
/// deck: a mesh's deck shells, a girder bridge's deck, |y| <= 10 m on a beam bridge (which has
/// no width; the message says so).
#[test]
fn vehicles_and_outputs_off_the_deck_are_refused() {
    let error = refused(&BEAM.replacen("speed_kmh = 72.0", "speed_kmh = 72.0\nlateral_offset_m = 100.0", 1));
    assert_eq!(error.field.as_deref(), Some("vehicles[0].lateral_offset_m"), "{error}");
    assert_eq!(error.line, Some(23), "{error}");
    assert!(error.message.contains("|y| <= 10 m"), "{error}");
    parse(&BEAM.replacen("speed_kmh = 72.0", "speed_kmh = 72.0\nlateral_offset_m = 9.5", 1))
        .unwrap_or_else(|error| panic!("{error}"));
    // A two-axle truck at 9.5 m has its left tyres beyond 10 m.
    let truck = BEAM.replacen("speed_kmh = 72.0", "speed_kmh = 72.0\nlateral_offset_m = 9.5", 1).replacen(
        r#"{ kind = "moving_force", load_n = 1.0e5 }"#,
        r#"{ kind = "preset", name = "kim2003-two-axle" }"#,
        1,
    );
    let error = refused(&truck);
    assert_eq!(error.field.as_deref(), Some("vehicles[0].lateral_offset_m"), "{error}");
    let error = refused(&BEAM.replacen("x_m = 15.0", "x_m = 15.0\ny_m = 50.0", 1));
    assert_eq!(error.field.as_deref(), Some("outputs[0].y_m"), "{error}");

    let mesh = std::fs::read_to_string(MESH_SCENARIO).unwrap();
    let mesh_refused =
        |source: String| parse_scenario(Path::new(MESH_SCENARIO), &source).expect_err("the scenario should be refused");
    let error = mesh_refused(mesh.replacen("lateral_offset_m = 0.0", "lateral_offset_m = 50.0", 1));
    assert_eq!(error.field.as_deref(), Some("vehicles[0].lateral_offset_m"), "{error}");
    assert!(error.message.contains("y = -4 to 4 m"), "{error}");
    let error = mesh_refused(mesh.replacen("y_m = 0.0", "y_m = 50.0", 1));
    assert_eq!(error.field.as_deref(), Some("outputs[0].y_m"), "{error}");
    assert!(error.line.is_some(), "{error}");
    parse_scenario(Path::new(MESH_SCENARIO), &mesh.replacen("y_m = 0.0", "y_m = 3.9", 1))
        .unwrap_or_else(|error| panic!("{error}"));
}

/// Issue 15, bullet 3, the final guard: a value beyond the range that slipped past reading
/// (here a moving force of 1e300 N set on the validated scenario, as a library caller could)
/// stops the run with the quantity and the likely cause instead of writing infinity.
#[test]
fn no_infinite_result_is_returned() {
    let source = BEAM.replacen("x_m = 15.0", "x_m = 15.0\nquantity = \"acceleration\"", 1);
    let mut scenario = parse(&source).unwrap();
    scenario.vehicles[0].model = VehicleModel::MovingForce(1e300);
    let error = run_refused(&scenario);
    let RunError::NonFinite { quantity, cause, .. } = &error else { panic!("{error}") };
    assert!(quantity.contains("midspan"), "{error}");
    assert!(cause.contains("magnitudes"), "{error}");
    assert!(error.to_string().contains("is not a finite number"), "{error}");
}

/// Issue 15, bullet 4: `/dev/zero` as a mesh read until memory ran out. Files are checked
/// before they are read: not a regular file, or larger than the limit of their kind (16 MiB for
/// TOML, 1 GiB for meshes and CSV files), is refused with the file named.
#[test]
fn files_of_the_wrong_kind_or_size_are_refused_before_reading() {
    let error = load_scenario(Path::new("/dev/zero")).expect_err("/dev/zero is refused");
    assert_eq!(error.file, Path::new("/dev/zero"));
    assert!(error.message.contains("not a regular file"), "{error}");
    let error = load_scenario(Path::new("tests")).expect_err("a directory is refused");
    assert!(error.message.contains("a directory"), "{error}");
    let directory = std::env::temp_dir().join(format!("hashi-guarantees-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    // Sparse files: their size is checked, nothing is read.
    let big_toml = directory.join("big.toml");
    std::fs::File::create(&big_toml).unwrap().set_len(hashi_input::limits::MAX_TOML_BYTES + 1).unwrap();
    let error = load_scenario(&big_toml).expect_err("a 16 MiB scenario is refused");
    assert!(error.message.contains("more than the 16777216 bytes"), "{error}");
    let big_mesh = directory.join("big.msh");
    std::fs::File::create(&big_mesh).unwrap().set_len(hashi_input::limits::MAX_DATA_BYTES + 1).unwrap();
    let mesh = std::fs::read_to_string(MESH_SCENARIO).unwrap();
    let scenario_path = directory.join("scenario.toml");
    for (file, expected) in [("big.msh", "more than the 1073741824 bytes"), ("/dev/zero", "not a regular file")] {
        let error = parse_scenario(&scenario_path, &mesh.replacen("meshes/deck-plate.msh", file, 1))
            .expect_err("the mesh is refused");
        assert_eq!(error.field.as_deref(), Some("bridge.mesh.file"), "{error}");
        assert!(error.message.contains(expected) && error.message.contains(file), "{error}");
    }
    let profile = BEAM.replacen("spacing_m = 0.01", "spacing_m = 0.01\nprofile = { path = \"/dev/zero\" }", 1);
    let error = parse(&profile).expect_err("a road profile that is /dev/zero is refused");
    assert_eq!(error.file, Path::new("/dev/zero"));
    std::fs::remove_dir_all(&directory).unwrap();
}

/// Issue 15, bullet 4: the 1e9-element beam and `time_step_s = 1e-12` ended in an allocation
/// abort. The memory a model or a transit needs is estimated before anything is allocated and
/// refused, naming the field and the estimate, when it exceeds the memory the machine has free.
#[test]
fn runs_needing_more_memory_than_the_machine_has_are_refused() {
    assert!(hashi_input::limits::available_memory_bytes().is_some(), "this test needs /proc/meminfo");
    let error = refused(&BEAM.replacen("elements_per_span = 10", "elements_per_span = 1000000000", 1));
    assert_eq!(error.field.as_deref(), Some("bridge.continuous_beam.elements_per_span"), "{error}");
    assert_eq!(error.line, Some(4), "{error}");
    assert!(error.message.contains("1e9 beam elements") && error.message.contains("TB of memory"), "{error}");
    let tiny_step = BEAM.replacen("[road]", "[analysis]\ntime_step_s = 1e-12\n[road]", 1);
    let error = run_refused(&load(&tiny_step, "tiny-step"));
    let RunError::Input(error) = error else { panic!("{error}") };
    assert_eq!(error.field.as_deref(), Some("analysis.time_step_s"), "{error}");
    assert_eq!(error.line, Some(26), "{error}");
    assert!(error.message.contains("steps of 0.000000000001 s would need about"), "{error}");
}

/// Issue 15, bullet 8: outputs `P 1` and `P_1` shared a column. Names equal once sanitised (as
/// columns and plot files use them) are refused, for outputs and vehicles; so is an output
/// whose name is another output's static column.
#[test]
fn names_equal_after_sanitising_are_refused() {
    let two_outputs = format!(
        "{BEAM}\n[[outputs]]\nname = \"midspan.2\"\nx_m = 10.0\n[[outputs]]\nname = \"midspan_2\"\nx_m = 12.0\n"
    );
    let error = refused(&two_outputs);
    assert_eq!(error.field.as_deref(), Some("outputs[2].name"), "{error}");
    assert_eq!(error.line, Some(36), "{error}");
    assert!(error.message.contains("`midspan.2`") && error.message.contains("both are `midspan_2`"), "{error}");
    let two_vehicles = BEAM.replacen(
        "[road]",
        "[[vehicles]]\nname = \"force,\"\nspeed_kmh = 72.0\nmodel = { kind = \"moving_force\", load_n = 1.0e5 }\n[road]",
        1,
    )
    .replacen("name = \"force\"", "name = \"force;\"", 1);
    let error = refused(&two_vehicles);
    assert_eq!(error.field.as_deref(), Some("vehicles[1].name"), "{error}");
    // `midspan_static` is the static counterpart's column of `midspan`.
    let clash = format!("{BEAM}\n[[outputs]]\nname = \"midspan_static\"\nx_m = 10.0\n");
    let error = refused(&clash);
    assert_eq!(error.field.as_deref(), Some("outputs[1].name"), "{error}");
    assert!(error.line.is_some() && error.message.contains("`midspan_static`"), "{error}");
    // The run checks again (a library caller may rename outputs after reading), before writing.
    let two = format!("{BEAM}\n[[outputs]]\nname = \"quarter\"\nx_m = 7.5\n");
    let mut scenario = load(&two, "clash");
    scenario.outputs[1].name = "midspan static".into();
    let error = run_refused(&scenario);
    let RunError::Input(error) = error else { panic!("{error}") };
    assert!(error.message.contains("`midspan_static` and `midspan static`"), "{error}");
}

/// Issue 14: output names are identifier-like (ASCII letters, digits, `_`, `-`, `.`): `P 1` and
/// `a,b` (which split a CSV row) are refused where they are written, naming the character.
#[test]
fn output_names_that_are_not_identifier_like_are_refused() {
    for (name, bad) in [("P 1", "` `"), ("a,b", "`,`"), ("mid\u{e9}", "`\u{e9}`")] {
        let text = format!("{BEAM}\n[[outputs]]\nname = \"{name}\"\nx_m = 10.0\n");
        let error = refused(&text);
        assert_eq!(error.field.as_deref(), Some("outputs[1].name"), "{error}");
        let line = text.lines().position(|line| line.starts_with(&format!("name = \"{name}\""))).map(|i| i + 1);
        assert_eq!(error.line, line, "{error}");
        assert!(error.message.contains(bad) && error.message.contains("ASCII letters"), "{error}");
    }
    let fine = format!("{BEAM}\n[[outputs]]\nname = \"G1-mid.bottom_2\"\nx_m = 10.0\n");
    load(&fine, "identifier");
}

/// Issue 15, bullet 3, for road profiles: x beyond ±1e6 m or an elevation beyond ±1e4 m (a
/// profile in micrometres read as metres) is refused with the CSV file's line, column and
/// field (the column's header name); a profile within the ranges is accepted.
#[test]
fn road_profile_values_beyond_the_physical_range_are_refused_at_their_line() {
    let directory = std::env::temp_dir().join(format!("hashi-guarantees-{}-profile", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let write = |rows: &[(f64, f64)]| {
        let mut text = String::from("# a measured profile\nx_m,elevation_m\n");
        for (x, z) in rows {
            text.push_str(&format!("{x},{z}\n"));
        }
        std::fs::write(directory.join("road.csv"), text).unwrap();
    };
    let rows: Vec<(f64, f64)> = (0..=200).map(|i| (-40.0 + 0.5 * f64::from(i), 0.001)).collect();
    let scenario = BEAM.replacen("spacing_m = 0.01", "spacing_m = 0.01\nprofile = { path = \"road.csv\" }", 1);
    let path = directory.join("scenario.toml");
    write(&rows);
    parse_scenario(&path, &scenario).unwrap_or_else(|error| panic!("{error}"));
    let mut high = rows.clone();
    high[1].1 = 2.0e4;
    write(&high);
    let error = parse_scenario(&path, &scenario).expect_err("an elevation of 20 km is refused");
    assert_eq!(error.file, directory.join("road.csv"));
    assert_eq!(error.line, Some(4), "{error}");
    assert_eq!((error.column, error.field.as_deref()), (Some(2), Some("elevation_m")), "{error}");
    assert!(error.message.contains("elevation 20000 m is beyond ±1e4 m"), "{error}");
    let far: Vec<(f64, f64)> = rows.iter().map(|(x, z)| (x + 2.0e6, *z)).collect();
    write(&far);
    let error = parse_scenario(&path, &scenario).expect_err("x = 2000 km is refused");
    assert_eq!(error.line, Some(3), "{error}");
    assert!(error.message.contains("is beyond ±1e6 m"), "{error}");
    assert_eq!((error.column, error.field.as_deref()), (Some(1), Some("x_m")), "{error}");
    std::fs::remove_dir_all(&directory).unwrap();
}

/// Issue 15, bullets 1 and 4, for `hashi ride`: a time step that crosses a bump in fewer than
/// 4 steps at the highest speed is refused at `time_step_s` with a step that works, and so is
/// one whose histories would need more memory than the machine has free.
#[test]
fn a_ride_time_step_that_misses_a_bump_or_the_memory_is_refused() {
    const RIDE: &str = "../../examples/kim2003-ch3-two-axle-rough-road.toml";
    let ride = std::fs::read_to_string(RIDE).unwrap().replacen(
        "spacing_m = 0.01",
        "spacing_m = 0.01\nbumps = [{ shape = \"half_sine\", start_m = 20.0, height_m = 0.01, length_m = 0.5 }]",
        1,
    );
    hashi_engine::ride::parse_ride(Path::new(RIDE), &ride).unwrap_or_else(|error| panic!("{error}"));
    // 82.73 km/h over 0.5 m: 0.0218 s, 2.18 steps of 0.01 s.
    let error =
        hashi_engine::ride::parse_ride(Path::new(RIDE), &ride.replacen("time_step_s = 0.001", "time_step_s = 0.01", 1))
            .expect_err("a coarse step over the bump is refused");
    assert_eq!(error.field.as_deref(), Some("time_step_s"), "{error}");
    assert!(error.line.is_some() && error.message.contains("2.18 steps"), "{error}");
    assert!(error.message.contains("use time_step_s <= 2.176e-3 s"), "{error}");
    let error = hashi_engine::ride::parse_ride(
        Path::new(RIDE),
        &ride.replacen("time_step_s = 0.001", "time_step_s = 1e-12", 1),
    )
    .expect_err("a ride larger than the memory is refused");
    assert_eq!(error.field.as_deref(), Some("time_step_s"), "{error}");
    assert!(error.message.contains("of memory, more than"), "{error}");
}
