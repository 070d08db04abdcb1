//! End-to-end tests of the `hashi` binary on the shipped examples and on bad input.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::Command;

fn repository_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn hashi(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).current_dir(repository_root()).output().unwrap()
}

/// Kim (2003), Table 4-1: the chapter-4 girder as a beam; the first vertical bending frequency
/// is the source's analysed 2.32 Hz within 1 % (the issue's acceptance figure), and the first
/// torsion frequency is the calibrated 3.56 Hz.
#[test]
fn kim2003_ch4_girder_beam_example_gives_the_source_frequencies() {
    let output = hashi(&["modes", "examples/kim2003-ch4-girder-beam.toml", "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let frequencies: Vec<f64> =
        json["frequencies_hz"].as_array().unwrap().iter().map(|f| f.as_f64().unwrap()).collect();
    let labels: Vec<&str> = json["mode_labels"].as_array().unwrap().iter().map(|l| l.as_str().unwrap()).collect();
    assert_eq!(json["count"].as_u64().unwrap() as usize, frequencies.len());
    assert_eq!(labels[0], "vertical bending");
    assert!((frequencies[0] - 2.32).abs() / 2.32 < 0.01, "{frequencies:?}");
    let torsion = labels.iter().position(|l| *l == "torsion").unwrap();
    assert!((frequencies[torsion] - 3.56).abs() / 3.56 < 0.01, "{frequencies:?}");
    assert!(json["max_relative_residual"].as_f64().unwrap() < 1e-8);
    // Rayleigh damping from modes 1 and 2 with h2 = h1 = 0.0253.
    let damping = json["damping_ratios"].as_array().unwrap();
    assert!((damping[0].as_f64().unwrap() - 0.0253).abs() < 1e-12);
    assert!((damping[1].as_f64().unwrap() - 0.0253).abs() < 1e-12);
}

#[test]
fn up_to_and_export_matrices_write_matrix_market_files() {
    let directory = std::env::temp_dir().join(format!("hashi-cli-test-{}", std::process::id()));
    let output = hashi(&[
        "modes",
        "examples/kim2003-ch4-girder-beam.toml",
        "--up-to",
        "5",
        "--json",
        "--export-matrices",
        directory.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert!(json["frequencies_hz"].as_array().unwrap().iter().all(|f| f.as_f64().unwrap() < 5.0));
    let stiffness = std::fs::read_to_string(directory.join("K.mtx")).unwrap();
    assert!(stiffness.starts_with("%%MatrixMarket matrix coordinate real symmetric"));
    assert!(directory.join("M.mtx").exists());
    std::fs::remove_dir_all(directory).unwrap();
}

#[test]
fn bad_input_names_file_line_and_field() {
    let example = std::fs::read_to_string(repository_root().join("examples/kim2003-ch4-girder-beam.toml")).unwrap();
    let directory = std::env::temp_dir().join(format!("hashi-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let cases = [
        ("spans_m = [40.4]", "spans_m = [40.4, -3.0]", "field `bridge.continuous_beam.spans_m[1]`"),
        ("area_m2 = 0.142", "area_m2 = -0.142", "field `bridge.continuous_beam.section.area_m2`"),
        ("kind = \"roller\"", "kind = \"rolle\"", "unknown variant `rolle`"),
        ("count = 8", "count = 8\nup_to_hz = 3.0", "field `modes`"),
    ];
    for (index, (from, to, expected)) in cases.iter().enumerate() {
        let path = directory.join(format!("bad{index}.toml"));
        std::fs::write(&path, example.replace(from, to)).unwrap();
        let output = hashi(&["modes", path.to_str().unwrap()]);
        assert!(!output.status.success());
        let message = String::from_utf8_lossy(&output.stderr);
        let line_pattern = format!("bad{index}.toml:");
        assert!(message.contains(&line_pattern), "{message}");
        let after = &message[message.find(&line_pattern).unwrap() + line_pattern.len()..];
        assert!(after.chars().next().unwrap().is_ascii_digit(), "no line number in {message}");
        assert!(message.contains(expected), "{message}");
        assert!(!message.contains("panicked"), "{message}");
    }
    std::fs::remove_dir_all(directory).unwrap();
}

/// `hashi spectrum` on a two-tone acceleration: 0.05 m/s² at 10 Hz plus 0.02 m/s² at 2 Hz,
/// fs = 200 Hz, 10 s (whole periods). Closed forms: RMS = sqrt((0.05² + 0.02²)/2), the dominant
/// frequency is 10 Hz, the 10 Hz band holds VL = 20 log10(0.05/√2/1e-5) and the 1.995 Hz band
/// (edges 1.78–2.24 Hz) the 2 Hz tone; OAL is the level of the total RMS. Tolerance round-off.
#[test]
fn spectrum_of_a_two_tone_acceleration() {
    let directory = std::env::temp_dir().join(format!("hashi-cli-spectrum-{}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    let path = directory.join("history.csv");
    let mut text = String::from("time_s,deck_acceleration_m_s2\n");
    for i in 0..2000 {
        let t = i as f64 / 200.0;
        let a =
            0.05 * (2.0 * std::f64::consts::PI * 10.0 * t).sin() + 0.02 * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
        text.push_str(&format!("{t},{a}\n"));
    }
    std::fs::write(&path, text).unwrap();
    let output = hashi(&["spectrum", path.to_str().unwrap(), "--column", "deck_acceleration_m_s2", "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let rms = ((0.05f64.powi(2) + 0.02f64.powi(2)) / 2.0).sqrt();
    assert!((json["rms"].as_f64().unwrap() - rms).abs() < 1e-9 * rms);
    assert!((json["dominant_frequency_hz"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert!((json["oal_db"].as_f64().unwrap() - 20.0 * (rms / 1e-5).log10()).abs() < 1e-6);
    assert!((json["vl_db"].as_f64().unwrap() - 20.0 * (rms / 1e-5).log10()).abs() < 1e-6);
    let bands = json["third_octave"].as_array().unwrap();
    assert_eq!(bands.len(), 21);
    let band_10 = bands.iter().find(|b| (b["centre_hz"].as_f64().unwrap() - 10.0).abs() < 1e-9).unwrap();
    let expected = 20.0 * (0.05 / 2f64.sqrt() / 1e-5).log10();
    assert!((band_10["level_db"].as_f64().unwrap() - expected).abs() < 1e-6);
    let missing = hashi(&["spectrum", path.to_str().unwrap(), "--column", "nope"]);
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("deck_acceleration_m_s2"));
    std::fs::remove_dir_all(directory).unwrap();
}

/// `hashi run` on the teaching example: the static counterpart of the mid-span deflection
/// peaks at P L³ / (48 EI) (Roark, Table 8.1 case 1e) for P = 5 t × g; the bump makes the
/// dynamic response exceed it (DIF > 1); summary.json and histories.csv are written.
#[test]
fn run_teaching_example_writes_summary_and_histories() {
    let directory = std::env::temp_dir().join(format!("hashi-cli-run-{}", std::process::id()));
    let output =
        hashi(&["run", "examples/teaching-sprung-mass-beam.toml", "--json", "--out", directory.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let midspan = &json["outputs"]["midspan"];
    let exact = -5000.0 * 9.80665 * 30f64.powi(3) / (48.0 * 2.1e11 * 0.02);
    assert!((midspan["static_extreme"].as_f64().unwrap() - exact).abs() < 1e-6 * exact.abs());
    assert!(midspan["dif"].as_f64().unwrap() > 1.0);
    assert!(json["wheels"][0]["dlc"].as_f64().unwrap() > 0.0);
    let histories = std::fs::read_to_string(directory.join("histories.csv")).unwrap();
    assert!(histories.starts_with("time_s,midspan,midspan_static,midspan_acceleration,sprung_mass_tyre0_load_n"));
    assert!(directory.join("summary.json").exists());
    std::fs::remove_dir_all(&directory).unwrap();
    // An output off the deck is named with its line.
    let example = std::fs::read_to_string(repository_root().join("examples/teaching-sprung-mass-beam.toml")).unwrap();
    let bad = std::env::temp_dir().join(format!("hashi-cli-run-bad-{}.toml", std::process::id()));
    std::fs::write(&bad, example.replace("x_m = 15.0\n\n", "x_m = 45.0\n\n")).unwrap();
    let output = hashi(&["run", bad.to_str().unwrap()]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("outputs[0].x_m") && message.contains("off the deck"), "{message}");
    std::fs::remove_file(bad).unwrap();
}

/// `hashi road generate` then `hashi road analyse`: a 1 km class-C profile (ISO 8608, Gd(n0) =
/// 256e-6 m³ at the class centre) is classified C on both tracks, its fitted Gd(n0) is within
/// a factor √2 of the centre (half the class width in the log: a wrong class would fail), and
/// its IRI is finite and positive.
#[test]
fn road_generate_then_analyse_recovers_the_iso_class() {
    let file = std::env::temp_dir().join(format!("hashi-cli-road-{}.csv", std::process::id()));
    let output = hashi(&[
        "road",
        "generate",
        "--class",
        "C",
        "--length",
        "1000",
        "--spacing",
        "0.05",
        "--seed",
        "3",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let output = hashi(&["road", "analyse", file.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    for track in json["tracks"].as_array().unwrap() {
        assert_eq!(track["iso_class"], "C");
        let gd = track["gd_n0_m3"].as_f64().unwrap();
        assert!(gd > 256e-6 / 2f64.sqrt() && gd < 256e-6 * 2f64.sqrt(), "{gd}");
        assert!(track["iri_m_per_km"].as_f64().unwrap() > 0.0);
    }
    std::fs::remove_file(file).unwrap();
}

/// Bad input of `hashi run` (issues 5 and 15): a time step too large for the retained modes
/// (modes up to 100 Hz) is run but warned about, with the advice, when it still gives the
/// highest mode 5 steps per period (0.002 s); at 1 step per period (0.01 s) the run is refused
/// with the field and the fix. An unknown named output point is an error naming the point, the
/// field and its line, and listing the points that exist.
#[test]
fn run_warns_about_a_coarse_time_step_and_rejects_an_unknown_point() {
    let example = std::fs::read_to_string(repository_root().join("examples/teaching-sprung-mass-beam.toml")).unwrap();
    let coarse = std::env::temp_dir().join(format!("hashi-cli-coarse-{}.toml", std::process::id()));
    std::fs::write(&coarse, example.replace("time_step_s = 0.0002", "time_step_s = 0.002")).unwrap();
    let directory = std::env::temp_dir().join(format!("hashi-cli-coarse-out-{}", std::process::id()));
    let output = hashi(&["run", coarse.to_str().unwrap(), "--json", "--out", directory.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let warnings = json["warnings"].as_array().unwrap();
    assert!(
        warnings.iter().any(|w| w["kind"] == "coarse_step_for_mode"
            && w["time_step_s"] == 0.002
            && w["message"].as_str().unwrap().contains("time step 0.002 s")
            && w["message"].as_str().unwrap().contains("use at most")),
        "{warnings:?}"
    );
    std::fs::write(&coarse, example.replace("time_step_s = 0.0002", "time_step_s = 0.01")).unwrap();
    let output = hashi(&["run", coarse.to_str().unwrap(), "--json", "--out", directory.to_str().unwrap()]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("field `analysis.time_step_s`") && message.contains("use time_step_s <="), "{message}");
    std::fs::remove_file(coarse).unwrap();
    std::fs::remove_dir_all(directory).unwrap();

    let example = std::fs::read_to_string(repository_root().join("examples/kim2003-ch5-veh-ex-transit.toml")).unwrap();
    let bad = repository_root().join(format!("target/hashi-cli-point-{}.toml", std::process::id()));
    std::fs::write(&bad, example.replacen("point = \"V2\"", "point = \"V9\"", 1)).unwrap();
    let output = hashi(&["run", bad.to_str().unwrap()]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("no output point `V9`") && message.contains("outputs[1].point"), "{message}");
    assert!(message.contains("V1") && message.contains("H4"), "{message}");
    std::fs::remove_file(bad).unwrap();
}

/// Guyan (1965), "Reduction of stiffness and mass matrices", AIAA J. 3(2) 380: the reduced
/// model's frequencies are Rayleigh-Ritz upper bounds of the full model's (the reduction
/// restricts the motion to the span of T = [I; −K_ss⁻¹ K_sm]).
///
/// ```text
///   deck shells (masters: ux, uy, uz of every deck node)
///   ============================  20 m, two plate girders (slaves: rotations, girder
///   pin                   roller   beams' offsets, bearings)
/// ```
/// Goal: `hashi modes --reduce deck-translations` on a plane girder bridge gives each of the
/// first eight frequencies (6.5 to 33 Hz; lumped mass) at or above the full model's; the first (vertical
/// bending) within 1e-5 of it, the slaves carrying only rotary inertia; `--reduce
/// deck-vertical` keeps that mode within 1e-3 of the full model's nearest mode (measured
/// 8.0e-4: with the in-plane DOFs as slaves, the deck's longitudinal inertia in bending is
/// only condensed statically).
/// Parameters: crates/hashi-engine/tests/data/two-girder-bridge-20m.toml (m, Pa, kg/m³).
/// Tolerance: the bound is asserted to 1e-9 relative (round-off of two eigen-solves). The
/// first mode's excess was measured at 1e-7; Guyan's error grows with frequency (as (f/f_s)²,
/// f_s the slaves' own frequencies) and reaches 1.1e-3 at the sixth mode (26.0 Hz), so the
/// eight are held within 2e-3: a regression guard set from that measurement, not a derived
/// figure.
#[test]
fn guyan_1965_reduced_girder_bridge_frequencies_are_upper_bounds_of_the_full_ones() {
    let model = format!(
        "title = \"Guyan test bridge\"\n{}",
        include_str!("../../hashi-engine/tests/data/two-girder-bridge-20m.toml")
    );
    let file = repository_root().join(format!("target/hashi-cli-guyan-{}.toml", std::process::id()));
    std::fs::write(&file, &model).unwrap();
    let frequencies = |extra: &[&str]| -> (Vec<f64>, serde_json::Value) {
        let mut arguments = vec!["modes", file.to_str().unwrap(), "--count", "8", "--json"];
        arguments.extend_from_slice(extra);
        let output = hashi(&arguments);
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        let values = json["frequencies_hz"].as_array().unwrap().iter().map(|f| f.as_f64().unwrap()).collect();
        (values, json)
    };
    let (full, _) = frequencies(&[]);
    let (reduced, json) = frequencies(&["--reduce", "deck-translations"]);
    assert_eq!(json["guyan_reduction"]["masters"], "deck-translations");
    let mut worst: f64 = 0.0;
    for (r, f) in reduced.iter().zip(&full) {
        assert!(*r >= f * (1.0 - 1e-9), "reduced {r} Hz below full {f} Hz");
        worst = worst.max(r / f - 1.0);
    }
    println!("full {full:?}\nreduced {reduced:?}\nlargest relative excess {worst:e}");
    assert!(reduced[0] / full[0] - 1.0 < 1e-5, "first mode {} vs {}", reduced[0], full[0]);
    assert!(worst < 2e-3, "{worst:e}");
    let (vertical, _) = frequencies(&["--reduce", "deck-vertical"]);
    let nearest = full.iter().map(|f| (f - vertical[0]).abs() / f).fold(f64::INFINITY, f64::min);
    println!("deck-vertical: first {} Hz, nearest full mode {nearest:e} away", vertical[0]);
    assert!(nearest < 1e-3);
    std::fs::remove_file(file).unwrap();
}

/// `hashi ride` (the source's chapter 3, a vehicle alone on a rigid road). Statics (lever rule
/// on Table 3-1 of Kim 2003: sprung 14,790 kg with its centre of gravity 3.94 m behind the front
/// axle of a 6.20 m wheelbase, unsprung 650 kg front and 1,070 kg rear): the static wheel loads
/// are (m_s b/L + m_u) g / 2 per wheel, to 1e-9. On a smooth road the vehicle starts in static
/// equilibrium and stays there: every wheel's DLC is 0 and its load is the static one to 1e-9
/// (a wrong initial state or road term would set it oscillating). A non-positive speed is a
/// located error.
#[test]
fn ride_static_loads_follow_the_lever_rule_and_a_smooth_road_gives_no_dynamics() {
    let ride = r#"
title = "smooth"
vehicle = { kind = "preset", name = "kim2003-two-axle" }
speeds_kmh = [40.0, 80.0]
distance_m = 50.0
[road]
spacing_m = 0.01
"#;
    let file = repository_root().join(format!("target/hashi-cli-ride-{}.toml", std::process::id()));
    let out = repository_root().join(format!("target/hashi-cli-ride-out-{}", std::process::id()));
    std::fs::write(&file, ride).unwrap();
    let output = hashi(&["ride", file.to_str().unwrap(), "--json", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let g = 9.80665;
    let front = (14_790.0 * (6.20 - 3.94) / 6.20 + 650.0) / 2.0 * g;
    let rear = (14_790.0 * 3.94 / 6.20 + 1_070.0) / 2.0 * g;
    for run in json["runs"].as_array().unwrap() {
        for (index, wheel) in run["wheels"].as_array().unwrap().iter().enumerate() {
            let expected = if index < 2 { front } else { rear };
            let value = |key: &str| wheel[key].as_f64().unwrap();
            assert!((value("static_load_n") - expected).abs() < 1e-9 * expected, "{wheel}");
            assert!(value("dlc") < 1e-9, "{wheel}");
            assert!((value("max_load_n") - expected).abs() < 1e-9 * expected, "{wheel}");
            assert!((value("min_load_n") - expected).abs() < 1e-9 * expected, "{wheel}");
        }
    }
    assert!(out.join("summary.json").exists());
    std::fs::write(&file, ride.replace("[40.0, 80.0]", "[40.0, -5.0]")).unwrap();
    let output = hashi(&["ride", file.to_str().unwrap()]);
    assert!(!output.status.success());
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("speeds_kmh[1]") && message.contains("must be positive"), "{message}");
    std::fs::remove_file(file).unwrap();
    std::fs::remove_dir_all(out).unwrap();
}

/// A float64 NPY file's shape and values (C order), read by hand from the format's header.
fn read_npy(path: &std::path::Path) -> (Vec<usize>, Vec<f64>) {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY");
    let length = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let header = std::str::from_utf8(&bytes[10..10 + length]).unwrap();
    assert!(header.contains("'descr': '<f8'") && header.contains("'fortran_order': False"), "{header}");
    let shape = header.split("'shape': (").nth(1).unwrap().split(')').next().unwrap();
    let shape: Vec<usize> =
        shape.split(',').filter(|s| !s.trim().is_empty()).map(|s| s.trim().parse().unwrap()).collect();
    let values = bytes[10 + length..].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    (shape, values)
}

/// `hashi influence`: the influence line of the teaching example's mid-span deflection along its
/// vehicle's track, as CSV (x_m, one column per track), NPY and a plot; it is zero over the
/// bearings, negative (downward) between them and largest at mid-span (a simple span). Its
/// influence surface as CSV, NPY and a heat map.
#[test]
fn influence_writes_the_line_of_an_output_along_the_track() {
    let out = std::env::temp_dir().join(format!("hashi-cli-influence-{}", std::process::id()));
    let scenario = repository_root().join("examples/teaching-sprung-mass-beam.toml");
    let output =
        hashi(&["influence", scenario.to_str().unwrap(), "--output", "midspan", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = std::fs::read_to_string(out.join("influence_midspan.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x_m,sprung_mass_y_0"));
    let rows: Vec<(f64, f64)> = lines
        .map(|line| {
            let (x, v) = line.split_once(',').unwrap();
            (x.parse().unwrap(), v.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.first().map(|r| r.1), Some(0.0));
    assert!(rows.last().unwrap().1.abs() < 1e-15);
    let lowest = rows.iter().cloned().fold((0.0, 0.0), |low, row| if row.1 < low.1 { row } else { low });
    assert!((lowest.0 - 15.0).abs() < 1e-9 && lowest.1 < 0.0, "{lowest:?}");
    assert!(out.join("influence_midspan.png").exists() && out.join("influence_midspan.svg").exists());
    // The line as an array: the CSV's table (10 significant digits there).
    let (shape, values) = read_npy(&out.join("influence_midspan.npy"));
    assert_eq!(shape, vec![rows.len(), 2]);
    for (row, (x, v)) in rows.iter().enumerate() {
        assert!((values[2 * row] - x).abs() <= 1e-6 && (values[2 * row + 1] - v).abs() <= 1e-9 * lowest.1.abs());
    }

    // The surface over the carriageway (a beam deck: |y| <= 10 m): linear in y through the
    // twist, so its row at y = 0 is the line of the track at y = 0, station for station.
    let surface = std::fs::read_to_string(out.join("influence_surface_midspan.csv")).unwrap();
    let mut surface_lines = surface.lines();
    let header: Vec<&str> = surface_lines.next().unwrap().split(',').collect();
    let centre = header.iter().position(|name| *name == "y_0.000" || *name == "y_-0.000").unwrap();
    let table: Vec<Vec<f64>> =
        surface_lines.map(|line| line.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(table.len(), rows.len());
    for (row, (x, v)) in table.iter().zip(&rows) {
        assert!((row[0] - x).abs() <= 1e-6, "{} against {x}", row[0]);
        assert!((row[centre] - v).abs() <= 1e-9 * lowest.1.abs(), "{} against {v} at x = {x}", row[centre]);
    }
    let (shape, values) = read_npy(&out.join("influence_surface_midspan.npy"));
    assert_eq!(shape, vec![table.len(), header.len()]);
    for (index, value) in table.iter().flatten().enumerate() {
        assert!((values[index] - value).abs() <= 1e-9 * value.abs().max(1e-12), "{} against {value}", values[index]);
    }
    let (shape, stations) = read_npy(&out.join("influence_surface_midspan_y_m.npy"));
    assert_eq!(shape, vec![header.len() - 1]);
    assert!((stations[centre - 1]).abs() < 1e-9, "{stations:?}");
    assert!(out.join("influence_surface_midspan.png").exists() && out.join("influence_surface_midspan.svg").exists());
    let refused = hashi(&["influence", scenario.to_str().unwrap(), "--output", "midspan_acceleration"]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("no static response"));
}
