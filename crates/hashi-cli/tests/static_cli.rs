//! `hashi static` end to end: the Scordelis-Lo example, a continuous beam's TOML load cases
//! (line load, settlement, combination) against closed forms, the files of `--out` and `--vtk`, and bad
//! input refused with a located error.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::Command;

fn repository_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn hashi(arguments: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_hashi")).args(arguments).current_dir(repository_root()).output().unwrap()
}

fn temporary(name: &str) -> PathBuf {
    let directory = std::env::temp_dir().join(format!("hashi-static-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&directory).unwrap();
    directory
}

/// MacNeal & Harder (1985), Table 6: the shipped example's free-edge deflection is the
/// benchmark's 0.3024 within 2 % (16 × 16 quadrilaterals, as in static_benchmarks.rs); its
/// pressure case equals its self-weight case (the same 90 per unit area), and `--out` writes
/// results.json (schema_version, units), points.csv and reactions.csv.
#[test]
fn scordelis_lo_example_gives_the_benchmark_deflection() {
    let out = temporary("slo");
    let output = hashi(&["static", "examples/scordelis-lo-roof-static.toml", "--json", "--out", out.to_str().unwrap()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["schema_version"].as_u64(), Some(1));
    assert_eq!(json["units"]["displacement_m"].as_str(), Some("m"));
    let w = |result: usize| json["results"][result]["points"][0]["displacement_m"][2].as_f64().unwrap();
    println!("w_A = {} (self-weight), {} (pressure)", w(0), w(1));
    assert!((w(0) + 0.3024).abs() < 0.02 * 0.3024, "{}", w(0));
    assert!((w(0) - w(1)).abs() < 1e-9 * w(0).abs());
    assert!((w(2) - 2.0 * w(0)).abs() < 1e-9 * w(0).abs());
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(written, json);
    let points = std::fs::read_to_string(out.join("points.csv")).unwrap();
    assert!(points.starts_with("result,kind,point,node,ux_m"), "{points}");
    assert_eq!(points.lines().count(), 4, "{points}");
    assert!(std::fs::read_to_string(out.join("reactions.csv")).unwrap().starts_with("result,kind,node,dof,value"));
    std::fs::remove_dir_all(out).unwrap();
}

const BEAM: &str = r#"
title = "two spans"
[bridge.continuous_beam]
spans_m = [10.0, 10.0]
elements_per_span = 8
supports = [{ kind = "pin" }, { kind = "roller" }, { kind = "roller" }]

[bridge.continuous_beam.section]
youngs_modulus_pa = 2.1e11
shear_modulus_pa = 8.1e10
area_m2 = 0.1
second_moment_vertical_m4 = 0.02
second_moment_lateral_m4 = 0.05
torsion_constant_m4 = 0.01
mass_per_length_kg_per_m = 800.0
rotary_inertia_kg_m2_per_m = 120.0
"#;

/// A settled middle support of a two-span beam written in TOML (`settlements`), and a line
/// load: the mid-span deflection of span 1 against the force method
/// (`analytical::statics::TwoSpanSettlement`, w(L/2) = δ (L/2)(3L² − L²/4)/(2L³) = 11δ/16) and
/// the combination = the factored sum; to 1e-8 (the Hermite beam is exact here).
#[test]
fn continuous_beam_settlement_from_toml_matches_the_force_method() {
    let directory = temporary("beam");
    let file = directory.join("beam.toml");
    let text = format!(
        "{BEAM}
[[load_cases]]
name = \"settle\"
settlements = [{{ support = 1, dof = \"uz\", displacement_m = -0.01 }}]

[[load_cases]]
name = \"traffic\"
line_loads = [{{ force_n_per_m = [0.0, 0.0, -2.0e4] }}]

[[combinations]]
name = \"both\"
factors = {{ settle = 1.0, traffic = 1.5 }}
"
    );
    std::fs::write(&file, text).unwrap();
    let output = hashi(&["static", file.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let point = |result: usize| {
        let points = json["results"][result]["points"].as_array().unwrap();
        let mid = points.iter().find(|p| p["name"] == "span1-mid").unwrap();
        mid["displacement_m"][2].as_f64().unwrap()
    };
    let exact = -0.01 * 11.0 / 16.0;
    println!("span1-mid under the settlement: {} m (force method {exact} m)", point(0));
    assert!((point(0) - exact).abs() < 1e-8 * 0.01);
    assert!((point(2) - (point(0) + 1.5 * point(1))).abs() < 1e-12);
    let vtk = directory.join("vtk");
    let plain = hashi(&["static", file.to_str().unwrap(), "--vtk", vtk.to_str().unwrap()]);
    assert!(plain.status.success(), "{}", String::from_utf8_lossy(&plain.stderr));
    let table = String::from_utf8_lossy(&plain.stdout);
    assert!(table.contains("span1-mid") && table.contains("combination"), "{table}");
    // `--vtk`: one displaced shape per case and combination (their content: hashi-output's vtk.rs).
    let collection = std::fs::read_to_string(vtk.join("static.pvd")).unwrap();
    for name in ["settle", "traffic", "both"] {
        assert!(collection.contains(&format!("file=\"{name}.vtu\"")), "{collection}");
        assert!(vtk.join(format!("{name}.vtu")).is_file());
    }
    std::fs::remove_dir_all(directory).unwrap();
}

/// Bad input is refused with the file, line, column and field: a combination naming a case
/// that does not exist, a pressure on a bridge without that shell group, and a settlement of a
/// DOF no support fixes.
#[test]
fn bad_static_input_names_the_file_line_and_field() {
    let directory = temporary("bad");
    let cases = [
        (
            "[[load_cases]]\nname = \"dead\"\nself_weight = true\n\n[[combinations]]\nname = \"uls\"\nfactors = { dead = 1.35, live = 1.5 }\n",
            ":24:26:",
            "combinations[0].factors.live",
            "no load case `live`",
        ),
        (
            "[[load_cases]]\nname = \"wet\"\npressure = [{ group = \"deck\", value_pa = -100.0 }]\n",
            ":20:",
            "load_cases[0].pressure[0].group",
            "no shell group `deck`",
        ),
        (
            "[[load_cases]]\nname = \"slide\"\nsettlements = [{ support = 1, dof = \"ux\", displacement_m = 0.01 }]\n",
            ":20:",
            "load_cases[0].settlements[0].dof",
            "only a fixed DOF can settle",
        ),
    ];
    for (index, (tail, line, field, message)) in cases.iter().enumerate() {
        let file = directory.join(format!("bad{index}.toml"));
        std::fs::write(&file, format!("{BEAM}\n{tail}")).unwrap();
        let output = hashi(&["static", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&output.stderr);
        println!("{stderr}");
        assert!(!output.status.success());
        assert!(stderr.contains(&format!("bad{index}.toml{line}")), "{stderr}");
        assert!(stderr.contains(&format!("field `{field}`")), "{stderr}");
        assert!(stderr.contains(message), "{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    std::fs::remove_dir_all(directory).unwrap();
}
